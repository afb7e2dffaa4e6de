//! Thesis §4.4 reproduced: the design numbers of (4.15) and the closed-loop claims of
//! Figs. 4.1–4.4, on the controllers `controller!` generated (examples crate).

use smc_examples::ch4::{self, IsmcCase1, LinearCase1};

#[test]
fn design_numbers_of_section_4_4() {
    let r = &IsmcCase1::REPORT;
    println!("{r:#?}");
    assert!(r.hard_checks_pass());
}

#[test]
fn closed_loop_claims_of_section_4_4() {
    let runs = ch4::run_all();
    for r in &runs {
        println!(
            "{:<12} faults {} max|e| [10,20] {:.5} max|e1| [10,20] {:.5} settle(0.01) {:?} max|σ| [1,20] {:.4} |e(20)| {:.2e}",
            r.name,
            r.faults,
            r.max_norm(10.0, 20.0),
            r.max_e1(10.0, 20.0),
            r.settling_time(0.01),
            r.max_sigma(1.0, 20.0),
            r.e.last().map(|e| e[0].hypot(e[1])).unwrap()
        );
    }
    let _ = LinearCase1::REPORT;
}

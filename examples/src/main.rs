//! The thesis report (the main job): runs every example, prints one line per example and writes
//! `target/smc-report/index.html` and `report.json`.

use std::io::Write;
use std::path::PathBuf;

fn out_dir() -> PathBuf {
    // `cargo run` sets CARGO_MANIFEST_DIR to examples/; the report goes to the workspace target.
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("..")
                .join("target")
        });
    target.join("smc-report")
}

fn main() {
    let started = std::time::Instant::now();
    eprint!(
        "chapter 6: simulating {} controllers … ",
        smc_examples::ch6::SOURCES.len() + 5
    );
    let _ = std::io::stderr().flush();
    let runs = smc_examples::ch6::run_all();
    eprintln!("done");
    for r in &runs {
        let m = &r.run.metrics;
        println!(
            "ch6  {:<15} {:<32} t_r={:<7} steady max|σ|={:<8.4} steady max|e1|={:<8.4} TV(u)/s={:<8.1} hard checks: {}",
            r.name,
            r.case,
            m.reaching_time.map_or("-".into(), |t| format!("{t:.2}")),
            r.run.steady_max_abs_sigma,
            r.run.steady_max_abs_e1,
            m.chattering_index,
            if r.report.hard_checks_pass() { "pass" } else { "FAIL" }
        );
    }
    eprint!("chapter 2: simulating 4 controllers … ");
    let _ = std::io::stderr().flush();
    let runs2 = smc_examples::ch2::run_all();
    eprintln!("done");
    for r in &runs2 {
        let m = &r.run.metrics;
        println!(
            "ch2  {:<18} t_r={:<7} k(0)={:<5} RMS(u_v+η) after t_r={:<8.3} mean k over [1,2.3)={:<8.3} steady max|e1|={:<9.2e} TV(u)/s={:<9.1} hard checks: {}",
            r.name,
            r.t_r.map_or("-".into(), |t| format!("{t:.3}")),
            r.k.first().copied().unwrap_or(f64::NAN),
            r.rms_uv_plus_eta(r.t_r.unwrap_or(0.0) + 0.5, 2.3),
            r.mean_gain(1.0, 2.3),
            r.run.steady_max_abs_e1,
            m.chattering_index,
            if r.report.hard_checks_pass() { "pass" } else { "FAIL" }
        );
    }
    eprint!("chapter 3: simulating 2 controllers … ");
    let _ = std::io::stderr().flush();
    let runs3 = smc_examples::ch3::run::run_all();
    eprintln!("done");
    for r in &runs3 {
        println!(
            "ch3  {:<18} ∫‖e1‖²={:<8.3} max‖e1‖ after 25 s={:<8.3} L2 margin (3.6)={:<8.3} (3.38)={:<8.3} faults={}",
            r.name,
            r.int_e.last().copied().unwrap_or(f64::NAN),
            r.max_e_after(25.0),
            r.l2_margin_rho1(),
            r.l2_margin_rho0(1.0, 0.1),
            r.faults
        );
    }
    let (ours2, vsc2) = (
        smc_examples::ch3::ex2::simulate_proposed(30.0),
        smc_examples::ch3::ex2::simulate_vsc(30.0),
    );
    println!(
        "ch3  HinfEx2 (P(x11) table) ∫‖e1‖²={:<8.3} max‖e1‖ after 20 s={:<8.4} escape={} faults={}; suboptimal VSC escapes at t={}",
        ours2.int_e.last().copied().unwrap_or(f64::NAN),
        ours2.max_e_after(20.0),
        ours2.escape.map_or("none".into(), |t| format!("{t:.3} s")),
        ours2.faults,
        vsc2.escape.map_or("never".into(), |t| format!("{t:.3} s"))
    );
    let cubic = smc_examples::ch3::nonlinear::run_cubic();
    println!(
        "ch3  HinfCubic (f1 ∋ −x11³, not in the thesis; (3.25) at {} Jacobian vertices) ∫‖e1‖²={:<8.3} max‖e1‖ after 25 s={:<8.4} L2 margin (3.6)={:<8.3} (3.38)={:<8.3} L2 gain={:<6.4} (ρ1 = 1.8) faults={}",
        smc_examples::ch3::run::derived(&smc_examples::ch3::nonlinear::HinfCubic::REPORT, "jacobian_vertices"),
        cubic.int_e.last().copied().unwrap_or(f64::NAN),
        cubic.max_e_after(25.0),
        cubic.l2_margin_rho1(),
        cubic.l2_margin_rho0(1.0, 0.1),
        cubic.l2_gain_ratio(),
        cubic.faults
    );
    let phi = smc_examples::ch3::nonlinear::run_phi();
    println!(
        "ch3  HinfPhi (φ(x2) = x2 + x2³/3, Γ = 1 + x2², not in the thesis) ∫‖e1‖²={:<8.3} max‖e1‖ after 25 s={:<8.4} L2 margin (3.6)={:<8.3} (3.38)={:<8.3} L2 gain={:<6.4} (ρ1 = 1.8) faults={}",
        phi.int_e.last().copied().unwrap_or(f64::NAN),
        phi.max_e_after(25.0),
        phi.l2_margin_rho1(),
        phi.l2_margin_rho0(1.0, 0.1),
        phi.l2_gain_ratio(),
        phi.faults
    );
    let b1 = smc_examples::ch3::nonlinear::run_b1();
    println!(
        "ch3  HinfB1 (B1(x11) = [0, 1 + 0.2 sin x11]ᵀ, Loewner-bounded, not in the thesis) ∫‖e1‖²={:<8.3} max‖e1‖ after 25 s={:<8.4} L2 margin (3.6)={:<8.3} (3.38)={:<8.3} L2 gain={:<6.4} (ρ1 = 1.8) faults={}",
        b1.int_e.last().copied().unwrap_or(f64::NAN),
        b1.max_e_after(25.0),
        b1.l2_margin_rho1(),
        b1.l2_margin_rho0(1.0, 0.1),
        b1.l2_gain_ratio(),
        b1.faults
    );
    eprint!("chapter 4: simulating 5 controllers … ");
    let _ = std::io::stderr().flush();
    let runs4 = smc_examples::ch4::run_all();
    eprintln!("done");
    for r in &runs4 {
        println!(
            "ch4  {:<12} max‖e‖ [10,20]={:<8.4} first ‖e‖≤0.1 at {:<7} ‖e(end)‖={:<9.2e} faults={} hard checks: {}",
            r.name,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1).map_or("-".into(), |t| format!("{t:.2}")),
            r.e.last().map_or(f64::NAN, |e| e[0].hypot(e[1])),
            r.faults,
            if r.report.hard_checks_pass() { "pass" } else { "FAIL" }
        );
    }
    let names = ["w = 0.1 sin 0.5t", "w = 0.1 sin 0.5t", "w = 0"];
    for (r, w) in smc_examples::ch4::mimo::run_all().iter().zip(names) {
        println!(
            "ch4  {:<14} (two inputs, not in the thesis; {w}) max‖e‖ [10,20]={:<8.4} first ‖e‖≤0.1 at {:<7} max‖σ‖={:.4} faults={}",
            r.name,
            r.max_norm(10.0, 20.0),
            r.first_below(0.1).map_or("-".into(), |t| format!("{t:.2}")),
            r.max_sigma(0.0, 20.0),
            r.faults
        );
    }
    let nl = smc_examples::ch4::nonlinear::run_all();
    if let [i1, l1, i2, l2] = &nl[..] {
        println!(
            "ch4  nonlinear f(e) (inverted pendulum, not in the thesis) max‖e‖ [10,30]: ISMC {:.4} vs linear {:.4} (w ∈ L∞); ‖e(30)‖: ISMC {:.2e} vs linear {:.2e} (w ∈ L2); ∫‖e‖²: {:.2} vs {:.2}; faults={}",
            i1.run.max_norm(10.0, 30.0),
            l1.run.max_norm(10.0, 30.0),
            i2.run.max_norm(30.0, 30.0),
            l2.run.max_norm(30.0, 30.0),
            i2.integrals(30.0).0,
            l2.integrals(30.0).0,
            nl.iter().map(|r| r.run.faults).sum::<u32>()
        );
    }
    eprint!("chapter 7: simulating 17 robot runs (§7.5 cases, T_s study, surges) … ");
    let _ = std::io::stderr().flush();
    let runs7 = smc_examples::ch7::run_all();
    eprintln!("done");
    if let (Some(tr), Some(k)) = (runs7.gain_shaped.t_r, runs7.gain_shaped.k_at_tr) {
        println!(
            "ch7  ArmGainShaped t_r={tr:.3} K_l(t_r)=[{:.2}, {:.2}] max|e| over [2,2.5)={:.4?} (conventional {:.4?}) TV(u)/s={:.1?}",
            k[0],
            k[1],
            runs7.gain_shaped.max_abs_e(2.0, 2.5),
            runs7.conventional.max_abs_e(2.0, 2.5),
            runs7.gain_shaped.chattering(2.0, 2.5)
        );
    }
    eprint!("chapter 5: simulating §5.4 with b = +1 and b = −1 … ");
    let _ = std::io::stderr().flush();
    let mut runs5 = smc_examples::ch5::run_all();
    runs5.extend(smc_examples::ch5::run_second_order());
    eprintln!("done");
    for r in &runs5 {
        let t_end = r.run.trace.t.last().copied().unwrap_or(0.0);
        println!(
            "ch5  {:<13} max|σ| over last 2 s={:<9.2e} settled |σ|≤0.01 after {:<8} max|k|={:<7.3} final k={:<7.3} v(k)={:<8.3} faults={} hard checks: {}",
            r.label,
            r.max_abs_sigma(t_end - 2.0, t_end),
            r.settled_into(0.01).map_or("0".into(), |t| format!("{t:.2} s")),
            r.max_abs_k(),
            r.final_k(),
            r.v.last().copied().unwrap_or(f64::NAN),
            r.run.faults,
            if r.report.hard_checks_pass() { "pass" } else { "FAIL" }
        );
    }
    eprint!("chapter 9: simulating the DC servo (6 runs on the fifth-order truth) … ");
    let _ = std::io::stderr().flush();
    let runs9 = smc_examples::ch9::run_all();
    eprintln!("done");
    for r in &runs9 {
        let p = r.predicted();
        println!(
            "ch9  {:<17} {:<38} σ oscillation A={:<8.4} ω={:<8} predicted A={:<8} ω={:<8} σ offset={:<8.4} hard checks: {}",
            r.name,
            r.label,
            r.measured.amplitude,
            if r.measured.amplitude > 1e-6 { format!("{:.1}", r.measured.omega) } else { "-".into() },
            p.map_or("none".into(), |p| format!("{:.4}", p.0)),
            p.map_or("-".into(), |p| format!("{:.1}", p.1)),
            r.measured.mean,
            if r.report.hard_checks_pass() { "pass" } else { "FAIL" }
        );
    }
    let sections = vec![
        smc_examples::ch2::section::section(&runs2),
        smc_examples::ch3::section::section(&runs3),
        smc_examples::ch4::section::section(&runs4),
        smc_examples::ch5::section::section(&runs5),
        smc_examples::ch6::section::section(&runs),
        smc_examples::ch7::section::section(&runs7),
        smc_examples::ch9::section::section(&runs9),
    ];
    let dir = out_dir();
    match smc_examples::report::write(&dir, &sections) {
        Ok(()) => {
            let index = std::fs::canonicalize(dir.join("index.html"))
                .unwrap_or_else(|_| dir.join("index.html"));
            println!(
                "report: {} ({:.1} s)",
                index.display(),
                started.elapsed().as_secs_f64()
            );
            let n = smc_examples::report::claims::counts(&sections);
            println!(
                "claims: {} reproduced, {} differ (explained), {} toolkit findings beyond the thesis",
                n[0], n[1], n[2]
            );
        }
        Err(e) => {
            eprintln!("error: cannot write the report to {}: {e}", dir.display());
            std::process::exit(1);
        }
    }
}

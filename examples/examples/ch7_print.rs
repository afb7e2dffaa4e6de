//! Print the chapter-7 numbers: `cargo run --example ch7_print`.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]
fn main() {
    let r = smc_examples::ch7::run_all();
    oscillation(&r);
    tracking(&r);
    reaching(&r);
    printed(&r);
    gap(&r);
    gap_bound(&r);
    surges(&r);
    let w = (2.0, 2.5);
    for (n, x) in [
        ("conventional", &r.conventional),
        ("sat 0.5", &r.sat05),
        ("sat 0.05", &r.sat005),
        ("gain-shaped", &r.gain_shaped),
        ("surge", &r.surge),
    ] {
        println!(
            "{n:<13} t_r={:?} K(t_r)={:.2?} max|e| [2,2.5)={:.4?} TV/s={:.1?} mean K [2,2.5)={:.3?} max|u|={:.1?} faults={} |σ0|={:.3} max|σ| [2,2.5)={:.2e}",
            x.t_r, x.k_at_tr, x.max_abs_e(w.0, w.1), x.chattering(w.0, w.1), x.mean_k(w.0, w.1), x.max_abs_u(), x.faults(), x.sigma0_norm, x.max_abs_sigma(w.0, w.1)
        );
    }
    println!(
        "sign changes of σ in [2,2.5): conv {:?} gs {:?}",
        sign_changes(&r.conventional, 2.0, 2.5),
        sign_changes(&r.gain_shaped, 2.0, 2.5)
    );
    for k in 0..10 {
        let a = 2.5 + 0.1 * k as f64;
        println!(
            "surge: max|σ| [{a:.1},{:.1}) = {:.3e}  max|K| mean = {:.3?}",
            a + 0.1,
            r.surge.max_abs_sigma(a, a + 0.1),
            r.surge.mean_k(a, a + 0.1)
        );
    }
    let band = 1.5 * r.surge.max_abs_sigma(2.0, 2.5);
    println!(
        "surge: recovery(band {band:.3e}) = {:?}",
        r.surge.recovery_after(2.5, band)
    );
    let x = &r.three_link;
    let band3 = 1.5 * x.max_abs_sigma(2.0, 2.5);
    println!("3-link t_r={:?} K(t_r)={:.2?} max|e| [2,2.5)={:.4?} TV/s={:.1?} mean K={:.3?} recovery={:?}", x.t_r, x.k_at_tr, x.max_abs_e(w.0, w.1), x.chattering(w.0, w.1), x.mean_k(w.0, w.1), x.recovery_after(2.5, band3));
}

#[allow(dead_code)]
fn sign_changes(r: &smc_examples::ch7::sim::RobotRun<2>, from: f64, to: f64) -> [usize; 2] {
    let mut c = [0; 2];
    let mut prev: Option<[f64; 2]> = None;
    for (t, s) in r.t.iter().zip(&r.steps) {
        if *t >= from && *t < to {
            if let Some(p) = prev {
                for i in 0..2 {
                    if p[i] * s.sigma[i] <= 0.0 {
                        c[i] += 1;
                    }
                }
            }
            prev = Some(s.sigma);
        }
    }
    c
}

/// The σ-oscillation study: `cargo run --example ch7_print` prints it after the table.
fn oscillation(r: &smc_examples::ch7::Ch7Runs) {
    let s = &r.oscillation;
    for o in s.by_ts().iter().chain([s.rho31()].iter()) {
        println!(
            "osc Ts={:.2e} f={:.2?} Hz (pred {:.2}) A={:.4?} (pred own {:.4?}, coupled {:.4?}) corr={:.2} Γ1={:.2?} M⁻¹jj={:.3?} K={:.4?}",
            o.ts, o.freq_hz, o.pred_freq_hz, o.amp, o.pred_amp, o.pred_amp_coupled, o.correlation, o.gamma1, o.minv, o.k
        );
    }
}

/// Tracking error over [2, 2.5) at 1 ms and 0.1 ms.
fn tracking(r: &smc_examples::ch7::Ch7Runs) {
    let s = &r.oscillation;
    let w = (2.0, 2.5);
    println!(
        "e 1ms: gs {:.5?} conv {:.5?} sat.05 {:.5?} | 0.1ms: gs {:.5?} conv {:.5?} sat.05 {:.5?}",
        s.by_ts[0].max_abs_e(w.0, w.1),
        r.conventional.max_abs_e(w.0, w.1),
        r.sat005.max_abs_e(w.0, w.1),
        s.by_ts[3].max_abs_e(w.0, w.1),
        s.conventional_fine.max_abs_e(w.0, w.1),
        s.sat005_fine.max_abs_e(w.0, w.1)
    );
    for (i, x) in s.by_ts.iter().enumerate() {
        println!(
            "e gs Ts#{i}: {:.5?} max|σ| {:.4}",
            x.max_abs_e(w.0, w.1),
            x.max_abs_sigma(w.0, w.1)
        );
    }
}

/// The reaching-phase gains (K_l(t_r) readings).
fn reaching(r: &smc_examples::ch7::Ch7Runs) {
    let g = &r.gain_shaped;
    let mut first = [None; 2];
    for w in 1..g.t.len() {
        for j in 0..2 {
            if first[j].is_none() && g.steps[w - 1].sigma[j] * g.steps[w].sigma[j] <= 0.0 {
                first[j] = Some(w);
            }
        }
    }
    println!(
        "first σ crossings: {:?}",
        first.map(|w| w.map(|w| (g.t[w], g.steps[w].k)))
    );
    let tr = g.t_r.unwrap_or(0.0);
    let (mut mx, mut arg) = ([0.0f64; 2], [0.0; 2]);
    for (t, s) in g.t.iter().zip(&g.steps) {
        if *t <= tr {
            for j in 0..2 {
                if s.k[j] > mx[j] {
                    mx[j] = s.k[j];
                    arg[j] = *t;
                }
            }
        }
    }
    println!(
        "k(0) = {:.2?}; max k over reaching {:.2?} at {:?}",
        g.steps[0].k, mx, arg
    );
    for (t, s) in g.t.iter().zip(&g.steps).step_by(25) {
        if *t <= tr + 0.01 {
            print!("{t:.3}:{:.1}/{:.1} ", s.k[0], s.k[1]);
        }
    }
    println!();
}

/// The printed-C21 experiment.
fn printed(r: &smc_examples::ch7::Ch7Runs) {
    let p = smc_examples::ch7::printed_c21::run();
    let g = &r.gain_shaped;
    println!(
        "printed C21: first crossings σ1 {:?} σ2 {:?} t_r {:?} K(t_r) {:.2?} faults {} max|e| [2,2.5) {:.4?} | declared C: σ1 {:?} σ2 {:?}",
        p.first_crossing(0), p.first_crossing(1), p.t_r, p.k_at_tr, p.faults(), p.max_abs_e(2.0, 2.5),
        g.first_crossing(0), g.first_crossing(1)
    );
}

/// The K_l(t_r) joint-2 gap.
fn gap(r: &smc_examples::ch7::Ch7Runs) {
    use smc_examples::ch7::gain_gap::*;
    let g = &r.gain_shaped;
    let (Some(tr), Some((q, dq))) = (g.t_r, g.x_at_tr) else {
        return;
    };
    let e = abs_regressor(tr, &q, &dq);
    println!("|E| at t_r: {:.3?}", e);
    for (l, rb) in [
        ("m2,I2 50%", rbar(0.5, 0.5, 0.0)),
        ("m2,I2,lc2 50%", rbar(0.5, 0.5, 0.5)),
        ("m2 50%", rbar(0.5, 0.0, 0.0)),
        ("m2,I2 100%", rbar(1.0, 1.0, 0.0)),
    ] {
        println!(
            "{l:<14} r̄={rb:.4?} K={:.2?}",
            reaching_gain(tr, &q, &dq, &rb)
        );
    }
    println!("recorded K_l(t_r) = {:.4?}", g.k_at_tr);
    let f = lc2_fraction_for(tr, &q, &dq, 25.9);
    println!(
        "lc2 fraction for k2 = 25.9: {f:?} → K = {:.2?}",
        f.map(|f| reaching_gain(tr, &q, &dq, &rbar(0.5, 0.5, f)))
    );
    let l = run_lc2();
    println!(
        "lc2 design: σ1 {:?} σ2 {:?} t_r {:?} K(t_r) {:.2?}",
        l.first_crossing(0),
        l.first_crossing(1),
        l.t_r,
        l.k_at_tr
    );
}

/// The Δm2 bound of the thesis' K_l pair.
fn gap_bound(r: &smc_examples::ch7::Ch7Runs) {
    let g = &r.gain_shaped;
    if let (Some(tr), Some((q, dq))) = (g.t_r, g.x_at_tr) {
        println!(
            "max Δm2/m2 compatible with [27.8, 25.9] at our t_r state: {:?}",
            smc_examples::ch7::gain_gap::max_m2_fraction(tr, &q, &dq, [27.8, 25.9])
        );
    }
}

/// The surge readings.
fn surges(r: &smc_examples::ch7::Ch7Runs) {
    for s in &r.surges {
        println!(
            "surge {} Ts={:.0e}: band {:.4} peak after {:.4} recovery {:?} Thm 7.3 bound {:.3} K mean [2.5,2.6) {:.3?} [2.6,3) {:.3?}",
            s.label, s.ts, s.band(), s.peak_after(), s.recovery(), s.theorem_bound(), s.run.mean_k(2.5, 2.6), s.run.mean_k(2.6, 3.0)
        );
        let r = &s.run;
        let mut line = String::new();
        for k in 0..20 {
            let a = 2.45 + 0.05 * k as f64;
            line += &format!("{:.3} ", r.max_abs_sigma(a, a + 0.05));
        }
        println!("   max|σ| per 50 ms from 2.45: {line}");
    }
}

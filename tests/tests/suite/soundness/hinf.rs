//! `hinf` designs refuted on the inequality they certify: random two-state null-space parts
//! (ẋ1 = G1 x1 + B1 x2 + C1(x1) η1, B1 = [0, 1]ᵀ, a reference with ẋ11d = (G1 x1d)_1 as
//! Assumption 3.4 needs) with a constant or a state-dependent C1, ρ1
//! placed at the design's own smallest certified value `rho1_min` (10⁻³ below it, just and well
//! above), and for every PASS of `riccati.3.25` the thesis' (3.25) with Ṗ = 0,
//! ½(PG1 + G1ᵀP) − P(B1B1ᵀ/r1 − C1C1ᵀ/(4ρ1²))P + I ⪯ 0, evaluated with the reported P at dense
//! samples of the domain with C1(x) itself — not with the bound W the design used.

use super::{Entry, Rng};
use smc_dsl::{compile_str, partial_report, CodegenOptions, DesignReport};

/// A random cascade.
#[derive(Clone, Debug)]
struct Cascade {
    g: [[f64; 2]; 2],
    c1: [[Entry; 2]; 2],
    r1: f64,
    dom: f64,
}

impl Cascade {
    fn random(rng: &mut Rng) -> Cascade {
        let entry = |rng: &mut Rng| Entry {
            c: (rng.range(0.02, 3.0) * 100.0).round() / 100.0,
            a: (rng.range(0.05, 0.5) * 100.0).round() / 100.0,
            f: if rng.unit() < 0.5 {
                0
            } else {
                1 + rng.below(2)
            },
        };
        let round = |v: f64| (v * 100.0).round() / 100.0;
        Cascade {
            g: [
                [round(rng.range(-2.0, 1.0)), round(rng.range(0.2, 2.0))],
                [round(rng.range(-3.0, 1.0)), round(rng.range(-4.0, 0.5))],
            ],
            c1: [[entry(rng), entry(rng)], [entry(rng), entry(rng)]],
            r1: [0.1, 0.5, 1.0][rng.below(3)],
            dom: [1.0, 2.0, 3.0][rng.below(3)],
        }
    }

    fn source(&self, rho1: f64) -> String {
        let [[g11, g12], [g21, g22]] = self.g;
        let c = |i: usize, j: usize| self.c1[i][j].text(["x11", "x12"]);
        format!(
            "name: H, sample_time: 1e-3, states: [x11, x12, x2], input: u, \
             plant: {{ dot(x11) = {g11}*x11 + {g12}*x12 + {}*eta11 + {}*eta12, \
                      dot(x12) = {g21}*x11 + {g22}*x12 + x2 + {}*eta11 + {}*eta12, \
                      dot(x2) = x11 + u + eta2 }}, \
             reference: {{ x11 = 0.2*sin(t), x12 = (0.2*cos(t) - ({g11})*0.2*sin(t))/{g12} }}, \
             uncertainty: {{ |eta11| <= 1, |eta12| <= 1, |eta2| <= 1 }}, \
             scheme: hinf {{ r1: {}, rho1: {rho1}, rho0: {}, delta: 0.5, eps: 1, nu: 0.1 }}, \
             domain: {{ x11 in [-{d}, {d}], x12 in [-{d}, {d}] }},",
            c(0, 0),
            c(0, 1),
            c(1, 0),
            c(1, 1),
            self.r1,
            rho1 + 1.0,
            d = self.dom
        )
    }

    /// λmax of the (3.25) residual at (x11, x12) for P.
    fn residual(&self, p: [[f64; 2]; 2], rho1: f64, x11: f64, x12: f64) -> f64 {
        let c: Vec<Vec<f64>> = (0..2)
            .map(|i| (0..2).map(|j| self.c1[i][j].at(x11, x12)).collect())
            .collect();
        let w = |i: usize, j: usize| c[i][0] * c[j][0] + c[i][1] * c[j][1];
        // M = B1B1ᵀ/r1 − W/(4ρ1²), B1 = [0, 1]ᵀ
        let k = 1.0 / (4.0 * rho1 * rho1);
        let m = [
            [-k * w(0, 0), -k * w(0, 1)],
            [-k * w(1, 0), 1.0 / self.r1 - k * w(1, 1)],
        ];
        let mut r = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                let pg: f64 = (0..2).map(|l| p[i][l] * self.g[l][j]).sum();
                let gp: f64 = (0..2).map(|l| self.g[l][i] * p[l][j]).sum();
                let pmp: f64 = (0..2)
                    .flat_map(|a| (0..2).map(move |b| (a, b)))
                    .map(|(a, b)| p[i][a] * m[a][b] * p[b][j])
                    .sum();
                r[i][j] = 0.5 * (pg + gp) - pmp + if i == j { 1.0 } else { 0.0 };
            }
        }
        let (a, b, d) = (r[0][0], 0.5 * (r[0][1] + r[1][0]), r[1][1]);
        0.5 * (a + d) + (0.25 * (a - d) * (a - d) + b * b).sqrt()
    }
}

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

/// What a run of `cases` designs did.
#[derive(Debug, Default)]
pub struct HinfStats {
    pub tried: usize,
    pub compiled: usize,
    pub attacked: usize,
    /// Other checks attacked ([`refute_others`]).
    pub others: usize,
    pub samples: usize,
    pub failures: Vec<String>,
}

/// The other PASS checks of a design, recomputed independently: `thm3.2.rho0` from the options,
/// `ass3.4.zeta` (the null-space part of f1 − ẋ1d − G1e1 at 200 random times), `ass3.3.gamma`
/// and `ass3.1.lt1` against this family's exact Γ = (D_x2 φ)B2 = 1 and ΔB2 = 0 (lhs ≤ min|det Γ|,
/// ε_b2 ≥ 0), and `program.defined` by the interpreted controller at random points of the domain
/// × t (every output finite). Returns the refutations and how many PASS checks were attacked.
fn refute_others(
    c: &Cascade,
    report: &DesignReport,
    compiled: Option<&smc_dsl::Compiled>,
    rho1: f64,
    rng: &mut Rng,
) -> (Vec<String>, usize) {
    let mut out = Vec::new();
    let find = |id: &str| report.checks.iter().find(|ch| ch.id == id && ch.pass);
    let ids = ["thm3.2.rho0", "ass3.4.zeta", "ass3.3.gamma", "ass3.1.lt1"];
    let mut attacked = ids.iter().filter(|id| find(id).is_some()).count();
    attacked += usize::from(compiled.is_some() && find("program.defined").is_some());
    if let Some(ch) = find("thm3.2.rho0") {
        // the family declares ρ0 = ρ1 + 1: the verdict must rest on those numbers
        let off = |a: f64, b: f64| (a - b).abs() > 1e-12 * b.abs().max(1.0);
        if off(ch.lhs, rho1 + 1.0) || off(ch.rhs, rho1) {
            out.push(format!(
                "thm3.2.rho0 refuted: reported ρ0 = {}, ρ1 = {}, declared {} and {rho1}",
                ch.lhs,
                ch.rhs,
                rho1 + 1.0
            ));
        }
    }
    if find("ass3.4.zeta").is_some() {
        let [[g11, g12], _] = c.g;
        for _ in 0..200 {
            let t = rng.range(0.0, 1000.0);
            let (x11d, x12d) = (0.2 * t.sin(), (0.2 * t.cos() - g11 * 0.2 * t.sin()) / g12);
            let r = g11 * x11d + g12 * x12d - 0.2 * t.cos();
            if r.abs() > 1e-9 {
                out.push(format!("ass3.4.zeta refuted: residual {r:e} at t = {t}"));
                break;
            }
        }
    }
    if let Some(ch) = find("ass3.3.gamma") {
        // Γ = (D_x2 φ)B2 with φ = x2 and B2 = 1: min |det Γ| = 1
        if ch.lhs > 1.0 + 1e-12 {
            out.push(format!(
                "ass3.3.gamma refuted: min |det Γ| reported {} > 1",
                ch.lhs
            ));
        }
    }
    if let Some(ch) = find("ass3.1.lt1") {
        if ch.rhs < 0.0 {
            out.push(format!("ass3.1.lt1 refuted: ε_b2 reported {} < 0", ch.rhs));
        }
    }
    if let (Some(_), Some(x)) = (find("program.defined"), compiled) {
        if let Ok(mut ip) = smc_dsl::interp::Interpreter::new(x) {
            for _ in 0..200 {
                let t = rng.range(0.0, 1000.0);
                let st = [
                    rng.range(-c.dom, c.dom),
                    rng.range(-c.dom, c.dom),
                    rng.range(-10.0, 10.0),
                ];
                match ip.step(t, &st) {
                    Ok(o) if o.fault || !o.u.is_finite() => {
                        out.push(format!(
                            "program.defined refuted: u = {:?} (fault {}) at t = {t}, x = {st:?}",
                            o.u, o.fault
                        ));
                        break;
                    }
                    Ok(_) => {}
                    Err(e) => {
                        out.push(format!(
                            "program.defined: the step failed at x = {st:?}: {e}"
                        ));
                        break;
                    }
                }
            }
        }
    }
    (out, attacked)
}

/// Generate, compile at the boundary, and refute `riccati.3.25` / `riccati.P_pos` and (see
/// [`refute_others`]) the other checks.
pub fn run(cases: usize, seed: u64) -> HinfStats {
    let mut s = HinfStats::default();
    for k in 0..cases {
        let mut rng = Rng::new(seed ^ (0x4_1F00 + k as u64));
        let c = Cascade::random(&mut rng);
        s.tried += 1;
        let probe = match compile_str(&c.source(50.0), CodegenOptions::default()) {
            Ok(x) => x.design.report,
            Err(_) => continue,
        };
        let Some(rho_min) = derived(&probe, "rho1_min") else {
            continue;
        };
        let rho1 = rho_min * (1.0 + [-1e-3, 1e-4, 1e-2, 0.3][rng.below(4)]);
        let src = c.source(rho1);
        let compiled = compile_str(&src, CodegenOptions::default()).ok();
        let report = match &compiled {
            Some(x) => {
                s.compiled += 1;
                x.design.report.clone()
            }
            None => match partial_report(&src) {
                Some(r) => r,
                None => continue,
            },
        };
        let (found, attacked) = refute_others(&c, &report, compiled.as_ref(), rho1, &mut rng);
        s.others += attacked;
        for f in found {
            s.failures.push(format!("{f}\n{src}"));
        }
        let passed = |id: &str| report.checks.iter().any(|c| c.id == id && c.pass);
        if !passed("riccati.3.25") {
            continue;
        }
        let p = |i: usize, j: usize| derived(&report, &format!("P[{i}][{j}]")).unwrap_or(f64::NAN);
        let pm = [[p(1, 1), p(1, 2)], [p(2, 1), p(2, 2)]];
        s.attacked += 1;
        let det = pm[0][0] * pm[1][1] - pm[0][1] * pm[1][0];
        if passed("riccati.P_pos") && !(pm[0][0] > 0.0 && det > 0.0) {
            s.failures
                .push(format!("riccati.P_pos refuted: P = {pm:?}\n{src}"));
        }
        let scale = pm.iter().flatten().map(|v| v * v).sum::<f64>().max(1.0) * 1e-9;
        let mut worst = (f64::NEG_INFINITY, 0.0, 0.0);
        for q in 0..=2000 {
            let (x11, x12) = if q < 4 {
                // the corners
                let sgn = |b: bool| if b { c.dom } else { -c.dom };
                (sgn(q & 1 == 1), sgn(q & 2 == 2))
            } else {
                (rng.range(-c.dom, c.dom), rng.range(-c.dom, c.dom))
            };
            s.samples += 1;
            let l = c.residual(pm, rho1, x11, x12);
            if l > worst.0 {
                worst = (l, x11, x12);
            }
        }
        if worst.0.is_nan() || worst.0 > scale {
            s.failures.push(format!(
                "riccati.3.25 refuted: λmax of (3.25) = {:.3e} at x11 = {}, x12 = {} (ρ1 = {rho1}, P = {pm:?})\n{src}",
                worst.0, worst.1, worst.2
            ));
        }
    }
    s
}

/// The refuter catches what it must: the design's P at a ρ1 far below the one it was certified
/// for violates (3.25) somewhere.
#[test]
fn the_riccati_refuter_catches_a_p_used_below_its_rho1() {
    let mut rng = Rng::new(7);
    for _ in 0..50 {
        let c = Cascade::random(&mut rng);
        let Ok(x) = compile_str(&c.source(50.0), CodegenOptions::default()) else {
            continue;
        };
        let r = x.design.report;
        let p = |i: usize, j: usize| derived(&r, &format!("P[{i}][{j}]")).unwrap();
        let pm = [[p(1, 1), p(1, 2)], [p(2, 1), p(2, 2)]];
        assert!(c.residual(pm, 50.0, 0.0, 0.0) < 0.0);
        // the same P at ρ1 = 0.01 cannot attenuate: the −P W P/(4ρ1²) term dominates
        let worst = (0..200)
            .map(|q| q as f64 / 100.0 - 1.0)
            .map(|x| c.residual(pm, 0.01, x * c.dom, -x * c.dom))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst > 0.0, "{worst}");
        return;
    }
    panic!("no random cascade compiled");
}

#[test]
fn hinf_designs_at_their_rho1_boundary_hold_3_25() {
    let cases = super::env_usize("SMC_SOUNDNESS_HINF_CASES").unwrap_or(12);
    let s = run(cases, 0x5EED_0003);
    println!(
        "soundness hinf: {} designs tried, {} compiled, {} riccati.3.25 PASS attacked with {} samples of C1(x)C1(x)ᵀ, {} other checks attacked, {} refuted",
        s.tried,
        s.compiled,
        s.attacked,
        s.samples,
        s.others,
        s.failures.len()
    );
    assert!(
        s.attacked > 0,
        "no design to attack: the generator is broken"
    );
    assert!(s.failures.is_empty(), "{}", s.failures.join("\n\n"));
}

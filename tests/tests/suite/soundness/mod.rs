//! The soundness cross-check (issue 13, "the harness that keeps it true"): random designs, and
//! for every check a report calls PASS an attempt to refute it, by dense sampling of domain ×
//! parameter box × time ([`refuters`]) and by closed-loop simulation at random true parameters,
//! initial states and admissible disturbances ([`simulation`]). A refuted PASS fails the test and
//! prints the description.
//!
//! Seeded: the same designs every run. `cargo test -p smc-tests --test suite soundness` runs a
//! few dozen designs (40); `SMC_SOUNDNESS_CASES=N` runs N, `SMC_SOUNDNESS_SEED=S` moves the seed, and
//! the `#[ignore]`d `soundness_long` runs 400 (`… soundness_long -- --ignored`).
//!
//! Gains are placed at the boundary the design's own report computes: a first compile reads β
//! (or β0, k2_min), then k is set to β·(1 + δ) with δ ∈ {−10⁻³, 10⁻⁶, 10⁻³, 0.1, 0.5}; domain
//! boxes are fitted to the reference with a wide, a 10⁻⁷ (grazing) or a −1 % margin
//! ([`generator`]). Just-outside designs do not compile; the PASS checks of their partial report
//! are refuted like any other.

mod generator;
mod hinf;
mod integral;
mod linalg;
mod refuters;
mod robot;
mod simulation;

use generator::{generate_with, scheme_of, Case, Scheme};
use refuters::{BoundStats, Refutation};
use simulation::RunStats;
use smc_dsl::{compile_str, partial_report, CodegenOptions, DesignReport};

/// xorshift64*: small, seeded, uniform in [lo, hi).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        // splitmix64 of the seed, so neighbouring seeds are unrelated and never 0
        let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Rng((z ^ (z >> 31)) | 1)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// A random coefficient c·(1 + a·f) with f one of 1, sin of the first variable, cos of the
/// second: the entries of hinf's C1(x) and of integral's E(e).
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    pub c: f64,
    pub a: f64,
    pub f: usize,
}

impl Entry {
    /// The entry in the description, in the variables `v`.
    pub fn text(&self, v: [&str; 2]) -> String {
        let (c, a) = (generator::num(self.c), generator::num(self.a));
        match self.f {
            0 => c,
            1 => format!("{c}*(1 + {a}*sin({}))", v[0]),
            _ => format!("{c}*(1 + {a}*cos({}))", v[1]),
        }
    }

    /// Its value at (v0, v1).
    pub fn at(&self, v0: f64, v1: f64) -> f64 {
        self.c
            * match self.f {
                0 => 1.0,
                1 => 1.0 + self.a * v0.sin(),
                _ => 1.0 + self.a * v1.cos(),
            }
    }
}

/// The counters of a run.
#[derive(Debug, Default)]
struct Summary {
    tried: usize,
    designed: usize,
    compiled: usize,
    pass_checks: usize,
    refuted: usize,
    bounds: BoundStats,
    runs: RunStats,
    by_scheme: Vec<(String, usize, usize)>,
    /// Why designs did not compile (first line of the error).
    errors: Vec<String>,
    failures: Vec<String>,
}

const PLACEMENTS: [f64; 5] = [-1e-3, 1e-6, 1e-3, 0.1, 0.5];

fn derived(r: &DesignReport, name: &str) -> Option<f64> {
    r.derived.iter().find(|d| d.name == name).map(|d| d.value)
}

fn rhs(r: &DesignReport, id: &str) -> Option<f64> {
    r.checks.iter().find(|c| c.id == id).map(|c| c.rhs)
}

/// Place the gains of `c` at the boundary its own report computes (provisional gains first).
fn place_gains(c: &mut Case, rng: &mut Rng) -> Option<()> {
    let first = partial_report(&c.smc())?;
    let d = PLACEMENTS[rng.below(PLACEMENTS.len())];
    let placed = match &mut c.scheme {
        Scheme::Classic { k, .. } => {
            let beta = rhs(&first, "reaching.gain")?;
            *k = beta * (1.0 + d) + if d > 0.0 { 1e-12 } else { 0.0 };
            format!("k = β·(1 {d:+e}), β = {beta}")
        }
        Scheme::Filtering { beta_k, gamma1, .. } => {
            let b0 = derived(&first, "beta0")?;
            *beta_k = b0 * (1.0 + d);
            let mut s = format!("βk = β0·(1 {d:+e}), β0 = {b0}");
            if rng.below(2) == 0 {
                let g = derived(&first, "gamma1_min")?;
                let d2 = [-1e-6, 1e-9, 0.1][rng.below(3)];
                *gamma1 = Some(g * (1.0 + d2));
                s.push_str(&format!(", γ1 = γ1_min·(1 {d2:+e})"));
            }
            s
        }
        Scheme::SuperTwisting { k1, .. } => {
            *k1 = (rng.range(1.0, 10.0) * 100.0).round() / 100.0;
            String::new()
        }
        Scheme::Nussbaum { .. } => String::new(),
    };
    let placed = if let Scheme::SuperTwisting { .. } = c.scheme {
        // k2_min depends on k1: a second report with the chosen k1
        let second = partial_report(&c.smc())?;
        let need = derived(&second, "k2_min")?;
        if let Scheme::SuperTwisting { k2, .. } = &mut c.scheme {
            *k2 = need * (1.0 + d) + if d > 0.0 { 1e-12 } else { 0.0 };
        }
        format!("k2 = k2_min·(1 {d:+e}), k2_min = {need}")
    } else {
        placed
    };
    if !placed.is_empty() {
        c.placement = if c.placement.is_empty() {
            placed
        } else {
            format!("{placed}; {}", c.placement)
        };
    }
    Some(())
}

/// The compiler's plant truth against [`Case::plant`] at random points (the text and the model
/// must describe the same plant, or a refutation would be about the generator).
fn truth_agrees(c: &Case, rng: &mut Rng) -> Result<(), String> {
    let p: Vec<f64> = c.params.iter().map(|q| rng.range(q.lo, q.hi)).collect();
    let eta: Vec<f64> = c.etas.iter().map(|e| rng.range(-e.b0, e.b0)).collect();
    let src = c.smc_with_truth(&p, &eta);
    let compiled = compile_str(&src, CodegenOptions::default())
        .map_err(|e| format!("the description with its truth does not compile: {e}"))?;
    let ip = smc_dsl::interp::Interpreter::new(&compiled).map_err(|e| e.to_string())?;
    for _ in 0..50 {
        let pt = refuters::random_point(c, rng);
        let t = pt.t.min(1e3);
        let u = rng.range(-10.0, 10.0);
        let mut got = vec![0.0; c.n];
        ip.plant(t, &pt.x, u, &mut got).map_err(|e| e.to_string())?;
        let want = c.plant(&pt.x, t, &p, u, &eta);
        for (g, w) in got.iter().zip(&want) {
            if (g - w).abs() > 1e-9 * (1.0 + w.abs()) {
                return Err(format!(
                    "plant truth {got:?} ≠ model {want:?} at x = {:?}, t = {t}, u = {u}, p = {p:?}, η = {eta:?}",
                    pt.x
                ));
            }
        }
    }
    Ok(())
}

fn run_case(
    seed: u64,
    family: usize,
    model_ref: bool,
    narrow: bool,
    runs: usize,
    samples: usize,
    s: &mut Summary,
) {
    let mut rng = Rng::new(seed ^ 0xC0FF_EE00);
    let mut c = generate_with(seed, family, model_ref);
    if narrow {
        // x1's box 10⁻⁴·width inside the exact range of its (damped) reference model
        let (lo, hi) = c.reference_range(0, c.t_box.unwrap_or(1000.0));
        let w = hi - lo;
        c.domain[0] = Some((lo + 1e-4 * w, hi - 1e-4 * w));
        c.placement = format!(
            "x1's box 1e-4·width inside its reference's range; {}",
            c.placement
        );
    }
    s.tried += 1;
    if place_gains(&mut c, &mut rng).is_none() {
        return;
    }
    let src = c.smc();
    let compiled = match compile_str(&src, CodegenOptions::default()) {
        Ok(x) => Some(x),
        Err(e) => {
            s.errors.push(first_line(&e.to_string()));
            if verbose() {
                eprintln!("soundness: {seed:#x} does not compile: {e}\n{src}");
            }
            None
        }
    };
    let Some(report) = compiled
        .as_ref()
        .map(|x| x.design.report.clone())
        .or_else(|| partial_report(&src))
    else {
        return;
    };
    s.designed += 1;
    let name = c.scheme.name().to_string();
    let slot = match s.by_scheme.iter().position(|b| b.0 == name) {
        Some(i) => i,
        None => {
            s.by_scheme.push((name, 0, 0));
            s.by_scheme.len() - 1
        }
    };
    s.by_scheme[slot].1 += 1;
    let passes = report.checks.iter().filter(|ch| ch.pass).count();
    s.pass_checks += passes;
    let interp = compiled
        .as_ref()
        .and_then(|x| smc_dsl::interp::Interpreter::new(x).ok());
    let mut found: Vec<Refutation> = refuters::refute_bounds(
        &c,
        &report,
        interp.as_ref(),
        &mut rng,
        samples,
        &mut s.bounds,
    );
    if let Some(compiled) = &compiled {
        s.compiled += 1;
        s.by_scheme[slot].2 += 1;
        if let Err(e) = truth_agrees(&c, &mut rng) {
            found.push(Refutation {
                check: "harness.truth".into(),
                what: e,
            });
        }
        let t_end = match c.scheme {
            Scheme::Nussbaum { .. } => 3.0,
            _ => 2.0,
        };
        for _ in 0..runs {
            found.extend(simulation::run(&c, compiled, &mut rng, t_end, &mut s.runs));
        }
    }
    if !found.is_empty() {
        s.refuted += found
            .iter()
            .map(|r| r.check.as_str())
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        let mut msg = format!(
            "soundness: case seed {seed:#x} ({}), refuted:\n",
            c.scheme.name()
        );
        for r in &found {
            msg.push_str(&format!("  [{}] {}\n", r.check, r.what));
        }
        msg.push_str(&format!("report:\n{}description:\n{src}\n", report.table()));
        s.failures.push(msg);
    }
}

/// The case families of a run: the chain schemes with explicit references, or (reference
/// models) classic and closed-loop filtering with a [`generator::RefModel`] reference.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Families {
    Explicit,
    ReferenceModels,
    /// Reference models with x1's box a hair (10⁻⁴ of the width) inside the reference's range.
    ReferenceModelsNarrow,
}

fn run_all(cases: usize, base: u64, families: Families) -> Summary {
    let mut s = Summary::default();
    let started = std::time::Instant::now();
    for i in 0..cases {
        let seed = base.wrapping_add(i as u64 * 0x9E37_79B9);
        match families {
            Families::Explicit => run_case(seed, scheme_of(i), false, false, 3, 3000, &mut s),
            Families::ReferenceModels => run_case(seed, i % 2, true, false, 3, 3000, &mut s),
            Families::ReferenceModelsNarrow => run_case(seed, i % 2, true, true, 3, 3000, &mut s),
        }
    }
    let ratios = &s.bounds.beta_ratio;
    let (rmin, rmax) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    eprintln!(
        "soundness: {} designs tried, {} designed, {} compiled; {} checks PASS, {} tested by a refuter, {} refuted; {} closed-loop runs, {} left the domain, {} with the hold error above k − β; certified/sampled β in [{rmin:.4}, {rmax:.4}]; {:.1} s",
        s.tried,
        s.designed,
        s.compiled,
        s.pass_checks,
        s.bounds.tested,
        s.refuted,
        s.runs.runs,
        s.runs.left_domain,
        s.runs.hold_dominated,
        started.elapsed().as_secs_f64()
    );
    for (name, designed, compiled) in &s.by_scheme {
        eprintln!("soundness:   {name}: {designed} designed, {compiled} compiled");
    }
    let mut why: Vec<(String, usize)> = Vec::new();
    for e in &s.errors {
        match why.iter_mut().find(|w| &w.0 == e) {
            Some(w) => w.1 += 1,
            None => why.push((e.clone(), 1)),
        }
    }
    let why: Vec<String> = why.iter().map(|(e, n)| format!("{n}× {e}")).collect();
    eprintln!("soundness:   not compiled: {}", why.join("; "));
    eprintln!(
        "soundness:   PASS ids without a refuter here: {}",
        s.bounds.untested.join(", ")
    );
    s
}

fn verbose() -> bool {
    std::env::var_os("SMC_SOUNDNESS_VERBOSE").is_some()
}

/// The error's condition, without the numbers (to count the reasons).
fn first_line(e: &str) -> String {
    let line = e.lines().next().unwrap_or("");
    match line.find('`') {
        Some(i) => line[i..]
            .split_whitespace()
            .next()
            .unwrap_or(line)
            .to_string(),
        None => line.chars().take(60).collect(),
    }
}

fn env_usize(name: &str) -> Option<usize> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

fn check(cases: usize, families: Families) {
    let base = env_usize("SMC_SOUNDNESS_SEED").map_or(0x50_0D5EED, |v| v as u64);
    let base = match families {
        Families::Explicit => base,
        Families::ReferenceModels | Families::ReferenceModelsNarrow => base ^ 0x4D0D_E15E,
    };
    let s = run_all(cases, base, families);
    if let Families::ReferenceModelsNarrow = families {
        // every box is left by the reference: no design may compile
        assert!(
            s.designed > 0 && s.compiled == 0,
            "{} of {} narrow-box designs compiled",
            s.compiled,
            s.designed
        );
    } else {
        assert!(
            s.compiled > 0,
            "no generated design compiled: the generator is broken"
        );
    }
    assert!(
        s.failures.is_empty(),
        "{} refuted design(s):\n{}",
        s.failures.len(),
        s.failures.join("\n")
    );
}

#[test]
fn soundness_random_designs() {
    check(
        env_usize("SMC_SOUNDNESS_CASES").unwrap_or(40),
        Families::Explicit,
    );
}

/// Classic and closed-loop filtering designs whose reference is a stable (damped) reference
/// model; `SMC_SOUNDNESS_REFMODEL_CASES=N` runs N.
#[test]
fn soundness_reference_models() {
    check(
        env_usize("SMC_SOUNDNESS_REFMODEL_CASES").unwrap_or(6),
        Families::ReferenceModels,
    );
}

/// The reference-model family with x1's box 10⁻⁴·width inside the reference's exact range:
/// `reference.in_domain` must fail. It passed where the decisive peak of a damped model fell
/// between two of the check's RK4 samples (2 of 20 designs, see the regression below); the check
/// now brackets the reference between samples by the Hermite interpolant and its error bound.
#[test]
fn soundness_reference_models_narrow_boxes() {
    check(
        env_usize("SMC_SOUNDNESS_REFMODEL_CASES").unwrap_or(10),
        Families::ReferenceModelsNarrow,
    );
}

#[test]
#[ignore = "the long seeded run (minutes): cargo test -p smc-tests --test suite soundness_long -- --ignored"]
fn soundness_long() {
    check(
        env_usize("SMC_SOUNDNESS_CASES").unwrap_or(400),
        Families::Explicit,
    );
    check(
        env_usize("SMC_SOUNDNESS_REFMODEL_CASES").unwrap_or(100),
        Families::ReferenceModels,
    );
    let ic = integral::run(
        env_usize("SMC_SOUNDNESS_INTEGRAL_CASES").unwrap_or(60),
        0x5EED_0004,
    );
    ic.print_and_assert();
    let rc = robot::run(
        env_usize("SMC_SOUNDNESS_ROBOT_CASES").unwrap_or(30),
        0x5EED_0007,
    );
    rc.print_and_assert();
}

/// Regression (found by this harness, case seed 0x541c92cb5): without a `t` box the design
/// bounds range over t ∈ [0, ∞), but `reference.in_domain` proved the reference inside its box
/// on t ∈ [0, 1000] only, so a reference that leaves the box later passed. Here x1d = 0.5·t/(t +
/// 300) is 0.385 at t = 1000 and leaves x1 ∈ [−1, 0.45] at t = 2700.
#[test]
fn reference_in_domain_covers_the_time_after_the_horizon() {
    let desc = |domain: &str| {
        format!(
            "name: Drift, sample_time: 1e-3, states: [x1, x2], input: u,
             plant: {{ dot(x1) = x2, dot(x2) = u + eta }},
             reference: {{ x1 = 0.5*t/(t + 300) }},
             uncertainty: {{ |eta| <= 1 }},
             surface: sigma = e2 + 2*e1,
             domain: {{ {domain} }},
             scheme: classic {{ k: 1.5, switching: sign }},"
        )
    };
    let leaves = desc("x1 in [-1, 0.45], x2 in [-1, 1]");
    let r = partial_report(&leaves).expect("a report");
    let c = r
        .checks
        .iter()
        .find(|c| c.id == "reference.in_domain")
        .expect("the check");
    assert!(!c.pass, "x1d leaves x1 ∈ [−1, 0.45] at t ≈ 2700: {c:?}");
    assert!(compile_str(&leaves, CodegenOptions::default()).is_err());
    // on a declared time range that the reference stays in, it passes
    let boxed = desc("x1 in [-1, 0.45], x2 in [-1, 1], t in [0, 1000]");
    assert!(compile_str(&boxed, CodegenOptions::default()).is_ok());
}

/// Regression (found while writing this harness's Nussbaum refuters): `nussbaum` folds every
/// parameter but b at its nominal value into θ, c_η and β_η, so a parameter with an interval
/// there compiled with every check PASS although (5.4) does not hold over the box. It is now an
/// error naming the parameter; as a point value it compiles.
#[test]
fn nussbaum_refuses_an_interval_it_would_use_at_the_nominal_value() {
    let desc = |a: &str, d: &str| {
        format!(
            "name: NussbaumBox, sample_time: 1e-3, states: [x1], input: u,
             params: {{ b in [-2, 2], {a}, {d} }},
             plant: {{ dot(x1) = a*x1 + d*eta + b*u }},
             reference: {{ x1 = 0.2 + 0.2*sin(pi*t)^2 }},
             uncertainty: {{ |eta| <= 1 }},
             surface: sigma = -e1,
             scheme: nussbaum {{ eps: 0.5 }},"
        )
    };
    for (a, d, culprit) in [
        ("a = 1 +- 50 %", "d = 1", "`a`"),
        ("a = 1", "d in [0.5, 1.5]", "`d`"),
    ] {
        let err = compile_str(&desc(a, d), CodegenOptions::default())
            .err()
            .unwrap_or_else(|| panic!("{a}, {d}: compiled"))
            .to_string();
        assert!(
            err.contains("nominal value") && err.contains(culprit),
            "{err}"
        );
    }
    assert!(compile_str(&desc("a = 1", "d = 1"), CodegenOptions::default()).is_ok());
}

/// Regression of a false PASS found by this harness's reference-model family:
/// `reference.in_domain` of a reference model is established by RK4 samples at the step
/// max(T_s, horizon/20000) = 0.05 s on t ∈ [0, 1000], and a damped reference's one decisive peak
/// can fall between two samples. Here ẍ1d = −ω²x1d − 2ζωẋ1d with ω = 1.9278, ζ = 0.2,
/// x1d(0) = 0, ẋ1d(0) = 1 peaks at t* ≈ 0.7249 s (between the samples 0.70 and 0.75) with
/// x1d(t*) ≈ 0.3923; the box x1 ≤ x1d(t*) − 10⁻⁴ is left by 10⁻⁴ for ~0.01 s, and the check
/// passed (sampled maximum 0.391775). Between samples the check now takes the cubic Hermite
/// interpolant of the samples and slopes, widened by its error bound; a box 10⁻³ above the peak
/// still passes.
#[test]
fn reference_model_in_domain_between_two_rk4_samples() {
    let reference = generator::Reference {
        c: 0.0,
        a: 0.0,
        w: 1.9278,
        drift: 0.0,
        t0: 300.0,
        model: Some(generator::RefModel {
            zeta: 0.2,
            y0: 0.0,
            v0: 1.0,
        }),
    };
    // the exact peak, densely
    let (peak, t_peak) = (0..200_000)
        .map(|i| {
            let t = 2.0 * i as f64 / 200_000.0;
            (reference.d(0, t), t)
        })
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        );
    let desc = |hi: f64| {
        format!(
            "name: Between, scalar: f64, sample_time: 1e-3, states: [x1, x2], input: u,
         plant: {{ dot(x1) = x2, dot(x2) = 2*(u + eta1) }},
         reference: model {{ dot(x1d) = x2d, dot(x2d) = -wr*x1d - {z2:?}*x2d }}
                    with {{ wr = {wr:?}, x1d(0) = 0, x2d(0) = 1 }},
         uncertainty: {{ |eta1| <= 1 }},
         surface: sigma = e2 + 2*e1,
         domain: {{ x1 in [-1, {hi:?}], x2 in [-3, 3] }},
         scheme: classic {{ k: 3, switching: sign }},",
            z2 = 2.0 * 0.2 * 1.9278,
            wr = 1.9278f64 * 1.9278,
        )
    };
    let check = |hi: f64| {
        let r = partial_report(&desc(hi)).expect("a report");
        r.checks
            .iter()
            .find(|c| c.id == "reference.in_domain")
            .expect("the check")
            .clone()
    };
    let hi = peak - 1e-4;
    let c = check(hi);
    assert!(
        !c.pass,
        "x1d({t_peak}) = {peak} > {hi}, yet reference.in_domain passes: {c:?}"
    );
    let c = check(peak + 1e-3);
    assert!(c.pass, "a box 1e-3 above the peak {peak} fails: {c:?}");
}

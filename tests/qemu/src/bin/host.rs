//! Host side: runs the same scenario natively and compares it with the QEMU run.
//!
//! `host` prints the scenario's lines; `host compare QEMU_STDOUT PLUGIN_LOG` checks that every
//! output of the firmware equals the host's to f32 precision (reports how many are bit-identical
//! and the largest difference in units in the last place) and prints the instructions per
//! `step()` of each controller from the plugin's counts (the empty bracket subtracted). Exit 1
//! on any mismatch, a missing line, or a failed firmware run.

use smc_qemu_run::{run, Sink};
use std::process::ExitCode;

#[derive(Default)]
struct Collect {
    lines: Vec<String>,
}

impl Sink for Collect {
    fn group(&mut self, name: &str) {
        self.lines.push(format!("G {name}"));
    }
    fn begin(&mut self) {}
    fn end(&mut self) {}
    fn line(&mut self, text: &str) {
        self.lines.push(text.to_owned());
    }
}

/// Distance in units in the last place between two finite f32 (sign-aware).
fn ulps(a: f32, b: f32) -> u64 {
    let key = |v: f32| {
        let i = v.to_bits() as i32;
        if i < 0 {
            i64::from(i32::MIN) - i64::from(i)
        } else {
            i64::from(i)
        }
    };
    (key(a) - key(b)).unsigned_abs()
}

/// Generated controllers and their hand-written baselines (same inputs).
const HAND_PAIRS: [(&str, &str); 2] = [("Case1Sat", "HandCase1Sat"), ("HinfEx1", "HandHinfEx1")];

/// The hand-written law must compute what the generated one does (to f32 rounding of a different
/// operation order): otherwise the instruction comparison would be of different laws.
fn agree(lines: &[String], generated: &str, hand: &str) -> Result<(), String> {
    let values = |name: &str| -> Vec<Vec<f32>> {
        let tag = format!("C {name} ");
        lines
            .iter()
            .filter(|l| l.starts_with(&tag))
            .map(|l| {
                l.split(' ')
                    .skip(4)
                    .filter_map(|v| u32::from_str_radix(v, 16).ok().map(f32::from_bits))
                    .collect()
            })
            .collect()
    };
    let (g, h) = (values(generated), values(hand));
    if g.len() != h.len() || g.is_empty() {
        return Err(format!(
            "{generated} and {hand} ran different numbers of samples"
        ));
    }
    let mut worst = 0f32;
    for (a, b) in g.iter().zip(&h) {
        for (x, y) in a.iter().zip(b) {
            let d = (x - y).abs() / x.abs().max(y.abs()).max(1.0);
            if d.is_nan() || d > 1e-3 {
                return Err(format!("{hand} differs from {generated}: {y} vs {x}"));
            }
            worst = worst.max(d);
        }
    }
    println!("{hand} computes the law of {generated}: largest relative difference {worst:.1e}");
    Ok(())
}

fn compare(qemu_out: &str, plugin_log: &str) -> Result<(), String> {
    let mut host = Collect::default();
    run(&mut host);
    let fw: Vec<&str> = qemu_out
        .lines()
        .filter(|l| l.starts_with("C ") || l.starts_with("G ") || l.starts_with("FAULT"))
        .collect();
    if let Some(f) = fw.iter().find(|l| l.starts_with("FAULT")) {
        return Err(format!("the firmware failed: {f}"));
    }
    if fw.len() != host.lines.len() {
        return Err(format!(
            "the firmware printed {} lines, the host {}",
            fw.len(),
            host.lines.len()
        ));
    }
    let (mut values, mut identical, mut worst) = (0usize, 0usize, 0u64);
    for (a, b) in fw.iter().zip(&host.lines) {
        let (fa, fb): (Vec<&str>, Vec<&str>) = (a.split(' ').collect(), b.split(' ').collect());
        if fa.len() != fb.len() || fa.get(..4) != fb.get(..4) {
            return Err(format!(
                "line differs beyond its values:\n  qemu: {a}\n  host: {b}"
            ));
        }
        for (x, y) in fa.iter().zip(&fb).skip(4) {
            let parse = |s: &str| u32::from_str_radix(s, 16).map(f32::from_bits);
            let (Ok(x), Ok(y)) = (parse(x), parse(y)) else {
                return Err(format!("unparsable value in {a}"));
            };
            values += 1;
            if x.to_bits() == y.to_bits() {
                identical += 1;
                continue;
            }
            if !(x.is_finite() && y.is_finite()) {
                return Err(format!("non-finite mismatch {x} vs {y} in\n  {a}"));
            }
            let d = ulps(x, y);
            worst = worst.max(d);
            let scale = x.abs().max(y.abs()).max(1.0);
            if (x - y).abs() > 1e-5 * scale {
                return Err(format!("{x} (qemu) vs {y} (host), {d} ulp, in\n  {a}"));
            }
        }
    }
    println!(
        "outputs: {values} f32 values over {} samples, {identical} bit-identical, largest difference {worst} ulp",
        fw.iter().filter(|l| l.starts_with("C ")).count()
    );
    // instruction counts: the plugin logs `group` at each group marker and `region N` per step
    let names: Vec<&str> = fw.iter().filter_map(|l| l.strip_prefix("G ")).collect();
    let mut groups: Vec<Vec<u64>> = Vec::new();
    for l in plugin_log.lines() {
        if l == "group" {
            groups.push(Vec::new());
        } else if let Some(n) = l.strip_prefix("region ") {
            let n: u64 = n
                .trim()
                .parse()
                .map_err(|_| format!("bad plugin line {l}"))?;
            groups
                .last_mut()
                .ok_or("a region before the first group")?
                .push(n);
        }
    }
    if groups.len() != names.len() {
        return Err(format!(
            "the plugin saw {} groups, the firmware printed {}",
            groups.len(),
            names.len()
        ));
    }
    let base = groups
        .first()
        .and_then(|g| g.iter().min().copied())
        .ok_or("no calibration bracket")?;
    println!("instructions per step() on the Cortex-M4F (QEMU TCG count of everything step() executes in a function of its own (never inlined into the harness, so a count depends on that controller alone), including the call, the f32 math routines it calls and moving its inputs and outputs through memory; bracket overhead {base} subtracted):");
    println!(
        "{:<16} {:>8} {:>8} {:>8}",
        "controller", "min", "mean", "max"
    );
    for (name, g) in names.iter().zip(&groups).skip(1) {
        if g.is_empty() {
            continue;
        }
        let sub: Vec<u64> = g.iter().map(|&n| n.saturating_sub(base)).collect();
        let min = sub.iter().min().copied().unwrap_or(0);
        let max = sub.iter().max().copied().unwrap_or(0);
        let mean = sub.iter().sum::<u64>() as f64 / sub.len() as f64;
        println!("{name:<16} {min:>8} {mean:>8.1} {max:>8}");
    }
    let mean_of = |name: &str| -> Option<f64> {
        let g = names
            .iter()
            .position(|n| *n == name)
            .and_then(|i| groups.get(i))?;
        let sum: u64 = g.iter().map(|&n| n.saturating_sub(base)).sum();
        Some(sum as f64 / g.len().max(1) as f64)
    };
    for (generated, hand) in HAND_PAIRS {
        agree(&host.lines, generated, hand)?;
        let (Some(g), Some(h)) = (mean_of(generated), mean_of(hand)) else {
            return Err(format!("no counts for {generated} / {hand}"));
        };
        println!(
            "{generated} generated / hand-written: {g:.1} / {h:.1} instructions = {:.3}",
            g / h
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        None => {
            let mut host = Collect::default();
            run(&mut host);
            for l in host.lines {
                println!("{l}");
            }
            ExitCode::SUCCESS
        }
        Some("compare") if args.len() == 4 => {
            let read = |p: &str| std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"));
            let result = read(&args[2]).and_then(|q| read(&args[3]).and_then(|l| compare(&q, &l)));
            match result {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("FAIL: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        _ => {
            eprintln!("usage: host [compare QEMU_STDOUT PLUGIN_LOG]");
            ExitCode::from(2)
        }
    }
}

//! The report of a multi-input run (m > 1: chapter-3 `hinf` with `inputs: [u1, u2]`, chapter-4
//! `integral` with m inputs): the run-level metrics over max_j |σ_j|, then one line per input
//! channel (reaching of |σ_j| ≤ band, max |σ_j| after it, chattering of u_j, max |u_j|).

use super::{
    opt, show, write_chattering_and_recovery, write_reaching_and_tracking, write_svg_and_json, Run,
};
use std::io::Write;

/// Text or JSON, and the SVG.
pub(super) fn write(r: &Run, out: &mut dyn Write) -> Result<(), String> {
    let inputs: Vec<&str> =
        r.ip.model()
            .inputs
            .iter()
            .map(|u| u.name.as_str())
            .collect();
    let input = |j: usize| inputs.get(j).copied().unwrap_or("u");
    let svg = || {
        r.svg(&|j| format!("σ{}(t)", j + 1), &|j| {
            format!("{}(t)", input(j))
        })
    };
    let channels: Vec<serde_json::Value> = r
        .trace
        .channels
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let cm = &c.metrics;
            serde_json::json!({
                "input": input(j),
                "reaching_time": opt(cm.reaching_time),
                "max_abs_sigma_after_reach": opt(cm.max_abs_sigma_after_reach),
                "chattering_index": cm.chattering_index,
                "chattering_index_after_reach": opt(cm.chattering_index_after_reach),
                "max_abs_u": c.max_abs_u,
            })
        })
        .collect();
    let mut json = r.json_base();
    json.insert("inputs".into(), serde_json::json!(inputs));
    json.insert("channels".into(), serde_json::Value::Array(channels));
    if !write_svg_and_json(r, out, &svg, json)? {
        return Ok(());
    }
    let m = r.metrics();
    let _ = writeln!(
        out,
        "simulated {} ({} inputs: {}): {} samples, T_s = {} s, t_end = {} s, {} RK4 substeps: {}",
        r.name(),
        inputs.len(),
        inputs.join(", "),
        m.samples,
        r.ip.sample_time(),
        r.t_end,
        r.substeps,
        r.status
    );
    let _ = writeln!(out, "  reaching band              max_j |σ_j| ≤ {}", r.band);
    write_reaching_and_tracking(out, &m, r.ip.has_reference());
    write_chattering_and_recovery(out, r, ", summed over inputs");
    for (j, c) in r.trace.channels.iter().enumerate() {
        let cm = &c.metrics;
        let _ = writeln!(
            out,
            "  {:<4} |σ{}| ≤ band from {}, max |σ{}| after {}, chattering {:.6} ({} after reaching), max |{}| {:.6}",
            input(j),
            j + 1,
            show(cm.reaching_time, " s"),
            j + 1,
            show(cm.max_abs_sigma_after_reach, ""),
            cm.chattering_index,
            show(cm.chattering_index_after_reach, ""),
            input(j),
            c.max_abs_u
        );
    }
    Ok(())
}

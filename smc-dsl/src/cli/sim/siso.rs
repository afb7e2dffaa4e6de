//! The report of a single-input run.

use super::{write_chattering_and_recovery, write_reaching_and_tracking, write_svg_and_json, Run};
use std::io::Write;

/// Text or JSON, and the SVG.
pub(super) fn write(r: &Run, out: &mut dyn Write) -> Result<(), String> {
    let svg = || r.svg(&|_| "σ(t)".to_string(), &|_| "u(t)".to_string());
    if !write_svg_and_json(r, out, &svg, r.json_base())? {
        return Ok(());
    }
    let m = r.metrics();
    let _ = writeln!(
        out,
        "simulated {}: {} samples, T_s = {} s, t_end = {} s, {} RK4 substeps: {}",
        r.name(),
        m.samples,
        r.ip.sample_time(),
        r.t_end,
        r.substeps,
        r.status
    );
    let _ = writeln!(out, "  reaching band              |σ| ≤ {}", r.band);
    write_reaching_and_tracking(out, &m, r.ip.has_reference());
    write_chattering_and_recovery(out, r, "");
    Ok(())
}

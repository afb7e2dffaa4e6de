//! The report of a robot-form run (chapter 7): σ and e as the largest joint magnitude,
//! max_i |σ_i| and max_i |q_i − q_d,i| (the thesis plots every joint; one number per run must
//! bound them all), the true parameters, and the controller's phase switch t_r against the
//! reaching bound (7.19).

use super::{opt, show, write_chattering_and_recovery, write_svg_and_json, Run};
use std::io::Write;

/// Text or JSON, and the SVG.
pub(super) fn write(r: &Run, out: &mut dyn Write) -> Result<(), String> {
    let model = r.ip.model();
    let n = r.ip.joints();
    let true_params = model
        .simulate
        .as_ref()
        .map(|s| s.params.clone())
        .unwrap_or_default();
    let factor =
        r.c.design
            .report
            .derived
            .iter()
            .find(|d| d.name == "reaching_factor")
            .map(|d| d.value);
    let bound = factor.map(|f| f * r.trace.sigma0);
    let svg = || {
        r.svg(&|i| format!("σ{}(t)", i + 1), &|i| {
            format!("u{}(t)", i + 1)
        })
    };
    let mut json = r.json_base();
    json.insert("form".into(), "robot".into());
    json.insert("joints".into(), n.into());
    json.insert(
        "true_params".into(),
        serde_json::Value::Object(
            model
                .params
                .iter()
                .zip(&true_params)
                .map(|(p, v)| (p.sym.name.clone(), serde_json::Value::from(*v)))
                .collect(),
        ),
    );
    if let Some(serde_json::Value::Object(m)) = json.get_mut("metrics") {
        m.insert("controller_reaching_time".into(), opt(r.trace.t_r));
        m.insert("reaching_bound_7_19".into(), opt(bound));
        m.insert("sigma0_norm".into(), r.trace.sigma0.into());
    }
    if !write_svg_and_json(r, out, &svg, json)? {
        return Ok(());
    }
    let m = r.metrics();
    let _ = writeln!(
        out,
        "simulated {} ({n} joints): {} samples, T_s = {} s, t_end = {} s, {} RK4 substeps: {}",
        r.name(),
        m.samples,
        r.ip.sample_time(),
        r.t_end,
        r.substeps,
        r.status
    );
    let truth: Vec<String> = model
        .params
        .iter()
        .zip(&true_params)
        .filter(|(p, v)| p.nominal != **v)
        .map(|(p, v)| format!("{} = {v} (nominal {})", p.sym.name, p.nominal))
        .collect();
    if !truth.is_empty() {
        let _ = writeln!(out, "  true parameters            {}", truth.join(", "));
    }
    let _ = writeln!(out, "  reaching band              max_i |σ_i| ≤ {}", r.band);
    let _ = writeln!(
        out,
        "  reaching time              {}",
        show(m.reaching_time, " s")
    );
    let gain_shaped = matches!(
        &r.c.design.detail,
        crate::design::Design::Robot(d) if matches!(d.law, crate::design::robot::RobotLaw::GainShaped { .. })
    );
    if gain_shaped {
        let _ = writeln!(
            out,
            "  phase switch t_r           {} (every σ_i crossed zero; bound (7.19) {})",
            show(r.trace.t_r, " s"),
            show(bound, " s")
        );
    }
    let _ = writeln!(
        out,
        "  max |σ| after reaching     {}",
        show(m.max_abs_sigma_after_reach, "")
    );
    let _ = writeln!(
        out,
        "  RMS max_i|e_i| after reach {}",
        show(m.rms_error_after_reach, " rad")
    );
    let _ = writeln!(
        out,
        "  max |e_i| after reaching   {}",
        show(m.max_error_after_reach, " rad")
    );
    write_chattering_and_recovery(out, r, ", summed over joints");
    Ok(())
}

// Controllers covering every switching function, both scalar types, the `hurwitz` surface,
// parameters with intervals, a state-dependent bound over a domain and `simulate:`. Included by the
// lint tests (the trybuild pass case and the clippy-checked expansion) so both lint the same code.
// None has a soft finding: each would expand to a `deprecated` use (a warning, an error under the
// lint tests' `deny(warnings)`), which `smc-dsl`'s `soft_findings_expand_to_deprecated_uses` tests.

smc_macros::controller! {
    /// Sign switching, f64, with the simulation truth.
    name: LintSign, scalar: f64, sample_time: 0.02,
    states: [x1, x2], input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: hurwitz [5],
    scheme: classic { k: 10.1, switching: sign },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 1, substeps: 4 },
}

smc_macros::controller! {
    /// Saturation, f32, a parameter with a tolerance and its true value.
    name: LintSat, scalar: f32, sample_time: 0.01,
    states: [x1, x2], input: u,
    params: { b = 2 +- 10%, c = 1.5 in [1, 2] },
    plant: { dot(x1) = x2, dot(x2) = -c*x1 + b*(u + eta) },
    reference: { x1 = sin(t) },
    uncertainty: { |eta| <= 5 },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    surface: sigma = e2 + 3*e1,
    scheme: classic { eps: 0.5, switching: sat { alpha: 0.2 } },
    simulate: { x0: [0.5, 0], eta: 5*sin(10*t), b: 2.1, t_end: 1, band: 0.1 },
}

smc_macros::controller! {
    /// Zinober's interpolation, f64, a bound that depends on the state over a domain.
    name: LintZinober, scalar: f64, sample_time: 0.02,
    states: [x1, x2], input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 5 + 5*abs(x2) },
    domain: { x1 in [-5, 5], x2 in [-2, 2] },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 16, switching: zinober { delta: 0.2, alpha: 4 } },
}

smc_macros::controller! {
    /// The new fractional interpolation, f32, with a disturbance surge.
    name: LintNewF32, scalar: f32, sample_time: 0.005,
    states: [x1, x2], input: u,
    plant: { dot(x1) = x2, dot(x2) = u + eta },
    reference: { x1 = 1 - sin(t) },
    uncertainty: { |eta| <= 10 },
    surface: sigma = e2 + 5*e1,
    scheme: classic { k: 10.1, switching: new_fractional { delta: 0.2, alpha: 0.1 } },
    simulate: { x0: [1.5, 0], eta: 10, t_end: 1, surge: { at: 0.5, eta: -10 } },
}

smc_macros::controller! {
    /// The new fractional interpolation, f64, three states, δ1 given.
    name: LintNew3, sample_time: 0.001,
    states: [x1, x2, x3], input: u,
    plant: { dot(x1) = x2, dot(x2) = x3, dot(x3) = x1*x2 + u + eta },
    reference: { x1 = sin(t) },
    uncertainty: { |eta| <= 1 },
    surface: hurwitz [6, 5],
    scheme: classic { k: 2, switching: new_fractional { delta: 0.1, alpha: 0.1, delta1: 0.3 } },
}

smc_macros::controller! {
    /// Chapter-3 `hinf`, f32, two inputs, r1(x11) and the scheduled P̂(x11) table (Example 2).
    name: LintHinf2, scalar: f32, sample_time: 0.001,
    states: [x11, x12, x21, x22], inputs: [u1, u2],
    plant: {
        dot(x11) = x12 + x21 + (1 + x11^2)*eta11,
        dot(x12) = -2*x11 - 4*x12 + x22 + 0.5*eta12,
        dot(x21) = x11*sin(x21) + (1 + db21)*(u1 + eta21),
        dot(x22) = x12*sin(x22) + (1 + db22)*(u2 + eta22),
    },
    reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
    uncertainty: { |eta11| <= 1, |eta12| <= 1, |db21| <= 0.2, |db22| <= 0.2, |eta21| <= 1, |eta22| <= 1 },
    scheme: hinf { r1: 4*0.3^2/(1 + x11^2)^2, schedule: x11, rho1: 0.3, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
    domain: { x11 in [-2, 2] },
    simulate: { x0: [0.5, 0.5, 0.2, 0.2], t_end: 1, eta11: exp(-0.1*t), eta21: sin(pi*t) },
}

smc_macros::controller! {
    /// Two-input integral SMC, f32, nonlinear f (Jacobian vertices), with the bound conditions.
    name: LintIsmc2, scalar: f32, sample_time: 0.001,
    states: [x1, x2, x3], inputs: [u1, u2],
    plant: { dot(x1) = x2 + cos(x3)*w1,
             dot(x2) = -x1 + x3 - 0.2*sin(x1) + (1 + db)*u1 + eta1,
             dot(x3) = -2*x2 - x3 + (1 + db)*(0.5*u1 + u2) + 0.5*eta1 + eta2 },
    uncertainty: { |db| <= 0.2, |eta1| <= 1, |eta2| <= 0.5, |w1| <= 0.1 },
    domain: { x1 in [-2, 2], x2 in [-2, 2], x3 in [-2, 2] },
    scheme: integral { H: [[1, 1, 0], [0, 0, 1]], r: 0.1, rho: 1.5, alpha: 0.5,
                       matched: [eta1, eta2], input_uncertainty: db, boundary_layer: 0.02,
                       bound_conditions: c },
}

/// Uses every generated item, so that an unused-item warning would point at a real problem.
pub fn exercise() -> f64 {
    let mut acc = 0.0f64;
    let mut a = LintSign::new();
    let o = a.step(0.0, &LintSign::SIM_X0);
    acc += o.u + o.sigma + o.u_c + o.u_s + f64::from(u8::from(o.fault));
    a.reset();
    acc += f64::from(a.faults()) + LintSign::SAMPLE_TIME + f64::from(LintSign::SIM_SUBSTEPS);
    acc += LintSign::SIM_T_END + LintSign::SIM_BAND.unwrap_or(0.0) + LintSign::SIM_SURGES.len() as f64;
    acc += LintSign::sim_plant(0.0, &[1.0, 0.0], o.u)[1];
    acc += LintSign::STATES.len() as f64 + f64::from(u8::from(LintSign::REPORT.hard_checks_pass()));

    let mut b = LintSat::new();
    let o = b.step(0.0, &[0.5, 0.0]);
    acc += f64::from(o.u + o.sigma + o.u_c + o.u_s) + f64::from(u8::from(o.fault));
    b.reset();
    acc += f64::from(b.faults()) + f64::from(LintSat::SAMPLE_TIME) + LintSat::STATES.len() as f64;
    acc += LintSat::sim_plant(0.0, &LintSat::SIM_X0, 0.0)[0] + LintSat::SIM_T_END + f64::from(LintSat::SIM_SUBSTEPS);
    acc += LintSat::SIM_BAND.unwrap_or(0.0) + LintSat::SIM_SURGES.len() as f64;
    acc += LintSat::REPORT.derived("k").unwrap_or(0.0);

    let mut c = LintZinober::new();
    let o = c.step(0.0, &[0.0, 0.0]);
    acc += o.u + o.sigma + o.u_c + o.u_s + f64::from(u8::from(o.fault));
    c.reset();
    acc += f64::from(c.faults()) + LintZinober::SAMPLE_TIME + LintZinober::STATES.len() as f64;
    acc += f64::from(u8::from(LintZinober::REPORT.check("reaching.gain").is_some()));

    let mut d = LintNewF32::new();
    let o = d.step(0.0, &[1.5, 0.0]);
    acc += f64::from(o.u + o.sigma + o.u_c + o.u_s) + f64::from(u8::from(o.fault));
    d.reset();
    acc += f64::from(d.faults()) + f64::from(LintNewF32::SAMPLE_TIME) + LintNewF32::STATES.len() as f64;
    acc += LintNewF32::sim_plant(0.0, &LintNewF32::SIM_X0, 0.0)[0] + LintNewF32::SIM_T_END;
    acc += f64::from(LintNewF32::SIM_SUBSTEPS) + LintNewF32::SIM_BAND.unwrap_or(0.0) + LintNewF32::SIM_SURGES[0];

    let mut e = LintNew3::new();
    let o = e.step(0.0, &[0.0, 0.0, 0.0]);
    acc += o.u + o.sigma + o.u_c + o.u_s + f64::from(u8::from(o.fault));
    e.reset();
    acc += f64::from(e.faults()) + LintNew3::SAMPLE_TIME + LintNew3::STATES.len() as f64;
    acc += LintNew3::REPORT.derived("delta1").unwrap_or(0.0);

    let mut h = LintHinf2::new();
    let o = h.step(0.0, &[0.5, 0.5, 0.2, 0.2]);
    acc += f64::from(o.u[0] + o.u[1] + o.sigma[0] + o.u_c[1] + o.u_s[0]) + f64::from(u8::from(o.fault));
    h.reset();
    acc += f64::from(h.faults()) + f64::from(LintHinf2::SAMPLE_TIME) + LintHinf2::STATES.len() as f64;
    acc += f64::from(LintHinf2::P_TABLE.lookup(0.3).map_or(0.0, |p| p.0[0] + p.1[2]) + LintHinf2::P_TABLE.cells()[0].0[0]);
    acc += f64::from(LintHinf2::reference(0.0)[0]) + LintHinf2::sim_plant(0.0, &LintHinf2::SIM_X0, [0.0, 0.0])[0];
    acc += LintHinf2::sim_disturbance(0.0, &LintHinf2::SIM_X0)[0] + LintHinf2::SIM_T_END + f64::from(LintHinf2::SIM_SUBSTEPS);
    acc += LintHinf2::SIM_BAND.unwrap_or(0.0) + LintHinf2::SIM_SURGES.len() as f64;

    let mut g = LintIsmc2::new();
    let o = g.step(0.0, &[0.5, -0.5, 0.3]);
    let s: f32 = o.u.iter().chain(&o.sigma).chain(&o.u_c).chain(&o.u_s).sum();
    acc += f64::from(s + o.beta) + f64::from(u8::from(o.fault)) + f64::from(g.integral_state()[0]);
    g.reset();
    acc += f64::from(g.faults()) + f64::from(LintIsmc2::SAMPLE_TIME);
    acc += (LintIsmc2::STATES.len() + LintIsmc2::INPUTS.len()) as f64;
    acc + f64::from(u8::from(LintIsmc2::REPORT.hard_checks_pass()))
}

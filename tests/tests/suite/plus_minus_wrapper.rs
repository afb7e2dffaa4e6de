//! `m = 3 +- 50%` survives a user's `macro_rules!` wrapper: forwarding the body as `$($t:tt)*`
//! re-spaces `+-` to `+ -`, which the parser reads as the same tolerance (a parameter value
//! only; `a + -b` elsewhere is still a sum). Before the fix the wrapped description read
//! `3 + -(50%)` and failed to compile.

use smc_examples::ch7::ArmGainShaped;

/// A user's wrapper: fixed settings plus whatever the caller writes.
macro_rules! two_link {
    ($name:ident, $($rest:tt)*) => {
        ::smc_macros::controller! {
            name: $name,
            scalar: f64,
            sample_time: 1e-3,
            $($rest)*
        }
    };
}

two_link!(WrappedArm,
    params: { m1 = 4, m2 = 3 +- 50%, l1 = 0.5, lc1 = 0.3, lc2 = 0.25,
              I1 = 0.4, I2 = 0.25 + - 50 %, g0 = 9.8 },
    robot: {
        q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
        M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2),
             I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
            [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
        C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)],
            [m2*l1*lc2*sin(q2)*dq1, 0]],
        g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)),
            m2*lc2*g0*cos(q1 + q2)],
        saturation: [300, 300],
    },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                          Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] },
);

#[test]
fn tolerance_through_a_wrapper_is_the_declared_interval() {
    // the example declares m2 = 3 in [1.5, 4.5], I2 = 0.25 in [0.125, 0.375]: the same box
    assert_eq!(WrappedArm::PARAMS_NOMINAL, ArmGainShaped::PARAMS_NOMINAL);
    let (a, b) = (WrappedArm::REPORT, ArmGainShaped::REPORT);
    assert!(!b.derived.is_empty());
    for d in b.derived {
        assert_eq!(a.derived(d.name), Some(d.value), "{}", d.name);
    }
}

#[test]
fn every_spacing_of_the_tolerance_parses_the_same() {
    let body = |decl: &str| {
        format!(
            "name: X, sample_time: 0.01, states: [x1, x2], input: u, params: {{ {decl} }}, \
             plant: {{ dot(x1) = x2, dot(x2) = -x1 + -2*x2 + b*(u + w) }}, uncertainty: {{ |w| <= 1 }}, reference: {{ x1 = sin(t) }}, \
             domain: {{ x1 in [-2, 2], x2 in [-2, 2] }}, surface: sigma = e1 + e2, scheme: classic {{ eps: 0.5, switching: sign }}"
        )
    };
    let compile = |src: &str| {
        smc_dsl::compile_str(src, Default::default()).unwrap_or_else(|e| panic!("{src}: {e}"))
    };
    let interval = |decl: &str| {
        let c = compile(&body(decl));
        let p = &c.model.params[0];
        (p.nominal, p.interval.lo, p.interval.hi)
    };
    assert_eq!(interval("b = 2 in [1.5, 2.5]"), (2.0, 1.5, 2.5));
    for decl in [
        "b = 2 +- 25%",
        "b = 2 + - 25%",
        "b = 2 + -25 %",
        "b = 2 +-0.5",
        "b = 2 + - 0.5",
    ] {
        assert_eq!(interval(decl), (2.0, 1.5, 2.5), "`{decl}`");
    }
    // a sum with a negated term stays a sum inside parentheses of a parameter value …
    assert_eq!(interval("b = (3 + -1)"), (2.0, 2.0, 2.0));
    // … and everywhere outside parameter values: dot(x2) = −x1 + −2·x2 + b(u + w)
    let c = compile(&body("b = 2"));
    let m = &c.model;
    let env = |id| {
        if id == m.states[0].id || id == m.states[1].id {
            Some(1.0)
        } else if m.params.first().is_some_and(|p| p.sym.id == id) {
            Some(2.0)
        } else {
            Some(0.0)
        }
    };
    assert_eq!(m.arena.eval(m.rhs()[1], &env).expect("evaluates"), -3.0);
}

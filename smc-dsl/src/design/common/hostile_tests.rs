//! Issue 13 "Panics found": raw identifiers, subnormal options and non-finite literals must be
//! spanned errors or work, never an internal compiler error.

use crate::{compile_str, CodegenOptions};

const ISMC: &str = "name: Ismc, scalar: f64, sample_time: 1e-3,
states: [x1, x2], input: u,
plant: { dot(x1) = x2 + cos(x2)*w1 + sin(x2)*w2,
         dot(x2) = -2*x1 - 4*x2 + (1 + db)*u + eta + sin(x1)*w1 + cos(x1)*w2 },
uncertainty: { |db| <= 0.2, |eta| <= 1, |w1| <= 1, |w2| <= 1 },
domain: { x1 in [-2, 2], x2 in [-2, 2] },
scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5, matched: eta,
                   input_uncertainty: db, boundary_layer: 0.02 },";

const ARM: &str = "name: Arm, scalar: f64, sample_time: 1e-3,
params: { m1 = 4, m2 = 3 in [1.5, 4.5], l1 = 0.5, lc1 = 0.3, lc2 = 0.25,
          I1 = 0.4, I2 = 0.25 in [0.125, 0.375], g0 = 9.8 },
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
scheme: robot_classic { lambda: [5, 5], eps: [1, 1], switching: sat { phi: [0.05, 0.05] } },";

fn error_of(src: &str) -> String {
    match compile_str(src, CodegenOptions::default()) {
        Ok(_) => panic!("compiled:\n{src}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn fixtures_compile() {
    for src in [ISMC, ARM] {
        compile_str(src, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// `q: [r#q1, q2]` panicked in codegen ("`__in_r#q1` is not a valid Ident"): `r#q1` is `q1`.
#[test]
fn raw_identifier_joint_compiles_as_its_plain_name() {
    let src = ARM.replacen("q: [q1, q2]", "q: [r#q1, q2]", 1);
    let c = compile_str(&src, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let code = c.code.to_string();
    assert!(!code.contains("r#q1"), "generated idents are unraw");
    syn::parse2::<syn::File>(c.code).expect("the generated code parses");
}

/// `states: [r#x1, x1]` was accepted as two names and emitted code rustc rejects.
#[test]
fn raw_and_plain_identifier_are_one_name() {
    let src = ISMC.replacen("states: [x1, x2]", "states: [r#x1, x1, x2]", 1);
    let e = error_of(&src);
    assert!(e.contains("x1"), "{e}");
    let src = ISMC.replacen("states: [x1, x2]", "states: [r#x1, x2]", 1);
    compile_str(&src, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
}

/// `boundary_layer: 5e-324` made 1/φ = ∞ reach a `proc_macro2::Literal` (a panic).
#[test]
fn subnormal_boundary_layer_is_a_range_error() {
    for bad in ["5e-324", "1e-300", "1e300"] {
        let src = ISMC.replacen("boundary_layer: 0.02", &format!("boundary_layer: {bad}"), 1);
        let e = error_of(&src);
        assert!(
            e.contains("boundary_layer") && e.contains("must lie in"),
            "{bad}: {e}"
        );
    }
}

/// Robot form: `sat { phi: [5e-324, …] }` likewise.
#[test]
fn subnormal_robot_phi_is_a_range_error() {
    let src = ARM.replacen("phi: [0.05, 0.05]", "phi: [5e-324, 0.05]", 1);
    let e = error_of(&src);
    assert!(
        e.contains("boundary layer φ") && e.contains("must lie in"),
        "{e}"
    );
}

/// No non-finite (or beyond-f32) value reaches `proc_macro2::Literal`: it is an error.
#[test]
fn non_finite_literal_is_an_error_not_a_panic() {
    use crate::ir::Scalar;
    assert!(crate::codegen::lit(f64::INFINITY, Scalar::F64).is_err());
    assert!(crate::codegen::lit(f64::NAN, Scalar::F32).is_err());
    assert!(crate::codegen::lit(1e300, Scalar::F32).is_err());
    assert!(crate::codegen::lit(1e300, Scalar::F64).is_ok());
    assert!(crate::codegen::lit(5e-324, Scalar::F64).is_ok());
}

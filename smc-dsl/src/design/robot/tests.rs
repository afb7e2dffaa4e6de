//! Unit tests of the robot-form derivations on the thesis' two-link arm (§7.5).
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use crate::design::checks::CheckKind;
use crate::{compile_str, CodegenOptions};

/// A compiled robot description: the model and the robot design.
#[derive(Debug)]
struct Robot {
    model: crate::ir::Model,
    design: super::RobotDesign,
    report: crate::design::DesignReport,
}

fn compile_robot_str(src: &str, opts: CodegenOptions) -> syn::Result<Robot> {
    let c = compile_str(src, opts)?;
    match c.design.detail {
        crate::design::Design::Robot(d) => Ok(Robot {
            model: c.model,
            design: *d,
            report: c.design.report,
        }),
        _ => Err(c.model.span.error("not a robot design")),
    }
}

/// The §7.5 arm with C derived from the Christoffel symbols (see `C_PRINTED` for the thesis'
/// printed matrix).
pub(crate) fn two_link(c21: &str, scheme: &str) -> String {
    format!(
        "name: TwoLink, sample_time: 0.001,
        params: {{ m1 = 4, m2 = 3 +- 50%, l1 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25 +- 50%, g0 = 9.8 }},
        robot: {{
            q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
            M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2), I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
                [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
            C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)], [{c21}, 0]],
            g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)), m2*lc2*g0*cos(q1 + q2)],
        }},
        reference: {{ q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) }},
        scheme: {scheme},"
    )
}

const GS: &str = "gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1], Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] }";

#[test]
fn two_link_derivation() {
    let c = compile_robot_str(
        &two_link("m2*l1*lc2*sin(q2)*dq1", GS),
        CodegenOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let r = &c.report;
    println!("{}", r.table());
    for l in &c.design.lumped {
        println!("r = {}  r0 = {}  rbar = {}", l.text, l.nominal, l.bound);
    }
    assert!(r.hard_failures().next().is_none());
    let skew = r.checks.iter().find(|c| c.id == "robot.skew").unwrap();
    assert!(skew.pass);
    let pd = r.checks.iter().find(|c| c.id == "robot.M.posdef").unwrap();
    assert!(pd.pass && pd.kind == crate::design::CheckKind::Interval);
    // the uncertain lumped parameters are those containing m2 or I2
    assert!(c.design.lumped.iter().any(|l| l.bound > 0.0));
}

#[test]
fn printed_coriolis_is_not_skew() {
    // thesis §7.5 prints C21 = −h q̇1; with it Ṁ − 2C is not skew-symmetric
    let e = compile_robot_str(
        &two_link("-m2*l1*lc2*sin(q2)*dq1", GS),
        CodegenOptions::default(),
    )
    .expect_err("must fail");
    assert!(e.to_string().contains("robot.skew"), "{e}");
}

#[test]
fn non_separable_parameter_is_an_error() {
    let src = two_link("m2*l1*lc2*sin(q2)*dq1", GS)
        .replace("m2*lc2*g0*cos(q1 + q2)]", "m2*lc2*g0*cos(q1 + lc2*q2)]");
    let e = compile_robot_str(&src, CodegenOptions::default()).expect_err("must fail");
    assert!(
        e.to_string().contains("not linear in its parameters"),
        "{e}"
    );
}

#[test]
fn t2_below_t1_is_an_error() {
    let src = two_link(
        "m2*l1*lc2*sin(q2)*dq1",
        &GS.replace("T2: [0.1, 0.1]", "T2: [0.05, 0.1]"),
    );
    let e = compile_robot_str(&src, CodegenOptions::default()).expect_err("must fail");
    assert!(e.to_string().contains("thm7.2.T1"), "{e}");
}

#[test]
fn planar_three_link() {
    let src = "name: ThreeLink, sample_time: 0.001,
        params: { m1 = 4, m2 = 3, m3 = 2 +- 50%, l1 = 0.5, l2 = 0.5, l3 = 0.4, lc1 = 0.3, lc2 = 0.25, lc3 = 0.2,
                  I1 = 0.4, I2 = 0.25, I3 = 0.1 +- 50%, g0 = 9.8 },
        robot: planar_revolute { links: 3, m: [m1, m2, m3], l: [l1, l2, l3], lc: [lc1, lc2, lc3], I: [I1, I2, I3], gravity: g0 },
        reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)), q3 = deg(20)*(1 - cos(2*pi*t)) },
        scheme: gain_shaped { lambda: [5, 5, 5], eps: [1, 1, 1], T1: [0.1, 0.1, 0.1], T2: [0.1, 0.1, 0.1], alpha: 1.1, rho: [1, 1, 1] },";
    let c = compile_robot_str(src, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    println!("{}", c.report.table());
    for l in &c.design.lumped {
        println!("r = {}  r0 = {}  rbar = {}", l.text, l.nominal, l.bound);
    }
    assert!(c.report.hard_failures().next().is_none());
    // M is affine in m3 and I3: the vertex argument plus interval Cholesky over q proves M ≻ 0
    let pd = c
        .report
        .checks
        .iter()
        .find(|c| c.id == "robot.M.posdef")
        .unwrap();
    assert!(
        pd.pass && pd.kind == CheckKind::Interval && pd.lhs > 0.0,
        "{pd:?}"
    );
    assert!(pd.statement.contains("multi-affine"), "{}", pd.statement);
}

#[test]
fn planar_two_link_matches_the_explicit_model() {
    // planar_revolute with the §7.5 data gives the same M, C q̇, g as the hand-written model
    let gen = "name: P2, sample_time: 0.001,
        params: { m1 = 4, m2 = 3, l1 = 0.5, l2 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25, g0 = 9.8 },
        robot: planar_revolute { links: 2, m: [m1, m2], l: [l1, l2], lc: [lc1, lc2], I: [I1, I2], gravity: g0 },
        reference: { q1 = 0, q2 = 0 },
        scheme: robot_classic { lambda: [5, 5], eps: [1, 1] },";
    let a = compile_robot_str(gen, CodegenOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let b = compile_robot_str(
        &two_link(
            "m2*l1*lc2*sin(q2)*dq1",
            "robot_classic { lambda: [5, 5], eps: [1, 1] }",
        ),
        CodegenOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let pts = [(0.3, 1.1, 0.7, -0.4), (-2.0, 0.2, 1.5, 2.5)];
    for (q1, q2, d1, d2) in pts {
        for (ma, mb) in [(&a.model, &b.model)] {
            let ev = |m: &crate::ir::Model, e: crate::sym::Id| {
                let vals: Vec<(crate::sym::Id, f64)> = m
                    .params
                    .iter()
                    .map(|p| (p.sym.id, p.nominal))
                    .chain([
                        (m.q()[0].id, q1),
                        (m.q()[1].id, q2),
                        (m.dq()[0].id, d1),
                        (m.dq()[1].id, d2),
                    ])
                    .collect();
                m.arena
                    .eval(e, &|s| vals.iter().find(|v| v.0 == s).map(|v| v.1))
                    .unwrap()
            };
            for i in 0..2 {
                for j in 0..2 {
                    let (x, y) = (
                        ev(ma, ma.robot_plant().mass[i][j]),
                        ev(mb, mb.robot_plant().mass[i][j]),
                    );
                    assert!((x - y).abs() < 1e-12, "M{i}{j}: {x} vs {y}");
                }
                let cq = |m: &crate::ir::Model| {
                    ev(m, m.robot_plant().coriolis[i][0]) * d1
                        + ev(m, m.robot_plant().coriolis[i][1]) * d2
                        + ev(m, m.robot_plant().gravity[i])
                };
                assert!((cq(ma) - cq(mb)).abs() < 1e-12, "bias {i}");
            }
        }
    }
}

//! Thesis chapter 7, §7.5: gain-shaped SMC of the planar two-link arm in the vertical plane
//! (m1 = 4, m2 = 3, l1 = l2 = 0.5, lc1 = 0.3, lc2 = 0.25, I1 = 0.4, I2 = 0.25, g = 9.8), 50 %
//! uncertainty on the mass properties of link 2 (m2, I2), q(0) = (30°, 120°),
//! q_d = (30°, 45°)(1 − cos 2πt), T_s = 1 ms, Λ = 5I, ε = 1.
//!
//! Compared as in the thesis: conventional SMC (7.34)–(7.35) (Figs. 7.3–7.4), the saturation
//! smoothing (7.36) with φ = 0.5 and 0.05 (Figs. 7.5–7.6), the gain-shaped scheme with
//! T1 = T2 = 0.1I, Γ2 = K_g = I, α = 1.1, ρ = [1, 1] (Figs. 7.7–7.9), and the same with the
//! parametric surge at t = 2.5 s (40 % → 25 %, Fig. 7.10). A three-link arm from
//! `planar_revolute` shows the scheme is not tied to two links.
//!
//! The simulation truth is the declared model itself (`mass_matrix`, `bias`, `saturate` of the
//! generated controller) evaluated with the true, not the nominal, parameters.

pub mod gain_gap;
pub mod hand;
pub mod oscillation;
pub mod printed_c21;
pub mod section;
pub mod sim;
pub mod surge;

/// One §7.5 two-link controller with its scheme.
#[macro_export]
#[doc(hidden)]
macro_rules! ch7 {
    ($(#[$doc:meta])* $name:ident, scheme: { $($scheme:tt)* }) => {
        $crate::ch7!($(#[$doc])* $name, sample_time: 1e-3, scheme: { $($scheme)* });
    };
    ($(#[$doc:meta])* $name:ident, sample_time: $ts:literal, scheme: { $($scheme:tt)* }) => {
        $crate::ch7!(@emit $(#[$doc])* $name {
            name: $name,
            scalar: f64,
            sample_time: $ts,
            params: { m1 = 4, m2 = 3 in [1.5, 4.5], l1 = 0.5, lc1 = 0.3, lc2 = 0.25,
                      I1 = 0.4, I2 = 0.25 in [0.125, 0.375], g0 = 9.8 },
            robot: {
                q: [q1, q2], dq: [dq1, dq2], inputs: [u1, u2],
                M: [[I1 + m1*lc1^2 + I2 + m2*lc2^2 + m2*l1^2 + 2*m2*l1*lc2*cos(q2),
                     I2 + m2*lc2^2 + m2*l1*lc2*cos(q2)],
                    [I2 + m2*lc2^2 + m2*l1*lc2*cos(q2), I2 + m2*lc2^2]],
                // thesis §7.5 prints C21 = −h q̇1; Ṁ − 2C is skew only with +h q̇1 (the
                // Christoffel-symbol value), which the toolkit checks: see ch7_thesis.rs
                C: [[-m2*l1*lc2*sin(q2)*dq2, -m2*l1*lc2*sin(q2)*(dq1 + dq2)],
                    [m2*l1*lc2*sin(q2)*dq1, 0]],
                g: [m1*lc1*g0*cos(q1) + m2*g0*(lc2*cos(q1 + q2) + l1*cos(q1)),
                    m2*lc2*g0*cos(q1 + q2)],
                saturation: [300, 300],
            },
            reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)) },
            scheme: $($scheme)*,
        });
    };
    (@emit $(#[$doc:meta])* $name:ident { $($body:tt)* }) => {
        ::smc_macros::controller! { $(#[$doc])* $($body)* }
        impl $name {
            /// The description this controller was generated from.
            pub const SOURCE: &'static str = stringify!($($body)*);
        }
    };
}

ch7!(/// §7.5 case 1: conventional SMC u = u_c − K sign σ, k_i = [|E| r̄]_i + ε_i (7.34)–(7.35).
    ArmConventional,
    scheme: { robot_classic { lambda: [5, 5], eps: [1, 1], switching: sign } });

ch7!(/// §7.5 case 2: saturation smoothing (7.36) with φ = 0.5.
    ArmSat05,
    scheme: { robot_classic { lambda: [5, 5], eps: [1, 1], switching: sat { phi: [0.5, 0.5] } } });

ch7!(/// §7.5 case 2: saturation smoothing (7.36) with φ = 0.05.
    ArmSat005,
    scheme: { robot_classic { lambda: [5, 5], eps: [1, 1], switching: sat { phi: [0.05, 0.05] } } });

ch7!(/// §7.5 case 3: gain-shaped SMC (7.7)–(7.11), Γ1 from (7.20) per sample.
    ArmGainShaped,
    scheme: { gain_shaped { lambda: [5, 5], eps: [1, 1], T1: [0.1, 0.1], T2: [0.1, 0.1],
                            Gamma2: [1, 1], Kg: [1, 1], alpha: 1.1, rho: [1, 1] } });

::smc_macros::controller! {
    /// Not in the thesis: the same gain-shaped scheme on a three-link planar arm built by
    /// `planar_revolute`, 50 % uncertainty on the mass properties of link 3.
    name: Arm3GainShaped,
    scalar: f64,
    sample_time: 1e-3,
    params: { m1 = 4, m2 = 3, m3 = 2 +- 50%, l1 = 0.5, l2 = 0.5, l3 = 0.4, lc1 = 0.3, lc2 = 0.25,
              lc3 = 0.2, I1 = 0.4, I2 = 0.25, I3 = 0.1 +- 50%, g0 = 9.8 },
    robot: planar_revolute { links: 3, m: [m1, m2, m3], l: [l1, l2, l3], lc: [lc1, lc2, lc3],
                             I: [I1, I2, I3], gravity: g0, saturation: [300, 300, 300] },
    reference: { q1 = deg(30)*(1 - cos(2*pi*t)), q2 = deg(45)*(1 - cos(2*pi*t)),
                 q3 = deg(20)*(1 - cos(2*pi*t)) },
    scheme: gain_shaped { lambda: [5, 5, 5], eps: [1, 1, 1], T1: [0.1, 0.1, 0.1],
                          T2: [0.1, 0.1, 0.1], alpha: 1.1, rho: [1, 1, 1] },
}

crate::robot_controller!(ArmConventional, 2, 8);
crate::robot_controller!(ArmSat05, 2, 8);
crate::robot_controller!(ArmSat005, 2, 8);
crate::robot_controller!(ArmGainShaped, 2, 8);
crate::robot_controller!(Arm3GainShaped, 3, 13);

/// Every chapter-7 controller: (name, description source).
pub const SOURCES: &[(&str, &str)] = &[
    ("ArmConventional", ArmConventional::SOURCE),
    ("ArmSat05", ArmSat05::SOURCE),
    ("ArmSat005", ArmSat005::SOURCE),
    ("ArmGainShaped", ArmGainShaped::SOURCE),
];

/// Simulated horizon (s).
pub const T_END: f64 = 5.0;
/// RK4 steps per 1 ms sample.
pub const SUBSTEPS: usize = 4;
/// Time of the parametric surge (s).
pub const SURGE_AT: f64 = 2.5;
/// True deviation of the uncertain link-2 mass properties before the surge (thesis: 40 %).
pub const DEV_BEFORE: f64 = 0.40;
/// … and after it (thesis: 25 %).
pub const DEV_AFTER: f64 = 0.25;

/// The desired trajectory of §7.5.
pub fn qd2(t: f64) -> [f64; 2] {
    let c = 1.0 - (2.0 * std::f64::consts::PI * t).cos();
    [30f64.to_radians() * c, 45f64.to_radians() * c]
}

/// The three-link desired trajectory.
pub fn qd3(t: f64) -> [f64; 3] {
    let c = 1.0 - (2.0 * std::f64::consts::PI * t).cos();
    [
        30f64.to_radians() * c,
        45f64.to_radians() * c,
        20f64.to_radians() * c,
    ]
}

/// True two-link parameters: m2 (index 1) and I2 (index 6) off their nominal by `dev`.
pub fn truth2(dev: f64) -> [f64; 8] {
    let mut p = ArmGainShaped::PARAMS_NOMINAL;
    p[1] *= 1.0 + dev;
    p[6] *= 1.0 + dev;
    p
}

/// True three-link parameters: m3 (index 2) and I3 (index 11) off their nominal by `dev`.
pub fn truth3(dev: f64) -> [f64; 13] {
    let mut p = Arm3GainShaped::PARAMS_NOMINAL;
    p[2] *= 1.0 + dev;
    p[11] *= 1.0 + dev;
    p
}

/// q(0) of §7.5.
pub const Q0: [f64; 2] = [std::f64::consts::PI / 6.0, 2.0 * std::f64::consts::PI / 3.0];

/// The §7.5 runs.
pub struct Ch7Runs {
    /// Conventional SMC.
    pub conventional: sim::RobotRun<2>,
    /// sat, φ = 0.5.
    pub sat05: sim::RobotRun<2>,
    /// sat, φ = 0.05.
    pub sat005: sim::RobotRun<2>,
    /// Gain-shaped SMC.
    pub gain_shaped: sim::RobotRun<2>,
    /// Gain-shaped SMC with the surge at 2.5 s.
    pub surge: sim::RobotRun<2>,
    /// Three-link gain-shaped SMC (with the same surge on link 3).
    pub three_link: sim::RobotRun<3>,
    /// The σ-oscillation study (sample times, Γ1, fine-sampled baselines).
    pub oscillation: oscillation::Study,
    /// The surge read two ways, at 1 ms and 0.1 ms.
    pub surges: Vec<surge::SurgeRun>,
}

/// Simulate every chapter-7 case.
pub fn run_all() -> Ch7Runs {
    let steady = |_t: f64| truth2(DEV_BEFORE);
    let surge = |t: f64| truth2(if t < SURGE_AT { DEV_BEFORE } else { DEV_AFTER });
    let surge3 = |t: f64| truth3(if t < SURGE_AT { DEV_BEFORE } else { DEV_AFTER });
    Ch7Runs {
        conventional: sim::simulate(
            &mut ArmConventional::new(),
            Q0,
            T_END,
            SUBSTEPS,
            &steady,
            &qd2,
        ),
        sat05: sim::simulate(&mut ArmSat05::new(), Q0, T_END, SUBSTEPS, &steady, &qd2),
        sat005: sim::simulate(&mut ArmSat005::new(), Q0, T_END, SUBSTEPS, &steady, &qd2),
        gain_shaped: sim::simulate(
            &mut ArmGainShaped::new(),
            Q0,
            T_END,
            SUBSTEPS,
            &steady,
            &qd2,
        ),
        surge: sim::simulate(&mut ArmGainShaped::new(), Q0, T_END, SUBSTEPS, &surge, &qd2),
        three_link: sim::simulate(
            &mut Arm3GainShaped::new(),
            [Q0[0], Q0[1], 0.0],
            T_END,
            SUBSTEPS,
            &surge3,
            &qd3,
        ),
        oscillation: oscillation::run_study(),
        surges: surge::run_surges(),
    }
}

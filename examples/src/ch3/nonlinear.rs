//! Chapter 3 beyond the thesis' examples (not in the thesis): the cascaded form (3.1) with an
//! f1 that is nonlinear in x1, so Remark 3.1's constant G1 does not exist and Assumption 3.4 is
//! used with g1 = f1(x1) − f1(x1d) = Ḡe1 (the design certifies (3.25) at every vertex of the
//! interval hull of ∂f1/∂x1 over the domain).
//!
//! [`HinfCubic`] is Example 1's cascade with the C1 of Example 1 replaced by the identity and a
//! cubic damping term −x11³ in the first null-space row. The reference must satisfy
//! Assumption 3.4, f1(x1d) − ẋ1d ∈ range(B1) with B1 = [0, 1]ᵀ: the x11 row gives
//! x12d = ẋ11d + x11d³, so x11d = 0.2 sin(πt) comes with x12d = 0.2π cos(πt) + (0.2 sin πt)³.
//!
//! [`HinfPhi`] keeps Example 1's linear f1 but lets x2 enter the null space through
//! φ(x2) = x2 + x2³/3 (`phi:`): σ = σ1 + φ(x2), Γ = φ'(x2)·B2 = 1 + x2² (≥ 1, checked by interval
//! arithmetic over x2 ∈ [−5, 5]), and u_c (3.16) has Γ⁻¹ and (D_x2φ)f2.
//!
//! [`HinfB1`] has a state-dependent B1(x11) = [0, 1 + 0.2 sin x11]ᵀ: (3.25) is solved with the
//! Loewner bound B1B1ᵀ ⪰ (1 − θ)B0B0ᵀ − (1/θ − 1)D over the domain, and ζ = B1(x11)⁺(f1(x1d) − ẋ1d)
//! depends on x11.

crate::ch3_ex1!(@emit
    /// A cubic null-space term (not in the thesis): ẋ11 = x12 − x11³ + η11, ∂f1/∂x11 = −3x11²
    /// ∈ [−3, 0] over x11 ∈ [−1, 1], so (3.25) is solved at the 2 vertices of the Jacobian hull.
    HinfCubic {
        name: HinfCubic,
        scalar: f64,
        sample_time: 1e-3,
        states: [x11, x12, x2],
        input: u,
        plant: {
            dot(x11) = x12 - x11^3 + eta11,
            dot(x12) = -2*x11 - 4*x12 + x2 + eta12,
            dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2),
        },
        reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) + (0.2*sin(pi*t))^3 },
        uncertainty: { |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 },
        scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
        domain: { x11 in [-1, 1], x12 in [-2, 2] },
        simulate: {
            x0: [0.5, 0.5, 0.2], t_end: 30, substeps: 2,
            eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta2: sin(pi*t), db2: 0.2*cos(x12),
        },
    }
);

crate::ch3_ex1!(@emit
    /// A nonlinear φ(x2) = x2 + x2³/3 (not in the thesis): ẋ12 = −2x11 − 4x12 + φ(x2) + η12.
    HinfPhi {
        name: HinfPhi,
        scalar: f64,
        sample_time: 1e-3,
        states: [x11, x12, x2],
        input: u,
        plant: {
            dot(x11) = x12 + eta11,
            dot(x12) = -2*x11 - 4*x12 + x2 + x2^3/3 + eta12,
            dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2),
        },
        reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
        uncertainty: { |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 },
        scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1, phi: x2 + x2^3/3 },
        domain: { x11 in [-pi, pi], x12 in [-pi, pi], x2 in [-5, 5] },
        simulate: {
            x0: [0.5, 0.5, 0.2], t_end: 30, substeps: 2,
            eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta2: sin(pi*t), db2: 0.2*cos(x12),
        },
    }
);

crate::ch3_ex1!(@emit
    /// A state-dependent B1(x11) = [0, 1 + 0.2 sin x11]ᵀ (not in the thesis).
    HinfB1 {
        name: HinfB1,
        scalar: f64,
        sample_time: 1e-3,
        states: [x11, x12, x2],
        input: u,
        plant: {
            dot(x11) = x12 + eta11,
            dot(x12) = -2*x11 - 4*x12 + (1 + 0.2*sin(x11))*x2 + eta12,
            dot(x2) = x11*sin(x2) + (1 + db2)*(u + eta2),
        },
        reference: { x11 = 0.2*sin(pi*t), x12 = 0.2*pi*cos(pi*t) },
        uncertainty: { |eta11| <= 1, |eta12| <= 1, |db2| <= 0.2, |eta2| <= 1 },
        scheme: hinf { r1: 0.1, rho1: 1.8, rho0: 3.5, delta: 0.5, eps: 1, nu: 0.1 },
        domain: { x11 in [-pi, pi], x12 in [-pi, pi] },
        simulate: {
            x0: [0.5, 0.5, 0.2], t_end: 30, substeps: 2,
            eta11: exp(-0.1*t), eta12: -exp(-0.5*t), eta2: sin(pi*t), db2: 0.2*cos(x12),
        },
    }
);

/// Simulate [`HinfB1`].
pub fn run_b1() -> super::run::Ch3Run {
    crate::run_ch3_ex1!(HinfB1, rho1: 1.8, rho0: 3.5)
}

/// Simulate [`HinfPhi`] (same closed loop as [`run_cubic`]).
pub fn run_phi() -> super::run::Ch3Run {
    crate::run_ch3_ex1!(HinfPhi, rho1: 1.8, rho0: 3.5)
}

/// Simulate [`HinfCubic`] (the Example-1 closed loop: ZOH at T_s, RK4 truth, L2 integrals).
pub fn run_cubic() -> super::run::Ch3Run {
    crate::run_ch3_ex1!(HinfCubic, rho1: 1.8, rho0: 3.5)
}

// f(0, t) ≠ 0: a time-varying term that does not vanish at e = 0 is not f = F(e, t)e (Remark 4.4).
smc_macros::controller! {
    name: Ctl,
    sample_time: 0.001,
    states: [x1, x2],
    input: u,
    plant: { dot(x1) = x2, dot(x2) = -2*x1 - 4*x2 + 0.1*sin(t) + u },
    domain: { x1 in [-2, 2], x2 in [-2, 2] },
    scheme: integral { H: [1, 2], r: 0.1, rho: 1.2, alpha: 0.5 },
}

fn main() {}

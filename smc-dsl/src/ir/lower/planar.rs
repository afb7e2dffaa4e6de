//! `planar_revolute { links: n, m: […], l: […], lc: […], I: […], gravity: g0 }`: M, C, g of an
//! n-link planar arm with revolute joints in the vertical plane, derived symbolically.
//!
//! M is built from the closed form M_jk = Σ_i m_i Σ_{a=j..i} Σ_{b=k..i} L_a L_b cos(θ_a − θ_b)
//! plus Σ_{i ≥ max(j,k)} I_i (θ_a the absolute angle of link a, L_a = l_a for a < i and lc_i for
//! a = i), which is free of sin² + cos² so that the regressor separation and the interval proof
//! of M ≻ 0 stay tight. C comes from the Christoffel symbols of M (so Ṁ − 2C is skew by
//! construction, and the check proves it), g = ∂P/∂q with P = Σ m_i g0 y_ci.
// Matrix algebra over joints reads as the thesis' index notation.
#![allow(clippy::needless_range_loop)]

use super::robot::RobotBody;
use super::*;

impl Cx {
    pub(super) fn lower_planar_revolute(
        &mut self,
        opts: &[ast::Opt],
        span: SpanRange,
        _params: &[Param],
    ) -> Option<RobotBody> {
        for o in opts {
            if ![
                "links",
                "m",
                "l",
                "lc",
                "I",
                "gravity",
                "disturbance",
                "saturation",
            ]
            .contains(&o.key.to_string().as_str())
            {
                self.diags.error(
                    o.span,
                    format!(
                        "unknown `planar_revolute` key `{}`; expected links, m, l, lc, I, gravity, disturbance, saturation",
                        o.key
                    ),
                );
            }
        }
        let links = self.robot_opt_pub(opts, "links", span)?;
        let n = match self.constant(links, "`links`") {
            Some(v) if (1.0..=8.0).contains(&v) && v.fract() == 0.0 => v as usize,
            Some(v) => {
                self.diags.error(
                    links.span,
                    format!("`links` is a whole number of links from 1 to 8, found {v}"),
                );
                return None;
            }
            None => return None,
        };
        let names = |p: &str| -> Vec<(String, SpanRange)> {
            (1..=n).map(|i| (format!("{p}{i}"), span)).collect()
        };
        let q = self.joint_syms_pub(&names("q"), NameKind::State);
        let dq = self.joint_syms_pub(&names("dq"), NameKind::State);
        let inputs = self.joint_syms_pub(&names("u"), NameKind::Input);
        let lists: Vec<Option<Vec<Id>>> = ["m", "l", "lc", "I"]
            .iter()
            .map(|k| {
                let e = self.robot_opt_pub(opts, k, span)?;
                self.param_list(e, n, k)
            })
            .collect();
        let g0 = self
            .robot_opt_pub(opts, "gravity", span)
            .and_then(|e| self.expr(e, &[NameKind::Param], "`gravity`"));
        let saturation = self.saturation_pub(opts, n);
        let disturbance = self.disturbance(opts, n, span)?;
        let [Some(m), Some(l), Some(lc), Some(inertia)] =
            <[Option<Vec<Id>>; 4]>::try_from(lists).ok()?
        else {
            return None;
        };
        let g0 = g0?;
        let a = &mut self.arena;
        // absolute angles θ_i = q_1 + … + q_i
        let mut theta = Vec::new();
        let mut acc = a.num(0.0);
        for s in &q {
            acc = a.add(acc, s.id);
            theta.push(acc);
        }
        // relative cosine cos(θ_a − θ_b) = cos(q_{b+1} + … + q_a)
        let rel_cos = |a: &mut Arena, i: usize, j: usize| -> Id {
            let (lo, hi) = (i.min(j), i.max(j));
            if lo == hi {
                return a.num(1.0);
            }
            let mut s = a.num(0.0);
            for qs in &q[lo + 1..=hi] {
                s = a.add(s, qs.id);
            }
            a.cos(s)
        };
        let arm = |a: &mut Arena, i: usize, k: usize| -> Id {
            // length of link k as seen by the centre of mass of link i
            if k < i {
                l[k]
            } else {
                let _ = a;
                lc[i]
            }
        };
        let mut mass = vec![vec![a.num(0.0); n]; n];
        for j in 0..n {
            for k in j..n {
                let mut e = a.num(0.0);
                for i in k..n {
                    let mut inner = a.num(0.0);
                    for aa in j..=i {
                        for bb in k..=i {
                            let la = arm(a, i, aa);
                            let lb = arm(a, i, bb);
                            let c = rel_cos(a, aa, bb);
                            let p = a.mul(la, lb);
                            let p = a.mul(p, c);
                            inner = a.add(inner, p);
                        }
                    }
                    let t = a.mul(m[i], inner);
                    e = a.add(e, t);
                    e = a.add(e, inertia[i]);
                }
                mass[j][k] = e;
                mass[k][j] = e;
            }
        }
        // potential energy P = Σ m_i g0 y_ci
        let mut pot = a.num(0.0);
        for i in 0..n {
            let mut y = a.num(0.0);
            for k in 0..=i {
                let s = a.sin(theta[k]);
                let len = arm(a, i, k);
                let t = a.mul(len, s);
                y = a.add(y, t);
            }
            let w = a.mul(m[i], g0);
            let t = a.mul(w, y);
            pot = a.add(pot, t);
        }
        let mut gravity = Vec::new();
        for s in &q {
            gravity.push(a.diff(pot, s.id).ok()?);
        }
        // Christoffel symbols: C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i
        let half = a.num(0.5);
        let mut coriolis = vec![vec![a.num(0.0); n]; n];
        for k in 0..n {
            for j in 0..n {
                let mut c = a.num(0.0);
                for i in 0..n {
                    let d1 = a.diff(mass[k][j], q[i].id).ok()?;
                    let d2 = a.diff(mass[k][i], q[j].id).ok()?;
                    let d3 = a.diff(mass[i][j], q[k].id).ok()?;
                    let s = a.add(d1, d2);
                    let s = a.sub(s, d3);
                    let s = a.mul(half, s);
                    let s = a.mul(s, dq[i].id);
                    c = a.add(c, s);
                }
                coriolis[k][j] = c;
            }
        }
        Some(RobotBody {
            q,
            dq,
            inputs,
            mass,
            coriolis,
            gravity,
            disturbance,
            saturation,
        })
    }

    fn param_list(&mut self, e: &ast::Expr, n: usize, key: &str) -> Option<Vec<Id>> {
        let ExprKind::List(items) = &e.kind else {
            self.diags.error(
                e.span,
                format!("`{key}` is a list `[…]` of {n} parameters, one per link"),
            );
            return None;
        };
        if items.len() != n {
            self.diags.error(
                e.span,
                format!(
                    "`{key}` has {} entries; `links: {n}` needs {n}",
                    items.len()
                ),
            );
            return None;
        }
        let mut out = Vec::new();
        for it in items {
            out.push(self.expr(it, &[NameKind::Param], &format!("`{key}`"))?);
        }
        Some(out)
    }
}

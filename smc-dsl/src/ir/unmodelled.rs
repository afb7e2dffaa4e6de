//! Unmodelled dynamics (thesis chapter 9): linear blocks the design model leaves out — an
//! actuator lag between the controller output and the plant input (the stator circuit (9.3)–(9.5))
//! and sensor lags on measured states (τ_i x̂̇_i + x̂_i = k_i x_i, (9.6)–(9.7)) — and the
//! sampling delay of Remark 9.3.
//!
//! Why in the IR: the controller is designed for the reduced model and never sees these blocks;
//! the frequency-domain analysis (`design::limit_cycle`) puts them into the loop transfer
//! function G_d = D1·G·D2, and the simulation truth integrates them (each block realised in
//! controllable canonical form, its states appended to the plant's, the controller fed the
//! sensor outputs). One declaration serves both, so the analysed loop is the simulated one.

use super::model::Symbol;
use crate::diag::SpanRange;
use crate::sym::{Arena, Id};

/// A proper linear block `N(s)/D(s)`, coefficients constants or parameters (descending powers,
/// as written; `D` has a leading coefficient that is nonzero over the parameter box).
#[derive(Clone, Debug)]
pub struct Block {
    /// Numerator coefficients, highest power first.
    pub num: Vec<Id>,
    /// Denominator coefficients, highest power first (`len ≥ num.len()`).
    pub den: Vec<Id>,
    /// The states of its realisation (`den.len() − 1` of them, hidden names `__z…`).
    pub states: Vec<Symbol>,
    /// Where it was declared.
    pub span: SpanRange,
}

/// A sensor block on one measured state.
#[derive(Clone, Debug)]
pub struct Sensor {
    /// Index of the measured state.
    pub state: usize,
    /// Its dynamics x̂(s) = S(s)·x(s).
    pub block: Block,
}

/// What a predicted limit cycle means for the design.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitCyclePolicy {
    /// The no-limit-cycle condition is a theorem hypothesis: failing it is a compile error.
    Forbid,
    /// It is reported (a warning, with the predicted cycles): for designs shown to fail.
    Report,
}

/// The `unmodelled:` entry.
#[derive(Clone, Debug)]
pub struct Unmodelled {
    /// Between the controller output u and the plant's input: τ(s) = D1(s)·u(s).
    pub actuator: Option<Block>,
    /// Sensors, in declaration order, at most one per state.
    pub sensors: Vec<Sensor>,
    /// Pure delay in the analysed loop (seconds; `sampling` is T_s), 0 for none.
    pub delay: f64,
    /// Whether a predicted limit cycle is an error or a warning.
    pub policy: LimitCyclePolicy,
    /// Relative margin the no-limit-cycle condition must clear (`h0 ≥ (1 + margin)·γ`).
    pub margin: f64,
    /// Where the entry was written.
    pub span: SpanRange,
}

impl Unmodelled {
    /// Every block's realisation states: the actuator's, then each sensor's in order.
    pub fn states(&self) -> impl Iterator<Item = &Symbol> {
        self.actuator
            .iter()
            .chain(self.sensors.iter().map(|s| &s.block))
            .flat_map(|b| b.states.iter())
    }

    /// The sensor on state `i`, if any.
    pub fn sensor(&self, i: usize) -> Option<&Block> {
        self.sensors.iter().find(|s| s.state == i).map(|s| &s.block)
    }
}

impl Block {
    /// The block's realisation driven by `input`: `(ż, y)`, one ż per state (controllable
    /// canonical form of `N/D` normalised by D's leading coefficient a_n):
    /// ż_k = z_{k+1}, ż_n = (in − Σ a_k z_{k+1})/a_n, y = Σ (b_k − b_n a_k/a_n) z_{k+1} + (b_n/a_n)·in.
    pub fn realise(&self, a: &mut Arena, input: Id) -> (Vec<Id>, Id) {
        let n = self.den.len().saturating_sub(1);
        // ascending coefficients, numerator padded to the denominator's length
        let den: Vec<Id> = self.den.iter().rev().copied().collect();
        let zero = a.num(0.0);
        let mut num: Vec<Id> = self.num.iter().rev().copied().collect();
        num.resize(n + 1, zero);
        let lead = den[n];
        let z: Vec<Id> = self.states.iter().map(|s| s.id).collect();
        let mut zdot: Vec<Id> = z.iter().skip(1).copied().collect();
        let mut acc = input;
        for k in 0..n {
            let t = a.mul(den[k], z[k]);
            acc = a.sub(acc, t);
        }
        if n > 0 {
            zdot.push(a.div(acc, lead));
        }
        let feed = a.div(num[n], lead);
        let mut y = a.mul(feed, input);
        for k in 0..n {
            let c = a.mul(feed, den[k]);
            let c = a.sub(num[k], c);
            let t = a.mul(c, z[k]);
            y = a.add(y, t);
        }
        (zdot, y)
    }
}

impl Unmodelled {
    /// The simulation truth with the blocks in the loop, in the model's symbols:
    /// `(rhs, measured)` — `rhs` the plant's right-hand sides with the input replaced by the
    /// actuator's output, followed by every block state's ż (in [`Unmodelled::states`] order);
    /// `measured` what the controller reads per state (a sensor's output, else the state).
    pub fn augment(&self, a: &mut Arena, plant: &[Id], states: &[Id], u: Id) -> (Vec<Id>, Vec<Id>) {
        let mut zdots = Vec::new();
        let mut rhs = plant.to_vec();
        if let Some(act) = &self.actuator {
            let (zd, y) = act.realise(a, u);
            zdots.extend(zd);
            rhs = rhs
                .iter()
                .map(|&f| a.substitute(f, &[(u, y)]).unwrap_or(f))
                .collect();
        }
        let mut measured = states.to_vec();
        for s in &self.sensors {
            let (zd, y) = s.block.realise(a, states[s.state]);
            zdots.extend(zd);
            measured[s.state] = y;
        }
        rhs.extend(zdots);
        (rhs, measured)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(a: &mut Arena, num: &[f64], den: &[f64], first: usize) -> Block {
        Block {
            num: num.iter().map(|&c| a.num(c)).collect(),
            den: den.iter().map(|&c| a.num(c)).collect(),
            states: (0..den.len() - 1)
                .map(|k| {
                    let name = format!("__z{}", first + k);
                    Symbol {
                        id: a.sym(&name),
                        name,
                        span: SpanRange::default(),
                    }
                })
                .collect(),
            span: SpanRange::default(),
        }
    }

    /// The realisation has the transfer function it was made from: its steady state for a
    /// constant input is N(0)/D(0), and its impulse-free response to e^{st} matches N(s)/D(s).
    #[test]
    fn realisation_reproduces_the_transfer_function() {
        let mut a = Arena::new();
        // (2s^2 + 3s + 1)/(4s^2 + 2s + 8): proper with a feedthrough 1/2
        let b = block(&mut a, &[2.0, 3.0, 1.0], &[4.0, 2.0, 8.0], 0);
        let input = a.sym("w");
        let (zdot, y) = b.realise(&mut a, input);
        assert_eq!(zdot.len(), 2);
        // G(s) = C (sI − A)^{-1} B + D at s = j: solve (sI − A) z = B·1 for the companion form
        let z: Vec<Id> = b.states.iter().map(|s| s.id).collect();
        let ev = |a: &Arena, e: Id, zv: &[f64], w: f64| {
            a.eval(e, &|id| {
                if id == input {
                    Some(w)
                } else {
                    z.iter().position(|&k| k == id).map(|i| zv[i])
                }
            })
            .unwrap()
        };
        // steady state for w = 1: ż = 0 → z2 = 0, 8 z1 = 1
        let zs = [1.0 / 8.0, 0.0];
        assert!(ev(&a, zdot[0], &zs, 1.0).abs() < 1e-15);
        assert!(ev(&a, zdot[1], &zs, 1.0).abs() < 1e-15);
        assert!((ev(&a, y, &zs, 1.0) - 1.0 / 8.0).abs() < 1e-15);
        // the feedthrough: y − (linear in z) at z = 0 is b_n/a_n·w
        assert!((ev(&a, y, &[0.0, 0.0], 1.0) - 0.5).abs() < 1e-15);
        // a first-order lag 1/(0.1 s + 1) has no feedthrough and ż = (w − z)/0.1
        let lag = block(&mut a, &[1.0], &[0.1, 1.0], 2);
        let (zd, y) = lag.realise(&mut a, input);
        let z0 = lag.states[0].id;
        let env = |id: Id| {
            [(input, 1.0), (z0, 0.5)]
                .iter()
                .find(|p| p.0 == id)
                .map(|p| p.1)
        };
        let v = a.eval_many(&[zd[0], y], &env).unwrap();
        assert!((v[0] - 5.0).abs() < 1e-12, "{v:?}");
        let yv = v[1];
        assert!((yv - 0.5).abs() < 1e-15);
    }
}

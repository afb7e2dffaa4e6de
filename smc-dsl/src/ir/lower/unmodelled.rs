//! Lowering of `unmodelled: { actuator, sensors, delay, limit_cycles, margin }` (chapter 9).
//!
//! Only the structure is judged here (known keys, blocks on existing states, proper transfer
//! functions, coefficients in parameters); whether each block is stable over the parameter box is
//! a design check with its numbers (`unmodelled.stable`).

use super::items::names_of;
use super::*;
use crate::ir::unmodelled::{Block, LimitCyclePolicy, Sensor, Unmodelled};

/// The longest `delay` analysed, in seconds.
const MAX_DELAY: f64 = 1000.0;

/// The keys of the `unmodelled:` block.
const KEYS: &[&str] = &["actuator", "sensors", "delay", "limit_cycles", "margin"];

const BLOCK_FORMS: &str = "`tf([b_m, …, b_0], [a_n, …, a_0])` (descending powers of s, e.g. `tf([k_t], [L_q, R])` for k_t/(L_q s + R)) or `lag { tau: τ, gain: k }` (τ ẏ + y = k·in)";

impl Cx {
    /// Lower the `unmodelled:` entry of a state-space description.
    pub(super) fn lower_unmodelled(
        &mut self,
        v: &OptValue,
        span: SpanRange,
        states: &[Symbol],
        sample_time: f64,
    ) -> Option<Unmodelled> {
        let OptValue::Bare(opts) = v else {
            self.diags.error(
                span,
                "write `unmodelled: { actuator: …, sensors: { x1: …, … }, delay: sampling }`",
            );
            return None;
        };
        let mut out = Unmodelled {
            actuator: None,
            sensors: Vec::new(),
            delay: 0.0,
            policy: LimitCyclePolicy::Forbid,
            margin: 0.0,
            span,
        };
        let mut next_state = 0usize;
        let mut seen: Vec<String> = Vec::new();
        for o in opts {
            let key = o.key.to_string();
            if seen.contains(&key) {
                self.diags.error(
                    o.span,
                    format!("duplicate `{key}` in `unmodelled`; give it once"),
                );
                continue;
            }
            seen.push(key.clone());
            match key.as_str() {
                "actuator" => {
                    out.actuator = self.lower_block(&o.value, o.span, "the actuator", &mut next_state)
                }
                "sensors" => {
                    out.sensors = self.lower_sensors(&o.value, o.span, states, &mut next_state)
                }
                "delay" => out.delay = self.lower_delay(&o.value, o.span, sample_time).unwrap_or(0.0),
                "limit_cycles" => match &o.value {
                    OptValue::Expr(e) if is_name(e, "forbid") => out.policy = LimitCyclePolicy::Forbid,
                    OptValue::Expr(e) if is_name(e, "report") => out.policy = LimitCyclePolicy::Report,
                    _ => self.diags.error(
                        o.span,
                        "`limit_cycles` is `forbid` (a predicted limit cycle is a compile error, the default) or `report` (a warning with the predicted cycles)",
                    ),
                },
                "margin" => {
                    if let Some(m) = self.option_number(&o.value, o.span, "`margin`") {
                        if m >= 0.0 {
                            out.margin = m;
                        } else {
                            self.diags.error(o.span, format!("`margin` is a relative margin >= 0 (0.1 = 10 %), found {m}"));
                        }
                    }
                }
                _ => self.diags.error(
                    o.span,
                    format!("unknown key `{key}` in `unmodelled`; expected one of: {}", KEYS.join(", ")),
                ),
            }
        }
        if opts.is_empty() {
            self.diags.error(
                span,
                "`unmodelled` declares no block: give an `actuator`, `sensors` or a `delay`",
            );
        }
        Some(out)
    }

    fn lower_sensors(
        &mut self,
        v: &OptValue,
        span: SpanRange,
        states: &[Symbol],
        next_state: &mut usize,
    ) -> Vec<Sensor> {
        let OptValue::Bare(opts) = v else {
            self.diags.error(
                span,
                format!("write `sensors: {{ x1: …, x2: … }}`, one block per measured state, each {BLOCK_FORMS}"),
            );
            return Vec::new();
        };
        let mut out: Vec<Sensor> = Vec::new();
        for o in opts {
            let name = o.key.to_string();
            let Some(i) = states.iter().position(|s| s.name == name) else {
                self.diags.error(
                    o.span,
                    format!(
                        "no state `{name}`: a sensor measures a plant state; the states are {}",
                        names_of(states)
                    ),
                );
                continue;
            };
            if out.iter().any(|s| s.state == i) {
                self.diags
                    .error(o.span, format!("two sensors on `{name}`; give one"));
                continue;
            }
            let what = format!("the sensor of `{name}`");
            if let Some(block) = self.lower_block(&o.value, o.span, &what, next_state) {
                out.push(Sensor { state: i, block });
            }
        }
        out
    }

    fn lower_block(
        &mut self,
        v: &OptValue,
        span: SpanRange,
        what: &str,
        next_state: &mut usize,
    ) -> Option<Block> {
        let (num, den) = match v {
            OptValue::Expr(e) => self.lower_tf(e, what)?,
            OptValue::Block(n, opts) if n == "lag" => self.lower_lag(opts, span, what)?,
            _ => {
                self.diags
                    .error(span, format!("{what} is written {BLOCK_FORMS}"));
                return None;
            }
        };
        if num.len() > den.len() {
            self.diags.error(
                span,
                format!(
                    "{what} is improper: its numerator has degree {}, its denominator {}; a physical block has at least as many poles as zeros — add poles or drop leading numerator terms",
                    num.len() - 1,
                    den.len() - 1
                ),
            );
            return None;
        }
        let states = (1..den.len())
            .map(|_| {
                let n = format!("__z{}", *next_state);
                *next_state += 1;
                Symbol {
                    id: self.arena.sym(&n),
                    name: n,
                    span,
                }
            })
            .collect();
        Some(Block {
            num,
            den,
            states,
            span,
        })
    }

    fn lower_tf(&mut self, e: &ast::Expr, what: &str) -> Option<(Vec<Id>, Vec<Id>)> {
        let ExprKind::Call(f, args) = &e.kind else {
            self.diags
                .error(e.span, format!("{what} is written {BLOCK_FORMS}"));
            return None;
        };
        let lists: Vec<&Vec<ast::Expr>> = args
            .iter()
            .filter_map(|a| match &a.kind {
                ExprKind::List(l) => Some(l),
                _ => None,
            })
            .collect();
        if f != "tf" || args.len() != 2 || lists.len() != 2 {
            self.diags.error(
                e.span,
                format!(
                    "{what} is written {BLOCK_FORMS}; found `{f}(…)` with {} argument(s)",
                    args.len()
                ),
            );
            return None;
        }
        let num = self.coefficients(lists[0], e.span, what, "numerator")?;
        let den = self.coefficients(lists[1], e.span, what, "denominator")?;
        Some((num, den))
    }

    fn coefficients(
        &mut self,
        list: &[ast::Expr],
        span: SpanRange,
        what: &str,
        part: &str,
    ) -> Option<Vec<Id>> {
        if list.is_empty() {
            self.diags.error(
                span,
                format!("the {part} of {what} is empty; give its coefficients, highest power of s first"),
            );
            return None;
        }
        let ctx = format!("a coefficient of {what} (constants and parameters only)");
        let mut out = Vec::new();
        for c in list {
            out.push(self.expr(c, &[NameKind::Param], &ctx)?);
        }
        // leading zeros written as numbers do not count towards the degree
        while out.len() > 1 && self.arena.as_const(out[0]) == Some(0.0) {
            out.remove(0);
        }
        if out.len() == 1 && self.arena.as_const(out[0]) == Some(0.0) && part == "denominator" {
            self.diags
                .error(span, format!("the denominator of {what} is zero"));
            return None;
        }
        Some(out)
    }

    fn lower_lag(
        &mut self,
        opts: &[ast::Opt],
        span: SpanRange,
        what: &str,
    ) -> Option<(Vec<Id>, Vec<Id>)> {
        let ctx = format!("{what} (constants and parameters only)");
        let (mut tau, mut gain) = (None, None);
        for o in opts {
            let key = o.key.to_string();
            let OptValue::Expr(e) = &o.value else {
                self.diags.error(
                    o.span,
                    format!("`{key}` of `lag` is a number or a parameter"),
                );
                continue;
            };
            match key.as_str() {
                "tau" => tau = self.expr(e, &[NameKind::Param], &ctx),
                "gain" => gain = self.expr(e, &[NameKind::Param], &ctx),
                _ => self.diags.error(
                    o.span,
                    format!("unknown key `{key}` in `lag`; expected `tau` (time constant) and optionally `gain` (1 by default)"),
                ),
            }
        }
        let Some(tau) = tau else {
            self.diags.error(
                span,
                format!("{what}: `lag` needs its time constant, `lag {{ tau: 0.01 }}`"),
            );
            return None;
        };
        let one = self.arena.num(1.0);
        Some((vec![gain.unwrap_or(one)], vec![tau, one]))
    }

    fn lower_delay(&mut self, v: &OptValue, span: SpanRange, sample_time: f64) -> Option<f64> {
        if let OptValue::Expr(e) = v {
            if is_name(e, "sampling") {
                return Some(sample_time);
            }
            // a zero-order hold is e^{−sT_s/2}·sin(ωT_s/2)/(ωT_s/2): its phase exactly, its gain
            // (≤ 1 below the Nyquist rate) dropped, which can only enlarge |G_d|
            if is_name(e, "zoh") {
                return Some(0.5 * sample_time);
            }
            if is_name(e, "none") {
                return Some(0.0);
            }
        }
        let d = self.option_number(v, span, "`delay`")?;
        // the analysis' phase scans grow with the delay (≈ 2 s at 10⁴ s): a bound keeps a
        // description from stalling the compiler
        if d > MAX_DELAY {
            self.diags.error(
                span,
                format!("`delay` of {d} s is beyond the {MAX_DELAY} s the limit-cycle analysis takes; a transport delay that long belongs in the plant model"),
            );
            return None;
        }
        if d >= 0.0 {
            Some(d)
        } else {
            self.diags.error(
                span,
                format!("`delay` is `sampling` (one sample time, Remark 9.3), `zoh` (half a sample: the hold's phase lag), `none`, or a number of seconds >= 0; found {d}"),
            );
            None
        }
    }

    fn option_number(&mut self, v: &OptValue, span: SpanRange, what: &str) -> Option<f64> {
        match v {
            OptValue::Expr(e) => self.constant(e, what),
            _ => {
                self.diags.error(span, format!("{what} is a number"));
                None
            }
        }
    }
}

fn is_name(e: &ast::Expr, name: &str) -> bool {
    matches!(&e.kind, ExprKind::Var(i) if i == name)
}

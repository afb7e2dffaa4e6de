//! The integral scheme's options that name uncertainties and numbers (`matched: eta`,
//! `input_uncertainty: db`, `H: [1, 2]`) and the uncertainties' declared bounds (Assumption 4.1).

use crate::design::options::Options;
use crate::diag::{Diagnostics, SpanRange};
use crate::ir::{Model, OptionValue};
use crate::sym::Id;

/// Report `msg` at `at` and give up.
pub(super) fn err<T>(
    diags: &mut Diagnostics,
    at: SpanRange,
    msg: impl std::fmt::Display,
) -> Option<T> {
    diags.error(at, msg);
    None
}

/// A role option naming one uncertainty (`matched: eta`).
pub(super) fn role(
    o: &Options,
    key: &str,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<Option<(usize, SpanRange)>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    let found = match &opt.value {
        OptionValue::Name(n) => m.uncertainties.iter().position(|w| &w.sym.name == n),
        OptionValue::Expr(e) => m.uncertainties.iter().position(|w| w.sym.id == *e),
        _ => None,
    };
    match found {
        Some(i) => Some(Some((i, opt.span))),
        None => err(
            diags,
            opt.span,
            format!("`{key}` must name one declared uncertainty (`{key}: eta` with `uncertainty: {{ |eta| <= … }}`)"),
        ),
    }
}

/// A role option naming one uncertainty per input (`matched: eta` for m = 1,
/// `matched: [eta1, eta2]` for m = 2).
pub(super) fn roles(
    o: &Options,
    key: &str,
    m: &Model,
    diags: &mut Diagnostics,
) -> Option<Option<(Vec<usize>, SpanRange)>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    if let OptionValue::Names(v) = &opt.value {
        let idx: Option<Vec<usize>> = v
            .iter()
            .map(|(_, id)| m.uncertainties.iter().position(|w| w.sym.id == *id))
            .collect();
        return match idx {
            Some(i) => Some(Some((i, opt.span))),
            None => err(
                diags,
                opt.span,
                format!("`{key}` must name declared uncertainties"),
            ),
        };
    }
    role(o, key, m, diags).map(|r| r.map(|(i, sp)| (vec![i], sp)))
}

/// Numbers of a list option `H: [1, 2]`.
pub(super) fn list(o: &Options, key: &str, diags: &mut Diagnostics) -> Option<Option<Vec<f64>>> {
    let Some(opt) = o.get(key) else {
        return Some(None);
    };
    match &opt.value {
        OptionValue::List(v) => Some(Some(v.clone())),
        OptionValue::Num(v) => Some(Some(vec![*v])),
        _ => err(
            diags,
            opt.span,
            format!("`{key}` takes a list of numbers `[h1, …, hn]`"),
        ),
    }
}

/// The uncertainties' bounds, nominal parameters folded.
pub(super) fn bound_of(m: &mut Model, i: usize, diags: &mut Diagnostics) -> Option<Id> {
    let w = m.uncertainties[i].clone();
    let Some((b, _)) = w.bound else {
        return err(
            diags,
            w.sym.span,
            format!(
                "uncertainty `{}` needs a bound `|{}| <= …` (Assumption 4.1)",
                w.sym.name, w.sym.name
            ),
        );
    };
    fold_params(m, b)
}

pub(super) fn fold_params(m: &mut Model, e: Id) -> Option<Id> {
    let sub: Vec<(Id, Id)> = m
        .params
        .clone()
        .iter()
        .map(|p| (p.sym.id, m.arena.num(p.nominal)))
        .collect();
    m.arena.substitute(e, &sub).ok()
}

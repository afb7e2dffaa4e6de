//! The design report as static data in the generated code (`Name::REPORT`), so that `cargo test`
//! of the user's crate can assert it without the toolkit.

use crate::design::{CheckKind, DesignReport, Relation, Severity};
use proc_macro2::TokenStream;
use quote::quote;

/// An `f64` literal token, with the non-finite values spelled as constants.
pub fn f64_tokens(v: f64) -> TokenStream {
    if v.is_nan() {
        quote!(f64::NAN)
    } else if v == f64::INFINITY {
        quote!(f64::INFINITY)
    } else if v == f64::NEG_INFINITY {
        quote!(f64::NEG_INFINITY)
    } else if crate::sym::emit::looks_like_known_constant(v, crate::sym::emit::Scalar::F64) {
        // e.g. a bound √2 = 1.4142…: a plain literal would trip clippy's `approx_constant`
        crate::sym::emit::literal(v, crate::sym::emit::Scalar::F64)
            .unwrap_or_else(|_| quote!(f64::NAN))
    } else {
        let lit = proc_macro2::Literal::f64_suffixed(v.abs());
        if v.is_sign_negative() {
            quote!(-#lit)
        } else {
            quote!(#lit)
        }
    }
}

/// `::smc_runtime::report::DesignReport { … }` for a report.
pub fn report_tokens(r: &DesignReport) -> TokenStream {
    let name = &r.name;
    let scheme = &r.scheme;
    let chapter = r.chapter;
    let checks = r.checks.iter().map(|c| {
        let (id, reference, statement) = (&c.id, &c.reference, &c.statement);
        let (lhs, rhs, margin) = (f64_tokens(c.lhs), f64_tokens(c.rhs), f64_tokens(c.margin));
        let pass = c.pass;
        let tolerance = f64_tokens(c.tolerance);
        let relation = match c.relation {
            Relation::AtLeast => quote!(AtLeast),
            Relation::Greater => quote!(Greater),
            Relation::Equal => quote!(Equal),
            Relation::Decided => quote!(Decided),
        };
        let kind = match c.kind {
            CheckKind::Exact => quote!(Exact),
            CheckKind::Interval => quote!(Interval),
            CheckKind::Sampled => quote!(Sampled),
        };
        let severity = match c.severity {
            Severity::Hard => quote!(Hard),
            Severity::Soft => quote!(Soft),
        };
        quote! {
            ::smc_runtime::report::Check {
                id: #id,
                reference: #reference,
                statement: #statement,
                lhs: #lhs,
                rhs: #rhs,
                margin: #margin,
                pass: #pass,
                relation: ::smc_runtime::report::Relation::#relation,
                tolerance: #tolerance,
                kind: ::smc_runtime::report::CheckKind::#kind,
                severity: ::smc_runtime::report::Severity::#severity,
            }
        }
    });
    let derived = r.derived.iter().map(|d| {
        let (n, reference) = (&d.name, &d.reference);
        let v = f64_tokens(d.value);
        quote!(::smc_runtime::report::Derived { name: #n, value: #v, reference: #reference })
    });
    quote! {
        ::smc_runtime::report::DesignReport {
            name: #name,
            chapter: #chapter,
            scheme: #scheme,
            checks: &[#(#checks),*],
            derived: &[#(#derived),*],
        }
    }
}

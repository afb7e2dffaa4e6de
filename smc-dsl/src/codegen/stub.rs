//! The fallback emitted beside `compile_error!`: a stub of the controller type so that the user's
//! other code does not cascade into secondary errors (thiserror's `fallback.rs`).

use proc_macro2::{Ident, TokenStream, TokenTree};
use quote::{format_ident, quote};

/// A minimal type of the controller's name (no stub for a keyword: `name: self` is reported
/// by the error alone, a `struct self;` would not even parse).
pub fn stub(n: &Ident) -> TokenStream {
    if syn::parse2::<syn::Ident>(quote!(#n)).is_err() {
        return TokenStream::new();
    }
    let out = format_ident!("{}Output", n);
    quote! {
        /// Stub emitted because the description has errors.
        #[allow(dead_code)]
        #[derive(Clone, Debug, Default)]
        pub struct #n;
        /// Stub emitted because the description has errors.
        #[allow(dead_code)]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #out {
            /// Stub.
            pub u: f64,
            /// Stub.
            pub sigma: f64,
            /// Stub.
            pub fault: bool,
        }
        #[allow(dead_code)]
        impl #n {
            /// Stub.
            pub const fn new() -> Self {
                Self
            }
            /// Stub.
            pub fn reset(&mut self) {}
            /// Stub.
            pub fn step<T, X>(&mut self, _t: T, _x: X) -> #out {
                #out { u: 0.0, sigma: 0.0, fault: true }
            }
        }
    }
}

/// [`stub`] for tokens that do not parse as a description: find `name: Ident` in them.
pub fn stub_from_tokens(tokens: &TokenStream) -> TokenStream {
    let mut it = tokens.clone().into_iter();
    while let Some(tt) = it.next() {
        let TokenTree::Ident(i) = &tt else { continue };
        if i != "name" {
            continue;
        }
        let colon = matches!(it.next(), Some(TokenTree::Punct(p)) if p.as_char() == ':');
        if let (true, Some(TokenTree::Ident(n))) = (colon, it.next()) {
            return stub(&n);
        }
    }
    TokenStream::new()
}

//! The fallback emitted beside `compile_error!`: a stub of the controller type so that the user's
//! other code does not cascade into secondary errors (thiserror's `fallback.rs`).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// Find `name: Ident` in the raw tokens and emit a minimal type of that name.
pub fn stub(tokens: &TokenStream) -> TokenStream {
    let mut it = tokens.clone().into_iter().peekable();
    while let Some(tt) = it.next() {
        if let proc_macro2::TokenTree::Ident(i) = &tt {
            if i == "name" {
                if let Some(proc_macro2::TokenTree::Punct(p)) = it.next() {
                    if p.as_char() == ':' {
                        if let Some(proc_macro2::TokenTree::Ident(n)) = it.next() {
                            // A keyword (`name: self`) is no type name: the error alone says so,
                            // a stub `struct self;` would not even parse.
                            if syn::parse2::<syn::Ident>(quote!(#n)).is_err() {
                                return TokenStream::new();
                            }
                            let out = format_ident!("{}Output", n);
                            return quote! {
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
                            };
                        }
                    }
                }
            }
        }
    }
    TokenStream::new()
}

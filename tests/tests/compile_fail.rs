//! Compile-fail suite: one `ui/<category>/<case>.rs` per diagnostic class of the description
//! language, each with the committed `.stderr` the compiler must print (span, construct, fix).
//!
//! Regenerate after an intended message change with
//! `TRYBUILD=overwrite cargo test -p smc-tests --test compile_fail`, then read every `.stderr`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    for category in [
        "entries",
        "functions",
        "limits",
        "multi",
        "names",
        "plant",
        "robot",
        "scheme",
        "surface",
        "syntax",
        "values",
    ] {
        t.compile_fail(format!("ui/{category}/*.rs"));
    }
}

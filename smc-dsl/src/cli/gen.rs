//! `smc gen`: formatted standalone code for a description.

use crate::build::{compile_source, BuildError};
use crate::{CodegenOptions, Scalar};
use std::io::Write;
use std::path::Path;

/// Run `smc gen`.
pub(super) fn gen(
    file: &Path,
    output: Option<&Path>,
    scalar: Option<Scalar>,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> i32 {
    let src = match super::read(file, err) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let code = match compile_source(&src, file, CodegenOptions { scalar }) {
        Ok(c) => c,
        Err(BuildError::Compile {
            rendered, count, ..
        }) => {
            let _ = write!(err, "{rendered}");
            let _ = writeln!(
                err,
                "error: could not compile `{}` due to {count} previous error{}",
                file.display(),
                if count == 1 { "" } else { "s" }
            );
            return 1;
        }
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            return 1;
        }
    };
    match output {
        None => {
            let _ = write!(out, "{code}");
            0
        }
        Some(path) => match std::fs::write(path, &code) {
            Ok(()) => {
                let _ = writeln!(err, "wrote {}", path.display());
                0
            }
            Err(e) => {
                let _ = writeln!(err, "error: cannot write `{}`: {e}", path.display());
                2
            }
        },
    }
}

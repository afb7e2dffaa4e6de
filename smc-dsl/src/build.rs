//! Code generation from build scripts, in the prost-build / lalrpop style: `.smc` files in, formatted
//! `.rs` modules in `OUT_DIR` out, with `cargo:rerun-if-changed` for each input.
//!
//! ```no_run
//! // in `fn main` of the build.rs of a firmware crate (smc-dsl is a build-dependency only)
//! if let Err(e) = smc_dsl::build::Builder::new().compile(&["controllers/pitch.smc"]) {
//!     eprintln!("{e}");
//!     std::process::exit(1);
//! }
//! // src/lib.rs: include!(concat!(env!("OUT_DIR"), "/pitch.rs"));
//! ```
//!
//! Failures are values ([`BuildError`]) whose `Display` is the rustc-style rendering of every
//! diagnostic (`error: …`, ` --> file:line:col`, the source line and carets), so a build script can
//! print it and exit instead of panicking with a debug dump.

use crate::{compile_str, format_code, CodegenOptions, Scalar};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Descriptions larger than this are rejected before lexing (a description is a few kB).
pub const MAX_SOURCE_BYTES: u64 = 4 << 20;

/// Why a build step failed.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// The input could not be read (missing, a directory, not UTF-8, too large).
    #[error("cannot read `{}`: {reason}", path.display())]
    Read {
        /// The input file.
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
    /// The output could not be written.
    #[error("cannot write `{}`: {source}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Neither [`Builder::out_dir`] nor the `OUT_DIR` environment variable gives an output dir.
    #[error("no output directory: `OUT_DIR` is not set (call `Builder::out_dir`, or run from a build script)")]
    NoOutDir,
    /// The description does not compile; `rendered` holds every diagnostic, rustc style.
    #[error("{rendered}")]
    Compile {
        /// The input file.
        path: PathBuf,
        /// Number of diagnostics.
        count: usize,
        /// The rendered diagnostics.
        rendered: String,
    },
    /// The generated tokens did not parse as a Rust file (a compiler bug, reported not hidden).
    #[error("formatting the code generated from `{}`: {message}", path.display())]
    Format {
        /// The input file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
}

/// Characters of context shown either side of a span in a rendered diagnostic.
const WINDOW: usize = 80;

/// Render every error in `err` like rustc: `error: message`, ` --> file:line:col`, the source line
/// and `^^^` under the span. Spans whose location is unknown get the first two lines only.
pub fn render_diagnostics(err: &syn::Error, file: &str, src: &str) -> String {
    let lines: Vec<&str> = src.lines().collect();
    let mut out = String::new();
    for e in err.clone() {
        let (start, end) = (e.span().start(), e.span().end());
        let _ = writeln!(out, "error: {e}");
        if start.line == 0 || start.line > lines.len() {
            let _ = writeln!(out, " --> {file}");
            out.push('\n');
            continue;
        }
        let _ = writeln!(out, " --> {file}:{}:{}", start.line, start.column + 1);
        let full: Vec<char> = lines[start.line - 1].chars().collect();
        let width = start.line.to_string().len();
        let from = start.column.min(full.len());
        let to = if end.line == start.line {
            end.column.clamp(from + 1, full.len().max(from + 1))
        } else {
            full.len().max(from + 1)
        };
        // a window of the line around the span, so a 1 MB line does not flood the terminal
        let lo = from.saturating_sub(WINDOW);
        let span_end = to.min(from + WINDOW);
        let hi = (span_end + WINDOW).min(full.len()).max(lo);
        let to = span_end;
        let mut text: String = full[lo..hi].iter().collect();
        let mut from = from - lo;
        let mut to = to - lo;
        if lo > 0 {
            text.insert_str(0, "...");
            from += 3;
            to += 3;
        }
        if hi < full.len() {
            text.push_str("...");
        }
        let text = text.as_str();
        let pad = " ".repeat(width);
        let _ = writeln!(out, "{pad} |");
        let _ = writeln!(out, "{} | {text}", start.line);
        let lead: String = text
            .chars()
            .take(from)
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let _ = writeln!(out, "{pad} | {lead}{}", "^".repeat(to - from));
        out.push('\n');
    }
    out
}

/// Read a description file: bounded size, UTF-8 text.
pub fn read_source(path: &Path) -> Result<String, BuildError> {
    let fail = |reason: String| BuildError::Read {
        path: path.to_path_buf(),
        reason,
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string()))?;
    if meta.is_dir() {
        return Err(fail("it is a directory, not a `.smc` file".into()));
    }
    if meta.len() > MAX_SOURCE_BYTES {
        return Err(fail(format!(
            "{} bytes is larger than the {MAX_SOURCE_BYTES}-byte limit for a description",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| fail(e.to_string()))?;
    String::from_utf8(bytes).map_err(|e| {
        fail(format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })
}

/// The header every generated file starts with: where it came from and what it needs.
fn header(path: &Path) -> String {
    format!(
        "// @generated by smc from `{}`; do not edit, edit the description.\n\
         // Standalone `#![no_std]`-compatible code without allocation: it needs only the `smc-runtime`\n\
         // crate (every item is named by absolute path `::smc_runtime::…`), not the smc toolkit.\n\n",
        path.display()
    )
}

/// Compile description text of either form (SISO or robot) to a formatted Rust file (header
/// included). `path` labels diagnostics.
pub fn compile_source(src: &str, path: &Path, opts: CodegenOptions) -> Result<String, BuildError> {
    let compiled = compile_str(src, opts).map_err(|e| BuildError::Compile {
        path: path.to_path_buf(),
        count: e.clone().into_iter().count(),
        rendered: render_diagnostics(&e, &path.display().to_string(), src),
    })?;
    let code = format_code(&compiled.code).map_err(|e| BuildError::Format {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(header(path) + &code)
}

/// Compile one `.smc` file to a formatted Rust file with the scalar type it declares.
pub fn compile_file(path: impl AsRef<Path>) -> Result<String, BuildError> {
    let path = path.as_ref();
    compile_source(&read_source(path)?, path, CodegenOptions::default())
}

/// Turns `.smc` files into `.rs` files in an output directory (by default `OUT_DIR`).
#[derive(Debug, Clone)]
pub struct Builder {
    scalar: Option<Scalar>,
    out_dir: Option<PathBuf>,
    rerun: bool,
}

impl Default for Builder {
    fn default() -> Self {
        Self::new()
    }
}

impl Builder {
    /// Scalar type from each description, output to `OUT_DIR`, `cargo:rerun-if-changed` printed.
    pub fn new() -> Self {
        Builder {
            scalar: None,
            out_dir: None,
            rerun: true,
        }
    }

    /// Override the `scalar:` of every description (e.g. `f32` for an FPU without doubles).
    pub fn scalar(mut self, s: Scalar) -> Self {
        self.scalar = Some(s);
        self
    }

    /// Write into `dir` instead of `OUT_DIR`.
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// Whether to print `cargo:rerun-if-changed=<file>` lines (on by default; off outside
    /// build scripts, where stdout is not read by cargo).
    pub fn emit_rerun_if_changed(mut self, on: bool) -> Self {
        self.rerun = on;
        self
    }

    /// Compile every file to `<out_dir>/<file stem>.rs`; returns the written paths. All files are
    /// attempted; the first failure is returned after the others have been tried, with the
    /// diagnostics of every failing file in one error.
    pub fn compile<P: AsRef<Path>>(&self, files: &[P]) -> Result<Vec<PathBuf>, BuildError> {
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(BuildError::NoOutDir)?,
        };
        let opts = CodegenOptions {
            scalar: self.scalar,
        };
        let mut written = Vec::new();
        let mut failures: Vec<BuildError> = Vec::new();
        for f in files {
            let path = f.as_ref();
            if self.rerun {
                println!("cargo:rerun-if-changed={}", path.display());
            }
            let result = read_source(path).and_then(|src| compile_source(&src, path, opts));
            match result {
                Ok(code) => {
                    let stem = path
                        .file_stem()
                        .map_or_else(|| "controller".into(), |s| s.to_string_lossy().into_owned());
                    let out = dir.join(format!("{stem}.rs"));
                    std::fs::write(&out, code).map_err(|source| BuildError::Write {
                        path: out.clone(),
                        source,
                    })?;
                    written.push(out);
                }
                Err(e) => failures.push(e),
            }
        }
        match failures.len() {
            0 => Ok(written),
            1 => Err(failures.remove(0)),
            _ => {
                let count = failures
                    .iter()
                    .map(|e| {
                        if let BuildError::Compile { count, .. } = e {
                            *count
                        } else {
                            1
                        }
                    })
                    .sum();
                let rendered = failures
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join("\n");
                let path = PathBuf::from(format!("{} files", failures.len()));
                Err(BuildError::Compile {
                    path,
                    count,
                    rendered,
                })
            }
        }
    }
}

//! The `smc` command line (feature `cli`): `smc check`, `smc gen`, `smc sim` on any `.smc` file.
//!
//! [`run`] is the whole program as a function of its arguments and two writers, so tests drive it
//! in-process. Exit codes: 0 success; 1 the description does not compile, a hard design condition
//! fails, or the simulated state blew up; 2 usage and I/O errors (unreadable file, bad option).
//! 101 is an internal error (a panic inside the compiler, caught and reported, i.e. a bug).

mod check;
mod gen;
mod sim;
mod svg;

use clap::{Parser, Subcommand, ValueEnum};
use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;

/// Stack of the worker thread: the parser bounds its recursion, this is a second line of defence.
const STACK_BYTES: usize = 64 << 20;

#[derive(Parser, Debug)]
#[command(
    name = "smc",
    version,
    about = "Design, check, generate and simulate sliding-mode controllers from .smc descriptions"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Print the design report (every checked condition with its numbers); exit 1 when a hard
    /// condition fails or the description does not compile.
    Check {
        /// The description file.
        file: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write the formatted, standalone no_std controller (it needs only `smc-runtime`).
    Gen {
        /// The description file.
        file: PathBuf,
        /// Output file (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Override the scalar type of the description.
        #[arg(long, value_enum)]
        scalar: Option<ScalarArg>,
    },
    /// Simulate the declared plant truth (`simulate:`) in closed loop with the interpreted
    /// controller and print the metrics (robot form: the declared M, C, g with the true
    /// parameters of `simulate:`, σ and e measured as max over the joints).
    Sim {
        /// The description file.
        file: PathBuf,
        /// End time in seconds (default: the description's `t_end`).
        #[arg(long)]
        t_end: Option<f64>,
        /// Reaching band ε of |σ| ≤ ε (default: `band:` of `simulate:`, else the design's
        /// precision bound, else 0.05).
        #[arg(long)]
        band: Option<f64>,
        /// Write an SVG plot of σ(t) and u(t).
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Print the metrics as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum ScalarArg {
    F32,
    F64,
}

/// Run the CLI with `args` (the first one is the program name); returns the exit code. Output goes
/// to `out`, diagnostics to `err`. Never panics on any input: the work runs on a thread with a
/// large stack, and a panic there (a compiler bug) becomes exit code 101 with a message.
pub fn run<I, S>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> i32
where
    I: IntoIterator<Item = S>,
    S: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let worker = std::thread::Builder::new()
        .name("smc".into())
        .stack_size(STACK_BYTES)
        .spawn(move || {
            let (mut o, mut e) = (Vec::new(), Vec::new());
            let code = run_inner(args, &mut o, &mut e);
            (code, o, e)
        });
    let (code, o, e) = match worker.map(|h| h.join()) {
        Ok(Ok(r)) => r,
        Ok(Err(payload)) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            (
                101,
                Vec::new(),
                format!("error: internal compiler error (a bug in smc, please report it): {msg}\n")
                    .into_bytes(),
            )
        }
        Err(spawn) => (
            2,
            Vec::new(),
            format!("error: cannot start the worker thread: {spawn}\n").into_bytes(),
        ),
    };
    // a closed pipe is not worth a panic
    let _ = out.write_all(&o).and_then(|_| out.flush());
    let _ = err.write_all(&e).and_then(|_| err.flush());
    code
}

fn run_inner(args: Vec<OsString>, out: &mut dyn Write, err: &mut dyn Write) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let text = e.render().to_string();
            let _ = if e.use_stderr() {
                write!(err, "{text}")
            } else {
                write!(out, "{text}")
            };
            return e.exit_code();
        }
    };
    match cli.cmd {
        Command::Check { file, json } => check::check(&file, json, out, err),
        Command::Gen {
            file,
            output,
            scalar,
        } => {
            let scalar = scalar.map(|s| match s {
                ScalarArg::F32 => crate::Scalar::F32,
                ScalarArg::F64 => crate::Scalar::F64,
            });
            gen::gen(&file, output.as_deref(), scalar, out, err)
        }
        Command::Sim {
            file,
            t_end,
            band,
            svg,
            json,
        } => sim::sim(
            &sim::SimArgs {
                file,
                t_end,
                band,
                svg,
                json,
            },
            out,
            err,
        ),
    }
}

/// Read the description or report why not (exit code 2).
fn read(file: &std::path::Path, err: &mut dyn Write) -> Result<String, i32> {
    crate::build::read_source(file).map_err(|e| {
        let _ = writeln!(err, "error: {e}");
        2
    })
}

/// Render compile errors for the terminal.
fn report_errors(e: &syn::Error, file: &std::path::Path, src: &str, err: &mut dyn Write) {
    let _ = write!(
        err,
        "{}",
        crate::build::render_diagnostics(e, &file.display().to_string(), src)
    );
    let n = e.clone().into_iter().count();
    let _ = writeln!(
        err,
        "error: could not compile `{}` due to {n} previous error{}",
        file.display(),
        if n == 1 { "" } else { "s" }
    );
}

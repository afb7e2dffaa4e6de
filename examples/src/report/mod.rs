//! The thesis report: `target/smc-report/index.html` (one section per chapter: design-report
//! tables, metrics, inline SVG plots, thesis-vs-toolkit findings), `report.json` (shape:
//! `examples/report.schema.json`) and `data/<design id>.csv` (every simulated run's trace).

pub mod claims;
pub mod csv;
pub mod html;
pub mod ids;
pub mod json;
pub mod svg;

pub use claims::{Claim, Verdict};
pub use html::report_html;
pub use json::{design_json, report_json};

use crate::run::Run;
use smc_runtime::report::DesignReport;
use std::path::Path;

/// One design in the report: its static report and, when simulated, the run.
pub struct DesignEntry<'a> {
    /// Case / variant label.
    pub label: String,
    /// The design report the generated controller carries.
    pub report: &'static DesignReport,
    /// The closed-loop run.
    pub run: Option<&'a Run>,
    /// Solved matrices, by name.
    pub matrices: Vec<(String, Vec<Vec<f64>>)>,
    /// Quantities measured in the run beside the design's predictions (e.g. a limit cycle's
    /// amplitude and frequency, chapter 9), by name.
    pub measured: Vec<(String, f64)>,
}

/// One chapter's section.
pub struct Section<'a> {
    /// Thesis chapter.
    pub chapter: u32,
    /// Title.
    pub title: String,
    /// Introductory paragraph (HTML).
    pub intro: String,
    /// The designs.
    pub designs: Vec<DesignEntry<'a>>,
    /// Inline SVG plots with captions.
    pub plots: Vec<(String, String)>,
    /// The thesis' claims (and the toolkit's findings beyond them) with their verdicts: the rows
    /// of the table at the top of the report.
    pub claims: Vec<Claim>,
    /// Findings: where the toolkit reproduces or disagrees with the thesis, with numbers (HTML).
    pub findings: Vec<String>,
}

/// Write `index.html`, `report.json` and every run's trace as `data/<design id>.csv` into `dir`.
pub fn write(dir: &Path, sections: &[Section]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("index.html"), report_html(sections))?;
    let json =
        serde_json::to_string_pretty(&report_json(sections)).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("report.json"), json)?;
    write_data(dir, sections)
}

/// The traces, one CSV per simulated design, under the paths `report.json` and the HTML link.
fn write_data(dir: &Path, sections: &[Section]) -> std::io::Result<()> {
    for (sec, ids) in sections.iter().zip(ids::design_ids(sections)) {
        for (d, id) in sec.designs.iter().zip(ids) {
            let Some(run) = d.run else { continue };
            let path = dir.join(json::data_path(&id));
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent)?;
            }
            std::fs::write(path, csv::trace_csv(&run.trace))?;
        }
    }
    Ok(())
}

//! Structured thesis claims: what the thesis states, what the toolkit computes, and the verdict.
//! The prose findings explain; the claims are what a reader scans first (the verdict table at the
//! top of the report) and what a program reads from `report.json`.

use super::html::{count, esc};
use super::Section;
use serde_json::{json, Value};
use std::fmt::Write;

/// How the toolkit's number relates to the thesis' claim.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The toolkit reproduces the claim (within the stated reading precision).
    Reproduced,
    /// The toolkit's number differs, and the report explains why.
    DiffersExplained,
    /// Not a thesis claim: a result the toolkit adds beyond the thesis.
    ToolkitFinding,
}

impl Verdict {
    /// All verdicts, in display order.
    pub const ALL: [Verdict; 3] = [
        Verdict::Reproduced,
        Verdict::DiffersExplained,
        Verdict::ToolkitFinding,
    ];

    /// The machine-readable name (`report.json`, the schema's enum).
    pub fn slug(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::DiffersExplained => "differs_explained",
            Verdict::ToolkitFinding => "toolkit_finding",
        }
    }

    /// What the HTML shows.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::DiffersExplained => "differs (explained)",
            Verdict::ToolkitFinding => "toolkit finding beyond the thesis",
        }
    }

    fn css(self) -> &'static str {
        match self {
            Verdict::Reproduced => "v-ok",
            Verdict::DiffersExplained => "v-diff",
            Verdict::ToolkitFinding => "v-new",
        }
    }
}

/// One thesis claim (or toolkit finding) with the thesis' and the toolkit's values as display
/// strings. The toolkit string is formatted from the runs and design reports, never typed in.
#[derive(Clone, Debug)]
pub struct Claim {
    /// Id, unique within the chapter (a slug: `case1-zinober`).
    pub id: String,
    /// What is claimed.
    pub claim: String,
    /// The thesis' value or statement.
    pub thesis: String,
    /// The toolkit's value, computed.
    pub toolkit: String,
    /// The verdict.
    pub verdict: Verdict,
    /// HTML anchor of the claim in its chapter section (`ch6-claim-case1-zinober`).
    pub anchor: String,
}

impl Claim {
    /// A claim of chapter `chapter`; the anchor follows from the chapter and the id.
    pub fn new(
        chapter: u32,
        id: &str,
        claim: impl Into<String>,
        thesis: impl Into<String>,
        toolkit: impl Into<String>,
        verdict: Verdict,
    ) -> Self {
        Claim {
            id: id.to_string(),
            claim: claim.into(),
            thesis: thesis.into(),
            toolkit: toolkit.into(),
            verdict,
            anchor: format!("ch{chapter}-claim-{id}"),
        }
    }

    /// The global id: `ch6/case1-zinober`.
    pub fn global_id(&self, chapter: u32) -> String {
        format!("ch{chapter}/{}", self.id)
    }
}

/// The JSON record of a claim.
pub fn claim_json(c: &Claim, chapter: u32) -> Value {
    json!({
        "id": c.global_id(chapter), "chapter": chapter, "claim": c.claim,
        "thesis": c.thesis, "toolkit": c.toolkit, "verdict": c.verdict.slug(),
    })
}

/// Counts of each verdict over the claims of `sections`.
pub fn counts(sections: &[Section]) -> [usize; 3] {
    let mut n = [0; 3];
    for c in sections.iter().flat_map(|s| &s.claims) {
        n[Verdict::ALL
            .iter()
            .position(|v| *v == c.verdict)
            .unwrap_or(0)] += 1;
    }
    n
}

fn row(s: &mut String, c: &Claim, link: &str) {
    let _ = write!(
        s,
        "<tr><td>{}</td><td>{}</td><td>{}</td><td class={}>{}</td><td>{link}</td></tr>",
        esc(&c.claim),
        esc(&c.thesis),
        esc(&c.toolkit),
        c.verdict.css(),
        c.verdict.label()
    );
}

/// The verdict table of all claims over all chapters, for the top of the report.
pub fn overview_table(sections: &[Section]) -> String {
    let n = counts(sections);
    let mut s = format!(
        "<h2 id=claims>Thesis claims: {} reproduced, {} differ (explained), {} beyond the thesis</h2>\
         <table class=claims><tr><th>claim</th><th>thesis</th><th>toolkit</th><th>status</th><th>where</th></tr>",
        n[0],
        n[1],
        count(n[2], "toolkit finding")
    );
    for sec in sections {
        for c in &sec.claims {
            let link = format!("<a href=\"#{}\">ch. {}</a>", c.anchor, sec.chapter);
            row(&mut s, c, &link);
        }
    }
    s.push_str("</table>");
    s
}

/// The claims of one section, each row carrying its anchor (the target of the overview's links).
pub fn section_table(sec: &Section) -> String {
    if sec.claims.is_empty() {
        return String::new();
    }
    let mut s = String::from(
        "<h3>Claims</h3><table class=claims><tr><th>claim</th><th>thesis</th><th>toolkit</th><th>status</th><th>id</th></tr>",
    );
    for c in &sec.claims {
        let mut r = String::new();
        row(&mut r, c, &format!("<code>{}</code>", esc(&c.id)));
        s.push_str(&r.replacen("<tr>", &format!("<tr id=\"{}\">", c.anchor), 1));
    }
    s.push_str("</table>");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchor_and_global_id_follow_from_chapter_and_id() {
        let c = Claim::new(6, "case1", "c", "t", "k", Verdict::Reproduced);
        assert_eq!(c.anchor, "ch6-claim-case1");
        assert_eq!(c.global_id(6), "ch6/case1");
        assert_eq!(claim_json(&c, 6)["verdict"], "reproduced");
    }
}

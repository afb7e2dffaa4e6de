//! Unique design ids (`ch5/Ex54/adaptive_b=-1`): names repeat across a report (the same
//! controller on two plants), so an id joins chapter, name and a slug of the label, and a
//! repeated id gets a `~2`, `~3` suffix. The id names the design in `report.json` and its trace
//! file `data/<id>.csv`, so it is kept to characters safe in paths and URLs.

use super::Section;

/// Greek letters the labels use, spelled out (ids stay ASCII).
const GREEK: [(char, &str); 10] = [
    ('α', "alpha"),
    ('β', "beta"),
    ('γ', "gamma"),
    ('δ', "delta"),
    ('ε', "eps"),
    ('η', "eta"),
    ('ρ', "rho"),
    ('σ', "sigma"),
    ('φ', "phi"),
    ('τ', "tau"),
];

/// A label as an id part: `b = −1` → `b=-1`, `hinf ρ1 = 1.8` → `hinf_rho1=1.8`.
pub fn slug(label: &str) -> String {
    let mut out = String::new();
    for c in label.replace(" = ", "=").chars() {
        match c {
            c if c.is_ascii_alphanumeric() || "=.+-".contains(c) => out.push(c),
            '−' => out.push('-'),
            c if c.is_whitespace() || ",/_".contains(c) => {
                if !out.ends_with('_') && !out.is_empty() {
                    out.push('_');
                }
            }
            c => {
                if let Some((_, s)) = GREEK.iter().find(|g| g.0 == c) {
                    out.push_str(s);
                }
            }
        }
    }
    out.trim_end_matches('_').to_string()
}

/// The ids of every design of `sections`, section by section, unique over the report.
pub fn design_ids(sections: &[Section]) -> Vec<Vec<String>> {
    let mut seen = std::collections::HashMap::<String, usize>::new();
    sections
        .iter()
        .map(|s| {
            s.designs
                .iter()
                .map(|d| {
                    let base = format!("ch{}/{}/{}", s.chapter, d.report.name, slug(&d.label));
                    let n = seen.entry(base.clone()).or_insert(0);
                    *n += 1;
                    if *n == 1 {
                        base
                    } else {
                        format!("{base}~{n}")
                    }
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::slug;

    #[test]
    fn labels_become_path_safe_slugs() {
        assert_eq!(slug("b = −1"), "b=-1");
        assert_eq!(slug("nussbaum (b = +1)"), "nussbaum_b=+1");
        assert_eq!(slug("hinf ρ1 = 1.8"), "hinf_rho1=1.8");
        assert_eq!(
            slug("case 2, α = 0.3, δ = 1.5, nominal"),
            "case_2_alpha=0.3_delta=1.5_nominal"
        );
    }
}

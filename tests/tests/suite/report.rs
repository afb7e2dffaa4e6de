//! The thesis report: valid JSON of the documented shape and a self-contained HTML page.

/// `pass` recomputed from a check of `report.json` alone (its relation, margin and tolerance),
/// by the rule of `smc_runtime::report::Relation`, written out again here as a reader of the
/// JSON would; a `decided` check keeps its own verdict.
fn recomputed_pass(c: &serde_json::Value) -> Option<bool> {
    let margin = c["margin"].as_f64(); // null: not finite
    let finite = margin.is_some();
    let (m, tol) = (margin.unwrap_or(f64::NAN), c["tolerance"].as_f64());
    match c["relation"].as_str().expect("a relation") {
        "at_least" => Some(finite && m >= -tol.expect("a tolerance")),
        "greater" => Some(finite && m > 0.0),
        "equal" => Some(finite && -m <= tol.expect("a tolerance")),
        "decided" => c["pass"].as_bool(),
        other => panic!("unknown relation {other}"),
    }
}

#[test]
fn report_json_and_html_are_complete() {
    let runs = smc_examples::ch6::run_all();
    let sections = vec![smc_examples::ch6::section::section(&runs)];
    let json = smc_examples::report::report_json(&sections);
    let text = serde_json::to_string(&json).unwrap();
    let back: serde_json::Value = serde_json::from_str(&text).unwrap();
    let designs = back["designs"].as_array().unwrap();
    assert_eq!(designs.len(), runs.len());
    for d in designs {
        assert!(d["name"].is_string() && d["chapter"] == 6 && d["scheme"].is_string());
        let checks = d["checks"].as_array().unwrap();
        assert!(!checks.is_empty());
        for c in checks {
            for k in ["id", "reference", "statement", "kind"] {
                assert!(c[k].is_string(), "{k} in {c}");
            }
            assert!(c["pass"].is_boolean());
            assert!(["exact", "interval", "sampled"].contains(&c["kind"].as_str().unwrap()));
            assert_eq!(recomputed_pass(c), c["pass"].as_bool().or(None), "{c}");
        }
        let m = &d["metrics"];
        for k in [
            "reaching_time",
            "max_abs_sigma_after_reach",
            "rms_error_after_reach",
            "chattering_index",
            "recovery_time",
        ] {
            assert!(m.get(k).is_some(), "metric {k} missing");
        }
        assert!(m["chattering_index"].is_number());
    }
    let html = smc_examples::report::report_html(&sections);
    assert!(html.starts_with("<!doctype html>") && html.ends_with("</html>"));
    assert!(html.contains("id=\"ch6\"") && html.matches("<svg").count() >= 6);
    assert!(
        !html.contains("http://")
            || html.matches("http://").count()
                == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(),
        "no external resources"
    );
    let dir = std::env::temp_dir().join(format!("smc-report-test-{}", std::process::id()));
    smc_examples::report::write(&dir, &sections).unwrap();
    assert!(dir.join("index.html").exists() && dir.join("report.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every check of every example design states its relation and tolerance, and its verdict
/// follows from its numbers by them: a reader of `report.json` can recompute `pass`, and no
/// check passes with a negative margin beyond its stated tolerance (issue: slack passes).
#[test]
fn every_verdict_follows_from_the_numbers_and_the_stated_tolerance() {
    let groups: &[&[(&str, &str)]] = &[
        smc_examples::ch2::SOURCES,
        smc_examples::ch3::SOURCES,
        smc_examples::ch4::SOURCES,
        smc_examples::ch4::mimo::SOURCES,
        smc_examples::ch4::general::SOURCES,
        smc_examples::ch4::nonlinear::SOURCES,
        smc_examples::ch5::SOURCES,
        smc_examples::ch6::SOURCES,
        smc_examples::ch7::SOURCES,
    ];
    let mut n = 0;
    for &(name, source) in groups.iter().flat_map(|g| g.iter()) {
        let c = smc_dsl::compile_str(source, Default::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        for check in &c.design.report.checks {
            n += 1;
            assert!(
                check.verdict_follows_from_numbers(),
                "{name} {}: pass = {} but {:?} with margin {} and tolerance {}",
                check.id,
                check.pass,
                check.relation,
                check.margin,
                check.tolerance
            );
            // a decided check states no tolerance: its pass needs a margin that is not negative
            if check.pass && check.relation == smc_dsl::Relation::Decided {
                assert!(
                    check.margin.is_nan() || check.margin >= 0.0,
                    "{name} {}: passes with margin {}",
                    check.id,
                    check.margin
                );
            }
        }
    }
    assert!(n > 300, "{n} checks");
}

/// The gain checks of the smoothing carry the kind of the β they compare with: with a parameter
/// interval β is an interval enclosure over the domain × box, and `sat.outside_gain` says so
/// (it was labelled Exact).
#[test]
fn smoothing_gain_checks_are_labelled_by_how_beta_was_obtained() {
    let src = "name: SatInterval, scalar: f64, sample_time: 1e-3, states: [x1, x2], input: u,
        params: { a = 1 in [0.5, 1.5] },
        plant: { dot(x1) = x2, dot(x2) = a*sin(x1) + u + eta },
        domain: { x1 in [-1, 1], x2 in [-1, 1] },
        reference: { x1 = 0 },
        uncertainty: { |eta| <= 1 },
        surface: sigma = e2 + e1,
        scheme: classic { k: 5, switching: sat { alpha: 0.1 } },";
    let c = smc_dsl::compile_str(src, Default::default()).expect("compiles");
    let kind = |id: &str| {
        c.design
            .report
            .checks
            .iter()
            .find(|k| k.id == id)
            .map(|k| k.kind)
            .unwrap_or_else(|| panic!("no {id}"))
    };
    assert_eq!(kind("reaching.gain"), smc_dsl::CheckKind::Interval);
    assert_eq!(kind("sat.outside_gain"), smc_dsl::CheckKind::Interval);
}

/// An unbounded β names the sub-expression where the bound is lost (here a bound that divides
/// by a state whose declared range contains 0), not only "declare a domain" when one is
/// declared.
#[test]
fn an_unbounded_bound_names_the_division_that_loses_it() {
    let src = "name: DivByState, scalar: f64, sample_time: 1e-3, states: [x1, x2], input: u,
        plant: { dot(x1) = x2, dot(x2) = u + eta },
        domain: { x1 in [-1, 1], x2 in [-1, 1] },
        reference: { x1 = 0.5 },
        uncertainty: { |eta| <= 2 + 1/x1 },
        surface: sigma = e2 + e1,
        scheme: classic { k: 5 },";
    let e = smc_dsl::compile_str(src, Default::default())
        .expect_err("an unbounded β is an error")
        .to_string();
    assert!(
        e.contains("`1/x1` is unbounded although its operands are bounded"),
        "{e}"
    );
}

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
    // the verdict table opens the page, and every claim links to its row in the chapter
    let table = html.find("<h2 id=claims>").expect("the verdict table");
    assert!(table < html.find("<p>Every controller").unwrap());
    for c in &sections[0].claims {
        assert!(
            html.contains(&format!("href=\"#{}\"", c.anchor)),
            "{}",
            c.id
        );
        assert!(
            html.contains(&format!("<tr id=\"{}\">", c.anchor)),
            "{}",
            c.id
        );
    }
    // per design the counts, not a blanket "all hard conditions hold"
    assert!(!html.contains("all hard conditions hold"));
    assert_eq!(
        html.matches(" hard checks pass, ").count()
            + html.matches(" hard check passes, ").count()
            + html.matches("HARD CONDITION FAILS: ").count(),
        runs.len()
    );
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
    // every run's trace as CSV at the path report.json names, linked from the HTML
    for (d, r) in designs.iter().zip(&runs) {
        let data = d["data"]
            .as_str()
            .expect("a simulated design names its CSV");
        assert!(
            html.contains(&format!("href=\"{data}\"")),
            "{data} not linked"
        );
        let csv = std::fs::read_to_string(dir.join(data)).unwrap();
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some(smc_examples::report::csv::HEADER));
        assert_eq!(lines.count(), r.run.trace.t.len(), "{data}");
    }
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

/// A validator for the JSON Schema keywords `examples/report.schema.json` uses (`type`,
/// `required`, `properties`, `additionalProperties`, `items`, `enum`, and local `$ref`s into
/// `$defs`): enough to hold report.json to its documented shape without a schema crate. Errors
/// are collected with the instance path.
mod schema {
    use serde_json::Value;

    fn type_ok(t: &str, v: &Value) -> bool {
        match t {
            "object" => v.is_object(),
            "array" => v.is_array(),
            "string" => v.is_string(),
            "boolean" => v.is_boolean(),
            "null" => v.is_null(),
            "number" => v.is_number(),
            "integer" => v.is_i64() || v.is_u64(),
            other => panic!("schema type {other} not supported"),
        }
    }

    fn resolve<'a>(root: &'a Value, r: &str) -> &'a Value {
        let path = r.strip_prefix("#/").expect("a local $ref");
        let s = path.split('/').fold(root, |s, k| &s[k]);
        assert!(s.is_object(), "unresolved $ref {r}");
        s
    }

    /// Validate `v` against `s` (a sub-schema of `root`), pushing "path: what" per violation.
    pub fn validate(root: &Value, s: &Value, v: &Value, path: &str, errors: &mut Vec<String>) {
        if let Some(r) = s.get("$ref").and_then(Value::as_str) {
            return validate(root, resolve(root, r), v, path, errors);
        }
        let known = [
            "$schema",
            "$id",
            "title",
            "description",
            "type",
            "required",
            "properties",
            "additionalProperties",
            "items",
            "enum",
            "$ref",
            "$defs",
        ];
        for k in s.as_object().expect("a schema object").keys() {
            assert!(
                known.contains(&k.as_str()),
                "schema keyword {k} not supported"
            );
        }
        if let Some(t) = s.get("type") {
            let ok = match t {
                Value::String(t) => type_ok(t, v),
                Value::Array(ts) => ts.iter().any(|t| type_ok(t.as_str().unwrap(), v)),
                _ => panic!("bad type"),
            };
            if !ok {
                errors.push(format!("{path}: {v:.60} is not of type {t}"));
                return;
            }
        }
        if let Some(e) = s.get("enum").and_then(Value::as_array) {
            if !e.contains(v) {
                errors.push(format!("{path}: {v} not in {e:?}"));
            }
        }
        if let Some(o) = v.as_object() {
            for k in s
                .get("required")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                if !o.contains_key(k.as_str().unwrap()) {
                    errors.push(format!("{path}: required {k} missing"));
                }
            }
            let props = s.get("properties").and_then(Value::as_object);
            for (k, x) in o {
                let p = format!("{path}.{k}");
                match (props.and_then(|p| p.get(k)), s.get("additionalProperties")) {
                    (Some(sub), _) => validate(root, sub, x, &p, errors),
                    (None, Some(Value::Bool(false))) => {
                        errors.push(format!("{path}: property {k} not allowed"))
                    }
                    (None, Some(sub @ Value::Object(_))) => validate(root, sub, x, &p, errors),
                    _ => {}
                }
            }
        }
        if let (Some(a), Some(items)) = (v.as_array(), s.get("items")) {
            for (i, x) in a.iter().enumerate() {
                validate(root, items, x, &format!("{path}[{i}]"), errors);
            }
        }
    }

    /// The violations of `v` against the whole schema.
    pub fn errors(schema: &Value, v: &Value) -> Vec<String> {
        let mut e = Vec::new();
        validate(schema, schema, v, "$", &mut e);
        e
    }
}

fn report_schema() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/report.schema.json"
    );
    let text = std::fs::read_to_string(path).expect("examples/report.schema.json");
    serde_json::from_str(&text).expect("the schema is JSON")
}

/// report.json of chapters 6 and 9 follows `examples/report.schema.json`, with unique design ids,
/// structured claims, and a copy broken the ways a consumer would trip on is rejected (the
/// validator can fail).
#[test]
fn report_json_follows_its_schema() {
    let runs6 = smc_examples::ch6::run_all();
    let runs9 = smc_examples::ch9::run_all();
    let sections = vec![
        smc_examples::ch6::section::section(&runs6),
        smc_examples::ch9::section::section(&runs9),
    ];
    let schema = report_schema();
    let json = smc_examples::report::report_json(&sections);
    let errors = schema::errors(&schema, &json);
    assert!(errors.is_empty(), "{errors:#?}");
    assert_eq!(
        json["schema_version"],
        smc_examples::report::json::SCHEMA_VERSION
    );

    let designs = json["designs"].as_array().unwrap();
    let ids: std::collections::BTreeSet<&str> =
        designs.iter().map(|d| d["id"].as_str().unwrap()).collect();
    assert_eq!(ids.len(), designs.len(), "design ids are unique");
    assert!(designs.iter().all(|d| d["settings"]["ts"].is_number()));
    let claims = json["claims"].as_array().unwrap();
    for ch in [6, 9] {
        assert!(
            claims.iter().filter(|c| c["chapter"] == ch).count() >= 5,
            "chapter {ch}"
        );
    }
    let claim_ids: std::collections::BTreeSet<&str> =
        claims.iter().map(|c| c["id"].as_str().unwrap()).collect();
    assert_eq!(claim_ids.len(), claims.len(), "claim ids are unique");
    assert!(claims
        .iter()
        .any(|c| c["id"] == "ch9/joint-worst" && c["verdict"] == "toolkit_finding"));

    let mut no_id = json.clone();
    no_id["designs"][0].as_object_mut().unwrap().remove("id");
    assert!(schema::errors(&schema, &no_id)
        .iter()
        .any(|e| e.contains("required \"id\" missing")));
    let mut bad_verdict = json.clone();
    bad_verdict["claims"][0]["verdict"] = "probably".into();
    assert!(!schema::errors(&schema, &bad_verdict).is_empty());
    let mut extra = json.clone();
    extra["designs"][1]["metrics"]["reaching_time_ms"] = 1.0.into();
    assert!(!schema::errors(&schema, &extra).is_empty());
    let mut wrong_type = json;
    wrong_type["designs"][0]["checks"][0]["pass"] = "yes".into();
    assert!(!schema::errors(&schema, &wrong_type).is_empty());
}

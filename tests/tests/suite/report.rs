//! The thesis report: valid JSON of the documented shape and a self-contained HTML page.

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

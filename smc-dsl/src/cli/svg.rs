//! A minimal SVG line plot (one panel per series, shared time axis), written by hand so the CLI
//! needs no plotting crate.

use std::fmt::Write as _;

const W: f64 = 860.0;
const PANEL_H: f64 = 220.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 30.0;
const GAP: f64 = 40.0;
/// Points drawn per series at most (longer series are decimated by a fixed stride).
const MAX_POINTS: usize = 4000;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// An SVG document with one panel per `(label, values, band)`; a band ±b is drawn dashed.
pub(super) fn plot(title: &str, t: &[f64], series: &[(&str, &[f64], Option<f64>)]) -> String {
    let height = TOP + series.len() as f64 * (PANEL_H + GAP);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{height}" viewBox="0 0 {W} {height}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{LEFT}" y="18" font-size="14">{}</text>"#,
        esc(title)
    );
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    let tspan = if t1 > t0 { t1 - t0 } else { 1.0 };
    let pw = W - LEFT - RIGHT;
    for (i, (label, v, band)) in series.iter().enumerate() {
        let y0 = TOP + i as f64 * (PANEL_H + GAP);
        let finite = v.iter().copied().filter(|x| x.is_finite());
        let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if let Some(b) = band {
            lo = lo.min(-b);
            hi = hi.max(*b);
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (-1.0, 1.0);
        }
        if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
            (lo, hi) = (lo - 1.0, hi + 1.0);
        }
        let ymap = |y: f64| y0 + PANEL_H - (y - lo) / (hi - lo) * PANEL_H;
        let xmap = |x: f64| LEFT + (x - t0) / tspan * pw;
        let _ = writeln!(
            s,
            r##"<rect x="{LEFT}" y="{y0}" width="{pw}" height="{PANEL_H}" fill="none" stroke="#888"/>"##
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}">{}</text>"#,
            LEFT + 6.0,
            y0 + 14.0,
            esc(label)
        );
        let _ = writeln!(s, r#"<text x="4" y="{}">{hi:.4}</text>"#, y0 + 10.0);
        let _ = writeln!(s, r#"<text x="4" y="{}">{lo:.4}</text>"#, y0 + PANEL_H);
        let _ = writeln!(
            s,
            r#"<text x="{LEFT}" y="{}">{t0}</text>"#,
            y0 + PANEL_H + 14.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{t1} s</text>"#,
            LEFT + pw,
            y0 + PANEL_H + 14.0
        );
        if lo < 0.0 && hi > 0.0 {
            let z = ymap(0.0);
            let _ = writeln!(
                s,
                r##"<line x1="{LEFT}" y1="{z:.2}" x2="{}" y2="{z:.2}" stroke="#ccc"/>"##,
                LEFT + pw
            );
        }
        if let Some(b) = band {
            for y in [*b, -*b] {
                let yy = ymap(y);
                let _ = writeln!(
                    s,
                    r##"<line x1="{LEFT}" y1="{yy:.2}" x2="{}" y2="{yy:.2}" stroke="#c44" stroke-dasharray="4 3"/>"##,
                    LEFT + pw
                );
            }
        }
        let stride = v.len().div_ceil(MAX_POINTS).max(1);
        let mut pts = String::new();
        for (x, y) in t.iter().zip(v.iter()).step_by(stride) {
            if x.is_finite() && y.is_finite() {
                let _ = write!(pts, "{:.2},{:.2} ", xmap(*x), ymap(*y));
            }
        }
        let _ = writeln!(
            s,
            r##"<polyline fill="none" stroke="#1f5fa8" stroke-width="1.2" points="{}"/>"##,
            pts.trim_end()
        );
    }
    s.push_str("</svg>\n");
    s
}

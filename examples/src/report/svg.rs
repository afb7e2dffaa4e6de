//! Minimal SVG line charts (inline in the HTML report; no plotting crate needed).

use std::fmt::Write;

/// One line of a chart.
pub struct Series<'a> {
    /// Legend label.
    pub label: &'a str,
    /// x values.
    pub x: &'a [f64],
    /// y values.
    pub y: &'a [f64],
}

const COLORS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
];

fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    if (hi - lo).abs() < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A line chart with axes, ticks and a legend. `y_clip` limits the y range (for zooms).
pub fn line_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    y_clip: Option<(f64, f64)>,
) -> String {
    let (w, h, ml, mr, mt, mb) = (640.0, 300.0, 60.0, 150.0, 28.0, 40.0);
    let pw = w - ml - mr;
    let ph = h - mt - mb;
    let all_x = series.iter().flat_map(|s| s.x.iter().copied());
    let (xmin, xmax) = all_x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let (ymin, ymax) = match y_clip {
        Some(r) => r,
        None => {
            let all_y = series
                .iter()
                .flat_map(|s| s.y.iter().copied())
                .filter(|v| v.is_finite());
            let (a, b) = all_y.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
            nice_range(a, b)
        }
    };
    let (xmin, xmax) = if xmax > xmin {
        (xmin, xmax)
    } else {
        (0.0, 1.0)
    };
    let sx = |x: f64| ml + (x - xmin) / (xmax - xmin) * pw;
    let sy = |y: f64| mt + (1.0 - (y.clamp(ymin, ymax) - ymin) / (ymax - ymin)) * ph;
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w} {h}" width="{w}" height="{h}" font-family="sans-serif" font-size="11">"#
    );
    let _ = write!(
        s,
        r#"<text x="{}" y="16" font-size="13" font-weight="bold">{}</text>"#,
        ml,
        escape(title)
    );
    let _ = write!(
        s,
        r##"<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="#444"/>"##
    );
    for i in 0..=4 {
        let fx = xmin + (xmax - xmin) * i as f64 / 4.0;
        let fy = ymin + (ymax - ymin) * i as f64 / 4.0;
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle">{:.3}</text>"##,
            sx(fx),
            h - mb + 14.0,
            fx
        );
        let _ = write!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end">{:.3}</text>"##,
            ml - 4.0,
            sy(fy) + 4.0,
            fy
        );
        let _ = write!(
            s,
            r##"<line x1="{ml}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#ddd"/>"##,
            ml + pw,
            sy(fy),
            sy(fy)
        );
    }
    let _ = write!(
        s,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        ml + pw / 2.0,
        h - 6.0,
        escape(x_label)
    );
    let _ = write!(
        s,
        r#"<text x="14" y="{:.1}" text-anchor="middle" transform="rotate(-90 14 {:.1})">{}</text>"#,
        mt + ph / 2.0,
        mt + ph / 2.0,
        escape(y_label)
    );
    for (i, se) in series.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let step = (se.x.len() / 1500).max(1);
        let mut pts = String::new();
        for (x, y) in se.x.iter().zip(se.y).step_by(step) {
            if y.is_finite() {
                let _ = write!(pts, "{:.1},{:.1} ", sx(*x), sy(*y));
            }
        }
        let _ = write!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="1.2" points="{pts}"/>"#
        );
        let ly = mt + 14.0 * i as f64 + 8.0;
        let _ = write!(
            s,
            r#"<line x1="{:.1}" x2="{:.1}" y1="{ly:.1}" y2="{ly:.1}" stroke="{c}" stroke-width="2"/>"#,
            ml + pw + 8.0,
            ml + pw + 24.0
        );
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}">{}</text>"#,
            ml + pw + 28.0,
            ly + 4.0,
            escape(se.label)
        );
    }
    s.push_str("</svg>");
    s
}

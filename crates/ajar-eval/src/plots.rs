//! Plots as inline SVG, written by hand: bars of rates with their 95% intervals, stacked shares,
//! a line over a swept error. No plotting library: a study's report is a few hundred elements.

use std::fmt::Write as _;

use crate::summary::{Rate, Share, StepSummary, SweepPoint};

const GREEN: &str = "#3a7";
const GREY: &str = "#eee";

/// A fixed colour per failure cause or stage, so both breakdowns read alike.
fn colour_of(name: &str) -> &'static str {
    match name {
        "perception" => "#d55",
        "planning" => "#6a5",
        "navigation" => "#db3",
        "contact" => "#76b",
        "grasp" => "#39c",
        "pull" => "#e93",
        "robot" => "#555",
        _ => "#999",
    }
}

fn head(width: f64, height: f64, title: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
         font-family=\"sans-serif\"><text x=\"0\" y=\"16\" font-size=\"14\" font-weight=\"bold\">{}</text>",
        crate::report::escape(title)
    )
}

/// Horizontal bars of success rates with their Wilson intervals as whiskers.
pub(crate) fn rate_bars(title: &str, rates: &[(String, Rate)]) -> String {
    let row = 22.0;
    let (x0, w) = (130.0, 260.0);
    let mut svg = head(560.0, 34.0 + row * rates.len() as f64, title);
    for (k, (name, r)) in rates.iter().enumerate() {
        let y = 26.0 + row * k as f64;
        let [lo, hi] = r.wilson_95;
        let _ = write!(
            svg,
            "<text x=\"0\" y=\"{ty}\" font-size=\"12\">{name}</text>\
             <rect x=\"{x0}\" y=\"{y}\" width=\"{w}\" height=\"16\" fill=\"{GREY}\"/>\
             <rect x=\"{x0}\" y=\"{y}\" width=\"{bw:.1}\" height=\"16\" fill=\"{GREEN}\"/>\
             <line x1=\"{l:.1}\" x2=\"{h:.1}\" y1=\"{m}\" y2=\"{m}\" stroke=\"#222\"/>\
             <line x1=\"{l:.1}\" x2=\"{l:.1}\" y1=\"{a}\" y2=\"{b}\" stroke=\"#222\"/>\
             <line x1=\"{h:.1}\" x2=\"{h:.1}\" y1=\"{a}\" y2=\"{b}\" stroke=\"#222\"/>\
             <text x=\"{tx}\" y=\"{ty}\" font-size=\"12\">{}/{} ({:.0}%, {:.0}-{:.0}%)</text>",
            r.successes,
            r.episodes,
            r.success_rate * 100.0,
            lo * 100.0,
            hi * 100.0,
            name = crate::report::escape(name),
            ty = y + 12.0,
            bw = w * r.success_rate,
            l = x0 + w * lo,
            h = x0 + w * hi,
            m = y + 8.0,
            a = y + 4.0,
            b = y + 12.0,
            tx = x0 + w + 8.0,
        );
    }
    svg + "</svg>"
}

/// One bar split into the shares of failures, with a legend (the paper's failure breakdown).
pub(crate) fn share_bar(title: &str, shares: &[(String, Share)]) -> String {
    let (x0, w) = (0.0, 520.0);
    let mut svg = head(560.0, 64.0 + 18.0 * shares.len() as f64, title);
    let mut x = x0;
    for (name, s) in shares {
        let bw = w * s.share_of_failures;
        let _ = write!(
            svg,
            "<rect x=\"{x:.1}\" y=\"26\" width=\"{bw:.1}\" height=\"20\" fill=\"{}\"/>",
            colour_of(name)
        );
        x += bw;
    }
    if shares.is_empty() {
        svg += "<text x=\"0\" y=\"40\" font-size=\"12\">no failures</text>";
    }
    for (k, (name, s)) in shares.iter().enumerate() {
        let y = 58.0 + 18.0 * k as f64;
        let _ = write!(
            svg,
            "<rect x=\"0\" y=\"{y}\" width=\"12\" height=\"12\" fill=\"{}\"/>\
             <text x=\"18\" y=\"{}\" font-size=\"12\">{}: {} ({:.0}% of failures)</text>",
            colour_of(name),
            y + 10.0,
            crate::report::escape(name),
            s.count,
            s.share_of_failures * 100.0
        );
    }
    svg + "</svg>"
}

/// Median door opening (degrees, left axis) and door success (%, right axis) against a swept
/// error (cm).
pub(crate) fn sweep_plot(title: &str, points: &[SweepPoint]) -> String {
    let (x0, y0, w, h) = (50.0, 30.0, 420.0, 200.0);
    if points.len() < 2 {
        let mut svg = head(560.0, 56.0, title);
        let _ = write!(
            svg,
            "<text x=\"0\" y=\"44\" font-size=\"12\">One value ({:.1} cm) in this run; pass a list \
             (--radius-error 0,0.05,0.1,0.15) to sweep.</text></svg>",
            points.first().map_or(0.0, |p| p.error_m * 100.0)
        );
        return svg;
    }
    let mut svg = head(560.0, h + 80.0, title);
    let xmin = points.first().map_or(0.0, |p| p.error_m);
    let xmax = points.last().map_or(1.0, |p| p.error_m).max(xmin + 1e-6);
    let px = |e: f64| x0 + w * (e - xmin) / (xmax - xmin);
    let py = |frac: f64| y0 + h * (1.0 - frac.clamp(0.0, 1.0));
    let _ = write!(
        svg,
        "<rect x=\"{x0}\" y=\"{y0}\" width=\"{w}\" height=\"{h}\" fill=\"none\" stroke=\"#aaa\"/>"
    );
    for deg in [0.0, 30.0, 60.0, 90.0] {
        let y = py(deg / 90.0);
        let _ = write!(
            svg,
            "<line x1=\"{x0}\" x2=\"{}\" y1=\"{y}\" y2=\"{y}\" stroke=\"#ddd\"/>\
             <text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">{deg:.0}°</text>\
             <text x=\"{}\" y=\"{}\" font-size=\"11\">{:.0}%</text>",
            x0 + w,
            x0 - 4.0,
            y + 4.0,
            x0 + w + 4.0,
            y + 4.0,
            deg / 90.0 * 100.0
        );
    }
    let mut opening = String::new();
    let mut success = String::new();
    for p in points {
        let x = px(p.error_m);
        if let Some(d) = p.median_opening.door_deg {
            let _ = write!(opening, "{x:.1},{:.1} ", py(d / 90.0));
        }
        let _ = write!(success, "{x:.1},{:.1} ", py(p.doors.success_rate));
        let _ = write!(
            svg,
            "<text x=\"{x:.1}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{:.1}</text>",
            y0 + h + 14.0,
            p.error_m * 100.0
        );
    }
    let _ = write!(
        svg,
        "<polyline points=\"{opening}\" fill=\"none\" stroke=\"#36c\" stroke-width=\"2\"/>\
         <polyline points=\"{success}\" fill=\"none\" stroke=\"{GREEN}\" stroke-width=\"2\" stroke-dasharray=\"5,3\"/>\
         <text x=\"{}\" y=\"{}\" font-size=\"12\" text-anchor=\"middle\">injected error (cm)</text>\
         <text x=\"{x0}\" y=\"{}\" font-size=\"12\" fill=\"#36c\">median door opening (deg)</text>\
         <text x=\"260\" y=\"{}\" font-size=\"12\" fill=\"{GREEN}\">doors opened past 60° (%)</text></svg>",
        x0 + w / 2.0,
        y0 + h + 30.0,
        y0 + h + 48.0,
        y0 + h + 48.0,
    );
    svg
}

/// Mean robot (simulated) seconds per step as bars, wall seconds beside them.
pub(crate) fn step_bars(title: &str, steps: &[StepSummary]) -> String {
    let row = 22.0;
    let (x0, w) = (90.0, 220.0);
    let longest = steps.iter().map(|s| s.mean_robot_s).fold(1e-9, f64::max);
    let mut svg = head(560.0, 34.0 + row * steps.len() as f64, title);
    for (k, s) in steps.iter().enumerate() {
        let y = 26.0 + row * k as f64;
        let _ = write!(
            svg,
            "<text x=\"0\" y=\"{ty}\" font-size=\"12\">{}</text>\
             <rect x=\"{x0}\" y=\"{y}\" width=\"{:.1}\" height=\"16\" fill=\"#69c\"/>\
             <text x=\"{:.1}\" y=\"{ty}\" font-size=\"12\">{:.1} s robot, {:.2} s wall ({} episodes)</text>",
            crate::summary::name_of(&s.step).replace('_', " "),
            w * s.mean_robot_s / longest,
            x0 + w * s.mean_robot_s / longest + 6.0,
            s.mean_robot_s,
            s.wall_s,
            s.episodes,
            ty = y + 12.0,
        );
    }
    svg + "</svg>"
}

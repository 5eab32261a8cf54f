//! A picture of a training run's loss: each part's moving average over 50 steps on a log
//! scale, one colour per part. `ajar train` writes it beside the weights.
//!
//! Not here: the training itself (`train`).

use ajar_image::{draw_line, draw_text, RgbImage};

use crate::model::LossParts;
use crate::train::TrainLog;

/// Reads one part of the loss.
type LossPart = fn(&LossParts) -> f32;

/// Loss curves (moving averages over 50 steps, log scale), one colour per part.
pub fn plot_losses(log: &TrainLog) -> RgbImage {
    let (width, height) = (900usize, 500usize);
    let (left, right, top, bottom) = (60.0, 150.0, 30.0, 40.0);
    let mut img = RgbImage::new(width, height);
    img.data.fill(255);
    let parts: [(&str, [u8; 3], LossPart); 8] = [
        ("total", [0, 0, 0], |l| l.total()),
        ("rpn class", [230, 25, 75], |l| l.rpn_class),
        ("rpn box", [245, 130, 48], |l| l.rpn_box),
        ("class", [60, 180, 75], |l| l.class),
        ("box", [0, 130, 200], |l| l.r#box),
        ("mask", [145, 30, 180], |l| l.mask),
        ("keypoint", [70, 240, 240], |l| l.keypoint),
        ("orientation", [128, 128, 0], |l| l.orientation),
    ];
    let n = log.steps.len();
    let (lo, hi) = (1e-3f64.log10(), 10f64.log10());
    let x_of = |i: usize| left + (width as f64 - left - right) * i as f64 / n.max(2) as f64;
    let y_of = |v: f64| {
        let t = ((v.max(1e-3).log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
        top + (height as f64 - top - bottom) * (1.0 - t)
    };
    for decade in [-3, -2, -1, 0, 1] {
        let y = y_of(10f64.powi(decade));
        draw_line(
            &mut img,
            (left, y),
            (width as f64 - right, y),
            [225, 225, 225],
            1,
        );
        draw_text(
            &mut img,
            5,
            y as i64 - 4,
            &format!("1e{decade}"),
            [255, 255, 255],
            1,
        );
    }
    draw_text(
        &mut img,
        left as i64,
        8,
        &format!("training loss over {n} steps (mean of 50)"),
        [255, 255, 255],
        1,
    );
    for (k, (name, colour, get)) in parts.iter().enumerate() {
        let mut previous: Option<(f64, f64)> = None;
        let mut window: Vec<f64> = Vec::new();
        let stride = (n / 600).max(1);
        for (i, s) in log.steps.iter().enumerate() {
            window.push(get(&s.loss) as f64);
            if window.len() > 50 {
                window.remove(0);
            }
            if i % stride != 0 && i + 1 != n {
                continue;
            }
            let mean = window.iter().sum::<f64>() / window.len() as f64;
            let point = (x_of(i), y_of(mean));
            if let Some(p) = previous {
                draw_line(&mut img, p, point, *colour, if k == 0 { 2 } else { 1 });
            }
            previous = Some(point);
        }
        let y = top as i64 + 16 * k as i64;
        let x = width as i64 - right as i64 + 12;
        draw_line(
            &mut img,
            (x as f64, y as f64 + 3.0),
            (x as f64 + 18.0, y as f64 + 3.0),
            *colour,
            2,
        );
        draw_text(&mut img, x + 24, y, name, [255, 255, 255], 1);
    }
    img
}

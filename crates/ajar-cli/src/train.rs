//! `ajar train`: train the detector on a dataset, with a progress bar, checkpoints that
//! resume, and the loss curves as a PNG beside the weights.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use ajar_detector::train::{Start, TrainData, TrainLog, TrainSettings};
use ajar_detector::DetectorConfig;
use ajar_image::RgbImage;
use ajar_image::{draw_line, draw_text};

/// What `ajar train` was asked.
pub struct TrainArgs {
    /// Dataset folders, each `DIR` or `DIR:WEIGHT`.
    pub data: Vec<String>,
    /// Weights file to write (checkpoints too).
    pub out: PathBuf,
    /// Network config (TOML or JSON).
    pub config: Option<PathBuf>,
    /// Checkpoint to resume.
    pub resume: Option<PathBuf>,
    /// Model to fine-tune from.
    pub init: Option<PathBuf>,
    /// Published MobileNetV2 weights for a fresh trunk.
    pub backbone_weights: Option<PathBuf>,
    /// Settings file (TOML), overridden by the flags below.
    pub settings: Option<PathBuf>,
    /// Total steps.
    pub steps: Option<usize>,
    /// Images per step.
    pub batch: Option<usize>,
    /// Seed.
    pub seed: Option<u64>,
}

/// Path beside `out` with `suffix` replacing the extension.
pub fn beside(out: &Path, suffix: &str) -> PathBuf {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("model");
    out.with_file_name(format!("{stem}{suffix}"))
}

/// `DIR` or `DIR:WEIGHT` (a weight is a positive number after the last colon).
fn parse_data(text: &str) -> Result<TrainData> {
    if let Some((dir, weight)) = text.rsplit_once(':') {
        if let Ok(weight) = weight.parse::<f64>() {
            anyhow::ensure!(
                weight.is_finite() && weight > 0.0,
                "--data {text}: the weight {weight} must be positive and finite"
            );
            return Ok(TrainData {
                dir: PathBuf::from(dir),
                weight,
            });
        }
    }
    Ok(TrainData {
        dir: PathBuf::from(text),
        weight: 1.0,
    })
}

/// Runs `ajar train`.
pub fn train(args: &TrainArgs) -> Result<String> {
    let data = args
        .data
        .iter()
        .map(|d| parse_data(d))
        .collect::<Result<Vec<_>>>()?;
    let config = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            DetectorConfig::parse(&text, &path.display().to_string())?
        }
        None => DetectorConfig::default(),
    };
    let mut settings = match &args.settings {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("reading {}", path.display()))?;
            toml::from_str(&text).with_context(|| format!("{}", path.display()))?
        }
        None => TrainSettings::default(),
    };
    if let Some(steps) = args.steps {
        settings.steps = steps;
    }
    if let Some(batch) = args.batch {
        anyhow::ensure!(batch > 0, "--batch: must be at least 1");
        settings.batch = batch;
    }
    if let Some(seed) = args.seed {
        settings.seed = seed;
    }
    if let Some(path) = &args.backbone_weights {
        settings.backbone_weights = Some(path.clone());
    }
    let start = match (&args.resume, &args.init) {
        (Some(path), _) => Start::Resume(path),
        (None, Some(path)) => Start::Init(path),
        (None, None) => Start::Fresh,
    };
    anyhow::ensure!(settings.steps > 0, "--steps: must be at least 1");
    let bar = crate::progress_bar(settings.steps, "steps")?;
    let started = std::time::Instant::now();
    let mut recent: Vec<f32> = Vec::new();
    let log = ajar_detector::train::train(&data, &args.out, config, &settings, start, |step| {
        bar.set_position(step.step as u64);
        recent.push(step.loss.total());
        if recent.len() > 50 {
            recent.remove(0);
        }
        let mean = recent.iter().sum::<f32>() / recent.len() as f32;
        bar.set_message(format!(" loss {mean:.3} ({:.2} s/step)", step.seconds));
        // Without a terminal (nohup, CI) the bar is hidden: log a line now and then.
        if bar.is_hidden() && step.step % 50 == 0 {
            eprintln!(
                "step {}/{}: loss {mean:.3} (mean of 50), lr {:.2e}, {:.2} s/step",
                step.step, settings.steps, step.learning_rate, step.seconds
            );
        }
    })
    .with_context(|| format!("training on {}", args.data.join(", ")))?;
    bar.finish_and_clear();
    let log_path = beside(&args.out, ".train.json");
    std::fs::write(&log_path, serde_json::to_string_pretty(&log)?)
        .with_context(|| format!("writing {}", log_path.display()))?;
    let png = beside(&args.out, ".loss.png");
    plot_losses(&log).write_png(&png)?;
    let last = log.steps.last().map(|s| s.loss.total()).unwrap_or(f32::NAN);
    Ok(format!(
        "{} steps (this run {:.0} s); last loss {last:.3}; wrote {}, {} and {}\n",
        log.steps.len(),
        started.elapsed().as_secs_f64(),
        args.out.display(),
        log_path.display(),
        png.display()
    ))
}

/// Reads one part of the loss.
type LossPart = fn(&ajar_detector::model::LossParts) -> f32;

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

//! `ajar train`: train the detector on a dataset, with a progress bar, checkpoints that
//! resume, and the loss curves (`ajar_detector::loss_plot`) as a PNG beside the weights.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use ajar_detector::DetectorConfig;
use ajar_detector::{Start, TrainData, TrainSettings};

use crate::common::progress_bar;

/// What `ajar train` was asked.
#[derive(clap::Args)]
pub(crate) struct TrainArgs {
    /// Dataset folder (annotations.json, rgb/), optionally `DIR:WEIGHT` (how often it is
    /// drawn from relative to the others, default 1); repeat for a mix, e.g. simulated
    /// views and imported real photos. Seeds from 1,000,000 are refused.
    #[arg(long, required = true)]
    data: Vec<String>,
    /// Weights file (safetensors) to write; the loss curves and log go beside it.
    #[arg(long)]
    out: PathBuf,
    /// Network config (TOML or JSON); default: the shipped model's shape.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Training settings (TOML: steps, batch, learning_rate, warmup, ...).
    #[arg(long)]
    settings: Option<PathBuf>,
    /// Continue from a checkpoint written by an earlier run.
    #[arg(long, conflicts_with = "init")]
    resume: Option<PathBuf>,
    /// Fine-tune: start from this model's weights and config, with a fresh log.
    #[arg(long)]
    init: Option<PathBuf>,
    /// The published MobileNetV2 ImageNet weights the trunk of a fresh MobileNetV2
    /// detector starts from (e.g. ../shared/pretrained/mobilenetv2/mobilenetv2_1.0_224_imagenet.safetensors);
    /// overrides the settings' backbone_weights.
    #[arg(long)]
    backbone_weights: Option<PathBuf>,
    /// Total steps (overrides the settings).
    #[arg(long)]
    steps: Option<usize>,
    /// Images per step (overrides the settings).
    #[arg(long)]
    batch: Option<usize>,
    /// Seed (overrides the settings).
    #[arg(long)]
    seed: Option<u64>,
}

/// Path beside `out` with `suffix` replacing the extension.
fn beside(out: &Path, suffix: &str) -> PathBuf {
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
pub(crate) fn run(args: TrainArgs) -> Result<String> {
    let data = args
        .data
        .iter()
        .map(|d| parse_data(d))
        .collect::<Result<Vec<_>>>()?;
    let config = match &args.config {
        Some(path) => {
            let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
            DetectorConfig::parse(&text, &path.display().to_string())?
        }
        None => DetectorConfig::default(),
    };
    let mut settings = match &args.settings {
        Some(path) => {
            let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
            toml::from_str(&text).with_context(|| format!("{}", path.display()))?
        }
        None => TrainSettings::default(),
    };
    if let Some(steps) = args.steps {
        settings.steps = steps;
    }
    if let Some(batch) = args.batch {
        // A step's memory grows with its batch: past MAX_BATCH it would pass 4 GB.
        anyhow::ensure!(
            (1..=ajar_detector::MAX_BATCH).contains(&batch),
            "--batch: {batch} is not a batch ajar trains with (1 to {})",
            ajar_detector::MAX_BATCH
        );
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
    let bar = progress_bar(settings.steps, "steps")?;
    let started = std::time::Instant::now();
    let mut recent: Vec<f32> = Vec::new();
    let log = ajar_detector::train(&data, &args.out, config, &settings, start, |step| {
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
    ajar_core::write_atomic(&log_path, serde_json::to_string_pretty(&log)?)?;
    let png = beside(&args.out, ".loss.png");
    ajar_detector::plot_losses(&log).write_png(&png)?;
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

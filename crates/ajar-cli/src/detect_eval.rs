//! `ajar detect-eval`: the detector against an annotated dataset, with overlays of the worst
//! images (measured and written by `ajar_eval::detector_eval`).

use std::path::PathBuf;

use anyhow::Result;

use ajar_eval::{evaluate_detector, read_evaluation_set};

use crate::common::{load_detector, progress_bar};

/// What `ajar detect-eval` was asked.
#[derive(clap::Args)]
pub(crate) struct DetectEvalArgs {
    /// Dataset folder (annotations.json; images beside it or at absolute paths).
    #[arg(long)]
    data: PathBuf,
    /// Weights file; default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
    /// Folder for metrics.json and the worst overlays.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Overlays of this many worst images.
    #[arg(long, default_value_t = 12)]
    worst: usize,
}

/// Runs `ajar detect-eval`.
pub(crate) fn run(args: DetectEvalArgs) -> Result<String> {
    let (detector, device, name) = load_detector(args.model.as_deref())?;
    let dataset = read_evaluation_set(&args.data)?;
    let bar = progress_bar(dataset.images.len(), "images")?;
    let evaluation = evaluate_detector(&detector, &device, &args.data, dataset, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if let Some(dir) = &args.out {
        evaluation.write(dir, &args.data, &name, args.worst)?;
    }
    if args.json {
        return Ok(serde_json::to_string_pretty(&evaluation.to_json(&name, false)?)? + "\n");
    }
    Ok(evaluation.describe(&name, &args.data))
}

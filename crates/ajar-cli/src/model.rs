//! `ajar model ...`: change a trained model's post-processing (the weights stay).

use std::path::PathBuf;

use anyhow::Result;

/// What `ajar model` was asked.
#[derive(clap::Args)]
pub(crate) struct ModelArgs {
    #[command(subcommand)]
    command: ModelCommand,
}

#[derive(clap::Subcommand)]
enum ModelCommand {
    /// Write a copy of a model with another accept score (the score the robot acts on),
    /// keeping its weights and training log; choose it on held-out views with
    /// `ajar detect-eval`, never on the images you report.
    SetAcceptScore {
        /// The model (weights file).
        #[arg(long)]
        model: PathBuf,
        /// The new accept score, above the model's score_threshold and at most 1.
        #[arg(long)]
        score: f32,
        /// Where to write the copy (may be --model itself).
        #[arg(long)]
        out: PathBuf,
    },
    /// Write a copy of a model with the mirror test-time augmentation on or off (off: half
    /// the time per frame; on: steadier keypoints), keeping its weights and training log.
    SetMirrorTest {
        /// The model (weights file).
        #[arg(long)]
        model: PathBuf,
        /// `on` or `off`.
        #[arg(long, value_parser = ["on", "off"])]
        mirror: String,
        /// Where to write the copy (may be --model itself).
        #[arg(long)]
        out: PathBuf,
    },
}

/// Runs `ajar model ...`.
pub(crate) fn run(args: ModelArgs) -> Result<String> {
    match args.command {
        ModelCommand::SetAcceptScore { model, score, out } => {
            let config = ajar_detector::set_accept_score(&model, &out, score)?;
            Ok(format!(
                "wrote {} with accept_score {:.2}\n",
                out.display(),
                config.accept_score
            ))
        }
        ModelCommand::SetMirrorTest { model, mirror, out } => {
            let config = ajar_detector::set_mirror_test(&model, &out, mirror == "on")?;
            Ok(format!(
                "wrote {} with the mirror test {}\n",
                out.display(),
                if config.flip_test { "on" } else { "off" }
            ))
        }
    }
}

//! `ajar model ...`: change a trained model's post-processing (the weights stay), or average
//! fine-tuned siblings into one model.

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
    /// Write a copy of a model with post-processing switched (the weights and training log
    /// stay): `--mirror-test off` halves the time per frame (on: steadier keypoints);
    /// `--hinge-from-handle on` types each door by its handle's side (a door turns about the
    /// edge away from its handle). Choose on held-out views, never on the images you report.
    Set {
        /// The model (weights file).
        #[arg(long)]
        model: PathBuf,
        /// The mirror test-time augmentation: `on` or `off` (unchanged when not given).
        #[arg(long, value_parser = ["on", "off"])]
        mirror_test: Option<String>,
        /// Doors typed by their handle's side: `on` or `off` (unchanged when not given).
        #[arg(long, value_parser = ["on", "off"])]
        hinge_from_handle: Option<String>,
        /// Proposals the RPN hands the heads after NMS (config key `test_proposals`;
        /// unchanged when not given). More find fronts the RPN ranks low, at about the heads'
        /// time per proposal.
        #[arg(long)]
        proposals: Option<usize>,
        /// Detections kept per image (config key `max_detections`; unchanged when not given).
        #[arg(long)]
        max_detections: Option<usize>,
        /// The input's longer side in pixels (config key `input_long_side`; unchanged when not
        /// given): a test-time scale. Larger finds smaller fronts at about the square of the
        /// ratio in time per frame.
        #[arg(long)]
        input_long_side: Option<usize>,
        /// Where to write the copy (may be --model itself).
        #[arg(long)]
        out: PathBuf,
    },
    /// Write the element-wise mean of several models' weights (a uniform "model soup"):
    /// models fine-tuned from one parent average into one usually steadier than each; models
    /// trained apart do not. All must share one config; measure the result like any model.
    Average {
        /// A model to average (repeat: at least two).
        #[arg(long = "model", required = true)]
        models: Vec<PathBuf>,
        /// Where to write the mean.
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
        ModelCommand::Average { models, out } => {
            ajar_detector::average_weights(&models, &out)?;
            Ok(format!(
                "wrote {}: the mean of {} models\n",
                out.display(),
                models.len()
            ))
        }
        ModelCommand::Set {
            model,
            mirror_test,
            hinge_from_handle,
            proposals,
            max_detections,
            input_long_side,
            out,
        } => {
            let on = |s: Option<String>| s.map(|s| s == "on");
            let switches = ajar_detector::Switches {
                mirror_test: on(mirror_test),
                hinge_from_handle: on(hinge_from_handle),
                test_proposals: proposals,
                max_detections,
                input_long_side,
            };
            let config = ajar_detector::set_switches(&model, &out, switches)?;
            let word = |on: bool| if on { "on" } else { "off" };
            Ok(format!(
                "wrote {}: mirror test {}, hinge from handle {}, {} proposals, at most {} \
                 detections, input {} px on the long side\n",
                out.display(),
                word(config.flip_test),
                word(config.hinge_from_handle),
                config.test_proposals,
                config.max_detections,
                config.input_long_side
            ))
        }
    }
}

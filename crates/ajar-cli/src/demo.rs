//! `ajar demo`: one attempt at opening a cabinet in the simulator, with a report to look at
//! (written by `ajar_eval::attempt_report`).

use std::path::PathBuf;

use anyhow::Result;

use ajar_eval::write_demo_report;
use ajar_eval::{run_episode, Condition, DemoEpisode, Detections, Perception, PlanningScene};

use crate::common::{choice, load_detector};

/// What `ajar demo` was asked.
#[derive(clap::Args)]
pub(crate) struct DemoArgs {
    /// Scene seed (45: a kitchen, carpet, a left-hinged base-unit door).
    #[arg(long, default_value_t = 45)]
    seed: u64,
    /// Detections: `model` (the shipped learned detector) or `gt2d` (the simulator's labels).
    #[arg(long, default_value = "model", value_parser = choice::<Perception>("source"))]
    perception: Perception,
    /// Detector weights; default: the shipped model.
    #[arg(long)]
    model: Option<PathBuf>,
    /// What the planner knows of the world: `perceived` (the robot's own map from its looks),
    /// `truth` (the simulator's exact geometry: an ablation) or `none`.
    #[arg(long, default_value = "perceived", value_parser = choice::<PlanningScene>("scene"))]
    scene: PlanningScene,
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    out: PathBuf,
}

/// Runs the demo's episode of `--seed` under the default condition and writes its report.
pub(crate) fn run(args: DemoArgs) -> Result<String> {
    let loaded = match args.perception {
        Perception::Model => Some(load_detector(args.model.as_deref())?),
        Perception::Gt2d => None,
    };
    let (detections, perception_text) = match &loaded {
        Some((detector, device, name)) => (
            Detections::Model(detector, device),
            format!("the learned detector ({name}) on the colour image, lifted by ajar's geometry"),
        ),
        None => (
            Detections::Gt2d,
            "ground-truth 2-D detections lifted by ajar's geometry".to_string(),
        ),
    };
    let condition = Condition {
        perception: args.perception,
        model: args.model.as_ref().map(|m| m.display().to_string()),
        scene: args.scene,
        ..Condition::default()
    };
    let demo = DemoEpisode::of_seed(args.seed)?;
    let episode = run_episode(&demo.run(), &condition, detections)?;
    let outcome = write_demo_report(&args.out, args.seed, &episode, &perception_text)?;
    Ok(format!(
        "{outcome} with {perception_text}; {} of 10 waypoints, {:.1} s; report {}\n",
        episode.record.waypoints_executed,
        episode.record.wall_s,
        args.out.join("report.html").display()
    ))
}

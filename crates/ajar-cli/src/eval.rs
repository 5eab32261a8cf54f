//! `ajar eval`: a study (see the `ajar-eval` crate) from the command line, and `ajar eval merge`.

use std::path::{Path, PathBuf};

use anyhow::Result;

use ajar_eval::condition::{parse_lengths, parse_solver};
use ajar_eval::{
    Condition, Detections, FloorChoice, FrameKeeping, Perception, RunOptions, Shard, Suite,
};

/// The command line's description of a run.
pub struct EvalArgs {
    pub suite: String,
    pub episodes: Option<usize>,
    pub seed: Option<u64>,
    pub floor: String,
    pub calibration_error: f64,
    pub depth_noise: f64,
    pub no_recoil: bool,
    pub perception: String,
    pub model: Option<PathBuf>,
    pub planner: String,
    pub no_contact_correction: bool,
    pub no_whole_body: bool,
    pub no_look_again: bool,
    pub radius_error: String,
    pub handle_error: String,
    pub shard: Option<String>,
    pub frames: String,
    pub out: PathBuf,
}

/// Runs the study the arguments describe.
pub fn eval(args: &EvalArgs) -> Result<String> {
    let perception = Perception::parse(&args.perception)?;
    let condition = Condition {
        floor: FloorChoice::parse(&args.floor)?,
        calibration_error: args.calibration_error,
        depth_noise: args.depth_noise,
        recoil: !args.no_recoil,
        perception,
        model: match perception {
            Perception::Gt2d => None,
            Perception::Model => Some(
                args.model
                    .as_ref()
                    .map_or("shipped".into(), |p| p.display().to_string()),
            ),
        },
        planner: parse_solver(&args.planner)?,
        contact_correction: !args.no_contact_correction,
        whole_body: !args.no_whole_body,
        look_again: !args.no_look_again,
        radius_error_m: parse_lengths("--radius-error", &args.radius_error)?,
        handle_error_m: parse_lengths("--handle-error", &args.handle_error)?,
    };
    condition.validate()?;
    let options = RunOptions {
        shard: args.shard.as_deref().map(Shard::parse).transpose()?,
        frames: FrameKeeping::parse(&args.frames)?,
    };
    let suite = Suite::build(&args.suite, args.episodes, args.seed)?;
    let loaded = match perception {
        Perception::Gt2d => None,
        Perception::Model => Some(crate::detect::load_model(args.model.as_deref())?),
    };
    let detections = match &loaded {
        Some((detector, device, _)) => Detections::Model(detector, device),
        None => Detections::Gt2d,
    };
    let total = suite.specs.len() * condition.injections().len();
    let mine = match options.shard {
        Some(s) => (0..total).filter(|k| k % s.count == s.index).count(),
        None => total,
    };
    let bar = crate::progress_bar(mine, "episodes")?;
    let opened = std::sync::atomic::AtomicUsize::new(0);
    let summary = ajar_eval::run(&suite, &condition, detections, &options, &args.out, &|r| {
        if r.success {
            opened.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        bar.inc(1);
        bar.set_message(format!(
            ", {} opened",
            opened.load(std::sync::atomic::Ordering::Relaxed)
        ));
    })?;
    bar.finish_and_clear();
    Ok(format!(
        "{}wrote {}\n",
        ajar_eval::table(&summary),
        files(&args.out)
    ))
}

fn files(out: &Path) -> String {
    ["summary.json", "episodes.jsonl", "report.html"]
        .map(|f| out.join(f).display().to_string())
        .join(", ")
}

/// Joins shard folders into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<String> {
    let summary = ajar_eval::merge(dirs, out)?;
    Ok(format!(
        "merged {} shards\n{}wrote {}\n",
        dirs.len(),
        ajar_eval::table(&summary),
        files(out)
    ))
}

//! The study: how often ajar opens what, under which conditions it fails, and why.
//!
//! A [`Suite`] lists episodes (`paper31`, the paper's 31 objects in 13 rooms; `large`, any
//! number of generated rooms; `dir:PATH`, a folder of scenes or URDF objects). A [`Condition`]
//! fixes the world (floor, calibration error, depth noise, recoil), the system (detections,
//! planner, touch correction, whole body, looking again) and errors injected into perception.
//! [`study::run`] runs every episode of a suite under a condition in parallel (or one shard of
//! them) and writes `summary.json`, `episodes.jsonl`, `report.html` and each episode's frames;
//! [`study::merge`] joins shards into the same files.
//!
//! Each episode is judged from the simulator: success from the front's joint (7 of 10
//! waypoints, doors past 60 degrees), and the root cause of a failure from what the skill
//! believed of its target against the truth ([`episode::root_cause`]).
//!
//! Beside the study: the demo's episode of a seed ([`DemoEpisode`]), the report of one attempt
//! ([`attempt_report`], for `ajar demo` and `ajar run`), pictures of a look and of a plan
//! ([`pictures`]), the simulated views of the lifting benchmark ([`lift_benchmark`]) and the
//! detector's evaluation on an annotated dataset ([`detector_eval`]).
//!
//! Not here: the skill itself (`ajar-control`), the simulator (`ajar-sim`), the command line.

mod attempt_report;
mod condition;
mod detector_eval;
mod episode;
mod frames;
mod lift_views;
mod pictures;
mod plots;
mod report;
mod study;
mod suite;
mod summary;

pub use attempt_report::{
    write_demo_report, write_dry_run, write_frames, write_page, write_plan, write_robot_report,
};
pub use condition::{parse_lengths, Condition, FloorChoice, Injection, Perception, PlanningScene};
pub use detector_eval::{evaluate_detector, read_evaluation_set, DetectorEvaluation};
pub use episode::{
    prepare, prepare_with_model, run_episode, run_episode_with, Detections, Episode, EpisodeRecord,
    EpisodeRun, World,
};
pub use frames::FrameKeeping;
pub use lift_views::lift_benchmark;
pub use pictures::{draw_lifted, draw_plan};
pub use report::escape as html_escape;
pub use study::{merge, run, RunOptions, Shard};
pub use suite::{DemoEpisode, EpisodeSpec, SceneSource, Suite};
pub use summary::{table, Summary};

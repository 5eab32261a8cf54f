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
//! Not here: the skill itself (`ajar-control`), the simulator (`ajar-sim`), the command line.

pub mod condition;
pub mod episode;
pub mod frames;
pub mod plots;
pub mod report;
pub mod study;
pub mod suite;
pub mod summary;

pub use condition::{Condition, FloorChoice, Injection, Perception};
pub use episode::{
    prepare, run_episode, run_episode_with, Detections, Episode, EpisodeRecord, EpisodeRun, World,
};
pub use frames::FrameKeeping;
pub use study::{merge, run, RunOptions, Shard};
pub use suite::{EpisodeSpec, Suite};
pub use summary::{table, Summary};

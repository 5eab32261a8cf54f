//! The opening skill, written against the [`ajar_robot::Robot`] trait so that the same code drives
//! the simulated Stretch and a real one.
//!
//! The pieces: [`navigate`] (rotate, translate, rotate, as the authors do) and
//! [`correct_by_touch`] (the last centimetre by guarded moves, extending the arm or turning the
//! base, whichever follows the gripper's approach). Every motion is bounded in distance, angle,
//! steps and time, and ends with a reason.
//!
//! [`open_front`] chains them into one attempt: perceive, plan, navigate, look again and replan
//! (driving closer and looking once more while the plan still asks for a long drive), pre-grasp,
//! touch, ease off and close (regrasping when the fingers met nothing), replan from the held
//! handle, pull with base and joints moving together, with a stage and a reason for any failure,
//! and the time of each [`Step`] on the wall clock and the robot's. [`InjectedError`] perturbs
//! what perception reports, for studies of how much error the rest tolerates.
//!
//! Not here: detection (the caller passes a detector), maps, or judging success (only the world
//! knows how far the front opened; the simulator's episode does that).

mod comply;
mod contact;
mod inject;
mod look;
mod navigate;
mod settle;
mod skill;
mod timing;

pub use comply::{
    load_pct, ComplianceSettings, GiveRecord, GiveSettings, JointCompliance, PullCompliance,
};
pub use contact::{correct_by_touch, CorrectionReport, CorrectionSettings, TouchMotion};
pub use inject::{InjectedError, MIN_RADIUS_M};
pub use look::{head_at, perceive, Sighting};
pub use navigate::{navigate, NavigationReport, NavigationSettings};
pub use settle::{
    arrive, move_joints_arrived, rotate_base_arrived, settle, translate_base_arrived,
    SettleSettings, Settled,
};
pub use skill::{
    body_spheres, open_front, Approach, Attempt, DetectFn, MapRecord, Outcome, PreGrasp, SceneFn,
    Skill, SkillSettings, Stage, StageFailure,
};
pub use timing::{Step, StepTime};

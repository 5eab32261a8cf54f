//! Planning the opening motion of a Stretch.
//!
//! Input: an articulation in the robot's base frame *where it stands now* (the start frame `S`:
//! kind, handle point, outward normal, handle orientation, hinge axis and radius) and a planning
//! scene of primitives in the same frame. Output: a navigation target (a base pose in `S`) and a
//! whole-body joint trajectory through ten end-effector waypoints, with an honest report of which
//! waypoints were reached and why the others were not.
//!
//! Stages, each a plain function: [`trajectory::end_effector_targets`] (the authors' waypoints),
//! [`navigation::table_target`] (a base-pose table, the authors' refitted for doors) and [`navigation::search`]
//! (nearby poses when the table's fails), [`seqik::solve`] (ours: 4-D task, whole body, limits,
//! smoothness, collision avoidance, bounded iterations) or [`baseline::solve`] (the authors'
//! released recipe), all tied together by [`plan::plan`].
//!
//! Not here: executing the plan (ajar-control) or estimating the articulation (ajar-perception).

pub mod baseline;
pub mod benchset;
pub mod collision;
pub mod navigation;
pub mod plan;
pub mod seqik;
pub mod trajectory;

pub use plan::{plan, ArticulationFile, Plan, PlanSettings, Solver, WaypointResult, WholeBodyQ};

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

mod baseline;
mod benchset;
mod collision;
mod navigation;
mod plan;
mod seqik;
mod trajectory;

pub use baseline::{BaselineSettings, BaselineSolution};
pub use benchset::{
    case as bench_case, cases as bench_cases, measure as measure_solver, Case as BenchCase,
    SolverFigures,
};
pub use collision::{Clearance, CollisionModel};
pub use navigation::{authors_table_offset, base_pose_at};
pub use plan::{
    plan, ArticulationFile, AxisFile, Plan, PlanSettings, Solver, WaypointResult, WholeBodyQ,
    DOOR_RADIUS_RANGE_M, MAX_HANDLE_DISTANCE_M, MAX_HANDLE_HEIGHT_M, POSITION_TOLERANCE_M,
    YAW_TOLERANCE_RAD,
};
pub use seqik::SeqIkSettings;
pub use trajectory::{end_effector_targets, EeTarget, TrajectorySettings};

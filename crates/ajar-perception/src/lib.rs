//! Perception for ajar: from what the camera saw to how a front articulates.
//!
//! This crate is the geometric half: given an RGB-D frame, its intrinsics and 2-D detections
//! (articulation type, instance mask, handle keypoint, handle orientation, score) it lifts each
//! detection to an [`ajar_core::Articulation`] in the camera optical frame (the skill moves it to
//! base_link with the robot model, [`ajar_core::Articulation::transformed`]).
//! [`lift::lift_plane_quad`] is ajar's method (RANSAC plane with least-squares refinement,
//! quadrilateral corners as rays meeting the plane, the handle from its own depth pixels, a
//! hinge-side check); [`lift::lift_paper_recipe`] re-creates the paper's recipe for side-by-side
//! measurement ([`mod@bench`]). The detections come from the simulator's labels or from the learned
//! detector (`ajar-detector`, which also holds its boxes, datasets and metrics).
//!
//! Not here: the detector, simulation (perception consumes files or frames and never imports
//! the simulator), or the robot model.

mod bench;
mod detection;
mod lift;
mod plane;
mod quad;
mod world_map;

pub use bench::{BenchView, LiftBench, TruthInCamera};
pub use detection::{keypoint_inside, read_detections, Detection, MAX_DETECTIONS};
pub use lift::{lift_paper_recipe, lift_plane_quad, LiftSettings, Lifted, MAX_VALID_DEPTH_MM};
pub use world_map::{BodySphere, MapSettings, MapUpdate, SeenFront, WorldMap};

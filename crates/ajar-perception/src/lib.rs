//! Perception for ajar: from what the camera saw to how a front articulates.
//!
//! This crate holds the geometric half: given an RGB-D frame, its intrinsics and 2-D detections
//! (articulation type, instance mask, handle keypoint, handle orientation, score) it lifts each
//! detection to an [`ajar_core::Articulation`] in the camera optical frame, and with the robot
//! model and joint state in base_link. [`lift::lift_ours`] is ajar's method (RANSAC plane with
//! least-squares refinement, quadrilateral corners as rays meeting the plane, the handle from its
//! own depth pixels, a hinge-side check); [`lift::lift_authors`] re-creates the paper's recipe for
//! side-by-side measurement. The learned detector that will fill in detections lives here later.
//!
//! Not here: simulation (perception consumes files or frames and never imports the simulator).

pub mod boxes;
pub mod coco_import;
pub mod dataset;
pub mod detection;
pub mod lift;
pub mod metrics;
pub mod plane;
pub mod quad;

pub use detection::{keypoint_inside, read_detections, Detection};
pub use lift::{lift_authors, lift_ours, LiftSettings, Lifted};

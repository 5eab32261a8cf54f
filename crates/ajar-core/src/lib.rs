//! The shared vocabulary of ajar.
//!
//! Every other crate speaks in these types: rigid transforms (nalgebra's `Isometry3<f64>`, named
//! `a_from_b` for the map from frame `b` to frame `a`), planar base poses, joint states, camera
//! intrinsics and RGB-D frames, articulation estimates, collision primitives, and the error type
//! that names the bad input and its fault.
//!
//! This crate holds data and the small amount of geometry that belongs to the data (projection,
//! validation). It does not know about the Stretch, the simulator or any algorithm; those live in
//! `ajar-robot`, `ajar-sim`, `ajar-perception` and `ajar-planning`, which all depend on this crate.
//!
//! Conventions (ROS REP 103/105): base_link x forward, y left, z up, origin on the floor between
//! the wheels; camera optical frames z forward, x right, y down. SI units throughout.

pub mod articulation;
pub mod camera;
pub mod coco;
pub mod error;
pub mod geometry;
pub mod joint_state;
pub mod mask;
pub mod pose;

pub use articulation::{Articulation, ArticulationKind, HandleOrientation, HingeAxis};
pub use camera::{CameraIntrinsics, DistortionModel, RgbdFrame};
pub use error::{Error, Result};
pub use geometry::{Primitive, Shape};
pub use joint_state::JointState;
pub use pose::{BasePose, PoseJson};

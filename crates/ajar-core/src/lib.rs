//! The shared vocabulary of ajar.
//!
//! Every other crate speaks in these types: rigid transforms (nalgebra's `Isometry3<f64>`, named
//! `a_from_b` for the map from frame `b` to frame `a`), planar base poses, joint states, camera
//! intrinsics and RGB-D frames, articulation estimates, collision primitives, and the error type
//! that names the bad input and its fault.
//!
//! This crate holds data and the small amount of geometry that belongs to the data (projection,
//! validation), and the order statistics every crate reports ([`stats`]: one median, one
//! quantile). It does not know about the Stretch, the simulator or any algorithm; those live in
//! `ajar-robot`, `ajar-sim`, `ajar-perception` and `ajar-planning`, which all depend on this crate.
//!
//! Conventions (ROS REP 103/105): base_link x forward, y left, z up, origin on the floor between
//! the wheels; camera optical frames z forward, x right, y down. SI units throughout.

mod articulation;
mod camera;
mod coco;
mod error;
mod files;
mod geometry;
mod joint_state;
mod mask;
mod pose;
mod stats;

pub use articulation::{Articulation, ArticulationKind, HandleOrientation, HingeAxis};
pub use camera::{CameraIntrinsics, DistortionModel, RgbdFrame};
pub use coco::{
    category_id, category_name, dataset_categories, expected_category_name, extra_categories,
    validate_dataset, CocoAnnotation, CocoCategory, CocoDataset, CocoImage, CocoInfo, CocoTruth,
    DatasetSummary, DATASET_VERSION, FRONT_CATEGORIES, FRONT_OF_UNKNOWN_TYPE,
    FRONT_OF_UNKNOWN_TYPE_NAME, MAX_ANNOTATIONS_PER_IMAGE, NOT_A_FRONT, NOT_A_FRONT_NAME,
    READABLE_VERSIONS,
};
pub use error::{ensure_finite, Error, Result};
pub use files::{read_bounded, read_text, write_atomic, MAX_ANNOTATION_BYTES, MAX_TEXT_BYTES};
pub use geometry::{distance_to_point, Primitive, Shape, PERCEIVED_TARGET};
pub use joint_state::JointState;
pub use mask::{
    decode_rle, encode_rle, rle_area, CocoRle, RleCounts, MAX_IMAGE_SIDE, MAX_MASK_PIXELS,
};
pub use pose::{
    isometry_from_xyz_rpy, rotation_angle_between, rotation_from_rpy, rpy_from_rotation, BasePose,
    PoseJson,
};
pub use stats::{median, quantile};

//! Detector training data: simulated head-camera views in ajar's COCO format, each with its own
//! domain randomisation so that simulated views cover what real rooms look like.
//!
//! * `views.rs` — view `k` of a dataset with seed `S` (a generated room, a placed robot, a
//!   seeded sensor and calibration error), and [`write_dataset`], which writes them as COCO with
//!   PNG images. Seeds from [`EVALUATION_SEEDS_FROM`] are reserved for evaluation.
//! * `randomise.rs` — what a [`DatasetLook`] changes: materials from wide palettes, panels on
//!   fronts, fronts left ajar, lights, shadows, distractors and camera effects.
//! * `distractors.rs`, with `furniture.rs` and `furnishings.rs` — things in real rooms that look
//!   like fronts but are never labelled (pictures, TVs, room doors, fridges, beds, sofas...),
//!   built as solids in their own item frames.
//!
//! None of this changes the scene the study runs on: looks, distractors and panels are extra
//! solids and settings for one view. Not here: the renderer and camera models themselves
//! ([`crate::render`]) and the scene format and generator ([`crate::scene`]).

mod distractors;
mod furnishings;
mod furniture;
mod randomise;
mod views;

pub use self::randomise::{Aim, DatasetLook};
pub use self::views::{
    dataset_view, dataset_view_among, dataset_view_with, write_dataset, write_dataset_among,
    EVALUATION_SEEDS_FROM, OBJECT_VIEW_EVERY,
};

//! Detector training data: simulated head-camera views in ajar's COCO format, each with its own
//! domain randomisation so that simulated views cover what real rooms look like.
//!
//! * `views.rs` — view `k` of a dataset with seed `S` (a generated room, a placed robot, a
//!   seeded sensor and calibration error).
//! * `write.rs` — [`write_dataset`], which writes views as COCO with PNG images. Seeds from
//!   [`EVALUATION_SEEDS_FROM`] are reserved for evaluation.
//! * `randomise.rs` — what a [`DatasetLook`] changes: materials from wide palettes, panels on
//!   fronts, fronts left ajar, lights, shadows, distractors and camera effects.
//! * `photos.rs` — photo views ([`Aim::Photo`]): a room as people photograph it, landscape
//!   through a wider lens from across the room, for a share of a dataset's views.
//! * `distractors.rs`, with `furniture.rs`, `furnishings.rs` and `appliances.rs` — things in
//!   real rooms that look like fronts but are never labelled (pictures, TVs, room doors,
//!   fridges, washers, microwaves, beds, sofas...), built as solids in their own item frames.
//! * `false_fronts.rs` — sink false fronts: the fixed, unlabelled panel over a sink base's doors.
//!
//! None of this changes the scene the study runs on: looks, distractors and panels are extra
//! solids and settings for one view. Not here: the renderer and camera models themselves
//! ([`crate::render`]) and the scene format and generator ([`crate::scene`]).

mod appliances;
mod distractors;
mod false_fronts;
mod furnishings;
mod furniture;
mod photos;
mod randomise;
mod views;
mod write;

pub use self::randomise::{Aim, DatasetLook};
pub use self::views::{
    dataset_view, dataset_view_among, dataset_view_with, DatasetParams, OBJECT_VIEW_EVERY,
};
pub use self::write::{write_dataset, write_dataset_among, EVALUATION_SEEDS_FROM};

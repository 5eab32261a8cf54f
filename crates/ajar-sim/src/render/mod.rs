//! How the scene looks from the Stretch's head camera: the rasteriser, the camera as a sensor,
//! the labels of what it sees, and one view of a scene from a placed robot.
//!
//! * `raster.rs` — a z-buffer rasteriser: colour, depth and a solid id per pixel, shaded with
//!   `texture.rs` (procedural surfaces), the scene's `tessellate.rs` (primitives to triangles;
//!   imported meshes come as triangles already) and `shadow.rs` (the main light's shadow map).
//! * `camera.rs` — the D435i as a sensor: intrinsics with per-unit jitter, depth noise, holes,
//!   colour noise and exposure. `camera_effects.rs` — what a colour camera's image pipeline
//!   adds (white balance, vignetting, blur, noise, JPEG blocks), for dataset views.
//! * `labels.rs` — ground truth of every visible front, in pixels and in the camera and base
//!   frames (the `labels.json` format).
//! * `view.rs` — one view from the simulated Stretch: where it stands and looks (true and
//!   believed models), the rendered RGB-D frame with sensor noise, the labels, and pictures for
//!   people.
//!
//! Everything is a pure function of its inputs and seeds, whatever the thread count. Not here:
//! the scene's geometry ([`crate::scene`]) and the domain randomisation of detector training
//! views ([`crate::dataset`]), which only choose what is rendered and with which settings.

mod camera;
mod camera_effects;
mod labels;
mod raster;
mod shadow;
mod texture;
mod view;

pub use self::camera::{capture, d435_intrinsics, photo_intrinsics, SensorNoise};
pub use self::camera_effects::CameraEffects;
pub use self::labels::{AxisLabel, Labels, ObjectLabel, MIN_VISIBLE_PIXELS};
pub use self::raster::{render, RenderSettings, Rendered, NO_SOLID};
pub use self::view::{
    base_fits, depth_picture, handle_height_range, overlay, place_facing, random_calibration_error,
    render_view, render_view_with, sample_view, sample_view_with, travel_posture, Placement, View,
    ViewOptions, ViewRequest, FOOTPRINT_RADIUS,
};

//! Ground truth for every visible front, in the raw image's pixels and the camera and base frames.
//!
//! The file format (`labels.json`) is what `ajar perceive --detections` reads and what datasets
//! are built from: `{"target", "objects": [{"id", "kind", "handle_orientation", "handle_px",
//! "handle_camera", "handle_base", "handle_visible", "normal_camera", "axis_camera", "radius",
//! "corners_px", "mask_rle", "visible_fraction", "joint"}]}`. Camera = colour optical frame of the
//! true (calibration-error) robot, base = base_link.

use nalgebra::{Isometry3, Point3, Vector3};
use serde::{Deserialize, Serialize};

use ajar_core::{encode_rle, CocoRle};
use ajar_core::{ArticulationKind, CameraIntrinsics, HandleOrientation};

use super::raster::{Rendered, NO_SOLID};
use crate::scene::{FrontTruth, Part, Solid};

/// A hinge axis in a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisLabel {
    /// A point on the axis (m).
    pub point: [f64; 3],
    /// Unit direction; positive rotation about it opens the door.
    pub direction: [f64; 3],
}

/// Ground truth of one visible front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectLabel {
    /// The front's id in the scene.
    pub id: String,
    /// Articulation type.
    pub kind: ArticulationKind,
    /// Handle orientation.
    pub handle_orientation: HandleOrientation,
    /// Handle keypoint in raw image pixels.
    pub handle_px: [f64; 2],
    /// Handle grasp point in the colour optical frame (m).
    pub handle_camera: [f64; 3],
    /// Handle grasp point in base_link (m).
    pub handle_base: [f64; 3],
    /// Whether the handle itself is seen at `handle_px` (not occluded, inside the image).
    #[serde(default)]
    pub handle_visible: bool,
    /// Outward normal of the front in the optical frame.
    pub normal_camera: [f64; 3],
    /// Hinge axis in the optical frame, `null` for drawers.
    pub axis_camera: Option<AxisLabel>,
    /// Handle-to-axis distance (m), `null` for drawers.
    pub radius: Option<f64>,
    /// Outer-face corners in raw pixels: top-left, top-right, bottom-right, bottom-left as seen
    /// from the room.
    pub corners_px: [[f64; 2]; 4],
    /// Instance mask (front and handle), COCO RLE.
    pub mask_rle: CocoRle,
    /// Visible pixels over the pixels the front would cover unoccluded and uncropped.
    pub visible_fraction: f64,
    /// Joint value (m or rad).
    #[serde(default)]
    pub joint: f64,
    /// Detector confidence, for detections written in this format (absent in ground truth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<f64>,
}

/// The labels of one view.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Labels {
    /// The id of the front the robot was placed to open (`null` if none).
    pub target: Option<String>,
    /// Every front with at least [`MIN_VISIBLE_PIXELS`] visible pixels.
    pub objects: Vec<ObjectLabel>,
}

/// Fronts with fewer visible pixels are not labelled.
pub const MIN_VISIBLE_PIXELS: usize = 50;

fn arr(p: &Point3<f64>) -> [f64; 3] {
    [p.x, p.y, p.z]
}

fn varr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Area of a polygon (shoelace), pixels.
fn polygon_area(points: &[[f64; 2]]) -> f64 {
    let mut twice = 0.0;
    for i in 0..points.len() {
        let (a, b) = (points[i], points[(i + 1) % points.len()]);
        twice += a[0] * b[1] - b[0] * a[1];
    }
    twice.abs() / 2.0
}

/// Labels of the fronts seen in `rendered`.
///
/// `camera_from_room` and `base_from_room` are the true transforms at the time of the render.
pub(super) fn label_view(
    rendered: &Rendered,
    solids: &[Solid],
    truths: &[FrontTruth],
    intrinsics: &CameraIntrinsics,
    camera_from_room: &Isometry3<f64>,
    base_from_room: &Isometry3<f64>,
    target: Option<usize>,
) -> Labels {
    let (w, h) = (rendered.width, rendered.height);
    let mut objects = Vec::new();
    // Pixel counts per front: everything, and the panel alone.
    let mut counts = vec![(0usize, 0usize); truths.len()];
    for &id in &rendered.solid {
        if id == NO_SOLID {
            continue;
        }
        match solids[id as usize].part {
            Part::Front(i) => {
                counts[i].0 += 1;
                counts[i].1 += 1;
            }
            Part::Handle(i) => counts[i].0 += 1,
            _ => {}
        }
    }
    for truth in truths {
        let (pixels, panel_pixels) = counts[truth.index];
        if pixels < MIN_VISIBLE_PIXELS {
            continue;
        }
        let Some(handle_orientation) = truth.handle_orientation else {
            continue;
        };
        let handle_camera = camera_from_room * truth.handle_room;
        let Some(handle_px) = intrinsics.project(&handle_camera) else {
            continue;
        };
        let corners_camera = truth.corners_room.map(|c| camera_from_room * c);
        if corners_camera.iter().any(|c| c.z <= 0.01) {
            continue;
        }
        let corners_px = corners_camera.map(|c| {
            let p = intrinsics.project(&c).expect("in front of the camera");
            [p.x, p.y]
        });
        let mask: Vec<bool> = rendered
            .solid
            .iter()
            .map(|&id| id != NO_SOLID && solids[id as usize].part.front() == Some(truth.index))
            .collect();
        let handle_visible = {
            let (u, v) = (handle_px.x.round(), handle_px.y.round());
            u >= 0.0 && v >= 0.0 && (u as usize) < w && (v as usize) < h && {
                let id = rendered.solid[v as usize * w + u as usize];
                id != NO_SOLID && solids[id as usize].part == Part::Handle(truth.index)
            }
        };
        let full_area = polygon_area(&corners_px).max(1.0);
        objects.push(ObjectLabel {
            id: truth.id.clone(),
            kind: truth.kind,
            handle_orientation,
            handle_px: [handle_px.x, handle_px.y],
            handle_camera: arr(&handle_camera),
            handle_base: arr(&(base_from_room * truth.handle_room)),
            handle_visible,
            normal_camera: varr(&(camera_from_room.rotation * truth.normal_room.into_inner())),
            axis_camera: truth.axis_room.map(|axis| AxisLabel {
                point: arr(&(camera_from_room * axis.point)),
                direction: varr(&(camera_from_room.rotation * axis.direction.into_inner())),
            }),
            radius: truth.radius,
            corners_px,
            mask_rle: encode_rle(&mask, w, h),
            visible_fraction: (panel_pixels as f64 / full_area).min(1.0),
            joint: truth.joint,
            score: None,
        });
    }
    Labels {
        target: target.map(|t| truths[t].id.clone()),
        objects,
    }
}

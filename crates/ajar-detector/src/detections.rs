//! From the network's raw detections to the [`Detection`]s lifting consumes, with the
//! authors' acceptance rule: best score first, a detection is skipped when its handle keypoint
//! falls outside the image or inside the mask of one already accepted, or when the
//! orientation head says it has no handle.

use ajar_core::{ArticulationKind, HandleOrientation};
use ajar_perception::Detection;

use crate::model::RawDetection;

/// The articulation of a class index.
pub fn kind_of(class: usize) -> ArticulationKind {
    match class {
        0 => ArticulationKind::Drawer,
        1 => ArticulationKind::LeftHinged,
        _ => ArticulationKind::RightHinged,
    }
}

/// The handle orientation the head favours, `None` for "no handle".
pub fn orientation_of(probabilities: &[f32; 4]) -> Option<HandleOrientation> {
    let best = (0..4)
        .max_by(|&a, &b| probabilities[a].total_cmp(&probabilities[b]))
        .unwrap_or(0);
    match best {
        1 => Some(HandleOrientation::Knob),
        2 => Some(HandleOrientation::Vertical),
        3 => Some(HandleOrientation::Horizontal),
        _ => None,
    }
}

/// Accepted detections of a `width x height` image, best first.
pub fn accept(raw: &[RawDetection], width: usize, height: usize) -> Vec<Detection> {
    let mut order: Vec<&RawDetection> = raw.iter().collect();
    order.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut out: Vec<Detection> = Vec::new();
    for r in order {
        let Some(handle_orientation) = orientation_of(&r.orientation) else {
            continue;
        };
        let [u, v] = r.keypoint;
        if !(u >= 0.0 && v >= 0.0 && u < width as f32 && v < height as f32) {
            continue;
        }
        let pixel =
            (v.round() as usize).min(height - 1) * width + (u.round() as usize).min(width - 1);
        if out.iter().any(|d| d.mask[pixel]) {
            continue;
        }
        out.push(Detection {
            kind: kind_of(r.class),
            mask: r.mask.clone(),
            handle_px: [u as f64, v as f64],
            handle_orientation,
            score: r.score as f64,
            id: None,
        });
    }
    out
}

/// Detects fronts in a raw Stretch head-camera frame (`width x height` RGB8, rotated by the
/// mount): the image is turned upright for the network, and the accepted detections come back
/// in raw pixels (masks rotated back, keypoints mapped), as lifting wants them.
pub fn detect_raw_frame(
    detector: &crate::Detector,
    rgb_raw: &[u8],
    width: usize,
    height: usize,
    device: &burn::tensor::Device,
) -> Vec<Detection> {
    let upright = ajar_image::upright(rgb_raw, width, height, 3);
    // Upright is `height` wide and `width` tall.
    let raw = detector.detect(&upright, height, width, device);
    accept(&raw, height, width)
        .into_iter()
        .map(|d| {
            let mut mask = vec![false; width * height];
            for y in 0..height {
                for x in 0..width {
                    let (ux, uy) = (height - 1 - y, x);
                    mask[y * width + x] = d.mask[uy * height + ux];
                }
            }
            let (u, v) = ajar_image::raw_from_upright(d.handle_px[0], d.handle_px[1], height);
            Detection {
                mask,
                handle_px: [u, v],
                ..d
            }
        })
        .collect()
}

//! From the network's raw detections to the [`Detection`]s lifting consumes, by the authors'
//! acceptance rule with a score floor of our own: best score first, a detection is skipped
//! when it scores under `accept_score`, when its handle keypoint falls outside the image or
//! inside the mask of one already accepted, or when the orientation head says it has no handle.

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

/// Accepted detections of a `width x height` image, best first: those scoring at least
/// `min_score`, by the rule above.
pub fn accept(raw: &[RawDetection], width: usize, height: usize, min_score: f32) -> Vec<Detection> {
    let mut order: Vec<&RawDetection> = raw.iter().filter(|r| r.score >= min_score).collect();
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
    accept(&raw, height, width, detector.config.accept_score)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(
        score: f32,
        x0: usize,
        x1: usize,
        keypoint: [f32; 2],
        orientation: usize,
    ) -> RawDetection {
        let (w, h) = (10, 4);
        let mut mask = vec![false; w * h];
        for y in 0..h {
            for x in x0..x1 {
                mask[y * w + x] = true;
            }
        }
        let mut probabilities = [0.0; 4];
        probabilities[orientation] = 1.0;
        RawDetection {
            bbox: [x0 as f32, 0.0, x1 as f32, h as f32],
            class: 1,
            score,
            mask,
            keypoint,
            orientation: probabilities,
        }
    }

    #[test]
    fn acceptance_follows_the_authors_rule_and_the_score_floor() {
        let detections = [
            raw(0.9, 0, 5, [2.0, 1.0], 2),
            // Its handle lies inside the first one's mask.
            raw(0.8, 3, 8, [4.0, 2.0], 2),
            // Handle outside the image.
            raw(0.7, 6, 10, [12.0, 1.0], 3),
            // No handle.
            raw(0.7, 6, 10, [8.0, 1.0], 0),
            // Too unsure.
            raw(0.3, 5, 6, [5.0, 1.0], 3),
            raw(0.6, 6, 10, [8.0, 3.0], 3),
        ];
        let accepted = accept(&detections, 10, 4, 0.5);
        assert_eq!(accepted.len(), 2);
        assert_eq!(accepted[0].handle_orientation, HandleOrientation::Vertical);
        assert_eq!(accepted[1].handle_px, [8.0, 3.0]);
        assert_eq!(accepted[1].kind, ArticulationKind::LeftHinged);
        assert_eq!(accept(&detections, 10, 4, 0.2).len(), 3);
    }
}

//! Mirror test-time augmentation: the detector also sees the image mirrored left-right, and
//! each detection of the plain pass is averaged with its twin from the mirrored pass (what
//! [`crate::DetectorConfig::flip_test`] turns on).
//!
//! In the mirror a left-hinged door looks right-hinged, so a mirrored detection's class is
//! swapped back first. Twins are the same class with box IoU >= 0.7 (greedy, best score
//! first); their keypoints, boxes, scores and orientation probabilities are averaged, the plain
//! pass's mask is kept. A plain detection without a twin is kept as it is; mirrored detections
//! without a twin are dropped (the plain pass decides what is there).

use crate::boxes::iou;

use crate::model::RawDetection;

/// The class a mirrored detection stands for in the plain image.
fn unmirrored_class(class: usize) -> usize {
    match class {
        1 => 2,
        2 => 1,
        other => other,
    }
}

/// Averages `plain` detections with their twins in `mirrored` (already in the plain image's
/// pixels).
pub(crate) fn merge_twins(
    plain: Vec<RawDetection>,
    mirrored: Vec<RawDetection>,
) -> Vec<RawDetection> {
    let mut used = vec![false; mirrored.len()];
    let mut order: Vec<usize> = (0..plain.len()).collect();
    order.sort_by(|&a, &b| plain[b].score.total_cmp(&plain[a].score));
    let mut out: Vec<Option<RawDetection>> = plain.into_iter().map(Some).collect();
    for i in order {
        let Some(p) = out[i].as_mut() else { continue };
        let twin = mirrored
            .iter()
            .enumerate()
            .filter(|(j, m)| !used[*j] && unmirrored_class(m.class) == p.class)
            .map(|(j, m)| (j, iou(&p.bbox, &m.bbox)))
            .filter(|&(_, v)| v >= 0.7)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((j, _)) = twin else { continue };
        used[j] = true;
        let m = &mirrored[j];
        for k in 0..2 {
            p.keypoint[k] = 0.5 * (p.keypoint[k] + m.keypoint[k]);
        }
        for k in 0..4 {
            p.bbox[k] = 0.5 * (p.bbox[k] + m.bbox[k]);
        }
        for (a, b) in p.orientation.iter_mut().zip(m.orientation) {
            *a = 0.5 * (*a + b);
        }
        p.score = 0.5 * (p.score + m.score);
    }
    out.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn det(class: usize, x0: f32, score: f32, keypoint: [f32; 2]) -> RawDetection {
        RawDetection {
            bbox: [x0, 0.0, x0 + 10.0, 20.0],
            class,
            score,
            mask: vec![true; 4],
            keypoint,
            orientation: [0.0, 0.0, 1.0, 0.0],
        }
    }

    #[test]
    fn twins_are_averaged_with_left_and_right_swapped() {
        let plain = vec![
            det(1, 0.0, 0.9, [2.0, 10.0]),
            det(0, 50.0, 0.8, [55.0, 5.0]),
        ];
        // The mirrored pass calls the left-hinged door right-hinged; the drawer has no twin
        // of its class; an extra mirrored detection is ignored.
        let mirrored = vec![
            det(2, 0.5, 0.7, [3.0, 11.0]),
            det(1, 50.0, 0.9, [55.0, 5.0]),
            det(0, 100.0, 0.9, [105.0, 5.0]),
        ];
        let merged = merge_twins(plain, mirrored);
        assert_eq!(merged.len(), 2);
        assert_eq!(merged[0].keypoint, [2.5, 10.5]);
        assert!((merged[0].score - 0.8).abs() < 1e-6);
        assert_eq!(merged[0].bbox[0], 0.25);
        assert_eq!(merged[1].keypoint, [55.0, 5.0]);
        assert_eq!(merged[1].score, 0.8);
    }
}

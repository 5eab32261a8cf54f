//! Boxes for the detector: intersection over union, non-maximum suppression, and RoIAlign.
//!
//! Boxes are `[x0, y0, x1, y1]` in pixels of the image (or of a feature map's input), x to the
//! right and y down, with `x1 > x0` and `y1 > y0`; a box covers the continuous area between its
//! corners, so `[0, 0, 1, 1]` covers exactly pixel (0, 0).
//!
//! RoIAlign (He et al., Mask R-CNN) pools a box of a feature map into a fixed `out x out` grid
//! without rounding: each output bin averages `samples x samples` points placed evenly inside it,
//! each read by bilinear interpolation between the four nearest feature cells, whose centres sit
//! at `(i + 0.5) / scale` in input pixels (the `aligned = True` convention of detectron2 and
//! torchvision). Points outside the map read as zero, as in both libraries. Plain Rust over
//! row-major `channels x height x width` slices: the reference the network's tensor version is
//! tested against, and fast enough for post-processing.

/// `[x0, y0, x1, y1]`.
pub(crate) type Box2 = [f32; 4];

/// Area of a box (0 for an empty or inverted one).
pub(crate) fn area(b: &Box2) -> f32 {
    (b[2] - b[0]).max(0.0) * (b[3] - b[1]).max(0.0)
}

/// Intersection over union of two boxes (0 when either is empty).
pub(crate) fn iou(a: &Box2, b: &Box2) -> f32 {
    let inter = area(&[
        a[0].max(b[0]),
        a[1].max(b[1]),
        a[2].min(b[2]),
        a[3].min(b[3]),
    ]);
    let union = area(a) + area(b) - inter;
    if union <= 0.0 {
        0.0
    } else {
        inter / union
    }
}

/// Greedy non-maximum suppression: indices of the boxes kept, best score first. A box is dropped
/// when it overlaps a kept one by more than `iou_threshold`; ties in score keep the lower index.
/// Non-finite scores are dropped.
pub(crate) fn nms(boxes: &[Box2], scores: &[f32], iou_threshold: f32) -> Vec<usize> {
    let mut order: Vec<usize> = (0..boxes.len().min(scores.len()))
        .filter(|&i| scores[i].is_finite())
        .collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]).then(a.cmp(&b)));
    let mut kept: Vec<usize> = Vec::new();
    for i in order {
        if kept
            .iter()
            .all(|&k| iou(&boxes[k], &boxes[i]) <= iou_threshold)
        {
            kept.push(i);
        }
    }
    kept
}

/// A feature map: `channels x height x width`, row-major. With [`roi_align`], the plain
/// reference RoIAlign the network's batched [`crate::roi::roi_align_levels`] is checked against.
#[cfg(test)]
#[derive(Debug, Clone, Copy)]
pub(crate) struct FeatureMap<'a> {
    /// The values.
    pub data: &'a [f32],
    /// Channels.
    pub channels: usize,
    /// Rows.
    pub height: usize,
    /// Columns.
    pub width: usize,
    /// Feature cells per input pixel (1/stride: 0.25 for a stride-4 level).
    pub scale: f32,
}

#[cfg(test)]
impl FeatureMap<'_> {
    /// Bilinear read of channel `c` at continuous cell coordinates (cell centres at integers).
    fn bilinear(&self, c: usize, y: f32, x: f32) -> f32 {
        let plane = &self.data[c * self.height * self.width..(c + 1) * self.height * self.width];
        bilinear_taps(self.height, self.width, y, x)
            .map(|taps| taps.iter().map(|&(i, w)| w * plane[i]).sum())
            .unwrap_or(0.0)
    }
}

/// The four cells (row-major index `y * width + x`) and weights a bilinear read at continuous
/// cell coordinates `(y, x)` (cell centres at integers) combines; `None` when the point lies
/// more than one cell outside a `height x width` map (it reads zero), or the map is empty. Near
/// the border the point is clamped onto the edge cells, as torchvision does. The network's
/// tensor RoIAlign gathers through these same taps.
pub(crate) fn bilinear_taps(
    height: usize,
    width: usize,
    y: f32,
    x: f32,
) -> Option<[(usize, f32); 4]> {
    let (h, w) = (height as f32, width as f32);
    if height == 0 || width == 0 || !(y >= -1.0 && y <= h && x >= -1.0 && x <= w) {
        return None;
    }
    let (y, x) = (y.max(0.0), x.max(0.0));
    let (y0, x0) = (y.floor() as usize, x.floor() as usize);
    let (y0, y1, ly) = if y0 >= height - 1 {
        (height - 1, height - 1, 0.0)
    } else {
        (y0, y0 + 1, y - y0 as f32)
    };
    let (x0, x1, lx) = if x0 >= width - 1 {
        (width - 1, width - 1, 0.0)
    } else {
        (x0, x0 + 1, x - x0 as f32)
    };
    Some([
        (y0 * width + x0, (1.0 - ly) * (1.0 - lx)),
        (y0 * width + x1, (1.0 - ly) * lx),
        (y1 * width + x0, ly * (1.0 - lx)),
        (y1 * width + x1, ly * lx),
    ])
}

/// The sample points of RoIAlign, in continuous cell coordinates `(y, x)` of a map with
/// `scale` cells per input pixel: `out x out` bins in row-major order, each with
/// `samples x samples` points in row-major order.
pub(crate) fn roi_sample_points(
    roi: &Box2,
    scale: f32,
    out: usize,
    samples: usize,
) -> Vec<(f32, f32)> {
    // Input pixels to cell coordinates with cell centres at integers.
    let to_cell = |v: f32| v * scale - 0.5;
    let (x0, y0) = (to_cell(roi[0]), to_cell(roi[1]));
    let (bin_w, bin_h) = (
        (to_cell(roi[2]) - x0) / out as f32,
        (to_cell(roi[3]) - y0) / out as f32,
    );
    let mut points = Vec::with_capacity(out * out * samples * samples);
    for by in 0..out {
        for bx in 0..out {
            for sy in 0..samples {
                let y = y0 + bin_h * (by as f32 + (sy as f32 + 0.5) / samples as f32);
                for sx in 0..samples {
                    let x = x0 + bin_w * (bx as f32 + (sx as f32 + 0.5) / samples as f32);
                    points.push((y, x));
                }
            }
        }
    }
    points
}

/// RoIAlign of `roi` (input pixels) into `channels x out x out` values, `samples x samples`
/// points per bin. Returns `None` for an empty map, a zero `out` or `samples`, or a data slice
/// of the wrong length.
#[cfg(test)]
pub(crate) fn roi_align(
    map: &FeatureMap,
    roi: &Box2,
    out: usize,
    samples: usize,
) -> Option<Vec<f32>> {
    if map.channels == 0
        || map.height == 0
        || map.width == 0
        || out == 0
        || samples == 0
        || map.data.len() != map.channels * map.height * map.width
    {
        return None;
    }
    let points = roi_sample_points(roi, map.scale, out, samples);
    let per_bin = samples * samples;
    let mut result = vec![0.0; map.channels * out * out];
    for c in 0..map.channels {
        for (bin, chunk) in points.chunks(per_bin).enumerate() {
            let sum: f32 = chunk.iter().map(|&(y, x)| map.bilinear(c, y, x)).sum();
            result[c * out * out + bin] = sum / per_bin as f32;
        }
    }
    Some(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iou_of_hand_computed_pairs() {
        assert_eq!(iou(&[0.0, 0.0, 2.0, 2.0], &[0.0, 0.0, 2.0, 2.0]), 1.0);
        // Half overlap: intersection 2, union 6.
        assert!((iou(&[0.0, 0.0, 2.0, 2.0], &[1.0, 0.0, 3.0, 2.0]) - 2.0 / 6.0).abs() < 1e-6);
        assert_eq!(iou(&[0.0, 0.0, 1.0, 1.0], &[2.0, 2.0, 3.0, 3.0]), 0.0);
        assert_eq!(iou(&[0.0, 0.0, 0.0, 1.0], &[0.0, 0.0, 1.0, 1.0]), 0.0);
    }

    #[test]
    fn nms_keeps_the_best_of_each_cluster() {
        let boxes = [
            [0.0, 0.0, 10.0, 10.0],
            [1.0, 1.0, 11.0, 11.0], // IoU 81/119 = 0.68 with the first
            [20.0, 20.0, 30.0, 30.0],
            [0.0, 0.0, 10.0, 5.0], // IoU 0.5 with the first
        ];
        let scores = [0.9, 0.95, 0.5, 0.8];
        assert_eq!(nms(&boxes, &scores, 0.5), vec![1, 3, 2]);
        // At 0.7 the first survives its neighbour; the half box (IoU 0.5) survives too.
        assert_eq!(nms(&boxes, &scores, 0.7), vec![1, 0, 3, 2]);
        // Ties keep the lower index; NaN scores are dropped.
        assert_eq!(nms(&boxes[..2], &[0.5, 0.5], 0.5), vec![0]);
        assert_eq!(nms(&boxes[..2], &[f32::NAN, 0.1], 0.5), vec![1]);
    }

    #[test]
    fn roi_align_of_hand_computed_cases() {
        // A 1-channel 4x4 map whose value is x + 10 y at cell (y, x), at stride 1.
        let data: Vec<f32> = (0..16)
            .map(|i| (i % 4) as f32 + 10.0 * (i / 4) as f32)
            .collect();
        let map = FeatureMap {
            data: &data,
            channels: 1,
            height: 4,
            width: 4,
            scale: 1.0,
        };
        // The box covering cell (1, 1) exactly, one bin, one sample: the sample sits at the
        // cell centre, so it reads 11.
        assert_eq!(
            roi_align(&map, &[1.0, 1.0, 2.0, 2.0], 1, 1).unwrap(),
            vec![11.0]
        );
        // A 2x2 grid over pixels [1, 1]-[3, 3]: its bin centres are the centres of cells 1 and 2
        // along each axis, so it reads 11, 12, 21, 22.
        assert_eq!(
            roi_align(&map, &[1.0, 1.0, 3.0, 3.0], 2, 1).unwrap(),
            vec![11.0, 12.0, 21.0, 22.0]
        );
        // Averaging 2x2 samples in a bin of a linear map gives the value at the bin's centre.
        let v = roi_align(&map, &[0.5, 0.5, 2.5, 2.5], 1, 2).unwrap();
        assert!((v[0] - (1.0 + 10.0 * 1.0)).abs() < 1e-5, "{v:?}");
        // At stride 2 (scale 0.5), input pixels [2, 2]-[4, 4] are cell (1, 1).
        let half = FeatureMap { scale: 0.5, ..map };
        assert_eq!(
            roi_align(&half, &[2.0, 2.0, 4.0, 4.0], 1, 1).unwrap(),
            vec![11.0]
        );
        // Far outside the map reads zero; bad shapes are refused.
        assert_eq!(
            roi_align(&map, &[50.0, 50.0, 60.0, 60.0], 1, 1).unwrap(),
            vec![0.0]
        );
        assert!(roi_align(&map, &[0.0, 0.0, 1.0, 1.0], 0, 1).is_none());
        let short = FeatureMap {
            data: &data[..15],
            ..map
        };
        assert!(roi_align(&short, &[0.0, 0.0, 1.0, 1.0], 1, 1).is_none());
    }
}

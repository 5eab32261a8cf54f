//! RoIAlign over the feature pyramid as tensor operations, so gradients reach the features.
//!
//! Each RoI reads the level its size calls for (the FPN paper's rule, `k = 4 + log2(s / 112)`
//! with `s` the square root of the box area in network-input pixels at our half-resolution
//! input, clamped to P3..P5). The sample points and their bilinear taps are computed in plain
//! Rust by `crate::boxes` (the same code as the CPU reference); the network gathers
//! the tapped cells from all levels flattened side by side, weights and sums them. Gradients flow
//! to the features, not to the box coordinates (as in detectron2).

use burn::tensor::{Device, Int, Tensor, TensorData};

use crate::boxes::{bilinear_taps, roi_sample_points, Box2};

/// Samples per bin along each axis.
const SAMPLES: usize = 2;
/// The canonical box side of level 4.
const CANONICAL: f32 = 112.0;

/// The index into the pooled levels (0 = `lowest`, P2 or P3, up to P5) a box is pooled from.
pub(crate) fn level_of(b: &Box2, lowest: usize) -> usize {
    let side = ((b[2] - b[0]).max(1e-3) * (b[3] - b[1]).max(1e-3)).sqrt();
    let k = (4.0 + (side / CANONICAL).log2()).floor();
    (k.clamp(lowest as f32, 5.0) as usize) - lowest
}

/// Pools `rois` (each with the index of its image in the batch) from `levels` (P2 or P3 to P5
/// of a batch, with their `strides`) into `[n, channels, out, out]`.
pub fn roi_align_levels(
    levels: &[Tensor<4>],
    strides: &[f32],
    rois: &[(usize, Box2)],
    out: usize,
    device: &Device,
) -> Tensor<4> {
    let [batch, channels, _, _] = levels[0].dims();
    // [channels, sum over levels of batch * h * w], with each level's offset.
    let mut offsets = Vec::new();
    let mut flat = Vec::new();
    let mut total = 0;
    for level in levels {
        let [_, _, h, w] = level.dims();
        offsets.push(total);
        total += batch * h * w;
        flat.push(
            level
                .clone()
                .permute([1, 0, 2, 3])
                .reshape([channels, batch * h * w]),
        );
    }
    let flat = Tensor::cat(flat, 1);
    let per_bin = SAMPLES * SAMPLES * 4;
    let taps = rois.len() * out * out * per_bin;
    let mut index: Vec<i64> = Vec::with_capacity(taps);
    let mut weight: Vec<f32> = Vec::with_capacity(taps);
    let norm = 1.0 / (SAMPLES * SAMPLES) as f32;
    for &(image, roi) in rois {
        let level = level_of(&roi, 6 - levels.len());
        let [_, _, h, w] = levels[level].dims();
        let base = offsets[level] + image * h * w;
        for (y, x) in roi_sample_points(&roi, 1.0 / strides[level], out, SAMPLES) {
            match bilinear_taps(h, w, y, x) {
                Some(t) => {
                    for (cell, wt) in t {
                        index.push((base + cell) as i64);
                        weight.push(wt * norm);
                    }
                }
                None => {
                    for _ in 0..4 {
                        index.push(0);
                        weight.push(0.0);
                    }
                }
            }
        }
    }
    let n = rois.len();
    let index = Tensor::<1, Int>::from_data(TensorData::new(index, [taps]), device);
    let weight = Tensor::<2>::from_data(TensorData::new(weight, [1, taps]), device);
    let gathered = flat.select(1, index) * weight;
    gathered
        .reshape([channels, n * out * out, per_bin])
        .sum_dim(2)
        .reshape([channels, n, out, out])
        .permute([1, 0, 2, 3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boxes::{roi_align, FeatureMap};

    #[test]
    fn levels_follow_box_size() {
        assert_eq!(level_of(&[0.0, 0.0, 30.0, 30.0], 3), 0);
        assert_eq!(level_of(&[0.0, 0.0, 112.0, 112.0], 3), 1);
        assert_eq!(level_of(&[0.0, 0.0, 300.0, 300.0], 3), 2);
        // With P2 below: small boxes go to P2, the rest as before, one index up.
        assert_eq!(level_of(&[0.0, 0.0, 20.0, 20.0], 2), 0);
        assert_eq!(level_of(&[0.0, 0.0, 30.0, 30.0], 2), 0);
        assert_eq!(level_of(&[0.0, 0.0, 60.0, 60.0], 2), 1);
        assert_eq!(level_of(&[0.0, 0.0, 300.0, 300.0], 2), 3);
    }

    #[test]
    fn tensor_roi_align_matches_the_reference() {
        let device = Device::flex();
        // Two images, two channels; P3 8x8, P4 4x4, P5 2x2 with distinct values.
        let dims = [(8, 8), (4, 4), (2, 2)];
        let mut levels = Vec::new();
        let mut raw = Vec::new();
        for (l, &(h, w)) in dims.iter().enumerate() {
            let values: Vec<f32> = (0..2 * 2 * h * w)
                .map(|i| ((i * 7 + l * 13) % 17) as f32 - 8.0)
                .collect();
            levels.push(Tensor::<4>::from_data(
                TensorData::new(values.clone(), [2, 2, h, w]),
                &device,
            ));
            raw.push(values);
        }
        let strides = [8.0, 16.0, 32.0];
        let rois = [
            (1usize, [3.0, 5.0, 40.0, 30.0]),
            (0, [0.0, 0.0, 64.0, 64.0]),
        ];
        let pooled = roi_align_levels(&levels, &strides, &rois, 3, &device);
        assert_eq!(pooled.dims(), [2, 2, 3, 3]);
        let got: Vec<f32> = pooled.into_data().try_to_vec::<f32>().unwrap();
        for (r, &(image, roi)) in rois.iter().enumerate() {
            let level = level_of(&roi, 6 - levels.len());
            let (h, w) = dims[level];
            let plane = 2 * h * w;
            let map = FeatureMap {
                data: &raw[level][image * plane..(image + 1) * plane],
                channels: 2,
                height: h,
                width: w,
                scale: 1.0 / strides[level],
            };
            let expected = roi_align(&map, &roi, 3, SAMPLES).unwrap();
            for (i, e) in expected.iter().enumerate() {
                let g = got[r * 18 + i];
                assert!((g - e).abs() < 1e-4, "roi {r} value {i}: {g} vs {e}");
            }
        }
    }
}

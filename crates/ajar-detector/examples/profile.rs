//! Times the pieces of a training step on random input (forward of the trunk, the RPN, the
//! RoI heads, and backward), to find where a step's time goes.

use std::time::Instant;

use ajar_detector::roi_align_levels;
use ajar_detector::DetectorConfig;
use ajar_detector::Network;
use burn::tensor::{Device, Distribution, Tensor};

fn main() {
    let config = DetectorConfig::default();
    for autodiff in [false, true] {
        let device = if autodiff {
            Device::flex().autodiff()
        } else {
            Device::flex()
        };
        let net = Network::new(&config, &device);
        let strides = config.strides();
        let pooled_levels = config.levels() - 1;
        for _ in 0..3 {
            let x = Tensor::<4>::random([2, 3, 288, 384], Distribution::Normal(0.0, 1.0), &device);
            let t = Instant::now();
            let p = net.pyramid(x);
            let s = p.levels[0].clone().sum();
            let _ = s.clone().into_data();
            let t_pyr = t.elapsed();
            let t = Instant::now();
            let r = net.rpn(&p);
            let s2 = r
                .objectness
                .iter()
                .map(|o| o.clone().sum())
                .fold(s.clone(), |a, b| a + b);
            let _ = s2.clone().into_data();
            let t_rpn = t.elapsed();
            let t = Instant::now();
            let rois: Vec<(usize, [f32; 4])> = (0..128)
                .map(|i| (i % 2, [10.0 + i as f32, 20.0, 100.0 + i as f32, 150.0]))
                .collect();
            let pooled = roi_align_levels(
                &p.levels[..pooled_levels],
                &strides[..pooled_levels],
                &rois,
                7,
                &device,
            );
            let (c, _, _) = net.box_head(pooled);
            let s3 = s2.clone() + c.sum();
            let _ = s3.clone().into_data();
            let t_box = t.elapsed();
            let t = Instant::now();
            let pooled = roi_align_levels(
                &p.levels[..pooled_levels],
                &strides[..pooled_levels],
                &rois[..16],
                14,
                &device,
            );
            let m = net.mask_head(pooled.clone());
            let k = net.keypoint_head(pooled);
            let s4 = s3 + m.sum() + k.sum();
            let _ = s4.clone().into_data();
            let t_mask = t.elapsed();
            let t = Instant::now();
            if autodiff {
                let _g = s4.backward();
            }
            let t_back = t.elapsed();
            println!(
                "autodiff {autodiff}: pyramid {:?} rpn {:?} box {:?} mask+kp {:?} backward {:?}",
                t_pyr, t_rpn, t_box, t_mask, t_back
            );
        }
    }
}

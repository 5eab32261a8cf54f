//! The kinematic model's speed (`ajar bench robot`): grasp-centre FK with the whole-body
//! Jacobian, the head camera's pose and every link's pose, each the median over timed batches
//! of calls on 1,024 seeded random configurations and base poses.
//!
//! Not here: which URDF is measured (the caller loads it) or how the figures are printed.

use std::hint::black_box;
use std::time::Instant;

use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

use ajar_core::median;
use ajar_core::BasePose;

use crate::{Configuration, StretchModel};

/// Median per-call times (µs), each over `samples` timed batches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KinematicsTimes {
    /// Grasp-centre FK plus the whole-body Jacobian, built-in model.
    pub fk_jacobian_us: f64,
    /// The same on the URDF-loaded model.
    pub fk_jacobian_urdf_us: f64,
    /// The camera pose at a head pan and tilt (built-in model).
    pub camera_pose_us: f64,
    /// Every link's pose (built-in model).
    pub link_poses_us: f64,
}

/// Times the built-in model and `urdf_model` over `samples` batches per figure.
pub fn time_kinematics(
    builtin: &StretchModel,
    urdf_model: &StretchModel,
    samples: usize,
) -> KinematicsTimes {
    let inputs = random_inputs(builtin, 1024);
    let fk_jacobian = |model: &StretchModel| {
        median_us(samples, 2000, |i| {
            let (base, q) = &inputs[i & 1023];
            black_box(model.grasp_center_whole_body(black_box(base), black_box(q)));
        })
    };
    KinematicsTimes {
        fk_jacobian_us: fk_jacobian(builtin),
        fk_jacobian_urdf_us: fk_jacobian(urdf_model),
        camera_pose_us: median_us(samples, 2000, |i| {
            let (_, q) = &inputs[i & 1023];
            black_box(builtin.base_from_camera(black_box(q.head_pan), black_box(q.head_tilt)));
        }),
        link_poses_us: median_us(samples, 200, |i| {
            let (_, q) = &inputs[i & 1023];
            black_box(builtin.link_poses(black_box(q)));
        }),
    }
}

/// Median over `samples` batches of the per-call time (µs) of `f(i)`; NaN for no samples.
fn median_us(samples: usize, batch: usize, mut f: impl FnMut(usize)) -> f64 {
    let times: Vec<f64> = (0..samples)
        .map(|s| {
            let start = Instant::now();
            for k in 0..batch {
                f(s * batch + k);
            }
            start.elapsed().as_secs_f64() * 1e6 / batch as f64
        })
        .collect();
    median(&times).unwrap_or(f64::NAN)
}

/// `n` seeded configurations within the joints' limits, with base poses within 2 m.
fn random_inputs(model: &StretchModel, n: usize) -> Vec<(BasePose, Configuration)> {
    let mut rng = StdRng::seed_from_u64(7);
    (0..n)
        .map(|_| {
            let mut q = Configuration::default();
            for info in model.joints().iter().filter(|i| i.present) {
                q.set(
                    info.joint,
                    rng.random_range(info.limits.lower..=info.limits.upper),
                );
            }
            let base = BasePose::new(
                rng.random_range(-2.0..2.0),
                rng.random_range(-2.0..2.0),
                rng.random_range(-3.1..3.1),
            );
            (base, q)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_seeded_and_within_limits() {
        let model = StretchModel::builtin();
        let inputs = random_inputs(&model, 16);
        assert_eq!(inputs, random_inputs(&model, 16));
        for (_, q) in &inputs {
            for info in model.joints().iter().filter(|i| i.present) {
                let v = q.get(info.joint);
                assert!((info.limits.lower..=info.limits.upper).contains(&v));
            }
        }
        let times = time_kinematics(&model, &model, 1);
        assert!(times.fk_jacobian_us > 0.0 && times.link_poses_us > 0.0);
    }
}

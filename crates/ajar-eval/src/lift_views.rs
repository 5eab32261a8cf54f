//! The simulated views of the lifting benchmark (`ajar bench lift`): from seed 1,000,001 on
//! (rooms the detector never saw), a generated room (tile on even seeds, carpet on odd), a
//! front with a handle facing sideways, the robot 0.8-2.5 m from it and up to 45 degrees off
//! its normal with the head looking at the handle, a random calibration error and D435
//! intrinsics, and the realistic sensor; views where the front is less than half visible or
//! its handle hidden are skipped. Each view is measured by `ajar_perception::LiftBench` on the
//! simulator's 2-D labels.
//!
//! Not here: the measuring itself (`ajar_perception::bench`).

use anyhow::Result;
use nalgebra::{Rotation3, Vector3};
use rand::{Rng, SeedableRng};

use ajar_core::decode_rle;
use ajar_core::{BasePose, CameraIntrinsics};
use ajar_perception::{
    keypoint_inside, BenchView, Detection, LiftBench, LiftSettings, TruthInCamera,
};
use ajar_robot::{Configuration, StretchModel};
use ajar_sim::{
    base_fits, d435_intrinsics, front_truths, generate, random_calibration_error, render_view,
    travel_posture, FloorType, GenerateParams, ObjectLabel, Placement, RenderSettings, Scene,
    SensorNoise, View, ViewRequest,
};

/// The seed before the first view's.
const SEEDS_AFTER: u64 = 1_000_000;

/// Measures `n` simulated views (`n` at least 1).
pub fn lift_benchmark(n: usize) -> Result<LiftBench> {
    anyhow::ensure!(n > 0, "--n must be at least 1");
    let believed = StretchModel::builtin();
    let mut bench = LiftBench::default();
    let mut seed = SEEDS_AFTER;
    while bench.views() < n {
        seed += 1;
        let Some(sampled) = sample_view(seed, &believed)? else {
            continue;
        };
        measure_view(&mut bench, &sampled, &believed, seed)?;
    }
    Ok(bench)
}

/// A rendered view of seed's room with the target's label and what the robot believed.
struct SampledView {
    view: View,
    intrinsics: CameraIntrinsics,
    joints: Configuration,
}

impl SampledView {
    /// The target's label, if the view shows enough of it.
    fn target_label(&self) -> Option<&ObjectLabel> {
        let labels = &self.view.labels;
        let label = labels
            .objects
            .iter()
            .find(|o| Some(&o.id) == labels.target.as_ref())?;
        (label.visible_fraction >= 0.5 && label.handle_visible).then_some(label)
    }
}

/// The room of `seed`.
fn room(seed: u64) -> Scene {
    let floor = if seed.is_multiple_of(2) {
        FloorType::Tile
    } else {
        FloorType::Carpet
    };
    generate(
        seed,
        &GenerateParams {
            floor: Some(floor),
            ..Default::default()
        },
    )
}

/// The view of `seed`, or `None` when the room has no suitable front, the robot does not fit
/// where it was put, or the target is not seen well enough.
fn sample_view(seed: u64, believed: &StretchModel) -> Result<Option<SampledView>> {
    let scene = room(seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let truths = front_truths(&scene, &[]);
    let candidates: Vec<usize> = truths
        .iter()
        .filter(|t| t.handle_orientation.is_some() && t.normal_room.z.abs() < 0.5)
        .map(|t| t.index)
        .collect();
    if candidates.is_empty() {
        return Ok(None);
    }
    let target = candidates[rng.random_range(0..candidates.len())];
    let truth = &truths[target];
    // 0.8-2.5 m away, up to 45 degrees off the normal, the arm side to the front.
    let distance = rng.random_range(0.8..2.5);
    let off = rng.random_range(-45f64..45.0).to_radians();
    let n_xy = Vector3::new(truth.normal_room.x, truth.normal_room.y, 0.0).normalize();
    let dir = Rotation3::from_axis_angle(&Vector3::z_axis(), off) * n_xy;
    let spot = truth.handle_room.coords + dir * distance;
    let to_handle = -dir;
    let yaw = to_handle.y.atan2(to_handle.x) + rng.random_range(-0.8..0.8);
    let base = BasePose::new(spot.x, spot.y, yaw);
    if base_fits(&scene, &base).is_err() {
        return Ok(None);
    }
    let mut joints = travel_posture();
    let handle_base = base.world_from_base().inverse() * truth.handle_room;
    (joints.head_pan, joints.head_tilt) = believed.head_angles_to_look_at(&handle_base);
    let calibration = random_calibration_error(&mut rng, 1.0);
    let true_model = believed.with_calibration(&calibration)?;
    let intrinsics = d435_intrinsics(&mut rng);
    let placement = Placement { base, joints };
    let view = render_view(ViewRequest {
        scene: &scene,
        front_joints: &[],
        placement: &placement,
        true_model: &true_model,
        intrinsics: &intrinsics,
        noise: &SensorNoise::REALISTIC,
        settings: &RenderSettings::default(),
        noise_seed: seed,
        target_front: Some(target),
    });
    let sampled = SampledView {
        view,
        intrinsics,
        joints,
    };
    Ok(sampled.target_label().is_some().then_some(sampled))
}

/// The simulator's label as a detection (score 1).
fn detection_of(label: &ObjectLabel, id: Option<String>) -> Result<Detection> {
    Ok(Detection {
        kind: label.kind,
        mask: decode_rle(&label.mask_rle, &label.id)?,
        handle_px: label.handle_px,
        handle_orientation: label.handle_orientation,
        score: 1.0,
        id,
    })
}

/// Measures one sampled view: every labelled front whose keypoint is inside the image for the
/// speed, the target for the accuracy, lifted with the believed "up" and the view's seed.
fn measure_view(
    bench: &mut LiftBench,
    sampled: &SampledView,
    believed: &StretchModel,
    seed: u64,
) -> Result<()> {
    let Some(label) = sampled.target_label() else {
        return Ok(());
    };
    let view = &sampled.view;
    let (w, h) = (view.rendered.width, view.rendered.height);
    let all: Vec<Detection> = view
        .labels
        .objects
        .iter()
        .filter_map(|o| {
            let d = detection_of(o, None).ok()?;
            keypoint_inside(&d, w, h).then_some(d)
        })
        .collect();
    let target = detection_of(label, Some(label.id.clone()))?;
    let joints = &sampled.joints;
    let up = believed
        .base_from_camera(joints.head_pan, joints.head_tilt)
        .inverse()
        .rotation
        * Vector3::z();
    let settings = LiftSettings {
        up_camera: Some(up),
        seed,
        ..LiftSettings::default()
    };
    bench.measure(&BenchView {
        depth_mm: &view.depth_mm,
        width: w,
        height: h,
        intrinsics: &sampled.intrinsics,
        detections: &all,
        target: &target,
        truth: TruthInCamera {
            handle: label.handle_camera,
            normal: label.normal_camera,
            axis_direction: label.axis_camera.map(|a| a.direction),
            radius: label.radius,
        },
        settings: &settings,
    });
    Ok(())
}

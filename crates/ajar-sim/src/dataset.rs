//! Detector training data: simulated head-camera views in ajar's COCO format
//! ([`ajar_core::coco`]).
//!
//! View `k` of a dataset with seed `S` comes from seed `S + k`: a generated room (its own layout,
//! materials, colours, clutter and front states), the robot placed 0.8-2.5 m from a front with a
//! handle, facing it straight or turned up to 35 degrees, the head aimed near (not at) the handle
//! so fronts are also cut by the image border, a seeded exposure, a seeded D435 sensor and a
//! calibration error between the believed and the true robot. Seeds of 1,000,000 and above are
//! reserved for evaluation; [`write_dataset`] refuses to mix the two ranges.
//!
//! Not yet: distractor objects without handles (appliances, shelves, room doors) and randomised
//! lights; fronts left ajar.

use std::path::Path;

use rand::{Rng, SeedableRng};

use ajar_core::coco::{
    categories, category_id, CocoAnnotation, CocoDataset, CocoImage, CocoInfo, CocoTruth,
    DATASET_VERSION,
};
use ajar_core::mask::{decode_rle, encode_rle};
use ajar_core::{Error, Result};
use ajar_image::{upright, upright_from_raw, write_png_gray16, write_png_rgb8};
use ajar_robot::StretchModel;

use crate::camera::{d435_intrinsics, SensorNoise};
use crate::generate::{generate, GenerateParams};
use crate::render::RenderSettings;
use crate::view::{handle_height_range, place_facing, random_calibration_error, render_view, View};
use crate::world::{front_truths, initial_joints};

/// First seed reserved for evaluation data.
pub const EVALUATION_SEEDS_FROM: u64 = 1_000_000;

/// One dataset view from `seed`.
pub fn dataset_view(seed: u64) -> Result<View> {
    let scene = generate(seed, &GenerateParams::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x6461_7461);
    let intrinsics = d435_intrinsics(&mut rng);
    let calibration = random_calibration_error(&mut rng, 1.0);
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let joints = initial_joints(&scene);
    let truths = front_truths(&scene, &joints);
    let (low, high) = handle_height_range(&believed);
    let candidates: Vec<usize> = truths
        .iter()
        .filter(|t| t.handle_orientation.is_some())
        .filter(|t| (low - 0.3..=high + 0.3).contains(&t.handle_room.z))
        .map(|t| t.index)
        .collect();
    let mut last_error = None;
    for _ in 0..12 {
        let Some(&target) = candidates.get(rng.random_range(0..candidates.len().max(1))) else {
            break;
        };
        let distance = rng.random_range(0.8..2.5);
        let yaw = rng.random_range(-0.6..0.6);
        let lateral = rng.random_range(-0.3..0.3);
        match place_facing(&scene, &truths, target, distance, yaw, lateral, &believed) {
            Ok(mut placement) => {
                // Aim near the handle, not at it: fronts cut by the border, the target off centre.
                placement.joints.head_pan += rng.random_range(-0.25..0.25);
                placement.joints.head_tilt += rng.random_range(-0.15..0.15);
                let settings = RenderSettings {
                    exposure: rng.random_range(0.7..1.35),
                    ..RenderSettings::default()
                };
                return Ok(render_view(
                    &scene,
                    &joints,
                    &placement,
                    &true_model,
                    &intrinsics,
                    &SensorNoise::REALISTIC,
                    &settings,
                    seed,
                    Some(target),
                ));
            }
            Err(e) => last_error = Some(e),
        }
    }
    Err(last_error.unwrap_or_else(|| Error::Infeasible {
        what: format!("a dataset view from seed {seed}"),
        why: "the room has no front with a handle within reach".into(),
    }))
}

/// The view's images (upright) and annotations, image id `id`, files named after it.
fn annotate(
    view: &View,
    id: u64,
    seed: u64,
    first_annotation: u64,
) -> Result<(CocoImage, Vec<CocoAnnotation>)> {
    let (w, h) = (view.rendered.width, view.rendered.height);
    // Upright: width and height swap.
    let (uw, uh) = (h, w);
    let image = CocoImage {
        id,
        file_name: format!("rgb/{id:07}.png"),
        width: uw,
        height: uh,
        depth_file: format!("depth/{id:07}.png"),
        intrinsics: view.intrinsics.clone(),
        seed,
    };
    let mut annotations = Vec::new();
    for object in &view.labels.objects {
        let Some(category_id) = category_id(object.kind) else {
            continue;
        };
        let mask = upright(&decode_rle(&object.mask_rle, &object.id)?, w, h, 1);
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        let mut area = 0usize;
        for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
            let (x, y) = (i % uw, i / uw);
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            area += 1;
        }
        let (u, v) = upright_from_raw(object.handle_px[0], object.handle_px[1], h);
        if area == 0 || !(0.0..uw as f64).contains(&u) || !(0.0..uh as f64).contains(&v) {
            continue;
        }
        annotations.push(CocoAnnotation {
            id: first_annotation + annotations.len() as u64,
            image_id: id,
            category_id,
            segmentation: encode_rle(&mask, uw, uh),
            area: area as f64,
            bbox: [
                x0 as f64,
                y0 as f64,
                (x1 - x0 + 1) as f64,
                (y1 - y0 + 1) as f64,
            ],
            iscrowd: 0,
            keypoints: [u, v, if object.handle_visible { 2.0 } else { 1.0 }],
            num_keypoints: 1,
            handle_orientation: object.handle_orientation,
            truth: CocoTruth {
                handle_camera: object.handle_camera,
                normal_camera: object.normal_camera,
                axis_camera: object.axis_camera.as_ref().map(|a| [a.point, a.direction]),
                radius: object.radius,
            },
            front: object.id.clone(),
        });
    }
    Ok((image, annotations))
}

/// Renders `n` views from `seed` into `out` (`rgb/`, `depth/`, `annotations.json`); `progress`
/// is called after each view. Views render in parallel; the files do not depend on the thread
/// count.
pub fn write_dataset(
    n: usize,
    seed: u64,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<CocoDataset> {
    let last = seed
        .checked_add(n as u64)
        .ok_or_else(|| Error::invalid("dataset seed", format!("{seed} + {n} overflows")))?;
    if seed < EVALUATION_SEEDS_FROM && last > EVALUATION_SEEDS_FROM {
        return Err(Error::invalid(
            "dataset seeds",
            format!(
                "{seed}..{last} mixes training seeds with the evaluation seeds from {EVALUATION_SEEDS_FROM}"
            ),
        ));
    }
    for dir in ["rgb", "depth"] {
        std::fs::create_dir_all(out.join(dir)).map_err(|e| Error::io(out.join(dir), e))?;
    }
    use rayon::prelude::*;
    let results: Vec<Result<(CocoImage, Vec<CocoAnnotation>)>> = (0..n as u64)
        .into_par_iter()
        .map(|k| {
            let view = dataset_view(seed + k)?;
            // Ids are unique without coordination: 1,000 annotations per image at most.
            let (image, annotations) = annotate(&view, k, seed + k, k * 1000)?;
            let (w, h) = (view.rendered.width, view.rendered.height);
            write_png_rgb8(
                &out.join(&image.file_name),
                h,
                w,
                &upright(&view.rgb, w, h, 3),
            )?;
            write_png_gray16(
                &out.join(&image.depth_file),
                h,
                w,
                &upright(&view.depth_mm, w, h, 1),
            )?;
            progress();
            Ok((image, annotations))
        })
        .collect();
    let mut dataset = CocoDataset {
        info: CocoInfo {
            version: DATASET_VERSION.into(),
            description: format!("ajar simulated views, seeds {seed}..{last}"),
        },
        images: Vec::with_capacity(n),
        annotations: Vec::new(),
        categories: categories(),
    };
    for r in results {
        let (image, annotations) = r?;
        dataset.images.push(image);
        dataset.annotations.extend(annotations);
    }
    let path = out.join("annotations.json");
    let text =
        serde_json::to_string(&dataset).map_err(|e| Error::invalid("dataset", e.to_string()))?;
    std::fs::write(&path, text).map_err(|e| Error::io(&path, e))?;
    Ok(dataset)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dataset_is_valid_coco_and_deterministic() {
        let dir = std::env::temp_dir().join(format!("ajar-dataset-{}", std::process::id()));
        let a = write_dataset(2, 40, &dir, &|| {}).unwrap();
        let summary = ajar_core::coco::validate(&a, "dataset").unwrap();
        assert_eq!(summary.images, 2);
        assert!(summary.annotations >= 2, "{summary:?}");
        let again = write_dataset(2, 40, &dir.join("again"), &|| {}).unwrap();
        assert_eq!(a, again);
        assert!(dir.join("rgb/0000000.png").is_file() && dir.join("depth/0000001.png").is_file());
        // Keypoints lie in their masks' boxes, in upright pixels.
        for ann in &a.annotations {
            let [x, y, w, h] = ann.bbox;
            let [u, v, _] = ann.keypoints;
            assert!(
                u >= x - 2.0 && u <= x + w + 2.0 && v >= y - 2.0 && v <= y + h + 2.0,
                "{ann:?}"
            );
        }
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn training_and_evaluation_seeds_do_not_mix() {
        let dir = std::env::temp_dir().join("ajar-dataset-mixed");
        let err = write_dataset(10, EVALUATION_SEEDS_FROM - 5, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("evaluation seeds"), "{err}");
    }
}

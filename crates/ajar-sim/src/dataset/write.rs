//! Writing a dataset: `n` views from a seed ([`dataset_view_among`]) as ajar's COCO
//! ([`ajar_core::coco`]): upright PNG colour and 16-bit depth images, one annotation per labelled
//! front (mask as RLE, box, handle keypoint, orientation, the 3-D truth). Views render in
//! parallel; the files do not depend on the thread count. Seeds from [`EVALUATION_SEEDS_FROM`]
//! are reserved for evaluation, and a dataset may not mix the two ranges.

use std::path::Path;

use ajar_core::{
    category_id, dataset_categories, CocoAnnotation, CocoDataset, CocoImage, CocoInfo, CocoTruth,
    DATASET_VERSION,
};
use ajar_core::{decode_rle, encode_rle};
use ajar_core::{Error, Result};
use ajar_image::{upright, upright_from_raw, write_png_gray16, write_png_rgb8};

use super::views::{dataset_view_among, DatasetParams, OBJECT_VIEW_EVERY};
use crate::render::View;
use crate::scene::urdf_in_generated_room;

/// First seed reserved for evaluation data.
pub const EVALUATION_SEEDS_FROM: u64 = 1_000_000;

fn depth_file_name(id: u64) -> String {
    format!("depth/{id:07}.png")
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
        depth_file: Some(depth_file_name(id)),
        intrinsics: Some(view.intrinsics.clone()),
        seed: Some(seed),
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
            segmentation: Some(encode_rle(&mask, uw, uh)),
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
            handle_orientation: Some(object.handle_orientation),
            truth: Some(CocoTruth {
                handle_camera: object.handle_camera,
                normal_camera: object.normal_camera,
                axis_camera: object.axis_camera.as_ref().map(|a| [a.point, a.direction]),
                radius: object.radius,
                visible_fraction: Some(object.visible_fraction),
            }),
            front: Some(object.id.clone()),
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
    write_dataset_among(n, seed, &DatasetParams::default(), out, progress)
}

/// [`write_dataset`] with what `params` asks for ([`dataset_view_among`]): imported URDF
/// objects in one view of five, one kind of room, a share of photos. Each object is imported
/// once first, so a file that does not import fails before any view.
pub fn write_dataset_among(
    n: usize,
    seed: u64,
    params: &DatasetParams,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<CocoDataset> {
    params.validate()?;
    let (objects, environment) = (&params.objects, params.environment);
    for object in objects {
        urdf_in_generated_room(object, seed)?;
    }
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
            let view = dataset_view_among(seed + k, params)?;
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
                &out.join(depth_file_name(k)),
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
            description: {
                let mut text = format!("ajar simulated views, seeds {seed}..{last}");
                if let Some(environment) = environment {
                    text += &format!(", every generated room a {environment:?}").to_lowercase();
                }
                if params.photo_share > 0.0 {
                    text += &format!(", a share {} of views photos", params.photo_share);
                }
                if params.fitted_share > 0.0 {
                    text += &format!(
                        ", a share {} of head views in fitted kitchens",
                        params.fitted_share
                    );
                }
                if !objects.is_empty() {
                    let names: Vec<String> =
                        objects.iter().map(|p| p.display().to_string()).collect();
                    text += &format!(
                        ", imported objects in one view of {OBJECT_VIEW_EVERY}: {}",
                        names.join(", ")
                    );
                }
                text
            },
        },
        images: Vec::with_capacity(n),
        annotations: Vec::new(),
        categories: dataset_categories(),
    };
    for r in results {
        let (image, annotations) = r?;
        dataset.images.push(image);
        dataset.annotations.extend(annotations);
    }
    let path = out.join("annotations.json");
    let text =
        serde_json::to_string(&dataset).map_err(|e| Error::invalid("dataset", e.to_string()))?;
    ajar_core::write_atomic(&path, text)?;
    Ok(dataset)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::randomise::{Aim, DatasetLook};
    use crate::dataset::views::dataset_view;

    #[test]
    fn a_dataset_is_valid_coco_and_deterministic() {
        let dir = std::env::temp_dir().join(format!("ajar-dataset-{}", std::process::id()));
        let a = write_dataset(2, 40, &dir, &|| {}).unwrap();
        let summary = ajar_core::validate_dataset(&a, "dataset").unwrap();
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
    fn imported_objects_are_in_one_view_of_five_drawn_from_their_meshes() {
        let objects =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/objects");
        let objects = vec![
            objects.join("cupboard.urdf"),
            objects.join("partnet_dresser/mobility.urdf"),
        ];
        let dir = std::env::temp_dir().join(format!("ajar-objects-{}", std::process::id()));
        // Seeds 40..46: 40 and 45 show the cupboard and the dresser, in turn.
        let params = DatasetParams {
            objects: objects.clone(),
            ..DatasetParams::default()
        };
        let dataset = write_dataset_among(6, 40, &params, &dir, &|| {}).unwrap();
        let fronts_of = |image: u64| -> Vec<String> {
            dataset
                .annotations
                .iter()
                .filter(|a| a.image_id == dataset.images[image as usize].id)
                .filter_map(|a| a.front.clone())
                .collect()
        };
        assert!(fronts_of(0).iter().all(|f| f.starts_with("cupboard/")));
        assert!(!fronts_of(0).is_empty());
        assert!(fronts_of(5).iter().all(|f| f.starts_with("mobility/")));
        assert!(!fronts_of(5).is_empty());
        assert!(fronts_of(1).iter().all(|f| !f.starts_with("cupboard/")));
        assert!(dataset.info.description.contains("cupboard.urdf"));
        // The object's meshes are what the camera saw.
        let view = dataset_view_among(45, &params).unwrap();
        assert!(view.solids.iter().any(|s| s.mesh.is_some()));
        // A file that does not import fails before any view is drawn.
        let missing = DatasetParams {
            objects: vec![dir.join("none.urdf")],
            ..DatasetParams::default()
        };
        let err = write_dataset_among(1, 41, &missing, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("none.urdf"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_view_with_no_front_is_written_with_no_annotations() {
        let seed = (0..400u64)
            .filter(|&s| DatasetLook::draw(s).aim == Aim::Away)
            .take(12)
            .find(|&s| dataset_view(s).is_ok_and(|v| v.labels.objects.is_empty()))
            .expect("an away view with no front among the first twelve");
        let dir = std::env::temp_dir().join(format!("ajar-dataset-empty-{}", std::process::id()));
        let dataset = write_dataset(1, seed, &dir, &|| {}).unwrap();
        assert_eq!(dataset.images.len(), 1);
        assert!(dataset.annotations.is_empty());
        ajar_core::validate_dataset(&dataset, "dataset").unwrap();
        assert!(dir.join("rgb/0000000.png").is_file() && dir.join("depth/0000000.png").is_file());
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn training_and_evaluation_seeds_do_not_mix() {
        let dir = std::env::temp_dir().join("ajar-dataset-mixed");
        let err = write_dataset(10, EVALUATION_SEEDS_FROM - 5, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("evaluation seeds"), "{err}");
    }
}

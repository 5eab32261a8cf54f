//! The detector's dataset format: COCO instances JSON with ajar's extensions.
//!
//! One `annotations.json` beside `rgb/` (colour PNGs) and `depth/` (16-bit PNGs, mm, 0 = none).
//! Images are upright (the Stretch's raw frames rotated so the world's up is up); every pixel
//! coordinate here is in the upright image. Standard COCO fields (`images`, `annotations` with
//! `segmentation` RLE, `bbox` `[x, y, w, h]`, `area`, `iscrowd`, `keypoints` `[u, v, visibility]`,
//! `categories`) let detectron2 or torchvision train on it; ajar adds per image the depth file and
//! intrinsics, and per annotation the handle orientation and the 3-D ground truth.
//!
//! [`validate`] checks the structure (ids, references, boxes, masks, keypoints, attributes) and
//! names the first fault it finds; reading the image files is the caller's (it needs PNG I/O).

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::mask::{decode_rle, CocoRle};
use crate::{ArticulationKind, CameraIntrinsics, Error, HandleOrientation, Result};

/// Schema version written in `info.version`.
pub const DATASET_VERSION: &str = "ajar-coco-1";

/// The categories, in id order (1-based, as COCO).
pub const CATEGORIES: [ArticulationKind; 3] = [
    ArticulationKind::Drawer,
    ArticulationKind::LeftHinged,
    ArticulationKind::RightHinged,
];

/// The category id of an articulation type, if it is one of [`CATEGORIES`].
pub fn category_id(kind: ArticulationKind) -> Option<u32> {
    CATEGORIES
        .iter()
        .position(|k| *k == kind)
        .map(|i| i as u32 + 1)
}

/// The category name of an articulation type (its snake_case spelling).
pub fn category_name(kind: ArticulationKind) -> &'static str {
    match kind {
        ArticulationKind::Drawer => "drawer",
        ArticulationKind::LeftHinged => "left_hinged",
        ArticulationKind::RightHinged => "right_hinged",
        ArticulationKind::TopHinged => "top_hinged",
        ArticulationKind::BottomHinged => "bottom_hinged",
    }
}

/// `info`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoInfo {
    /// [`DATASET_VERSION`].
    pub version: String,
    /// Who made it and how.
    pub description: String,
}

/// One image.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoImage {
    /// Unique id.
    pub id: u64,
    /// Colour PNG, relative to the dataset folder.
    pub file_name: String,
    /// Upright width (px).
    pub width: usize,
    /// Upright height (px).
    pub height: usize,
    /// Aligned 16-bit depth PNG (mm), relative to the dataset folder.
    pub depth_file: String,
    /// Intrinsics of the raw (unrotated) camera.
    pub intrinsics: CameraIntrinsics,
    /// The seed that made it.
    pub seed: u64,
}

/// An articulation's 3-D ground truth in the camera optical frame (m).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoTruth {
    /// Handle grasp point.
    pub handle_camera: [f64; 3],
    /// Outward normal.
    pub normal_camera: [f64; 3],
    /// Hinge axis point and direction, for doors.
    pub axis_camera: Option<[[f64; 3]; 2]>,
    /// Handle-to-axis distance, for doors.
    pub radius: Option<f64>,
}

/// One instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoAnnotation {
    /// Unique id.
    pub id: u64,
    /// The image it is in.
    pub image_id: u64,
    /// Index into [`CATEGORIES`], 1-based.
    pub category_id: u32,
    /// The visible mask.
    pub segmentation: CocoRle,
    /// Mask pixels.
    pub area: f64,
    /// `[x, y, w, h]` of the mask (px).
    pub bbox: [f64; 4],
    /// 0 (every instance is a single object).
    pub iscrowd: u8,
    /// `[u, v, visibility]` of the handle (visibility 2 = visible, 1 = occluded).
    pub keypoints: [f64; 3],
    /// 1.
    pub num_keypoints: u32,
    /// The handle's orientation.
    pub handle_orientation: HandleOrientation,
    /// 3-D ground truth.
    pub truth: CocoTruth,
    /// The front's id in its scene.
    pub front: String,
}

/// One category.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoCategory {
    /// 1-based id.
    pub id: u32,
    /// `drawer`, `left_hinged`, `right_hinged`.
    pub name: String,
    /// `["handle"]`.
    pub keypoints: Vec<String>,
}

/// A whole dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoDataset {
    /// Version and provenance.
    pub info: CocoInfo,
    /// Images.
    pub images: Vec<CocoImage>,
    /// Instances.
    pub annotations: Vec<CocoAnnotation>,
    /// Categories.
    pub categories: Vec<CocoCategory>,
}

/// The categories as written in a dataset.
pub fn categories() -> Vec<CocoCategory> {
    CATEGORIES
        .iter()
        .enumerate()
        .map(|(i, kind)| CocoCategory {
            id: i as u32 + 1,
            name: category_name(*kind).to_string(),
            keypoints: vec!["handle".into()],
        })
        .collect()
}

/// Counts of a valid dataset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DatasetSummary {
    /// Images.
    pub images: usize,
    /// Instances.
    pub annotations: usize,
    /// Instances per category name.
    pub per_category: Vec<(String, usize)>,
}

/// Checks a dataset's structure; `source` names it in errors.
pub fn validate(dataset: &CocoDataset, source: &str) -> Result<DatasetSummary> {
    let bad = |what: String| Error::invalid(source, what);
    if dataset.info.version != DATASET_VERSION {
        return Err(bad(format!(
            "info.version is {:?}, expected {DATASET_VERSION:?}",
            dataset.info.version
        )));
    }
    let mut category_ids = BTreeSet::new();
    for c in &dataset.categories {
        if !category_ids.insert(c.id) {
            return Err(bad(format!("category id {} appears twice", c.id)));
        }
    }
    let mut images = std::collections::BTreeMap::new();
    for (k, image) in dataset.images.iter().enumerate() {
        if image.width == 0 || image.height == 0 {
            return Err(bad(format!("images[{k}] (id {}) has no pixels", image.id)));
        }
        if images.insert(image.id, image).is_some() {
            return Err(bad(format!("image id {} appears twice", image.id)));
        }
        image
            .intrinsics
            .validate(&format!("{source}: images[{k}].intrinsics"))?;
    }
    let mut ids = BTreeSet::new();
    let mut per_category = vec![0usize; dataset.categories.len()];
    for (k, a) in dataset.annotations.iter().enumerate() {
        let at = |what: String| bad(format!("annotations[{k}] (id {}): {what}", a.id));
        if !ids.insert(a.id) {
            return Err(at("the id appears twice".into()));
        }
        let image = images
            .get(&a.image_id)
            .ok_or_else(|| at(format!("image_id {} is not an image", a.image_id)))?;
        let category = dataset
            .categories
            .iter()
            .position(|c| c.id == a.category_id)
            .ok_or_else(|| at(format!("category_id {} is not a category", a.category_id)))?;
        per_category[category] += 1;
        if a.segmentation.size != [image.height, image.width] {
            return Err(at(format!(
                "segmentation size {:?} is not the image's [{}, {}]",
                a.segmentation.size, image.height, image.width
            )));
        }
        let mask = decode_rle(&a.segmentation, &format!("annotations[{k}].segmentation"))
            .map_err(|e| e.within(source))?;
        let area = mask.iter().filter(|&&m| m).count();
        if area == 0 || (area as f64 - a.area).abs() > 0.5 {
            return Err(at(format!(
                "area {} does not match the mask's {area} pixels",
                a.area
            )));
        }
        let [x, y, w, h] = a.bbox;
        let inside = x >= 0.0
            && y >= 0.0
            && w > 0.0
            && h > 0.0
            && x + w <= image.width as f64 + 1e-6
            && y + h <= image.height as f64 + 1e-6;
        if !inside || a.bbox.iter().any(|v| !v.is_finite()) {
            return Err(at(format!(
                "bbox {:?} is not a box inside the {}x{} image",
                a.bbox, image.width, image.height
            )));
        }
        let [u, v, visibility] = a.keypoints;
        if !(0.0..image.width as f64).contains(&u)
            || !(0.0..image.height as f64).contains(&v)
            || !(visibility == 1.0 || visibility == 2.0)
        {
            return Err(at(format!(
                "keypoints {:?} are not [u, v, 1 or 2] inside the image",
                a.keypoints
            )));
        }
        let t = &a.truth;
        let finite = t
            .handle_camera
            .iter()
            .chain(t.normal_camera.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(at("truth has a non-finite number".into()));
        }
    }
    Ok(DatasetSummary {
        images: dataset.images.len(),
        annotations: dataset.annotations.len(),
        per_category: dataset
            .categories
            .iter()
            .zip(per_category)
            .map(|(c, n)| (c.name.clone(), n))
            .collect(),
    })
}

//! The detector's dataset format: COCO instances JSON with ajar's extensions.
//!
//! One `annotations.json` beside `rgb/` (colour PNGs) and `depth/` (16-bit PNGs, mm, 0 = none).
//! Images are upright (the Stretch's raw frames rotated so the world's up is up); every pixel
//! coordinate here is in the upright image. Standard COCO fields (`images`, `annotations` with
//! `segmentation` RLE, `bbox` `[x, y, w, h]`, `area`, `iscrowd`, `keypoints` `[u, v, visibility]`,
//! `categories`) let detectron2 or torchvision train on it; ajar adds per image the depth file and
//! intrinsics, and per annotation the handle orientation and the 3-D ground truth.
//!
//! Version 2 (`ajar-coco-2`) also holds what real, partly labelled photographs give: an image
//! may lack depth, intrinsics and a seed; an annotation may lack a mask (boxes only), a handle
//! (`keypoints` visibility 0), a handle orientation and 3-D truth; and two categories beyond the
//! articulation types mark a front of unknown type ([`FRONT_OF_UNKNOWN_TYPE`], e.g. DoorDetect's
//! `cabinet_door`) and something that looks like a front but is not one ([`NOT_A_FRONT`]: room
//! doors, refrigerator doors). Training uses of each annotation only what it has. Version 1
//! files (every field present) read as they are.
//!
//! [`validate_dataset`] checks the structure (ids, references, boxes, masks, keypoints, attributes) and
//! names the first fault it finds; reading the image files is the caller's (it needs PNG I/O).

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::mask::{rle_area, CocoRle};
use crate::{ArticulationKind, CameraIntrinsics, Error, HandleOrientation, Result};

/// Schema version written in `info.version`.
pub const DATASET_VERSION: &str = "ajar-coco-2";

/// Versions this code reads (version 1 is version 2 with every optional field present).
pub const READABLE_VERSIONS: [&str; 2] = ["ajar-coco-1", DATASET_VERSION];

/// Category id of a front whose articulation type is not known (a box from a vocabulary that
/// does not tell drawers from doors).
pub const FRONT_OF_UNKNOWN_TYPE: u32 = 4;

/// Category id of something that looks like a front but is not one (room doors, appliance
/// doors): a hard negative.
pub const NOT_A_FRONT: u32 = 5;

/// Names of [`FRONT_OF_UNKNOWN_TYPE`] and [`NOT_A_FRONT`] in `categories`.
pub const FRONT_OF_UNKNOWN_TYPE_NAME: &str = "front";
/// See [`FRONT_OF_UNKNOWN_TYPE_NAME`].
pub const NOT_A_FRONT_NAME: &str = "not_a_front";

/// The categories, in id order (1-based, as COCO).
pub const FRONT_CATEGORIES: [ArticulationKind; 3] = [
    ArticulationKind::Drawer,
    ArticulationKind::LeftHinged,
    ArticulationKind::RightHinged,
];

/// The category id of an articulation type, if it is one of [`FRONT_CATEGORIES`].
pub fn category_id(kind: ArticulationKind) -> Option<u32> {
    FRONT_CATEGORIES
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
    /// Colour image (PNG or JPEG), relative to the dataset folder or absolute (an imported
    /// dataset refers to the photos where they lie).
    pub file_name: String,
    /// Upright width (px).
    pub width: usize,
    /// Upright height (px).
    pub height: usize,
    /// Aligned 16-bit depth PNG (mm), relative to the dataset folder; `None` for a colour photo.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_file: Option<String>,
    /// Intrinsics of the raw (unrotated) camera, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub intrinsics: Option<CameraIntrinsics>,
    /// The seed that made a simulated view; `None` for a real photograph.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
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
    /// The share of the front's face in view: visible panel pixels over the pixels the face
    /// would cover unoccluded and uncropped by the image's edges (absent in datasets written
    /// before it came).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub visible_fraction: Option<f64>,
}

/// One instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CocoAnnotation {
    /// Unique id.
    pub id: u64,
    /// The image it is in.
    pub image_id: u64,
    /// Index into [`FRONT_CATEGORIES`], 1-based, or [`FRONT_OF_UNKNOWN_TYPE`] or [`NOT_A_FRONT`].
    pub category_id: u32,
    /// The visible mask; `None` where only a box is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub segmentation: Option<CocoRle>,
    /// Mask pixels (the box's area where there is no mask).
    pub area: f64,
    /// `[x, y, w, h]` of the mask, or the labelled box (px).
    pub bbox: [f64; 4],
    /// 0 (every instance is a single object).
    #[serde(default)]
    pub iscrowd: u8,
    /// `[u, v, visibility]` of the handle (visibility 2 = visible, 1 = occluded, 0 = no handle
    /// labelled: `u` and `v` are then 0).
    #[serde(default)]
    pub keypoints: [f64; 3],
    /// Labelled keypoints (0 or 1).
    #[serde(default)]
    pub num_keypoints: u32,
    /// The handle's orientation; `None` where it is not labelled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub handle_orientation: Option<HandleOrientation>,
    /// 3-D ground truth (simulated views only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub truth: Option<CocoTruth>,
    /// The front's id in its scene (simulated views only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub front: Option<String>,
}

impl CocoAnnotation {
    /// The articulation type, for categories 1-3.
    pub fn kind(&self) -> Option<ArticulationKind> {
        FRONT_CATEGORIES
            .get((self.category_id as usize).wrapping_sub(1))
            .copied()
    }

    /// Whether this marks a front (of known or unknown type), not a hard negative.
    pub fn is_front(&self) -> bool {
        self.kind().is_some() || self.category_id == FRONT_OF_UNKNOWN_TYPE
    }

    /// The handle keypoint `[u, v]`, where one is labelled.
    pub fn handle(&self) -> Option<[f64; 2]> {
        (self.keypoints[2] > 0.0).then_some([self.keypoints[0], self.keypoints[1]])
    }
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

/// The two categories beyond the articulation types ([`FRONT_OF_UNKNOWN_TYPE`], [`NOT_A_FRONT`]).
pub fn extra_categories() -> Vec<CocoCategory> {
    vec![
        CocoCategory {
            id: FRONT_OF_UNKNOWN_TYPE,
            name: FRONT_OF_UNKNOWN_TYPE_NAME.into(),
            keypoints: vec!["handle".into()],
        },
        CocoCategory {
            id: NOT_A_FRONT,
            name: NOT_A_FRONT_NAME.into(),
            keypoints: vec![],
        },
    ]
}

/// The name a category id must carry in this schema.
pub fn expected_category_name(id: u32) -> Option<&'static str> {
    match id {
        FRONT_OF_UNKNOWN_TYPE => Some(FRONT_OF_UNKNOWN_TYPE_NAME),
        NOT_A_FRONT => Some(NOT_A_FRONT_NAME),
        _ => FRONT_CATEGORIES
            .get((id as usize).wrapping_sub(1))
            .map(|k| category_name(*k)),
    }
}

/// The categories as written in a dataset.
pub fn dataset_categories() -> Vec<CocoCategory> {
    FRONT_CATEGORIES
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

/// The most annotations one image may have: each decodes to a full-image mask when it is
/// checked or trained on, and a photo holds tens of fronts and handles.
pub const MAX_ANNOTATIONS_PER_IMAGE: usize = 1_000;

/// Checks a dataset's structure; `source` names it in errors.
pub fn validate_dataset(dataset: &CocoDataset, source: &str) -> Result<DatasetSummary> {
    let bad = |what: String| Error::invalid(source, what);
    if !READABLE_VERSIONS.contains(&dataset.info.version.as_str()) {
        return Err(bad(format!(
            "info.version is {:?}, expected one of {READABLE_VERSIONS:?}",
            dataset.info.version
        )));
    }
    let mut category_ids = BTreeSet::new();
    for c in &dataset.categories {
        if !category_ids.insert(c.id) {
            return Err(bad(format!("category id {} appears twice", c.id)));
        }
        match expected_category_name(c.id) {
            Some(name) if name == c.name => {}
            Some(name) => {
                return Err(bad(format!(
                    "category {} is named {:?}; in this schema id {} is {name:?}",
                    c.id, c.name, c.id
                )))
            }
            None => {
                return Err(bad(format!(
                    "category id {} ({:?}) is not one of this schema's ids 1-5",
                    c.id, c.name
                )))
            }
        }
    }
    let mut images = std::collections::BTreeMap::new();
    for (k, image) in dataset.images.iter().enumerate() {
        if image.width == 0 || image.height == 0 {
            return Err(bad(format!("images[{k}] (id {}) has no pixels", image.id)));
        }
        if image.width > crate::MAX_IMAGE_SIDE || image.height > crate::MAX_IMAGE_SIDE {
            return Err(bad(format!(
                "images[{k}] (id {}) is {}x{}, over the limit of {} px on a side",
                image.id,
                image.width,
                image.height,
                crate::MAX_IMAGE_SIDE
            )));
        }
        if images.insert(image.id, image).is_some() {
            return Err(bad(format!("image id {} appears twice", image.id)));
        }
        if let Some(intrinsics) = &image.intrinsics {
            intrinsics.validate(&format!("{source}: images[{k}].intrinsics"))?;
        }
    }
    let mut ids = BTreeSet::new();
    let mut per_category = vec![0usize; dataset.categories.len()];
    let mut per_image = std::collections::HashMap::new();
    for (k, a) in dataset.annotations.iter().enumerate() {
        let at = |what: String| bad(format!("annotations[{k}] (id {}): {what}", a.id));
        if !ids.insert(a.id) {
            return Err(at("the id appears twice".into()));
        }
        let image = images
            .get(&a.image_id)
            .ok_or_else(|| at(format!("image_id {} is not an image", a.image_id)))?;
        let count = per_image.entry(a.image_id).or_insert(0usize);
        *count += 1;
        if *count > MAX_ANNOTATIONS_PER_IMAGE {
            return Err(at(format!(
                "image {} has more than the {MAX_ANNOTATIONS_PER_IMAGE} annotations an image may have",
                a.image_id
            )));
        }
        // Training decodes every mask of an image at once.
        if count.saturating_mul(image.width * image.height) > crate::MAX_MASK_PIXELS {
            return Err(at(format!(
                "image {} has {count} annotations of {}x{} px: more than the {} mask pixels an image may decode to",
                a.image_id,
                image.width,
                image.height,
                crate::MAX_MASK_PIXELS
            )));
        }
        let category = dataset
            .categories
            .iter()
            .position(|c| c.id == a.category_id)
            .ok_or_else(|| at(format!("category_id {} is not a category", a.category_id)))?;
        per_category[category] += 1;
        if let Some(segmentation) = &a.segmentation {
            if segmentation.size != [image.height, image.width] {
                return Err(at(format!(
                    "segmentation size {:?} is not the image's [{}, {}]",
                    segmentation.size, image.height, image.width
                )));
            }
            let area = rle_area(segmentation, &format!("annotations[{k}].segmentation"))
                .map_err(|e| e.within(source))?;
            if area == 0 || (area as f64 - a.area).abs() > 0.5 {
                return Err(at(format!(
                    "area {} does not match the mask's {area} pixels",
                    a.area
                )));
            }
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
        let labelled = visibility == 1.0 || visibility == 2.0;
        if labelled
            && !((0.0..image.width as f64).contains(&u) && (0.0..image.height as f64).contains(&v))
        {
            return Err(at(format!(
                "keypoints {:?}: the handle lies outside the {}x{} image",
                a.keypoints, image.width, image.height
            )));
        }
        if !(labelled || a.keypoints == [0.0; 3]) {
            return Err(at(format!(
                "keypoints {:?} are neither [u, v, 1 or 2] nor [0, 0, 0] (no handle)",
                a.keypoints
            )));
        }
        if a.category_id == NOT_A_FRONT && (labelled || a.handle_orientation.is_some()) {
            return Err(at(
                "a not_a_front annotation cannot carry a handle or its orientation".into(),
            ));
        }
        if let Some(t) = &a.truth {
            let finite = t
                .handle_camera
                .iter()
                .chain(t.normal_camera.iter())
                .all(|v| v.is_finite());
            if !finite {
                return Err(at("truth has a non-finite number".into()));
            }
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

//! Importing labels made elsewhere: COCO instance annotations as CVAT, Label Studio or a
//! converter export them, turned into ajar's dataset schema ([`ajar_core::coco`], version 2).
//!
//! [`import_coco`] reads the foreign file, maps its categories by name onto ours
//! ([`CategoryMap`]: `drawer`, `left_hinged`, `right_hinged` are ours by default; other names
//! must be mapped to an articulation type, `front` (a front of unknown type), `not_a_front` (a
//! hard negative), `handle` or `ignore`), and converts each instance:
//!
//! - segmentation: polygons (one or several per instance, rasterised by the even-odd rule at pixel
//!   centres, the polygons' masks joined), uncompressed RLE (`counts` list), pycocotools'
//!   compressed RLE string, or nothing (box only). A polygon that covers no pixel centre leaves
//!   the instance box-only (counted in the summary).
//! - `bbox`: kept as labelled; a box overhanging the image by up to [`BOX_TOLERANCE_PX`] is
//!   clipped, a worse one refused. The same tolerance applies to handle keypoints.
//! - one keypoint, the handle (`[u, v, visibility]`; visibility 0 = none), and
//!   `attributes.handle_orientation` (`horizontal`, `vertical`, `knob`).
//! - boxes of a category mapped to `handle` are not instances: each gives the handle point (box
//!   centre) and orientation (width / height >= 1.5 horizontal, <= 1 / 1.5 vertical, else knob)
//!   to the smallest front box that contains its centre and has no handle yet (in annotation
//!   order); handles that find no such front are counted, not lost silently.
//!
//! Images are not copied: `file_name` becomes the absolute path of the photo (checked to exist,
//! to be a PNG or JPEG and to have the declared size, from its header). Images have no depth,
//! intrinsics or seed. Every fault is an error naming the file and what is wrong.
//!
//! Not for: keypoint skeletons beyond the handle, crowd regions (`iscrowd` 1 is skipped and
//! counted), video tracks, or reading image pixels (only headers).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use ajar_core::encode_rle;
use ajar_core::{
    CocoAnnotation, CocoDataset, CocoImage, CocoInfo, DATASET_VERSION, FRONT_OF_UNKNOWN_TYPE,
    FRONT_OF_UNKNOWN_TYPE_NAME, NOT_A_FRONT, NOT_A_FRONT_NAME,
};

mod kind_from_handle;
mod masks;
use ajar_core::{ArticulationKind, Error, HandleOrientation, Result};
pub use kind_from_handle::{infer_kinds_from_handles, kind_from_handle, KindInference};
use masks::segmentation_mask;

/// How far (px) a box or keypoint may overhang the image and still be clipped into it.
pub(crate) const BOX_TOLERANCE_PX: f64 = 2.0;

/// Handle box width / height at or above which the handle is horizontal (at or below its
/// inverse vertical; between the two a knob).
pub(crate) const HANDLE_ASPECT: f64 = 1.5;

/// What a foreign category becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// A front of this articulation type (drawer, left- or right-hinged).
    Kind(ArticulationKind),
    /// A front of unknown type.
    Front,
    /// Something that looks like a front but is not one.
    NotAFront,
    /// A handle box, giving its front the handle point and orientation.
    Handle,
    /// Left out.
    Ignore,
}

impl Target {
    /// Parses `drawer|left_hinged|right_hinged|front|not_a_front|handle|ignore`.
    pub fn parse(name: &str) -> Option<Target> {
        Some(match name {
            "drawer" => Target::Kind(ArticulationKind::Drawer),
            "left_hinged" => Target::Kind(ArticulationKind::LeftHinged),
            "right_hinged" => Target::Kind(ArticulationKind::RightHinged),
            FRONT_OF_UNKNOWN_TYPE_NAME => Target::Front,
            NOT_A_FRONT_NAME => Target::NotAFront,
            "handle" => Target::Handle,
            "ignore" => Target::Ignore,
            _ => return None,
        })
    }

    /// The category id in ajar's schema, for targets that are instances.
    fn category_id(self) -> Option<u32> {
        match self {
            Target::Kind(kind) => ajar_core::category_id(kind),
            Target::Front => Some(FRONT_OF_UNKNOWN_TYPE),
            Target::NotAFront => Some(NOT_A_FRONT),
            Target::Handle | Target::Ignore => None,
        }
    }
}

/// Foreign category names and what they become; names of ours (`drawer`, `left_hinged`,
/// `right_hinged`, `front`, `not_a_front`) map to themselves unless mapped otherwise.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CategoryMap {
    /// Explicit entries (`--map FROM=TO,...`).
    pub entries: BTreeMap<String, Target>,
}

impl CategoryMap {
    /// Parses `FROM=TO,FROM=TO` (spaces around names allowed); `flag` names it in errors.
    pub fn parse(text: &str, flag: &str) -> Result<CategoryMap> {
        let mut entries = BTreeMap::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let Some((from, to)) = item.split_once('=') else {
                return Err(Error::invalid(
                    flag,
                    format!("{item:?} is not FROM=TO (e.g. cabinet_door=front)"),
                ));
            };
            let (from, to) = (from.trim(), to.trim());
            let target = Target::parse(to).ok_or_else(|| {
                Error::invalid(
                    flag,
                    format!(
                        "{item:?}: {to:?} is not one of drawer, left_hinged, right_hinged, \
                         front, not_a_front, handle, ignore"
                    ),
                )
            })?;
            if from.is_empty() {
                return Err(Error::invalid(
                    flag,
                    format!("{item:?} has no category name"),
                ));
            }
            if entries.insert(from.to_string(), target).is_some() {
                return Err(Error::invalid(flag, format!("{from:?} is mapped twice")));
            }
        }
        Ok(CategoryMap { entries })
    }

    /// What `name` becomes, if anything decides it.
    pub fn target(&self, name: &str) -> Option<Target> {
        self.entries.get(name).copied().or_else(|| match name {
            "drawer"
            | "left_hinged"
            | "right_hinged"
            | FRONT_OF_UNKNOWN_TYPE_NAME
            | NOT_A_FRONT_NAME => Target::parse(name),
            _ => None,
        })
    }
}

/// What an import found.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ImportSummary {
    /// Images.
    pub images: usize,
    /// Images without any front (negatives; they may hold `not_a_front` boxes).
    pub images_without_fronts: usize,
    /// Fronts (known or unknown type).
    pub fronts: usize,
    /// Fronts per category name (`drawer`, `left_hinged`, `right_hinged`, `front`).
    pub fronts_per_category: BTreeMap<String, usize>,
    /// Fronts with a mask (the rest are boxes only).
    pub fronts_with_mask: usize,
    /// `not_a_front` instances.
    pub negatives: usize,
    /// Fronts with a handle, labelled as a keypoint or from a handle box.
    pub fronts_with_handle: usize,
    /// Fronts by handle orientation (`horizontal`, `vertical`, `knob`, `unknown`).
    pub handle_orientations: BTreeMap<String, usize>,
    /// Handle boxes (categories mapped to `handle`).
    pub handle_boxes: usize,
    /// Handle boxes that gave a front its handle.
    pub handles_assigned: usize,
    /// Handle boxes inside no front without a handle.
    pub handles_unassigned: usize,
    /// Boxes clipped to the image (they overhung it by at most [`BOX_TOLERANCE_PX`]).
    pub boxes_clipped: usize,
    /// Instances whose polygons covered no pixel centre, kept as boxes.
    pub empty_masks: usize,
    /// Annotations left out (`ignore` categories, crowd regions).
    pub ignored: usize,
    /// Handles labelled on `not_a_front` instances, dropped (the schema gives negatives none).
    pub negative_handles_dropped: usize,
    /// `--map` names that no category carries.
    pub unused_map_entries: Vec<String>,
}

#[derive(Deserialize)]
struct InFile {
    #[serde(default)]
    images: Vec<InImage>,
    #[serde(default)]
    annotations: Vec<InAnnotation>,
    #[serde(default)]
    categories: Vec<InCategory>,
}

#[derive(Deserialize)]
struct InImage {
    id: u64,
    file_name: String,
    width: usize,
    height: usize,
}

#[derive(Deserialize)]
struct InCategory {
    id: u64,
    name: String,
    #[serde(default)]
    keypoints: Vec<String>,
}

#[derive(Deserialize)]
struct InAnnotation {
    id: u64,
    image_id: u64,
    category_id: u64,
    bbox: [f64; 4],
    #[serde(default)]
    segmentation: Value,
    #[serde(default)]
    keypoints: Vec<f64>,
    #[serde(default)]
    iscrowd: u8,
    #[serde(default)]
    attributes: Value,
    #[serde(default)]
    handle_orientation: Value,
}

fn orientation_from_box(w: f64, h: f64) -> HandleOrientation {
    let aspect = w / h;
    if aspect >= HANDLE_ASPECT {
        HandleOrientation::Horizontal
    } else if aspect <= 1.0 / HANDLE_ASPECT {
        HandleOrientation::Vertical
    } else {
        HandleOrientation::Knob
    }
}

fn orientation_name(o: Option<HandleOrientation>) -> &'static str {
    match o {
        Some(HandleOrientation::Horizontal) => "horizontal",
        Some(HandleOrientation::Vertical) => "vertical",
        Some(HandleOrientation::Knob) => "knob",
        None => "unknown",
    }
}

fn parse_orientation(
    value: &Value,
    at: &dyn Fn(String) -> Error,
) -> Result<Option<HandleOrientation>> {
    match value {
        Value::Null => Ok(None),
        Value::String(s) if s.is_empty() => Ok(None),
        Value::String(s) => match s.trim().to_ascii_lowercase().as_str() {
            "horizontal" => Ok(Some(HandleOrientation::Horizontal)),
            "vertical" => Ok(Some(HandleOrientation::Vertical)),
            "knob" => Ok(Some(HandleOrientation::Knob)),
            _ => Err(at(format!(
                "handle_orientation {s:?} is not horizontal, vertical or knob"
            ))),
        },
        other => Err(at(format!(
            "handle_orientation {other} is not horizontal, vertical or knob"
        ))),
    }
}

/// A front waiting for handle boxes: its index among the output annotations and its box.
struct Open {
    index: usize,
    bbox: [f64; 4],
}

/// Each foreign category's target and the place of the handle among its keypoints.
fn map_categories(
    categories: &[InCategory],
    map: &CategoryMap,
    bad: &dyn Fn(String) -> Error,
) -> Result<BTreeMap<u64, (Target, Option<usize>)>> {
    let mut targets: BTreeMap<u64, (Target, Option<usize>)> = BTreeMap::new();
    let mut unknown = Vec::new();
    for c in categories {
        let Some(target) = map.target(&c.name) else {
            unknown.push(c.name.clone());
            continue;
        };
        // The handle's place in a category's keypoints (the only one when unnamed).
        let handle = if c.keypoints.is_empty() {
            Some(0)
        } else {
            c.keypoints.iter().position(|k| k == "handle")
        };
        if targets.insert(c.id, (target, handle)).is_some() {
            return Err(bad(format!("category id {} appears twice", c.id)));
        }
    }
    if !unknown.is_empty() {
        let example: Vec<String> = unknown.iter().map(|n| format!("{n}=TARGET")).collect();
        return Err(bad(format!(
            "unknown categories {unknown:?}: ours are drawer, left_hinged, right_hinged, front, \
             not_a_front; map the others with --map, e.g. --map {} (targets: drawer, \
             left_hinged, right_hinged, front, not_a_front, handle, ignore)",
            example.join(",")
        )));
    }
    Ok(targets)
}

/// The images, checked against their files' headers, and each id's index.
fn import_images(
    in_images: &[InImage],
    images_dir: &Path,
    images: &Path,
    source: &str,
) -> Result<(Vec<CocoImage>, BTreeMap<u64, usize>)> {
    let bad = |what: String| Error::invalid(source, what);
    let mut out_images = Vec::with_capacity(in_images.len());
    let mut index_of = BTreeMap::new();
    for (k, image) in in_images.iter().enumerate() {
        let at = |what: String| bad(format!("images[{k}] (id {}): {what}", image.id));
        if index_of.insert(image.id, k).is_some() {
            return Err(at("the id appears twice".into()));
        }
        if image.width == 0 || image.height == 0 {
            return Err(at(format!(
                "{}x{} has no pixels",
                image.width, image.height
            )));
        }
        let path = images_dir.join(&image.file_name);
        if !path.is_file() {
            return Err(at(format!(
                "image file {} is missing (file_name {:?} under --images {})",
                path.display(),
                image.file_name,
                images.display()
            )));
        }
        let (w, h) = ajar_image::image_size(&path).map_err(|e| e.within(source))?;
        if (w, h) != (image.width, image.height) {
            return Err(at(format!(
                "{} is {w}x{h}, but the annotations say {}x{}",
                path.display(),
                image.width,
                image.height
            )));
        }
        if w > ajar_image::MAX_SIDE || h > ajar_image::MAX_SIDE {
            return Err(at(format!(
                "{} is {w}x{h}, over the limit of {} px on a side",
                path.display(),
                ajar_image::MAX_SIDE
            )));
        }
        let file_name = path
            .to_str()
            .ok_or_else(|| at(format!("{} is not a UTF-8 path", path.display())))?
            .to_string();
        out_images.push(CocoImage {
            id: image.id,
            file_name,
            width: w,
            height: h,
            depth_file: None,
            intrinsics: None,
            seed: None,
        });
    }

    Ok((out_images, index_of))
}

/// The handle keypoint `[u, v, visibility]` from a foreign keypoint list (`[0, 0, 0]`: none).
fn handle_keypoint(
    values: &[f64],
    handle_slot: Option<usize>,
    image: &CocoImage,
    at: &dyn Fn(String) -> Error,
) -> Result<[f64; 3]> {
    let (width, height) = (image.width as f64, image.height as f64);
    let mut keypoints = [0.0; 3];
    if !values.is_empty() {
        if !values.len().is_multiple_of(3) || values.iter().any(|v| !v.is_finite()) {
            return Err(at(format!(
                "keypoints {:?} are not [u, v, visibility] triples",
                values
            )));
        }
        let Some(slot) = handle_slot else {
            return Err(at(
                "its category's keypoints have none named \"handle\"".into()
            ));
        };
        let Some(&[u, v, visibility]) = values.get(3 * slot..3 * slot + 3) else {
            return Err(at(format!(
                "keypoints {:?} have no triple for the handle (keypoint {slot})",
                values
            )));
        };
        if visibility > 0.0 {
            let out = (-u).max(-v).max(u - width).max(v - height);
            if out > BOX_TOLERANCE_PX || !(visibility == 1.0 || visibility == 2.0) {
                return Err(at(format!(
                    "keypoint [{u}, {v}, {visibility}] lies outside the {}x{} image (or its \
                     visibility is not 0, 1 or 2)",
                    image.width, image.height
                )));
            }
            // On or just past the border: the last pixel.
            let u = u.clamp(0.0, width - 0.5);
            let v = v.clamp(0.0, height - 0.5);
            keypoints = [u, v, visibility];
        }
    }
    Ok(keypoints)
}

/// Gives each handle box to the smallest front without a handle that contains its centre.
fn assign_handles(
    handle_boxes: &BTreeMap<u64, Vec<[f64; 4]>>,
    open: &mut BTreeMap<u64, Vec<Open>>,
    annotations: &mut [CocoAnnotation],
    summary: &mut ImportSummary,
) {
    for (image_id, boxes) in handle_boxes {
        let fronts = open.entry(*image_id).or_default();
        for [x, y, w, h] in boxes {
            let (cx, cy) = (x + w / 2.0, y + h / 2.0);
            let best = fronts
                .iter()
                .enumerate()
                .filter(|(_, f)| {
                    let [fx, fy, fw, fh] = f.bbox;
                    (fx..=fx + fw).contains(&cx) && (fy..=fy + fh).contains(&cy)
                })
                .min_by(|a, b| (a.1.bbox[2] * a.1.bbox[3]).total_cmp(&(b.1.bbox[2] * b.1.bbox[3])))
                .map(|(i, _)| i);
            let Some(i) = best else {
                summary.handles_unassigned += 1;
                continue;
            };
            let front = fronts.swap_remove(i);
            let a = &mut annotations[front.index];
            a.keypoints = [cx, cy, 2.0];
            a.num_keypoints = 1;
            if a.handle_orientation.is_none() {
                a.handle_orientation = Some(orientation_from_box(*w, *h));
            }
            summary.handles_assigned += 1;
        }
    }
}

/// Fills the summary's counts of images, fronts and negatives.
fn count(annotations: &[CocoAnnotation], images: usize, summary: &mut ImportSummary) {
    let mut with_fronts = BTreeSet::new();
    for a in annotations {
        if a.is_front() {
            with_fronts.insert(a.image_id);
            summary.fronts += 1;
            let name = ajar_core::expected_category_name(a.category_id).unwrap_or("?");
            *summary
                .fronts_per_category
                .entry(name.to_string())
                .or_default() += 1;
            summary.fronts_with_mask += usize::from(a.segmentation.is_some());
            summary.fronts_with_handle += usize::from(a.handle().is_some());
            *summary
                .handle_orientations
                .entry(orientation_name(a.handle_orientation).to_string())
                .or_default() += 1;
        } else {
            summary.negatives += 1;
        }
    }
    summary.images = images;
    summary.images_without_fronts = images - with_fronts.len();
}

/// What the annotations become: ajar's annotations (image by image in input order), the handle
/// boxes per image and the fronts still waiting for one.
#[derive(Default)]
struct Converted {
    annotations: Vec<CocoAnnotation>,
    handle_boxes: BTreeMap<u64, Vec<[f64; 4]>>,
    open: BTreeMap<u64, Vec<Open>>,
}

/// The box `[x, y, w, h]` of `a` in `image`, clipped when it overhangs by at most
/// [`BOX_TOLERANCE_PX`] (counted in the summary), refused when worse or empty.
fn clipped_box(
    a: &InAnnotation,
    image: &CocoImage,
    at: &dyn Fn(String) -> Error,
    summary: &mut ImportSummary,
) -> Result<[f64; 4]> {
    let (width, height) = (image.width as f64, image.height as f64);
    let [x, y, w, h] = a.bbox;
    if a.bbox.iter().any(|v| !v.is_finite()) || w <= 0.0 || h <= 0.0 {
        return Err(at(format!("bbox {:?} is not a box", a.bbox)));
    }
    let overhang = (-x).max(-y).max(x + w - width).max(y + h - height);
    if overhang > BOX_TOLERANCE_PX {
        return Err(at(format!(
            "bbox {:?} lies outside the {}x{} image by {overhang:.1} px (at most \
             {BOX_TOLERANCE_PX} px is clipped)",
            a.bbox, image.width, image.height
        )));
    }
    let (x0, y0) = (x.max(0.0), y.max(0.0));
    let (x1, y1) = ((x + w).min(width), (y + h).min(height));
    if x1 <= x0 || y1 <= y0 {
        return Err(at(format!(
            "bbox {:?} has no area inside the {}x{} image",
            a.bbox, image.width, image.height
        )));
    }
    if overhang > 0.0 {
        summary.boxes_clipped += 1;
    }
    Ok([x0, y0, x1 - x0, y1 - y0])
}

/// The annotation of ajar's category `category_id` that `a` becomes, with its clipped `bbox`:
/// the mask (an empty one leaves it box-only), the handle keypoint and orientation (dropped on
/// a hard negative).
fn instance_annotation(
    a: &InAnnotation,
    category_id: u32,
    bbox: [f64; 4],
    handle_slot: Option<usize>,
    image: &CocoImage,
    at: &dyn Fn(String) -> Error,
    summary: &mut ImportSummary,
) -> Result<CocoAnnotation> {
    let mask = segmentation_mask(&a.segmentation, image.width, image.height, at)?;
    let area_of = |m: &Vec<bool>| m.iter().filter(|&&v| v).count();
    let mask = match mask {
        Some(m) if area_of(&m) == 0 => {
            summary.empty_masks += 1;
            None
        }
        other => other,
    };
    let mut keypoints = handle_keypoint(&a.keypoints, handle_slot, image, at)?;
    let orientation = match &a.attributes {
        Value::Object(attributes) => attributes.get("handle_orientation"),
        _ => None,
    }
    .unwrap_or(&a.handle_orientation);
    let mut handle_orientation = parse_orientation(orientation, at)?;
    if category_id == NOT_A_FRONT && (keypoints[2] > 0.0 || handle_orientation.is_some()) {
        summary.negative_handles_dropped += 1;
        keypoints = [0.0; 3];
        handle_orientation = None;
    }
    let (segmentation, area) = match &mask {
        Some(m) => (
            Some(encode_rle(m, image.width, image.height)),
            area_of(m) as f64,
        ),
        None => (None, bbox[2] * bbox[3]),
    };
    Ok(CocoAnnotation {
        id: a.id,
        image_id: a.image_id,
        category_id,
        segmentation,
        area,
        bbox,
        iscrowd: 0,
        keypoints,
        num_keypoints: u32::from(keypoints[2] > 0.0),
        handle_orientation,
        truth: None,
        front: None,
    })
}

/// Converts the foreign annotations, image by image in input order; handle boxes wait for
/// their image's fronts ([`assign_handles`]).
fn import_annotations(
    in_annotations: &[InAnnotation],
    targets: &BTreeMap<u64, (Target, Option<usize>)>,
    images: &[CocoImage],
    index_of: &BTreeMap<u64, usize>,
    bad: &dyn Fn(String) -> Error,
    summary: &mut ImportSummary,
) -> Result<Converted> {
    let mut out = Converted::default();
    let mut ids = BTreeSet::new();
    for (k, a) in in_annotations.iter().enumerate() {
        let at = |what: String| bad(format!("annotations[{k}] (id {}): {what}", a.id));
        if !ids.insert(a.id) {
            return Err(at("the id appears twice".into()));
        }
        let Some(&image_index) = index_of.get(&a.image_id) else {
            return Err(at(format!("image_id {} is not an image", a.image_id)));
        };
        let image = &images[image_index];
        let Some(&(target, handle_slot)) = targets.get(&a.category_id) else {
            return Err(at(format!(
                "category_id {} is not a category",
                a.category_id
            )));
        };
        if target == Target::Ignore || a.iscrowd != 0 {
            summary.ignored += 1;
            continue;
        }
        let bbox = clipped_box(a, image, &at, summary)?;
        if target == Target::Handle {
            summary.handle_boxes += 1;
            out.handle_boxes.entry(a.image_id).or_default().push(bbox);
            continue;
        }
        let Some(category_id) = target.category_id() else {
            continue;
        };
        let annotation =
            instance_annotation(a, category_id, bbox, handle_slot, image, &at, summary)?;
        if category_id != NOT_A_FRONT && annotation.keypoints[2] == 0.0 {
            out.open.entry(a.image_id).or_default().push(Open {
                index: out.annotations.len(),
                bbox,
            });
        }
        out.annotations.push(annotation);
    }
    Ok(out)
}

/// Reads the COCO file `coco` whose `file_name`s are relative to `images`, and converts it as
/// described in the module documentation. The result is valid by [`ajar_core::validate_dataset`].
pub fn import_coco(
    coco: &Path,
    images: &Path,
    map: &CategoryMap,
) -> Result<(CocoDataset, ImportSummary)> {
    let source = coco.display().to_string();
    let bad = |what: String| Error::invalid(&source, what);
    let text = ajar_core::read_text(coco, ajar_core::MAX_ANNOTATION_BYTES)?;
    let file: InFile =
        serde_json::from_str(&text).map_err(|e| bad(format!("not COCO instances JSON: {e}")))?;
    if file.categories.is_empty() {
        return Err(bad(
            "no categories: a COCO file names its categories in `categories`".into(),
        ));
    }
    let images_dir = std::fs::canonicalize(images).map_err(|e| Error::io(images, e))?;

    let targets = map_categories(&file.categories, map, &bad)?;
    let mut summary = ImportSummary {
        unused_map_entries: map
            .entries
            .keys()
            .filter(|name| !file.categories.iter().any(|c| &c.name == *name))
            .cloned()
            .collect(),
        ..ImportSummary::default()
    };

    let (out_images, index_of) = import_images(&file.images, &images_dir, images, &source)?;
    let Converted {
        mut annotations,
        handle_boxes,
        mut open,
    } = import_annotations(
        &file.annotations,
        &targets,
        &out_images,
        &index_of,
        &bad,
        &mut summary,
    )?;
    assign_handles(&handle_boxes, &mut open, &mut annotations, &mut summary);

    let categories = categories_used(&annotations);

    count(&annotations, out_images.len(), &mut summary);
    let dataset = CocoDataset {
        info: CocoInfo {
            version: DATASET_VERSION.to_string(),
            description: format!(
                "imported by `ajar dataset import` from {} (images in {})",
                coco.display(),
                images_dir.display()
            ),
        },
        images: out_images,
        annotations,
        categories,
    };
    ajar_core::validate_dataset(&dataset, &format!("the import of {source}"))?;
    Ok((dataset, summary))
}

/// The categories `annotations` use, in id order.
pub(crate) fn categories_used(annotations: &[CocoAnnotation]) -> Vec<ajar_core::CocoCategory> {
    let used: BTreeSet<u32> = annotations.iter().map(|a| a.category_id).collect();
    ajar_core::dataset_categories()
        .into_iter()
        .chain(ajar_core::extra_categories())
        .filter(|c| used.contains(&c.id))
        .collect()
}

/// Writes `dir/annotations.json` (creating `dir`).
pub fn write_dataset(dir: &Path, dataset: &CocoDataset) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let path = dir.join("annotations.json");
    let text = serde_json::to_string(dataset)
        .map_err(|e| Error::invalid(path.display().to_string(), e.to_string()))?;
    ajar_core::write_atomic(&path, text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handle_box_shapes_give_orientations() {
        assert_eq!(
            orientation_from_box(30.0, 8.0),
            HandleOrientation::Horizontal
        );
        assert_eq!(orientation_from_box(8.0, 30.0), HandleOrientation::Vertical);
        assert_eq!(orientation_from_box(10.0, 9.0), HandleOrientation::Knob);
        assert_eq!(
            orientation_from_box(15.0, 10.0),
            HandleOrientation::Horizontal
        );
    }

    #[test]
    fn maps_parse_and_refuse_nonsense() {
        let m = CategoryMap::parse(
            "cabinet_door=front, handle=handle,door=not_a_front,refrigerator_door=not_a_front",
            "--map",
        )
        .unwrap();
        assert_eq!(m.target("cabinet_door"), Some(Target::Front));
        assert_eq!(
            m.target("drawer"),
            Some(Target::Kind(ArticulationKind::Drawer))
        );
        assert_eq!(m.target("door"), Some(Target::NotAFront));
        assert_eq!(m.target("sofa"), None);
        for bad in ["x", "a=b", "a=front,a=ignore", "=front"] {
            let err = CategoryMap::parse(bad, "--map").unwrap_err().to_string();
            assert!(err.starts_with("--map"), "{err}");
        }
    }
}

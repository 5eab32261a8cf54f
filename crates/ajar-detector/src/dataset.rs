//! Reading a detector dataset from disk ([`ajar_core::coco`]) and checking it whole: the JSON's
//! structure, and that every image and depth file is there, decodes (colour PNG or JPEG, depth
//! 16-bit PNG) and has the declared size. Works on any dataset of this schema, also one made
//! elsewhere or imported ([`crate::coco_import`]: JPEGs, absolute file names, no depth).
//!
//! Also splits a dataset by image ([`split_dataset`]), so that photos labelled for fine-tuning
//! keep a part back for measuring, and selects the images of one or more datasets that hold a
//! kind of front ([`select_images`]), so that a training mix can draw those views more often
//! with a recorded command rather than a hand-made filter.
//!
//! Not for: converting foreign formats (that is [`crate::coco_import`]).

use std::collections::BTreeSet;
use std::path::Path;

use ajar_core::{validate_dataset, CocoDataset, DatasetSummary};
use ajar_core::{Error, Result};
use ajar_image::{read_image_rgb8, read_png_gray16};
use rand::seq::SliceRandom;
use rand::SeedableRng;

/// Reads `dir/annotations.json`.
pub fn read_dataset(dir: &Path) -> Result<CocoDataset> {
    let path = dir.join("annotations.json");
    let text = ajar_core::read_text(&path, ajar_core::MAX_ANNOTATION_BYTES)?;
    serde_json::from_str(&text)
        .map_err(|e| Error::invalid(path.display().to_string(), e.to_string()))
}

/// Reads and checks the dataset in `dir`. File names are relative to `dir` or absolute.
pub fn check_dataset(dir: &Path) -> Result<DatasetSummary> {
    let dataset = read_dataset(dir)?;
    let source = dir.join("annotations.json").display().to_string();
    let summary = validate_dataset(&dataset, &source)?;
    for image in &dataset.images {
        let rgb = dir.join(&image.file_name);
        let (w, h, _) = read_image_rgb8(&rgb)?;
        let mut files = vec![(rgb, (w, h))];
        if let Some(depth) = &image.depth_file {
            let depth = dir.join(depth);
            let (dw, dh, _) = read_png_gray16(&depth)?;
            files.push((depth, (dw, dh)));
        }
        for (path, (fw, fh)) in files {
            if (fw, fh) != (image.width, image.height) {
                return Err(Error::invalid(
                    path.display().to_string(),
                    format!(
                        "is {fw}x{fh}, but image {} says {}x{}",
                        image.id, image.width, image.height
                    ),
                ));
            }
        }
    }
    Ok(summary)
}

/// Splits the dataset in `dir` by image: `share` of its images (at least one, and at least one
/// left over), drawn with `seed`, go to the first part with their annotations, the rest to the
/// second. File names become absolute, so each part may be written to any folder: images are
/// referred to, never copied. The same dataset, share and seed give the same split.
pub fn split_dataset(dir: &Path, share: f64, seed: u64) -> Result<(CocoDataset, CocoDataset)> {
    if !(share > 0.0 && share < 1.0) {
        return Err(Error::invalid(
            "--share",
            format!("{share} is not a share between 0 and 1 (both left out)"),
        ));
    }
    let dataset = read_dataset(dir)?;
    let source = dir.join("annotations.json").display().to_string();
    validate_dataset(&dataset, &source)?;
    let n = dataset.images.len();
    if n < 2 {
        return Err(Error::invalid(
            source,
            format!("has {n} image(s); a split needs at least 2"),
        ));
    }
    let mut ids: Vec<u64> = dataset.images.iter().map(|image| image.id).collect();
    ids.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    let first_count = ((n as f64 * share).round() as usize).clamp(1, n - 1);
    let first_ids: BTreeSet<u64> = ids[..first_count].iter().copied().collect();
    let images = dataset
        .images
        .iter()
        .map(|image| with_absolute_paths(dir, image))
        .collect::<Result<Vec<_>>>()?;
    let part = |first: bool, description: String| CocoDataset {
        info: ajar_core::CocoInfo {
            version: dataset.info.version.clone(),
            description,
        },
        images: images
            .iter()
            .filter(|image| first_ids.contains(&image.id) == first)
            .cloned()
            .collect(),
        annotations: dataset
            .annotations
            .iter()
            .filter(|annotation| first_ids.contains(&annotation.image_id) == first)
            .cloned()
            .collect(),
        categories: dataset.categories.clone(),
    };
    let whence = format!(
        "of {} (`ajar dataset split --share {share} --seed {seed}`; it was: {})",
        dir.display(),
        dataset.info.description
    );
    Ok((
        part(true, format!("{first_count} of the {n} images {whence}")),
        part(
            false,
            format!("the other {} images {whence}", n - first_count),
        ),
    ))
}

/// Which images [`select_images`] keeps: those holding at least one front that passes every
/// given test.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrontFilter {
    /// The front's kind, where given: a drawer, or a door (either hinge side), or one side.
    pub kind: Option<FrontKindFilter>,
    /// Where given, the front's handle keypoint must lie at least this share of its box's
    /// height below the box's top (0.75: the bottom quarter, as on wall cabinets seen from
    /// below). Fronts without a labelled handle fail it.
    pub handle_below: Option<f64>,
}

/// The kinds of front [`FrontFilter::kind`] tells apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrontKindFilter {
    /// Drawers.
    Drawer,
    /// Doors hinged on either side.
    Door,
    /// Doors hinged on the left.
    LeftHinged,
    /// Doors hinged on the right.
    RightHinged,
}

impl FrontFilter {
    /// As `ajar dataset select`'s options say it ("--kind door --handle-below 0.75"), or "no
    /// test" where none is given.
    pub fn describe(&self) -> String {
        let mut words = Vec::new();
        if let Some(kind) = self.kind {
            let kind = match kind {
                FrontKindFilter::Drawer => "drawer",
                FrontKindFilter::Door => "door",
                FrontKindFilter::LeftHinged => "left-hinged",
                FrontKindFilter::RightHinged => "right-hinged",
            };
            words.push(format!("--kind {kind}"));
        }
        if let Some(share) = self.handle_below {
            words.push(format!("--handle-below {share}"));
        }
        if words.is_empty() {
            "no test".to_string()
        } else {
            words.join(" ")
        }
    }

    /// Whether `annotation` is a front that passes every test.
    pub fn passes(&self, annotation: &ajar_core::CocoAnnotation) -> bool {
        use ajar_core::ArticulationKind as K;
        if !annotation.is_front() {
            return false;
        }
        let kind_ok = match self.kind {
            None => true,
            Some(wanted) => matches!(
                (wanted, annotation.kind()),
                (FrontKindFilter::Drawer, Some(K::Drawer))
                    | (FrontKindFilter::Door, Some(K::LeftHinged | K::RightHinged))
                    | (FrontKindFilter::LeftHinged, Some(K::LeftHinged))
                    | (FrontKindFilter::RightHinged, Some(K::RightHinged))
            ),
        };
        let handle_ok = match self.handle_below {
            None => true,
            Some(share) => {
                let [_, top, _, height] = annotation.bbox;
                annotation.keypoints[2] > 0.0
                    && height > 0.0
                    && (annotation.keypoints[1] - top) / height >= share
            }
        };
        kind_ok && handle_ok
    }
}

/// The images of the datasets in `dirs` (in that order) that hold a front passing `filter`,
/// with all their annotations, as one dataset: ids renumbered from 1, file names absolute so it
/// may be written to any folder (images are referred to, never copied). The datasets must share
/// their categories. Fails naming the dataset where one is invalid, and where no image passes.
pub fn select_images(dirs: &[&Path], filter: &FrontFilter) -> Result<CocoDataset> {
    if let Some(share) = filter.handle_below {
        if !(0.0..=1.0).contains(&share) {
            return Err(Error::invalid(
                "--handle-below",
                format!("{share} is not a share of the box's height between 0 and 1"),
            ));
        }
    }
    let Some(first_dir) = dirs.first() else {
        return Err(Error::invalid("--from", "no dataset given"));
    };
    let datasets = dirs
        .iter()
        .map(|dir| read_dataset(dir))
        .collect::<Result<Vec<_>>>()?;
    let mut selected = CocoDataset {
        info: datasets[0].info.clone(),
        images: Vec::new(),
        annotations: Vec::new(),
        categories: datasets[0].categories.clone(),
    };
    let mut kept_per_dir = Vec::new();
    for (dir, dataset) in dirs.iter().zip(&datasets) {
        let source = dir.join("annotations.json").display().to_string();
        validate_dataset(dataset, &source)?;
        if dataset.categories != selected.categories
            || dataset.info.version != selected.info.version
        {
            return Err(Error::invalid(
                source,
                format!(
                    "has another schema version or other categories than {}: datasets selected \
                     together must share them",
                    first_dir.join("annotations.json").display()
                ),
            ));
        }
        let keep: BTreeSet<u64> = dataset
            .annotations
            .iter()
            .filter(|a| filter.passes(a))
            .map(|a| a.image_id)
            .collect();
        let mut new_id = std::collections::BTreeMap::new();
        for image in dataset.images.iter().filter(|i| keep.contains(&i.id)) {
            let id = selected.images.len() as u64 + 1;
            new_id.insert(image.id, id);
            let mut image = with_absolute_paths(dir, image)?;
            image.id = id;
            selected.images.push(image);
        }
        for annotation in &dataset.annotations {
            if let Some(&image_id) = new_id.get(&annotation.image_id) {
                let mut annotation = annotation.clone();
                annotation.id = selected.annotations.len() as u64 + 1;
                annotation.image_id = image_id;
                selected.annotations.push(annotation);
            }
        }
        kept_per_dir.push(format!(
            "{} of the {} images of {}",
            new_id.len(),
            dataset.images.len(),
            dir.display()
        ));
    }
    if selected.images.is_empty() {
        return Err(Error::invalid(
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            format!("no image holds a front that passes {}", filter.describe()),
        ));
    }
    selected.info.description = format!(
        "the images holding a front that passes {} (`ajar dataset select`): {}",
        filter.describe(),
        kept_per_dir.join("; ")
    );
    Ok(selected)
}

/// `image` of the dataset in `dir` with its colour and depth file names (relative to `dir`, or
/// absolute) made absolute, so that it may be written into a dataset in any folder.
fn with_absolute_paths(dir: &Path, image: &ajar_core::CocoImage) -> Result<ajar_core::CocoImage> {
    let absolute = |name: &str| -> Result<String> {
        let path = std::path::absolute(dir.join(name)).map_err(|e| Error::io(dir, e))?;
        Ok(path.display().to_string())
    };
    let mut image = image.clone();
    image.file_name = absolute(&image.file_name)?;
    if let Some(depth) = &image.depth_file {
        image.depth_file = Some(absolute(depth)?);
    }
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_split_partitions_the_images_with_their_fronts_and_resolves_from_anywhere() {
        let root = std::env::temp_dir().join(format!("ajar-split-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let data = root.join("views");
        ajar_sim::write_dataset(7, 3, &data, &|| {}).unwrap();
        let whole = read_dataset(&data).unwrap();

        let (a, b) = split_dataset(&data, 0.4, 5).unwrap();
        assert_eq!((a.images.len(), b.images.len()), (3, 4));
        let ids = |d: &CocoDataset| d.images.iter().map(|i| i.id).collect::<BTreeSet<_>>();
        assert!(ids(&a).is_disjoint(&ids(&b)));
        assert_eq!(ids(&a).len() + ids(&b).len(), whole.images.len());
        for part in [&a, &b] {
            assert!(part
                .annotations
                .iter()
                .all(|x| ids(part).contains(&x.image_id)));
        }
        assert_eq!(
            a.annotations.len() + b.annotations.len(),
            whole.annotations.len()
        );
        // Written elsewhere, each part finds its images and depth.
        for (name, part) in [("a", &a), ("b", &b)] {
            let out = root.join("elsewhere").join(name);
            crate::write_dataset(&out, part).unwrap();
            check_dataset(&out).unwrap();
        }
        // The same seed splits the same way; shares and tiny sets are checked.
        assert_eq!(split_dataset(&data, 0.4, 5).unwrap().0, a);
        let err = split_dataset(&data, 1.0, 5).unwrap_err().to_string();
        assert!(
            err.contains("--share") && err.contains("between 0 and 1"),
            "{err}"
        );
        let (one, rest) = split_dataset(&data, 0.01, 5).unwrap();
        assert_eq!((one.images.len(), rest.images.len()), (1, 6));
        let single = root.join("single");
        ajar_sim::write_dataset(1, 3, &single, &|| {}).unwrap();
        let err = split_dataset(&single, 0.5, 0).unwrap_err().to_string();
        assert!(err.contains("a split needs at least 2"), "{err}");
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn a_selection_keeps_whole_the_images_holding_a_passing_front_from_several_datasets() {
        let root = std::env::temp_dir().join(format!("ajar-select-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let (a, b) = (root.join("a"), root.join("b"));
        ajar_sim::write_dataset(12, 20, &a, &|| {}).unwrap();
        ajar_sim::write_dataset(12, 40, &b, &|| {}).unwrap();
        let doors = FrontFilter {
            kind: Some(FrontKindFilter::Door),
            handle_below: None,
        };
        let selected = select_images(&[&a, &b], &doors).unwrap();

        // Exactly the source images with a door, each with all its annotations.
        let mut expected_images = 0;
        let mut expected_annotations = 0;
        for dir in [&a, &b] {
            let source = read_dataset(dir).unwrap();
            for image in &source.images {
                let of_image: Vec<_> = source
                    .annotations
                    .iter()
                    .filter(|x| x.image_id == image.id)
                    .collect();
                if of_image.iter().any(|x| doors.passes(x)) {
                    expected_images += 1;
                    expected_annotations += of_image.len();
                }
            }
        }
        assert!(
            expected_images > 0 && expected_images < 24,
            "{expected_images}"
        );
        assert_eq!(selected.images.len(), expected_images);
        assert_eq!(selected.annotations.len(), expected_annotations);
        for image in &selected.images {
            assert!(selected
                .annotations
                .iter()
                .any(|x| x.image_id == image.id && doors.passes(x)));
        }
        let ids: BTreeSet<u64> = selected.images.iter().map(|i| i.id).collect();
        assert_eq!(ids.len(), selected.images.len(), "image ids are unique");
        let ids: BTreeSet<u64> = selected.annotations.iter().map(|x| x.id).collect();
        assert_eq!(
            ids.len(),
            selected.annotations.len(),
            "annotation ids are unique"
        );
        // Written elsewhere, it is a valid dataset that finds its images and depth.
        let out = root.join("elsewhere");
        crate::write_dataset(&out, &selected).unwrap();
        check_dataset(&out).unwrap();
        assert!(
            selected
                .info
                .description
                .contains("passes --kind door (`ajar dataset select`)"),
            "{}",
            selected.info.description
        );

        // Handles by the bottom edge: a subset of the doors.
        let low = FrontFilter {
            handle_below: Some(0.5),
            ..doors
        };
        match select_images(&[&a, &b], &low) {
            Ok(low) => {
                let door_files: BTreeSet<&str> = selected
                    .images
                    .iter()
                    .map(|i| i.file_name.as_str())
                    .collect();
                assert!(low
                    .images
                    .iter()
                    .all(|i| door_files.contains(i.file_name.as_str())));
            }
            Err(e) => assert!(e.to_string().contains("no image holds"), "{e}"),
        }

        // Faults name the input.
        let err = select_images(
            &[&a],
            &FrontFilter {
                handle_below: Some(1.5),
                ..doors
            },
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("--handle-below") && err.contains("1.5"),
            "{err}"
        );
        let mut bare = read_dataset(&out).unwrap();
        bare.annotations.clear();
        let bare_dir = root.join("bare");
        crate::write_dataset(&bare_dir, &bare).unwrap();
        let err = select_images(&[&bare_dir], &doors).unwrap_err().to_string();
        assert!(
            err.contains("bare") && err.contains("no image holds"),
            "{err}"
        );
        let mut other = read_dataset(&out).unwrap();
        other.categories.extend(ajar_core::extra_categories());
        let other_dir = root.join("other");
        crate::write_dataset(&other_dir, &other).unwrap();
        let err = select_images(&[&a, &other_dir], &doors)
            .unwrap_err()
            .to_string();
        assert!(err.contains("other") && err.contains("categories"), "{err}");
        let _ = std::fs::remove_dir_all(&root);
    }

    #[test]
    fn the_handle_test_measures_from_the_box_top_and_fails_fronts_without_a_handle() {
        let mut front = ajar_core::CocoAnnotation {
            id: 1,
            image_id: 1,
            category_id: 2,
            segmentation: None,
            area: 100.0,
            bbox: [10.0, 100.0, 50.0, 200.0],
            iscrowd: 0,
            keypoints: [30.0, 260.0, 2.0],
            num_keypoints: 1,
            handle_orientation: None,
            truth: None,
            front: None,
        };
        let low = FrontFilter {
            kind: Some(FrontKindFilter::Door),
            handle_below: Some(0.75),
        };
        assert!(low.passes(&front), "260 px is 0.8 of the box down");
        front.keypoints[1] = 240.0;
        assert!(!low.passes(&front), "0.7 of the box down");
        front.keypoints = [0.0, 0.0, 0.0];
        assert!(!low.passes(&front), "no handle labelled");
        front.keypoints = [30.0, 260.0, 2.0];
        front.category_id = 1;
        assert!(!low.passes(&front), "a drawer is not a door");
        assert!(FrontFilter::default().passes(&front));
        front.category_id = ajar_core::NOT_A_FRONT;
        assert!(!FrontFilter::default().passes(&front), "a hard negative");
    }
}

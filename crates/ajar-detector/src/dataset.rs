//! Reading a detector dataset from disk ([`ajar_core::coco`]) and checking it whole: the JSON's
//! structure, and that every image and depth file is there, decodes (colour PNG or JPEG, depth
//! 16-bit PNG) and has the declared size. Works on any dataset of this schema, also one made
//! elsewhere or imported ([`crate::coco_import`]: JPEGs, absolute file names, no depth).
//!
//! Also splits a dataset by image ([`split_dataset`]), so that photos labelled for fine-tuning
//! keep a part back for measuring.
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
    let absolute = |name: &str| -> Result<String> {
        let path = std::path::absolute(dir.join(name)).map_err(|e| Error::io(dir, e))?;
        Ok(path.display().to_string())
    };
    let mut images = dataset.images.clone();
    for image in &mut images {
        image.file_name = absolute(&image.file_name)?;
        if let Some(depth) = &image.depth_file {
            image.depth_file = Some(absolute(depth)?);
        }
    }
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
}

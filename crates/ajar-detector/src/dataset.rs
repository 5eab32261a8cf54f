//! Reading a detector dataset from disk ([`ajar_core::coco`]) and checking it whole: the JSON's
//! structure, and that every image and depth file is there, decodes (colour PNG or JPEG, depth
//! 16-bit PNG) and has the declared size. Works on any dataset of this schema, also one made
//! elsewhere or imported ([`crate::coco_import`]: JPEGs, absolute file names, no depth).
//!
//! Not for: converting foreign formats (that is [`crate::coco_import`]).

use std::path::Path;

use ajar_core::{validate_dataset, CocoDataset, DatasetSummary};
use ajar_core::{Error, Result};
use ajar_image::{read_image_rgb8, read_png_gray16};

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

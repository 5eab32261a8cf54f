//! Reading a detector dataset from disk ([`ajar_core::coco`]) and checking it whole: the JSON's
//! structure, and that every image and depth file is there, is a PNG of the declared size and
//! kind. Works on any dataset of this schema, also one made elsewhere.

use std::path::Path;

use ajar_core::coco::{validate, CocoDataset, DatasetSummary};
use ajar_core::{Error, Result};
use ajar_image::{read_png_gray16, read_png_rgb8};

/// Reads `dir/annotations.json`.
pub fn read_dataset(dir: &Path) -> Result<CocoDataset> {
    let path = dir.join("annotations.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text)
        .map_err(|e| Error::invalid(path.display().to_string(), e.to_string()))
}

/// Reads and checks the dataset in `dir`.
pub fn check_dataset(dir: &Path) -> Result<DatasetSummary> {
    let dataset = read_dataset(dir)?;
    let source = dir.join("annotations.json").display().to_string();
    let summary = validate(&dataset, &source)?;
    for image in &dataset.images {
        let rgb = dir.join(&image.file_name);
        let (w, h, _) = read_png_rgb8(&rgb)?;
        let depth = dir.join(&image.depth_file);
        let (dw, dh, _) = read_png_gray16(&depth)?;
        for (path, (fw, fh)) in [(&rgb, (w, h)), (&depth, (dw, dh))] {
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

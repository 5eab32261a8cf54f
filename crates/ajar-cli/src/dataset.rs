//! `ajar dataset`: render simulated views as a COCO dataset; `ajar dataset check`: validate one;
//! `ajar dataset import`: convert a COCO export of labelled photographs to ajar's schema (the
//! conversion is `ajar_perception::coco_import`; this prints its summary).

use std::path::Path;

use anyhow::{Context, Result};

use ajar_core::coco::DatasetSummary;

fn describe(summary: &DatasetSummary) -> String {
    let per: Vec<String> = summary
        .per_category
        .iter()
        .map(|(name, n)| format!("{name} {n}"))
        .collect();
    format!(
        "{} images, {} instances ({})",
        summary.images,
        summary.annotations,
        per.join(", ")
    )
}

/// Renders `n` views from `seed` into `out`.
pub fn generate(n: usize, seed: u64, out: &Path) -> Result<String> {
    anyhow::ensure!(n > 0, "--n: must be at least 1");
    let bar = crate::progress_bar(n, "views")?;
    let start = std::time::Instant::now();
    let dataset = ajar_sim::dataset::write_dataset(n, seed, out, &|| bar.inc(1))
        .with_context(|| format!("writing the dataset to {}", out.display()))?;
    bar.finish_and_clear();
    let summary = ajar_core::coco::validate(&dataset, "the dataset just written")?;
    Ok(format!(
        "{} in {:.1} s; wrote {}\n",
        describe(&summary),
        start.elapsed().as_secs_f64(),
        out.join("annotations.json").display()
    ))
}

/// Checks the dataset in `dir`.
pub fn check(dir: &Path) -> Result<String> {
    let summary = ajar_perception::dataset::check_dataset(dir)?;
    Ok(format!(
        "{}: valid; {}\n",
        dir.display(),
        describe(&summary)
    ))
}

/// Imports `coco` (file names relative to `images`) into `out/annotations.json`.
pub fn import(coco: &Path, images: &Path, out: &Path, map: Option<&str>) -> Result<String> {
    use ajar_perception::coco_import::{import_coco, write_dataset, CategoryMap};
    let start = std::time::Instant::now();
    let map = CategoryMap::parse(map.unwrap_or(""), "--map")?;
    let (dataset, s) = import_coco(coco, images, &map)?;
    write_dataset(out, &dataset)
        .with_context(|| format!("writing the import to {}", out.display()))?;
    let counts = |m: &std::collections::BTreeMap<String, usize>| {
        m.iter()
            .map(|(k, n)| format!("{k} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut text = format!(
        "{} images ({} without fronts), {} fronts ({}; {} with masks, {} with a handle; \
         orientations: {}), {} not_a_front; handle boxes {}: {} assigned, {} in no front \
         without a handle\n",
        s.images,
        s.images_without_fronts,
        s.fronts,
        counts(&s.fronts_per_category),
        s.fronts_with_mask,
        s.fronts_with_handle,
        counts(&s.handle_orientations),
        s.negatives,
        s.handle_boxes,
        s.handles_assigned,
        s.handles_unassigned
    );
    if s.boxes_clipped + s.empty_masks + s.ignored + s.negative_handles_dropped > 0 {
        text += &format!(
            "{} boxes clipped to their image, {} empty masks kept as boxes, {} annotations \
             ignored, {} handles on not_a_front dropped\n",
            s.boxes_clipped, s.empty_masks, s.ignored, s.negative_handles_dropped
        );
    }
    if !s.unused_map_entries.is_empty() {
        text += &format!(
            "--map names no category of {}: {}\n",
            coco.display(),
            s.unused_map_entries.join(", ")
        );
    }
    text += &format!(
        "in {:.1} s; wrote {}\n",
        start.elapsed().as_secs_f64(),
        out.join("annotations.json").display()
    );
    Ok(text)
}

//! `ajar dataset`: render simulated views as a COCO dataset; `ajar dataset check`: validate one.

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

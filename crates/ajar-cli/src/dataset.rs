//! `ajar dataset`: render simulated views as a COCO dataset; `ajar dataset check`: validate one;
//! `ajar dataset import`: convert a COCO export of labelled photographs to ajar's schema (the
//! conversion is `ajar_detector::coco_import`; this prints its summary); `ajar dataset split`:
//! keep part of a dataset back for measuring; `ajar dataset select`: the views of datasets that
//! hold a kind of front, to draw them more often in a training mix.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use ajar_core::DatasetSummary;

use crate::common::progress_bar;

/// What `ajar dataset` was asked: render views, or `check`, `import`, `split` or `select` from a
/// dataset.
#[derive(clap::Args)]
pub(crate) struct DatasetArgs {
    #[command(subcommand)]
    check: Option<DatasetCommand>,
    /// Views to render (view k from seed S + k).
    #[arg(long, default_value_t = 100)]
    n: usize,
    /// First seed S (seeds from 1,000,000 are for evaluation only).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output folder (rgb/, depth/, annotations.json).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A URDF object (read as its NAME.import.toml says) shown in one view of five, in turn with
    /// the others given, against a wall of the view's generated room; repeat for several.
    #[arg(long = "object")]
    objects: Vec<PathBuf>,
    /// Generate every room as this kind instead of the kind each seed draws (kitchen: the only
    /// rooms with wall cabinets, which one view in five then looks up at).
    #[arg(long, value_enum)]
    environment: Option<RoomKind>,
    /// Share (0-1) of views taken as photos of the room instead of head-camera views: landscape
    /// 640 x 480 through a 61-77 degree lens from across the room, as stock and phone photos show
    /// whole runs of cabinets (0: none, the views the seeds always drew).
    #[arg(long, default_value_t = 0.0)]
    photos: f64,
    /// Share (0-1) of head-camera views whose room is a fitted kitchen: a wall unit as wide over
    /// every base unit, half of them with a row of small doors above (kitchens only; photos
    /// draw their own, 60%; 0: none).
    #[arg(long, default_value_t = 0.0)]
    fitted: f64,
}

/// The kinds of generated room (`--environment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum RoomKind {
    Kitchen,
    Office,
    Bedroom,
    Lounge,
    Classroom,
}

impl From<RoomKind> for ajar_sim::Environment {
    fn from(kind: RoomKind) -> Self {
        match kind {
            RoomKind::Kitchen => ajar_sim::Environment::Kitchen,
            RoomKind::Office => ajar_sim::Environment::Office,
            RoomKind::Bedroom => ajar_sim::Environment::Bedroom,
            RoomKind::Lounge => ajar_sim::Environment::Lounge,
            RoomKind::Classroom => ajar_sim::Environment::Classroom,
        }
    }
}

#[derive(clap::Subcommand)]
enum DatasetCommand {
    /// Check a dataset of ajar's COCO schema (annotations.json, images, depth), made here or
    /// elsewhere; names the first fault.
    Check {
        /// The dataset folder.
        dir: PathBuf,
    },
    /// Import labelled photographs from COCO instances JSON (as CVAT or Label Studio export
    /// it: polygons, RLE or boxes only; one `handle` keypoint; attributes.handle_orientation)
    /// into OUT/annotations.json in ajar's schema; images are referred to, not copied.
    Import {
        /// The COCO file.
        #[arg(long)]
        coco: PathBuf,
        /// The folder the COCO file's `file_name`s are relative to.
        #[arg(long)]
        images: PathBuf,
        /// Output folder (annotations.json).
        #[arg(long)]
        out: PathBuf,
        /// Category names onto ours, FROM=TO,...; TO is drawer, left_hinged, right_hinged,
        /// front (a front of unknown type), not_a_front (hard negative), handle (a handle box
        /// giving its front the handle point and orientation) or ignore. drawer, left_hinged,
        /// right_hinged map to themselves. DoorDetect: cabinet_door=front,handle=handle,
        /// door=not_a_front,refrigerator_door=not_a_front
        #[arg(long)]
        map: Option<String>,
        /// Give fronts of unknown type that have a handle the type its place says (handle near
        /// a side edge: a door hinged on the other side; centred on a front at least as wide as
        /// tall: a drawer; see `ajar_detector::kind_from_handle`). For box-only sets such as
        /// DoorDetect.
        #[arg(long)]
        kind_from_handle: bool,
    },
    /// Split a dataset by image into a part to train on and a part kept back for measuring
    /// (`ajar detect-eval`); each part's annotations.json refers to the images where they lie.
    Split {
        /// The dataset folder.
        dir: PathBuf,
        /// Share of the images for --train (the rest go to --heldout).
        #[arg(long, default_value_t = 0.5)]
        share: f64,
        /// Seed of the draw (the same seed splits the same way).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output folder of the part to train on.
        #[arg(long)]
        train: PathBuf,
        /// Output folder of the part kept back.
        #[arg(long)]
        heldout: PathBuf,
    },
    /// Select the images of one or more datasets that hold a front of a kind (with all their
    /// annotations) into OUT/annotations.json, referring to the images where they lie: a
    /// second dataset over the same views, so that `ajar train --data OUT:WEIGHT` draws them
    /// more often. E.g. doors with the handle by the bottom edge (wall cabinets seen from below):
    /// `--kind door --handle-below 0.75`.
    Select {
        /// A dataset folder to select from; repeat for several (image ids are renumbered).
        #[arg(long = "from", required = true)]
        from: Vec<PathBuf>,
        /// Keep images holding a front of this kind (any front where not given).
        #[arg(long, value_enum)]
        kind: Option<SelectKind>,
        /// Keep images holding a front whose handle keypoint lies at least this share of the
        /// front's box height below the box top (0-1).
        #[arg(long)]
        handle_below: Option<f64>,
        /// Output folder (annotations.json).
        #[arg(long)]
        out: PathBuf,
    },
}

/// The kinds of front `ajar dataset select --kind` keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SelectKind {
    Drawer,
    /// A door hinged on either side.
    Door,
    LeftHinged,
    RightHinged,
}

impl From<SelectKind> for ajar_detector::FrontKindFilter {
    fn from(kind: SelectKind) -> Self {
        use ajar_detector::FrontKindFilter as F;
        match kind {
            SelectKind::Drawer => F::Drawer,
            SelectKind::Door => F::Door,
            SelectKind::LeftHinged => F::LeftHinged,
            SelectKind::RightHinged => F::RightHinged,
        }
    }
}

/// Runs `ajar dataset ...`.
pub(crate) fn run(args: DatasetArgs) -> Result<String> {
    match args.check {
        Some(DatasetCommand::Check { dir }) => check(&dir),
        Some(DatasetCommand::Import {
            coco,
            images,
            out,
            map,
            kind_from_handle,
        }) => import(&coco, &images, &out, map.as_deref(), kind_from_handle),
        Some(DatasetCommand::Split {
            dir,
            share,
            seed,
            train,
            heldout,
        }) => split(&dir, share, seed, &train, &heldout),
        Some(DatasetCommand::Select {
            from,
            kind,
            handle_below,
            out,
        }) => select(&from, kind, handle_below, &out),
        None => match args.out {
            Some(out) => generate(
                args.n,
                args.seed,
                &ajar_sim::DatasetParams {
                    objects: args.objects,
                    environment: args.environment.map(Into::into),
                    photo_share: args.photos,
                    fitted_share: args.fitted,
                },
                &out,
            ),
            None => Err(anyhow::anyhow!("ajar dataset: --out DIR is required")),
        },
    }
}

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

/// Renders `n` views from `seed` into `out` as `params` asks (objects in one view of five, one
/// kind of room, a share of photos, a share of fitted kitchens).
fn generate(n: usize, seed: u64, params: &ajar_sim::DatasetParams, out: &Path) -> Result<String> {
    anyhow::ensure!(n > 0, "--n: must be at least 1");
    params.validate().context("--photos or --fitted")?;
    let bar = progress_bar(n, "views")?;
    let start = std::time::Instant::now();
    let dataset = ajar_sim::write_dataset_among(n, seed, params, out, &|| bar.inc(1))
        .with_context(|| format!("writing the dataset to {}", out.display()))?;
    bar.finish_and_clear();
    let summary = ajar_core::validate_dataset(&dataset, "the dataset just written")?;
    Ok(format!(
        "{} in {:.1} s; wrote {}\n",
        describe(&summary),
        start.elapsed().as_secs_f64(),
        out.join("annotations.json").display()
    ))
}

/// Checks the dataset in `dir`.
fn check(dir: &Path) -> Result<String> {
    let summary = ajar_detector::check_dataset(dir)?;
    Ok(format!(
        "{}: valid; {}\n",
        dir.display(),
        describe(&summary)
    ))
}

/// Splits the dataset in `dir` into `train` (`share` of its images) and `heldout`.
fn split(dir: &Path, share: f64, seed: u64, train: &Path, heldout: &Path) -> Result<String> {
    anyhow::ensure!(
        train != heldout && train != dir && heldout != dir,
        "--train {} and --heldout {} must be two folders other than {}",
        train.display(),
        heldout.display(),
        dir.display()
    );
    let (first, rest) = ajar_detector::split_dataset(dir, share, seed)?;
    let mut text = String::new();
    for (out, part) in [(train, &first), (heldout, &rest)] {
        ajar_detector::write_dataset(out, part)
            .with_context(|| format!("writing the split to {}", out.display()))?;
        let summary = ajar_core::validate_dataset(part, &out.display().to_string())?;
        text += &format!(
            "{}: {}\n",
            out.join("annotations.json").display(),
            describe(&summary)
        );
    }
    Ok(text)
}

/// Writes the images of `from` holding a front of `kind` (with its handle at least
/// `handle_below` down its box) to `out`.
fn select(
    from: &[PathBuf],
    kind: Option<SelectKind>,
    handle_below: Option<f64>,
    out: &Path,
) -> Result<String> {
    anyhow::ensure!(
        from.iter().all(|dir| dir != out),
        "--out {} must be a folder other than each --from (it would overwrite the views' own \
         annotations.json)",
        out.display()
    );
    let filter = ajar_detector::FrontFilter {
        kind: kind.map(Into::into),
        handle_below,
    };
    let dirs: Vec<&Path> = from.iter().map(PathBuf::as_path).collect();
    let selected = ajar_detector::select_images(&dirs, &filter)?;
    ajar_detector::write_dataset(out, &selected)
        .with_context(|| format!("writing the selection to {}", out.display()))?;
    let summary = ajar_core::validate_dataset(&selected, &out.display().to_string())?;
    Ok(format!(
        "{}: {}\n({})\n",
        out.join("annotations.json").display(),
        describe(&summary),
        selected.info.description
    ))
}

/// Imports `coco` (file names relative to `images`) into `out/annotations.json`.
fn import(
    coco: &Path,
    images: &Path,
    out: &Path,
    map: Option<&str>,
    kind_from_handle: bool,
) -> Result<String> {
    use ajar_detector::{import_coco, infer_kinds_from_handles, write_dataset, CategoryMap};
    let start = std::time::Instant::now();
    let map = CategoryMap::parse(map.unwrap_or(""), "--map")?;
    let (mut dataset, s) = import_coco(coco, images, &map)?;
    let inference = kind_from_handle.then(|| infer_kinds_from_handles(&mut dataset));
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
    if let Some(k) = &inference {
        text += &format!(
            "types from the handle's place: {} typed ({}), {} undecided and {} without a handle \
             left as fronts of unknown type\n",
            k.typed.values().sum::<usize>(),
            counts(&k.typed),
            k.undecided,
            k.without_handle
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

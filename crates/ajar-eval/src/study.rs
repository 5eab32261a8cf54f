//! Running a study: every episode of a suite under a condition (once per injected-error
//! combination), in parallel, optionally one shard of it, into a folder of `summary.json`,
//! `episodes.jsonl`, `report.html` and `episodes/<id>/`; and merging shards back into the files
//! the whole run would have written.
//!
//! Each episode is a pure function of its spec, its injected errors and the condition (all
//! randomness comes from the episode's seed), so the records do not depend on the thread count,
//! the shard split or the order episodes finish in; only wall times do.

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use rayon::prelude::*;

use ajar_robot::Robot as _;

use crate::condition::Condition;
use crate::episode::{run_episode, Detections, EpisodeRecord, EpisodeRun};
use crate::frames::{write_episode_frames, FrameKeeping};
use crate::report::report;
use crate::suite::Suite;
use crate::summary::{summarise, Summary};

/// One slice of a run: episode `k` belongs to shard `k % count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, from 0.
    pub index: usize,
    /// Shards in all.
    pub count: usize,
}

impl Shard {
    /// Parses `--shard i/n` (0 <= i < n).
    pub fn parse(text: &str) -> Result<Shard> {
        let (i, n) = text
            .split_once('/')
            .with_context(|| format!("--shard: {text:?} is not i/n (e.g. 0/4)"))?;
        let index: usize = i
            .trim()
            .parse()
            .with_context(|| format!("--shard: {i:?} in {text:?} is not a shard number"))?;
        let count: usize = n
            .trim()
            .parse()
            .with_context(|| format!("--shard: {n:?} in {text:?} is not a shard count"))?;
        if count == 0 || index >= count {
            bail!("--shard: {text:?} needs 0 <= i < n");
        }
        Ok(Shard { index, count })
    }
    /// Whether episode `k` of a run belongs to this shard.
    pub fn holds(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

/// How a run runs.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    /// Only this slice.
    pub shard: Option<Shard>,
    /// What of the camera to keep.
    pub frames: FrameKeeping,
    /// Continue an interrupted run in the same folder: episodes its journal holds are kept,
    /// only the others run.
    pub resume: bool,
}

/// The journal of a run in progress: a header line (what is being run), then one record per
/// finished episode, flushed as each finishes. It is removed once the run's files are written,
/// so its presence means an interrupted run (`--resume` continues it).
const JOURNAL: &str = "journal.jsonl";

/// The journal's first line: a resumed run must be the same run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct JournalHeader {
    suite: crate::suite::SuiteInfo,
    condition: Condition,
    shard: Option<String>,
}

/// The records an interrupted run in `out` finished, after checking it ran `header`.
fn read_journal(out: &Path, header: &JournalHeader) -> Result<Vec<EpisodeRecord>> {
    let path = out.join(JOURNAL);
    let text = ajar_core::read_text(&path, 1 << 30)
        .with_context(|| format!("--resume: no interrupted run in {}", out.display()))?;
    let mut lines = text.lines().enumerate();
    let first: JournalHeader = lines
        .next()
        .map(|(_, l)| serde_json::from_str(l))
        .transpose()
        .with_context(|| format!("{} line 1: not a journal header", path.display()))?
        .with_context(|| format!("{}: empty", path.display()))?;
    if &first != header {
        bail!(
            "--resume: {} is a run of another suite, condition or shard than this one",
            path.display()
        );
    }
    let mut records = Vec::new();
    let last = text.lines().count();
    for (k, line) in lines {
        // The last line may be cut short by the interruption: it is run again.
        match serde_json::from_str::<EpisodeRecord>(line) {
            Ok(r) => records.push(r),
            Err(_) if k + 1 == last => {}
            Err(e) => bail!(
                "{} line {}: not an episode record: {e}",
                path.display(),
                k + 1
            ),
        }
    }
    Ok(records)
}

/// Every run of an episode under `condition`, in index order.
fn episode_runs<'a>(suite: &'a Suite, condition: &Condition) -> Vec<EpisodeRun<'a>> {
    let injections = condition.injections();
    let swept = injections.len() > 1;
    suite
        .specs
        .iter()
        .flat_map(|spec| injections.iter().map(move |&injection| (spec, injection)))
        .enumerate()
        .map(|(index, (spec, injection))| EpisodeRun {
            spec,
            index,
            injection,
            swept,
        })
        .collect()
}

fn write_outputs(
    out: &Path,
    summary: &Summary,
    records: &[EpisodeRecord],
    frames: FrameKeeping,
) -> Result<()> {
    let mut lines = String::new();
    for r in records {
        lines += &serde_json::to_string(r)?;
        lines.push('\n');
    }
    ajar_core::write_atomic(&out.join("episodes.jsonl"), &lines)?;
    ajar_core::write_atomic(
        &out.join("report.html"),
        report(
            summary,
            records,
            frames != FrameKeeping::None,
            frames == FrameKeeping::All,
        ),
    )?;
    // The summary last: a folder with a summary holds a finished run.
    ajar_core::write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(summary)? + "\n",
    )?;
    Ok(())
}

/// Runs `suite` under `condition` into `out`; `progress` hears of each finished episode.
pub fn run(
    suite: &Suite,
    condition: &Condition,
    detections: Detections,
    options: &RunOptions,
    out: &Path,
    progress: &(dyn Fn(&EpisodeRecord) + Sync),
) -> Result<Summary> {
    condition.validate()?;
    let start = Instant::now();
    let header = JournalHeader {
        suite: suite.info(),
        condition: condition.clone(),
        shard: options.shard.map(|s| format!("{}/{}", s.index, s.count)),
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let done = if options.resume {
        read_journal(out, &header)?
    } else {
        Vec::new()
    };
    // An earlier run's summary must not stand beside this run's frames, finished or not.
    for stale in ["summary.json", "episodes.jsonl", "report.html"] {
        match std::fs::remove_file(out.join(stale)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("removing {}", out.join(stale).display()))
            }
            _ => {}
        }
    }
    let done_indices: std::collections::BTreeSet<usize> = done.iter().map(|r| r.index).collect();
    let runs: Vec<EpisodeRun> = episode_runs(suite, condition)
        .into_iter()
        .filter(|r| options.shard.is_none_or(|s| s.holds(r.index)))
        .filter(|r| !done_indices.contains(&r.index))
        .collect();
    let journal = {
        let mut text = serde_json::to_string(&header)? + "\n";
        for r in &done {
            text += &(serde_json::to_string(r)? + "\n");
        }
        ajar_core::write_atomic(&out.join(JOURNAL), &text)?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(out.join(JOURNAL))
            .with_context(|| format!("opening {}", out.join(JOURNAL).display()))?;
        std::sync::Mutex::new(file)
    };
    let results: Vec<Result<EpisodeRecord>> = runs
        .par_iter()
        .map(|run| {
            let mut episode = run_episode(run, condition, detections)
                .with_context(|| format!("episode {}", run.spec.id))?;
            if options.frames != FrameKeeping::None {
                let ended = episode
                    .attempt
                    .frames
                    .last()
                    .is_some_and(|(label, _)| label == "after the pull");
                if !ended {
                    let frame = episode.robot.camera_frame()?;
                    episode.attempt.frames.push(("end".into(), frame));
                }
                write_episode_frames(
                    &out.join("episodes").join(&episode.record.id),
                    &episode.record,
                    &episode.attempt.frames,
                    options.frames,
                )?;
            }
            {
                // One line per record, written whole and flushed: an interruption loses at
                // most the episodes still running.
                let line = serde_json::to_string(&episode.record)? + "\n";
                let mut file = journal
                    .lock()
                    .map_err(|_| anyhow::anyhow!("the journal's lock was poisoned"))?;
                file.write_all(line.as_bytes())
                    .and_then(|()| file.flush())
                    .with_context(|| format!("writing {}", out.join(JOURNAL).display()))?;
            }
            progress(&episode.record);
            Ok(episode.record)
        })
        .collect();
    let mut records = results.into_iter().collect::<Result<Vec<_>>>()?;
    records.extend(done);
    records.sort_by_key(|r| r.index);
    let summary = summarise(
        &suite.info(),
        condition,
        header.shard.clone(),
        &records,
        start.elapsed().as_secs_f64(),
    );
    write_outputs(out, &summary, &records, options.frames)?;
    std::fs::remove_file(out.join(JOURNAL))
        .with_context(|| format!("removing {}", out.join(JOURNAL).display()))?;
    Ok(summary)
}

fn read_run(dir: &Path) -> Result<(Summary, Vec<EpisodeRecord>)> {
    let path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let summary: Summary = serde_json::from_str(&text)
        .with_context(|| format!("{}: not an ajar eval summary", path.display()))?;
    let path = dir.join("episodes.jsonl");
    let text =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let records = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(k, l)| {
            serde_json::from_str(l).with_context(|| {
                format!("{} line {}: not an episode record", path.display(), k + 1)
            })
        })
        .collect::<Result<Vec<EpisodeRecord>>>()?;
    Ok((summary, records))
}

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to).with_context(|| format!("creating {}", to.display()))?;
    for entry in std::fs::read_dir(from).with_context(|| format!("reading {}", from.display()))? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .with_context(|| format!("copying {}", entry.path().display()))?;
        }
    }
    Ok(())
}

/// `path` made absolute with its symbolic links resolved, whether or not it exists yet (the
/// nearest existing ancestor is resolved and the rest appended).
fn resolved(path: &Path) -> Result<PathBuf> {
    let absolute =
        std::path::absolute(path).with_context(|| format!("resolving {}", path.display()))?;
    let mut existing = absolute.as_path();
    let mut rest = Vec::new();
    while !existing.exists() {
        let (Some(parent), Some(name)) = (existing.parent(), existing.file_name()) else {
            break;
        };
        rest.push(name.to_os_string());
        existing = parent;
    }
    let mut out = std::fs::canonicalize(existing).unwrap_or_else(|_| existing.to_path_buf());
    out.extend(rest.iter().rev());
    Ok(out)
}

/// Whether `id` is one folder name (letters, digits, `-`, `_`, `.`; no leading dot), so that a
/// shard's records cannot send their frames elsewhere.
fn is_plain_name(id: &str) -> bool {
    !id.is_empty()
        && !id.starts_with('.')
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
}

/// Joins the outputs of a run's shards (in `dirs`) into `out`: the same `summary.json`,
/// `episodes.jsonl` and `report.html` the unsharded run writes (wall times aside), and the
/// episodes' frames copied over.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Summary> {
    let Some(first_dir) = dirs.first() else {
        bail!("ajar eval merge: name the shard folders to merge");
    };
    let out_resolved = resolved(out)?;
    let mut first: Option<Summary> = None;
    // Frames to copy once every shard has been read and checked: a merge that fails leaves
    // `out` as it was.
    let mut copies: Vec<(PathBuf, PathBuf)> = Vec::new();
    let mut seen: BTreeMap<usize, String> = BTreeMap::new();
    let mut records: Vec<EpisodeRecord> = Vec::new();
    let mut wall_s = 0.0;
    let mut strips = false;
    let mut pages = false;
    for dir in dirs {
        // Frames copied onto themselves would be truncated (`--out` naming a shard, or a
        // folder inside one).
        if out_resolved.starts_with(resolved(dir)?) {
            bail!(
                "--out {} is inside the shard folder {}: merge into a new folder",
                out.display(),
                dir.display()
            );
        }
        let (summary, mut shard_records) = read_run(dir)?;
        let run = first.get_or_insert_with(|| summary.clone());
        if summary.suite != run.suite || summary.condition != run.condition {
            bail!(
                "{} ran another suite or condition than {}: they are not shards of one run",
                dir.display(),
                first_dir.display()
            );
        }
        wall_s += summary.wall_s;
        let episodes = dir.join("episodes");
        for r in &shard_records {
            if let Some(other) = seen.insert(r.index, r.id.clone()) {
                bail!(
                    "episode {} (index {}) is twice in the shards (in {}; also as {other})",
                    r.id,
                    r.index,
                    dir.display(),
                );
            }
            if !is_plain_name(&r.id) {
                bail!(
                    "{}: episode id {:?} is not a plain folder name: not written by ajar eval",
                    dir.join("episodes.jsonl").display(),
                    r.id
                );
            }
            let frames = episodes.join(&r.id);
            if frames.is_dir() {
                strips |= frames.join("strip.png").is_file();
                pages |= frames.join("index.html").is_file();
                copies.push((frames, out.join("episodes").join(&r.id)));
            }
        }
        records.append(&mut shard_records);
    }
    let first = first.context("no shard read")?;
    let expected = first.suite.objects
        * first.condition.radius_error_m.len()
        * first.condition.handle_error_m.len();
    let missing: Vec<usize> = (0..expected)
        .filter(|k| !seen.contains_key(k))
        .take(5)
        .collect();
    if let Some(extra) = seen.keys().find(|&&k| k >= expected) {
        bail!("the shards hold episode index {extra}, past the run's {expected} episodes");
    }
    if !missing.is_empty() {
        bail!(
            "the shards hold {} of the run's {expected} episodes (missing indices {missing:?}...): is a shard missing?",
            records.len()
        );
    }
    records.sort_by_key(|r| r.index);
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    // An earlier merge's summary must not describe frames this merge is about to replace.
    for stale in ["summary.json", "episodes.jsonl", "report.html"] {
        let _ = std::fs::remove_file(out.join(stale));
    }
    for (from, to) in &copies {
        copy_dir(from, to)?;
    }
    let summary = summarise(&first.suite, &first.condition, None, &records, wall_s);
    let frames = match (strips, pages) {
        (_, true) => FrameKeeping::All,
        (true, false) => FrameKeeping::Strip,
        _ => FrameKeeping::None,
    };
    write_outputs(out, &summary, &records, frames)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_bad_ones_say_why() {
        assert_eq!(Shard::parse("1/4").unwrap(), Shard { index: 1, count: 4 });
        for bad in ["4/4", "1", "a/2", "0/0"] {
            let e = Shard::parse(bad).unwrap_err();
            assert!(format!("{e:#}").contains("--shard"), "{bad}: {e:#}");
        }
    }

    #[test]
    fn only_plain_folder_names_pass_as_episode_ids() {
        for good in ["seed-5", "paper31-01-r2.5cm-h0cm", "my_scene"] {
            assert!(is_plain_name(good), "{good}");
        }
        for bad in ["", "..", "../x", "/abs", "a/b", ".hidden", "a b"] {
            assert!(!is_plain_name(bad), "{bad}");
        }
    }
}

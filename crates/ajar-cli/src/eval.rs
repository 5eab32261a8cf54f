//! `ajar eval`: many seeded episodes under one condition, summarised.
//!
//! Episode `k` runs on the scene of seed `S + k`, so two conditions evaluated with the same
//! `--seed` and `--episodes` see the same rooms, placements, calibration errors and sensor noise:
//! their numbers can be set side by side. Episodes run in parallel (rayon); each is
//! deterministic in its seed, so the files do not depend on the thread count (only `wall_s`
//! does).

use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use rayon::prelude::*;
use serde::Serialize;

use ajar_control::SkillSettings;
use ajar_planning::Solver;

use crate::episode::{run_episode, Detections, EpisodeRecord, Perception};

/// One evaluation condition.
#[derive(Debug, Clone, Copy)]
pub struct Condition {
    /// Where detections come from.
    pub perception: Perception,
    /// Correct the last centimetres by touch.
    pub contact_correction: bool,
    /// Keep the base still after navigating (plan with the arm, lift and wrist only).
    pub arm_only: bool,
    /// SeqIK solver.
    pub solver: Solver,
    /// Look again after navigating (and replan from what is seen).
    pub look_again: bool,
}

impl Condition {
    fn skill_settings(&self) -> SkillSettings {
        let mut settings = SkillSettings {
            contact_correction: self.contact_correction,
            ..SkillSettings::default()
        };
        settings.planning.solver = self.solver;
        settings.planning.seqik.base_fixed = self.arm_only;
        if !self.look_again {
            settings.max_looks = 0;
        }
        settings
    }
}

/// Success among some episodes.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Rate {
    /// Episodes.
    pub episodes: usize,
    /// Successes.
    pub successes: usize,
    /// successes / episodes.
    pub success_rate: f64,
}

impl Rate {
    fn of<'a>(records: impl Iterator<Item = &'a EpisodeRecord>) -> Self {
        let (mut episodes, mut successes) = (0, 0);
        for r in records {
            episodes += 1;
            successes += usize::from(r.success);
        }
        Self {
            episodes,
            successes,
            success_rate: if episodes == 0 {
                0.0
            } else {
                successes as f64 / episodes as f64
            },
        }
    }
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The condition, as the command line named it.
    pub condition: ConditionJson,
    /// First seed.
    pub seed: u64,
    /// Episodes.
    pub episodes: usize,
    /// Successes.
    pub successes: usize,
    /// successes / episodes.
    pub success_rate: f64,
    /// Success by articulation type.
    pub by_kind: BTreeMap<String, Rate>,
    /// Success by floor.
    pub by_floor: BTreeMap<String, Rate>,
    /// Failures by the stage they happened at.
    pub failures_by_stage: BTreeMap<String, usize>,
    /// Commands refused as outside the robot's limits, over all episodes.
    pub limit_violations: usize,
    /// Episodes where the skill chose another front than the one the robot was placed facing
    /// (a double door's twin nearer the image centre).
    pub chose_another_front: usize,
    /// Episodes that needed more than one close of the gripper.
    pub regrasped: usize,
    /// Mean waypoints executed.
    pub mean_waypoints_executed: f64,
    /// Wall time of the whole evaluation (s).
    pub wall_s: f64,
}

/// The condition in `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ConditionJson {
    /// `gt2d` or `model`.
    pub perception: Perception,
    /// Touch correction on.
    pub contact_correction: bool,
    /// Base fixed after navigation.
    pub arm_only: bool,
    /// `ajar` or `baseline`.
    pub solver: Solver,
    /// Looked again after navigating.
    pub look_again: bool,
}

fn name_of<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => "unknown".into(),
    }
}

/// Summarises episode records.
pub fn summarise(
    condition: &Condition,
    seed: u64,
    records: &[EpisodeRecord],
    wall_s: f64,
) -> Summary {
    let all = Rate::of(records.iter());
    let group = |key: &dyn Fn(&EpisodeRecord) -> String| {
        let mut keys: Vec<String> = records.iter().map(key).collect();
        keys.sort();
        keys.dedup();
        keys.into_iter()
            .map(|k| {
                let rate = Rate::of(records.iter().filter(|r| key(r) == k));
                (k, rate)
            })
            .collect::<BTreeMap<_, _>>()
    };
    let mut failures_by_stage = BTreeMap::new();
    for r in records.iter().filter(|r| !r.success) {
        let stage = r.stage.map_or("unknown".into(), |s| name_of(&s));
        *failures_by_stage.entry(stage).or_insert(0) += 1;
    }
    Summary {
        condition: ConditionJson {
            perception: condition.perception,
            contact_correction: condition.contact_correction,
            arm_only: condition.arm_only,
            solver: condition.solver,
            look_again: condition.look_again,
        },
        seed,
        episodes: all.episodes,
        successes: all.successes,
        success_rate: all.success_rate,
        by_kind: group(&|r| name_of(&r.kind)),
        by_floor: group(&|r| name_of(&r.floor)),
        failures_by_stage,
        limit_violations: records.iter().map(|r| r.limit_violations.len()).sum(),
        chose_another_front: records
            .iter()
            .filter(|r| r.target != r.aimed_target)
            .count(),
        regrasped: records.iter().filter(|r| r.grasp_tries > 1).count(),
        mean_waypoints_executed: if records.is_empty() {
            0.0
        } else {
            records
                .iter()
                .map(|r| r.waypoints_executed as f64)
                .sum::<f64>()
                / records.len() as f64
        },
        wall_s,
    }
}

/// A table of the summary for the terminal.
fn table(summary: &Summary) -> String {
    let mut text = format!(
        "{} of {} episodes succeeded ({:.0}%), mean {:.1} waypoints\n",
        summary.successes,
        summary.episodes,
        summary.success_rate * 100.0,
        summary.mean_waypoints_executed
    );
    for (title, groups) in [("kind", &summary.by_kind), ("floor", &summary.by_floor)] {
        for (k, r) in groups {
            text += &format!(
                "  {title} {k:<14} {:>3}/{:<3} {:>5.1}%\n",
                r.successes,
                r.episodes,
                r.success_rate * 100.0
            );
        }
    }
    for (stage, n) in &summary.failures_by_stage {
        text += &format!("  failed at {stage:<12} {n:>3}\n");
    }
    if summary.limit_violations > 0 {
        text += &format!(
            "  {} commands outside the robot's limits\n",
            summary.limit_violations
        );
    }
    text
}

/// Horizontal bars of success rates, as inline SVG.
fn bars(title: &str, rates: &BTreeMap<String, Rate>) -> String {
    let row_h = 22.0;
    let height = 30.0 + row_h * rates.len() as f64;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"460\" height=\"{height}\">\
         <text x=\"0\" y=\"16\" font-size=\"14\" font-weight=\"bold\">{title}</text>"
    );
    for (k, (name, r)) in rates.iter().enumerate() {
        let y = 26.0 + row_h * k as f64;
        let w = 260.0 * r.success_rate;
        svg += &format!(
            "<text x=\"0\" y=\"{}\" font-size=\"12\">{name}</text>\
             <rect x=\"110\" y=\"{y}\" width=\"260\" height=\"16\" fill=\"#eee\"/>\
             <rect x=\"110\" y=\"{y}\" width=\"{w:.1}\" height=\"16\" fill=\"#3a7\"/>\
             <text x=\"378\" y=\"{}\" font-size=\"12\">{}/{} ({:.0}%)</text>",
            y + 12.0,
            y + 12.0,
            r.successes,
            r.episodes,
            r.success_rate * 100.0
        );
    }
    svg + "</svg>"
}

/// `report.html`: the condition, success by type and floor, failures by stage, every episode.
fn report(summary: &Summary, records: &[EpisodeRecord]) -> String {
    let c = &summary.condition;
    let mut failures: BTreeMap<String, Rate> = BTreeMap::new();
    for (stage, n) in &summary.failures_by_stage {
        failures.insert(
            stage.clone(),
            Rate {
                episodes: summary.episodes,
                successes: *n,
                success_rate: *n as f64 / summary.episodes.max(1) as f64,
            },
        );
    }
    let mut rows = String::new();
    for r in records {
        rows += &format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2} {}</td><td>{}</td><td>{}</td></tr>",
            r.seed,
            r.target,
            name_of(&r.kind),
            name_of(&r.floor),
            if r.success { "yes" } else { "no" },
            r.waypoints_executed,
            r.opening,
            r.opening_unit,
            r.stage.map_or(String::new(), |s| name_of(&s)),
            r.reason.clone().unwrap_or_default().replace('<', "&lt;"),
        );
    }
    format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>ajar eval</title>\
         <style>body{{font-family:sans-serif;margin:2em}} td,th{{padding:2px 8px;font-size:13px}} tr:nth-child(even){{background:#f4f4f4}}</style></head><body>\
         <h1>ajar eval: {} of {} episodes opened ({:.0}%)</h1>\
         <p>Seeds {}..{}; perception {}; touch correction {}; base {}; solver {}; look again {}. \
         Mean {:.1} waypoints executed; {} commands outside the robot's limits; {} regrasps; \
         {} episodes chose another front than the one faced.</p>\
         {}{}{}\
         <h2>Episodes</h2><table><tr><th>seed</th><th>front</th><th>type</th><th>floor</th><th>opened</th><th>waypoints</th><th>opening</th><th>stage</th><th>reason</th></tr>{rows}</table>\
         <p><a href=\"summary.json\">summary.json</a>, <a href=\"episodes.jsonl\">episodes.jsonl</a></p></body></html>\n",
        summary.successes,
        summary.episodes,
        summary.success_rate * 100.0,
        summary.seed,
        summary.seed + summary.episodes as u64 - 1,
        name_of(&c.perception),
        if c.contact_correction { "on" } else { "off" },
        if c.arm_only { "fixed after navigating" } else { "free (whole body)" },
        name_of(&c.solver),
        if c.look_again { "on" } else { "off" },
        summary.mean_waypoints_executed,
        summary.limit_violations,
        summary.regrasped,
        summary.chose_another_front,
        bars("Success by articulation type", &summary.by_kind),
        bars("Success by floor", &summary.by_floor),
        bars("Failures by stage (share of all episodes)", &failures),
    )
}

/// Runs `episodes` episodes from `seed`, writes `summary.json`, `episodes.jsonl` and
/// `report.html` to `out`.
pub fn eval(
    episodes: usize,
    seed: u64,
    condition: &Condition,
    model: Option<&Path>,
    out: &Path,
) -> Result<String> {
    anyhow::ensure!(episodes > 0, "--episodes: must be at least 1");
    let loaded = match condition.perception {
        Perception::Gt2d => None,
        Perception::Model => Some(crate::detect::load_model(model)?),
    };
    let detections = match &loaded {
        Some((detector, device, _)) => Detections::Model(detector, device),
        None => Detections::Gt2d,
    };
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let settings = condition.skill_settings();
    let start = std::time::Instant::now();
    let bar = crate::progress_bar(episodes, "episodes")?;
    let successes = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<Result<EpisodeRecord>> = (0..episodes as u64)
        .into_par_iter()
        .map(|k| {
            let record = run_episode(seed + k, detections, &settings).map(|e| e.record);
            if record.as_ref().is_ok_and(|r| r.success) {
                successes.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            bar.inc(1);
            bar.set_message(format!(
                ", {} opened",
                successes.load(std::sync::atomic::Ordering::Relaxed)
            ));
            record
        })
        .collect();
    bar.finish_and_clear();
    let records = results.into_iter().collect::<Result<Vec<_>>>()?;
    let path = out.join("episodes.jsonl");
    let mut file = std::io::BufWriter::new(
        std::fs::File::create(&path).with_context(|| format!("creating {}", path.display()))?,
    );
    for r in &records {
        writeln!(file, "{}", serde_json::to_string(r)?)?;
    }
    file.flush()?;
    let summary = summarise(condition, seed, &records, start.elapsed().as_secs_f64());
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    std::fs::write(out.join("report.html"), report(&summary, &records))?;
    Ok(format!(
        "{}wrote {}, {} and {}\n",
        table(&summary),
        out.join("summary.json").display(),
        out.join("episodes.jsonl").display(),
        out.join("report.html").display()
    ))
}

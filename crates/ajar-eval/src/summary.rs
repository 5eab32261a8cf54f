//! `summary.json`: success with a 95% Wilson interval, overall and by articulation type, kind of
//! place, floor and injected error; failures by stage and by root cause; median opening; time
//! per step. A pure function of the episode records (and the run's description), so the merge of
//! a run's shards summarises to the same file as the run itself.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use ajar_control::Step;
use ajar_core::median;
use ajar_core::ArticulationKind;

use crate::condition::Condition;
use crate::episode::EpisodeRecord;
use crate::suite::SuiteInfo;

/// The z value of a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `successes` in `n` trials at 95%: `[low, high]`. Unlike the
/// normal approximation it stays inside [0, 1] and means something for 31 episodes.
pub(crate) fn wilson_interval(successes: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let n = n as f64;
    let p = successes as f64 / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// Success among some episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rate {
    /// Episodes.
    pub episodes: usize,
    /// Successes.
    pub successes: usize,
    /// successes / episodes.
    pub success_rate: f64,
    /// 95% Wilson interval of the rate.
    pub wilson_95: [f64; 2],
}

impl Rate {
    /// The rate of `records`.
    pub fn of<'a>(records: impl IntoIterator<Item = &'a EpisodeRecord>) -> Self {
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
            wilson_95: wilson_interval(successes, episodes),
        }
    }
}

/// Failures of one kind.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Share {
    /// Failed episodes.
    pub count: usize,
    /// Of all failures.
    pub share_of_failures: f64,
}

/// Medians of the opening reached.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Openings {
    /// Drawers (m); `None` without drawers.
    pub drawer_m: Option<f64>,
    /// Doors (degrees); `None` without doors.
    pub door_deg: Option<f64>,
}

/// One value of an injected error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPoint {
    /// The error (m).
    pub error_m: f64,
    /// Success at it, all types.
    pub all: Rate,
    /// Success of the doors.
    pub doors: Rate,
    /// Median opening at it.
    pub median_opening: Openings,
}

/// Time in one step, over the episodes that reached it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSummary {
    /// The step.
    pub step: Step,
    /// Episodes that reached the step.
    pub episodes: usize,
    /// Mean simulated (robot) time (s).
    pub mean_robot_s: f64,
    /// Mean wall time (s): computing and simulating; differs between runs.
    pub wall_s: f64,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// The suite.
    pub suite: SuiteInfo,
    /// The condition.
    pub condition: Condition,
    /// `i/n` for one shard of a run; absent for a whole (or merged) run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Episodes summarised.
    pub episodes: usize,
    /// Successes.
    pub successes: usize,
    /// successes / episodes.
    pub success_rate: f64,
    /// 95% Wilson interval.
    pub wilson_95: [f64; 2],
    /// Successes by the paper's rule (7 waypoints, doors past 60 degrees, drawers with no
    /// distance); `successes` is ours, stricter for drawers (out 0.15 m).
    #[serde(default)]
    pub successes_paper_rule: usize,
    /// Episodes whose front was not closed at the start (reported, never a success).
    #[serde(default)]
    pub not_closed_at_start: usize,
    /// By articulation type.
    pub by_kind: BTreeMap<String, Rate>,
    /// By kind of place.
    pub by_environment: BTreeMap<String, Rate>,
    /// By floor.
    pub by_floor: BTreeMap<String, Rate>,
    /// By injected radius error (m), smallest first.
    pub by_radius_error: Vec<SweepPoint>,
    /// By injected handle position error.
    pub by_handle_error: Vec<SweepPoint>,
    /// Failures by the stage they surfaced at.
    pub failures_by_stage: BTreeMap<String, Share>,
    /// Failures by root cause (perception when what the skill believed was wrong).
    pub failures_by_cause: BTreeMap<String, Share>,
    /// Failed episodes whose belief check was wrong, whatever the stage.
    pub failures_with_wrong_belief: usize,
    /// Median opening of all episodes.
    pub median_opening: Openings,
    /// Median opening of the successes.
    pub median_opening_of_successes: Openings,
    /// Time per step, in the order of an attempt.
    pub time_per_step: Vec<StepSummary>,
    /// Median distance of the believed handle from the true one (m).
    pub median_handle_error_m: Option<f64>,
    /// Episodes with the type right / with any belief.
    pub kind_correct: [usize; 2],
    /// Episodes with the handle orientation right / with any belief.
    pub orientation_correct: [usize; 2],
    /// Commands refused as outside the robot's limits, over all episodes.
    pub limit_violations: usize,
    /// Collisions of any link or the base, over all episodes (see the episodes' `collisions`).
    #[serde(default)]
    pub collisions: usize,
    /// Episodes with at least one collision.
    #[serde(default)]
    pub episodes_with_collisions: usize,
    /// Episodes where the skill chose another front than the one the robot was placed facing.
    pub chose_another_front: usize,
    /// Episodes that needed more than one close of the gripper.
    pub regrasped: usize,
    /// Mean waypoints executed.
    pub mean_waypoints_executed: f64,
    /// Mean simulated motion time per episode (s).
    pub mean_motion_time_s: f64,
    /// Wall time of the run (s; summed over shards for a merge); differs between runs.
    pub wall_s: f64,
}

/// The serde name of a unit enum value (`left_hinged`).
pub(crate) fn name_of<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => "unknown".into(),
    }
}

fn openings<'a>(records: impl Iterator<Item = &'a EpisodeRecord> + Clone) -> Openings {
    let of = |drawer: bool| {
        let values: Vec<f64> = records
            .clone()
            .filter(|r| (r.kind == ArticulationKind::Drawer) == drawer)
            .map(|r| r.opening)
            .collect();
        median(&values)
    };
    Openings {
        drawer_m: of(true),
        door_deg: of(false),
    }
}

fn group(
    records: &[EpisodeRecord],
    key: impl Fn(&EpisodeRecord) -> String,
) -> BTreeMap<String, Rate> {
    let mut groups: BTreeMap<String, Vec<&EpisodeRecord>> = BTreeMap::new();
    for r in records {
        groups.entry(key(r)).or_default().push(r);
    }
    groups
        .into_iter()
        .map(|(k, rs)| (k, Rate::of(rs)))
        .collect()
}

fn sweep(records: &[EpisodeRecord], value: impl Fn(&EpisodeRecord) -> f64) -> Vec<SweepPoint> {
    let mut values: Vec<f64> = records.iter().map(&value).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    values
        .into_iter()
        .map(|v| {
            let at = records.iter().filter(|r| value(r) == v);
            SweepPoint {
                error_m: v,
                all: Rate::of(at.clone()),
                doors: Rate::of(at.clone().filter(|r| r.kind != ArticulationKind::Drawer)),
                median_opening: openings(at),
            }
        })
        .collect()
}

fn shares<K: Ord>(
    counts: BTreeMap<K, usize>,
    failures: usize,
    name: impl Fn(&K) -> String,
) -> BTreeMap<String, Share> {
    counts
        .into_iter()
        .map(|(k, count)| {
            (
                name(&k),
                Share {
                    count,
                    share_of_failures: count as f64 / failures.max(1) as f64,
                },
            )
        })
        .collect()
}

/// Summarises episode records (in any order: they are sorted by index first).
pub(crate) fn summarise(
    suite: &SuiteInfo,
    condition: &Condition,
    shard: Option<String>,
    records: &[EpisodeRecord],
    wall_s: f64,
) -> Summary {
    let mut records = records.to_vec();
    records.sort_by_key(|r| r.index);
    let records = &records[..];
    let all = Rate::of(records);
    let failed: Vec<&EpisodeRecord> = records.iter().filter(|r| !r.success).collect();
    let mut by_stage: BTreeMap<ajar_control::Stage, usize> = BTreeMap::new();
    let mut by_cause: BTreeMap<ajar_control::Stage, usize> = BTreeMap::new();
    for r in &failed {
        if let Some(stage) = r.stage {
            *by_stage.entry(stage).or_default() += 1;
        }
        if let Some(cause) = r.cause {
            *by_cause.entry(cause).or_default() += 1;
        }
    }
    let mut steps: BTreeMap<Step, (usize, f64, f64)> = BTreeMap::new();
    for t in records.iter().flat_map(|r| &r.timings) {
        let e = steps.entry(t.step).or_default();
        e.0 += 1;
        e.1 += t.robot_s.unwrap_or(0.0);
        e.2 += t.wall_s;
    }
    let beliefs: Vec<_> = records.iter().filter_map(|r| r.belief.as_ref()).collect();
    let n = records.len().max(1) as f64;
    Summary {
        suite: suite.clone(),
        condition: condition.clone(),
        shard,
        episodes: all.episodes,
        successes: all.successes,
        successes_paper_rule: records.iter().filter(|r| r.success_paper_rule).count(),
        not_closed_at_start: records.iter().filter(|r| !r.closed_at_start).count(),
        success_rate: all.success_rate,
        wilson_95: all.wilson_95,
        by_kind: group(records, |r| name_of(&r.kind)),
        by_environment: group(records, |r| r.environment.clone()),
        by_floor: group(records, |r| name_of(&r.floor)),
        by_radius_error: sweep(records, |r| r.radius_error_m),
        by_handle_error: sweep(records, |r| r.handle_error_m),
        failures_by_stage: shares(by_stage, failed.len(), name_of),
        failures_by_cause: shares(by_cause, failed.len(), name_of),
        failures_with_wrong_belief: failed
            .iter()
            .filter(|r| r.belief.as_ref().is_some_and(|b| b.wrong()))
            .count(),
        median_opening: openings(records.iter()),
        median_opening_of_successes: openings(records.iter().filter(|r| r.success)),
        time_per_step: steps
            .into_iter()
            .map(|(step, (k, robot, wall))| StepSummary {
                step,
                episodes: k,
                mean_robot_s: robot / k as f64,
                wall_s: wall / k as f64,
            })
            .collect(),
        median_handle_error_m: median(
            &beliefs
                .iter()
                .map(|b| b.handle_error_m)
                .collect::<Vec<f64>>(),
        ),
        kind_correct: [
            beliefs.iter().filter(|b| b.kind_correct).count(),
            beliefs.len(),
        ],
        orientation_correct: [
            beliefs.iter().filter(|b| b.orientation_correct).count(),
            beliefs.len(),
        ],
        limit_violations: records.iter().map(|r| r.limit_violations.len()).sum(),
        collisions: records.iter().map(|r| r.collisions.len()).sum(),
        episodes_with_collisions: records.iter().filter(|r| !r.collisions.is_empty()).count(),
        chose_another_front: records
            .iter()
            .filter(|r| r.target != r.aimed_target)
            .count(),
        regrasped: records.iter().filter(|r| r.grasp_tries > 1).count(),
        mean_waypoints_executed: records
            .iter()
            .map(|r| r.waypoints_executed as f64)
            .sum::<f64>()
            / n,
        mean_motion_time_s: records.iter().map(|r| r.motion_time_s).sum::<f64>() / n,
        wall_s,
    }
}

/// A table of the summary for the terminal.
pub fn table(summary: &Summary) -> String {
    let pct = |r: &Rate| {
        format!(
            "{:>3}/{:<3} {:>5.1}%  [{:.0}-{:.0}%]",
            r.successes,
            r.episodes,
            r.success_rate * 100.0,
            r.wilson_95[0] * 100.0,
            r.wilson_95[1] * 100.0
        )
    };
    let mut text = format!(
        "{}: {} of {} episodes opened ({:.1}%, 95% interval {:.0}-{:.0}%), {}\n",
        summary.suite.name,
        summary.successes,
        summary.episodes,
        summary.success_rate * 100.0,
        summary.wilson_95[0] * 100.0,
        summary.wilson_95[1] * 100.0,
        summary.condition.describe()
    );
    text += &format!(
        "  by the paper's rule (drawers need no distance): {} of {}\n",
        summary.successes_paper_rule, summary.episodes
    );
    for skipped in &summary.suite.skipped {
        text += &format!("  skipped {skipped}\n");
    }
    if summary.not_closed_at_start > 0 {
        text += &format!(
            "  {} fronts were not closed at the start (reported, not judged a success)\n",
            summary.not_closed_at_start
        );
    }
    for (title, groups) in [
        ("type", &summary.by_kind),
        ("place", &summary.by_environment),
        ("floor", &summary.by_floor),
    ] {
        for (k, r) in groups {
            text += &format!("  {title:<5} {k:<14} {}\n", pct(r));
        }
    }
    for (title, points) in [
        ("radius error", &summary.by_radius_error),
        ("handle error", &summary.by_handle_error),
    ] {
        if points.len() > 1 {
            for p in points {
                text += &format!(
                    "  {title} {:>4.1} cm: {}; doors {:.0}%, median door opening {}\n",
                    p.error_m * 100.0,
                    pct(&p.all),
                    p.doors.success_rate * 100.0,
                    p.median_opening
                        .door_deg
                        .map_or("-".into(), |d| format!("{d:.0} deg"))
                );
            }
        }
    }
    for (k, s) in &summary.failures_by_cause {
        text += &format!(
            "  failed by {k:<11} {:>3} ({:.0}% of failures)\n",
            s.count,
            s.share_of_failures * 100.0
        );
    }
    text += &format!(
        "  {} collisions in {} episodes\n",
        summary.collisions, summary.episodes_with_collisions
    );
    if summary.limit_violations > 0 {
        text += &format!(
            "  {} commands outside the robot's limits\n",
            summary.limit_violations
        );
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn wilson_matches_a_worked_example() {
        // 19 of 31 (the paper's 61%): 0.4382 .. 0.7627.
        let [lo, hi] = wilson_interval(19, 31);
        assert!(
            (lo - 0.4382).abs() < 1e-3 && (hi - 0.7627).abs() < 1e-3,
            "{lo} {hi}"
        );
        assert_eq!(wilson_interval(0, 0), [0.0, 1.0]);
        assert_eq!(wilson_interval(0, 10)[0], 0.0);
        assert!((wilson_interval(10, 10)[1] - 1.0).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn wilson_brackets_the_rate(n in 1usize..500, k in 0usize..500) {
            let k = k.min(n);
            let [lo, hi] = wilson_interval(k, n);
            let p = k as f64 / n as f64;
            prop_assert!(0.0 <= lo && lo <= p + 1e-12 && p <= hi + 1e-12 && hi <= 1.0);
            // More episodes, a narrower interval.
            let [lo4, hi4] = wilson_interval(4 * k, 4 * n);
            prop_assert!(hi4 - lo4 <= hi - lo + 1e-12);
        }
    }

    #[test]
    fn medians_of_odd_and_even_lists() {
        // The study's medians are `ajar_core::median`.
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }
}

//! `report.html`: the study for a person. The headline with its interval, the condition in
//! full, plots (success by type, place and floor; the failure breakdown by root cause and by
//! stage; opening against an injected error; time per step) and a row per episode with its
//! thumbnail strip linking to its frames.

use crate::episode::EpisodeRecord;
use crate::plots::{rate_bars, share_bar, step_bars, sweep_plot};
use crate::summary::{name_of, Summary};

/// Escapes text for HTML.
pub fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One line on what an episode did.
pub(crate) fn outcome(r: &EpisodeRecord) -> String {
    let opening = format!("{:.2} {}", r.opening, r.opening_unit);
    if r.success {
        format!(
            "opened {} ({}) to {opening}",
            r.aimed_target,
            name_of(&r.kind)
        )
    } else {
        format!(
            "{} ({}) failed at {} (cause: {}): {}; opening {opening}",
            r.aimed_target,
            name_of(&r.kind),
            r.stage.map_or("-".into(), |s| name_of(&s)),
            r.cause.map_or("-".into(), |c| name_of(&c)),
            r.reason.clone().unwrap_or_default()
        )
    }
}

fn condition_table(summary: &Summary) -> String {
    let mut rows = String::new();
    if let Ok(serde_json::Value::Object(fields)) = serde_json::to_value(&summary.condition) {
        for (k, v) in fields {
            rows += &format!(
                "<tr><td>{}</td><td>{}</td></tr>",
                escape(&k),
                escape(&v.to_string())
            );
        }
    }
    format!("<table>{rows}</table>")
}

/// The report of `summary` over `records`; `strips` says whether episodes/<id>/strip.png exist,
/// `pages` whether episodes/<id>/index.html do.
pub(crate) fn report(
    summary: &Summary,
    records: &[EpisodeRecord],
    strips: bool,
    pages: bool,
) -> String {
    let rates = |m: &std::collections::BTreeMap<String, crate::summary::Rate>| {
        m.iter()
            .map(|(k, r)| (k.replace('_', " "), r.clone()))
            .collect::<Vec<_>>()
    };
    let shares = |m: &std::collections::BTreeMap<String, crate::summary::Share>| {
        let mut v: Vec<_> = m.iter().map(|(k, s)| (k.clone(), s.clone())).collect();
        v.sort_by(|a, b| b.1.count.cmp(&a.1.count).then(a.0.cmp(&b.0)));
        v
    };
    let mut rows = String::new();
    let mut sorted = records.to_vec();
    sorted.sort_by_key(|r| r.index);
    for r in &sorted {
        let strip = if strips {
            let img = format!(
                "<img src=\"episodes/{}/strip.png\" height=\"80\" loading=\"lazy\">",
                escape(&r.id)
            );
            if pages {
                format!(
                    "<a href=\"episodes/{}/index.html\">{img}</a>",
                    escape(&r.id)
                )
            } else {
                img
            }
        } else {
            String::new()
        };
        rows += &format!(
            "<tr class=\"{}\"><td>{strip}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2} {}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            if r.success { "ok" } else { "bad" },
            escape(&r.id),
            escape(&r.environment),
            if r.target == r.aimed_target {
                escape(&r.aimed_target)
            } else {
                format!("{} (pulled {})", escape(&r.aimed_target), escape(&r.target))
            },
            name_of(&r.kind).replace('_', " "),
            name_of(&r.floor),
            r.waypoints_executed,
            r.opening,
            escape(&r.opening_unit),
            r.stage.map_or(String::new(), |s| name_of(&s)),
            r.cause.map_or(String::new(), |c| name_of(&c)),
            escape(&r.reason.clone().unwrap_or_default()),
        );
    }
    let c = &summary.condition;
    let radius_points = &summary.by_radius_error;
    let handle_points = &summary.by_handle_error;
    let mut sweeps = sweep_plot(
        "Door opening against the injected radius error",
        radius_points,
    );
    if handle_points.len() > 1 {
        sweeps += &sweep_plot(
            "Door opening against the injected handle position error",
            handle_points,
        );
    }
    format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>ajar eval: {suite}</title>\
         <style>body{{font-family:sans-serif;margin:2em;max-width:1300px}} td,th{{padding:2px 6px;font-size:13px;vertical-align:middle}} \
         tr.bad td{{background:#fbeeee}} tr.ok td{{background:#eef8ee}} svg{{display:block;margin:1em 0}} \
         .grid{{display:flex;flex-wrap:wrap;gap:1em 3em}}</style></head><body>\
         <h1>ajar eval, {suite}: {succ} of {n} opened ({rate:.0}%, 95% interval {lo:.0}-{hi:.0}%)</h1>\
         <p>{describe}. Suite {suite}: {objects} objects in {scenes} scenes, first seed {seed}{shard}. \
         The paper's system opened 61% of 31 real objects. Success: at least 7 of 10 waypoints executed, \
         and for doors more than 60 degrees open, judged from the simulator's joint.</p>\
         <p>Median opening: drawers {drawer}, doors {door}. Believed handle {handle} from the truth (median); \
         type right in {kind_ok} of {beliefs}, handle orientation in {orient_ok}. \
         {violations} commands outside the robot's limits; {regrasped} regrasps; {another} episodes chose \
         another front than the one faced; mean {motion:.0} s of robot motion per episode; \
         wall time {wall:.0} s.</p>\
         <div class=\"grid\"><div>{by_kind}{by_env}{by_floor}</div><div>{causes}{stages}</div><div>{sweeps}</div><div>{steps}</div></div>\
         <h2>Condition</h2>{conditions}\
         <p>Root cause: <b>perception</b> when what the skill believed of its target was wrong against the simulator's truth \
         (type, handle orientation, handle more than {handle_limit:.0} cm off, or door radius more than {radius_limit:.0} cm off), \
         whatever stage then failed; otherwise the stage that failed.</p>\
         <h2>Episodes</h2><table><tr><th></th><th>episode</th><th>place</th><th>front</th><th>type</th><th>floor</th>\
         <th>waypoints</th><th>opening</th><th>stage</th><th>cause</th><th>reason</th></tr>{rows}</table>\
         <p><a href=\"summary.json\">summary.json</a>, <a href=\"episodes.jsonl\">episodes.jsonl</a></p></body></html>\n",
        suite = escape(&summary.suite.name),
        succ = summary.successes,
        n = summary.episodes,
        rate = summary.success_rate * 100.0,
        lo = summary.wilson_95[0] * 100.0,
        hi = summary.wilson_95[1] * 100.0,
        describe = escape(&c.describe()),
        objects = summary.suite.objects,
        scenes = summary.suite.scenes,
        seed = summary.suite.seed,
        shard = summary
            .shard
            .as_ref()
            .map_or(String::new(), |s| format!(" (shard {s})")),
        drawer = summary
            .median_opening
            .drawer_m
            .map_or("-".into(), |m| format!("{:.0} cm", m * 100.0)),
        door = summary
            .median_opening
            .door_deg
            .map_or("-".into(), |d| format!("{d:.0} degrees")),
        handle = summary
            .median_handle_error_m
            .map_or("-".into(), |m| format!("{:.1} cm", m * 100.0)),
        kind_ok = summary.kind_correct[0],
        beliefs = summary.kind_correct[1],
        orient_ok = summary.orientation_correct[0],
        violations = summary.limit_violations,
        regrasped = summary.regrasped,
        another = summary.chose_another_front,
        motion = summary.mean_motion_time_s,
        wall = summary.wall_s,
        by_kind = rate_bars("Success by articulation type", &rates(&summary.by_kind)),
        by_env = rate_bars("Success by kind of place", &rates(&summary.by_environment)),
        by_floor = rate_bars("Success by floor", &rates(&summary.by_floor)),
        causes = share_bar(
            "Failures by root cause (the paper: perception 59%)",
            &shares(&summary.failures_by_cause)
        ),
        stages = share_bar(
            "Failures by the stage they surfaced at",
            &shares(&summary.failures_by_stage)
        ),
        steps = step_bars("Time per step (mean over episodes reaching it)", &summary.time_per_step),
        conditions = condition_table(summary),
        handle_limit = crate::episode::HANDLE_ERROR_LIMIT_M * 100.0,
        radius_limit = crate::episode::RADIUS_ERROR_LIMIT_M * 100.0,
    )
}

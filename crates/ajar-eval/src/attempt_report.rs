//! The report of one attempt, for a person: the camera frames it took (the first with what
//! perception lifted drawn on it), its plan drawn, and a `report.html` that shows them under a
//! line on the outcome. `ajar demo` writes it for the demo's simulated episode
//! ([`write_demo_report`], with `episode.json`), `ajar run` for an attempt on a robot
//! ([`write_robot_report`], with `attempt.json`) or for a dry run ([`write_dry_run`]).
//!
//! Not here: the study's report of many episodes (`report`) and its episode pages (`frames`).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_control::Attempt;
use ajar_control::Sighting;
use ajar_core::Primitive;
use ajar_image::{upright, write_png_rgb8};
use ajar_planning::Plan;
use ajar_robot::StretchModel;

use crate::episode::{Episode, EpisodeRecord};
use crate::pictures::{draw_lifted, draw_plan};
use crate::report::escape;

/// `episode.json` of the demo: the episode's record and the plan it executed.
#[derive(Serialize)]
struct DemoEpisodeFile<'a> {
    #[serde(flatten)]
    record: &'a EpisodeRecord,
    plan: Option<&'a Plan>,
}

/// Writes the attempt's camera frames (the first with what perception lifted) into `out`;
/// returns their figures for the page.
pub fn write_frames(out: &Path, attempt: &Attempt) -> Result<String> {
    let mut figures = String::new();
    for (k, (label, frame)) in attempt.frames.iter().enumerate() {
        let (w, h) = (
            frame.intrinsics.width as usize,
            frame.intrinsics.height as usize,
        );
        let name = format!("frame_{k}.png");
        if k == 0 {
            // The first look, with what perception lifted from the detections.
            let picture = draw_lifted(
                &frame.rgb,
                w,
                h,
                &frame.intrinsics,
                &attempt.first_detections,
            );
            picture.write_png(&out.join(&name))?;
        } else {
            write_png_rgb8(&out.join(&name), h, w, &upright(&frame.rgb, w, h, 3))?;
        }
        let _ = write!(
            figures,
            "<figure><img src=\"{name}\" width=\"240\"><figcaption>{label}</figcaption></figure>"
        );
    }
    Ok(figures)
}

/// Draws the attempt's plan, if it has one, into `out/plan.png` over what it was planned
/// against (the attempt's own map where it kept one), else over `scene` (primitives in the
/// plan's base frame).
pub fn write_plan(out: &Path, attempt: &Attempt, scene: &[Primitive]) -> Result<()> {
    if let Some(plan) = &attempt.plan {
        let scene = if attempt.planned_against.is_empty() {
            scene
        } else {
            &attempt.planned_against
        };
        let picture = draw_plan(&StretchModel::builtin(), plan, scene);
        picture.write_png(&out.join("plan.png"))?;
    }
    Ok(())
}

/// Writes `out/report.html`: `title`, the `outcome` (escaped here), `details` (HTML, escaped by
/// the caller), the `figures` of [`write_frames`], the plan and a link to the `json` file.
pub fn write_page(
    out: &Path,
    title: &str,
    outcome: &str,
    details: &str,
    figures: &str,
    json: &str,
) -> Result<()> {
    let html = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>{title}</title>\
         <style>body{{font-family:sans-serif;margin:2em}} figure{{display:inline-block;margin:0.5em}}</style></head><body>\
         <h1>{title}</h1><p><b>{}</b></p><p>{details}</p>\
         <h2>The head camera</h2>{figures}<h2>The plan</h2><p>Drawn against what it was planned with: grey boxes are obstacles (the robot's own map where it kept one), red the target front.</p><img src=\"plan.png\" width=\"900\"><p><a href=\"{json}\">{json}</a></p></body></html>\n",
        escape(outcome),
    );
    ajar_core::write_atomic(&out.join("report.html"), html)?;
    Ok(())
}

/// Writes the demo's report of `episode` (the demo's episode of `seed`) into `out`: frames,
/// `plan.png`, `episode.json` and `report.html`, saying perception was `perception`. Returns
/// the line on the outcome.
pub fn write_demo_report(
    out: &Path,
    seed: u64,
    episode: &Episode,
    perception: &str,
) -> Result<String> {
    let Episode {
        attempt,
        robot,
        record,
    } = episode;
    let unit = robot
        .scene()
        .units
        .iter()
        .find(|u| u.fronts.iter().any(|f| f.id == record.aimed_target))
        .context("target unit missing")?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let figures = write_frames(out, attempt)?;
    write_plan(out, attempt, &robot.planning_scene_in_base(3.0))?;
    let file = DemoEpisodeFile {
        record,
        plan: attempt.plan.as_ref(),
    };
    ajar_core::write_atomic(
        &out.join("episode.json"),
        serde_json::to_string_pretty(&file)? + "\n",
    )?;
    let outcome = if record.success {
        format!(
            "opened {} ({:?}) to {:.2} {}",
            record.aimed_target, record.kind, record.opening, record.opening_unit
        )
    } else {
        format!(
            "failed at {:?}: {}",
            record.stage,
            record.reason.clone().unwrap_or_default()
        )
    };
    let details = format!(
        "Unit {} ({:?} front), perception: {}; \
         {} of 10 waypoints executed; opening {:.2} {}; contact found after {} cm; target seen {} cm from where it was expected after navigating.",
        escape(&unit.id),
        record.kind,
        escape(perception),
        record.waypoints_executed,
        record.opening,
        record.opening_unit,
        attempt.contact_extension_m.map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
        attempt.look_again_shift_m.map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
    );
    write_page(
        out,
        &format!("ajar demo: seed {seed}"),
        &outcome,
        &details,
        &figures,
        "episode.json",
    )?;
    Ok(outcome)
}

/// Writes the report of an attempt on a robot over ROS 2 (`ajar run`) into `out`: frames,
/// `plan.png`, `attempt.json` and `report.html`, saying perception was `perception` and that
/// `goals_sent` goals went to the driver. Returns the line on the outcome.
pub fn write_robot_report(
    out: &Path,
    attempt: &Attempt,
    perception: &str,
    goals_sent: usize,
) -> Result<String> {
    let figures = write_frames(out, attempt)?;
    write_plan(out, attempt, &[])?;
    ajar_core::write_atomic(
        &out.join("attempt.json"),
        serde_json::to_string_pretty(attempt)? + "\n",
    )?;
    let outcome = match attempt.failure() {
        None => format!(
            "executed {} of 10 waypoints (the paper's success: at least 7)",
            attempt.waypoints_executed
        ),
        Some(failure) => format!(
            "failed at {:?} after {} waypoints: {}",
            failure.stage, attempt.waypoints_executed, failure.reason
        ),
    };
    let details = format!(
        "Over ROS 2 (stretch_driver), perception: {}; {goals_sent} goals sent; contact found after {} cm.",
        escape(perception),
        attempt
            .contact_extension_m
            .map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
    );
    write_page(
        out,
        "ajar run --backend ros2",
        &outcome,
        &details,
        &figures,
        "attempt.json",
    )?;
    Ok(outcome)
}

/// Writes what a dry run on a robot found into `out` (`frame_0.png` with what perception
/// lifted, `plan.png`, `plan.json`) and says what the robot would do: the target, where the
/// base would drive, each waypoint. `perception` says how it perceived.
pub fn write_dry_run(
    out: &Path,
    model: &StretchModel,
    sighting: &Sighting,
    plan: &Plan,
    perception: &str,
) -> Result<String> {
    let k = &sighting.frame.intrinsics;
    draw_lifted(
        &sighting.frame.rgb,
        k.width as usize,
        k.height as usize,
        k,
        &sighting.lifted,
    )
    .write_png(&out.join("frame_0.png"))?;
    draw_plan(model, plan, &[]).write_png(&out.join("plan.png"))?;
    ajar_core::write_atomic(
        &out.join("plan.json"),
        serde_json::to_string_pretty(plan)? + "\n",
    )?;
    let nav = plan.navigation_target;
    let mut text = format!(
        "dry run, nothing moved: {perception}\nwould open a {:?} front, handle at ({:.2}, {:.2}, {:.2}) m in base_link\n\
         would drive to x {:.2} m, y {:.2} m, yaw {:.1} degrees, then follow {} of {} waypoints:\n",
        sighting.target.kind,
        sighting.target.handle_position.x,
        sighting.target.handle_position.y,
        sighting.target.handle_position.z,
        nav.x,
        nav.y,
        nav.yaw.to_degrees(),
        plan.executable_count,
        plan.waypoints.len()
    );
    for (k, w) in plan.waypoints.iter().enumerate() {
        let q = w.q.configuration();
        let b = w.q.base();
        text += &format!(
            "  {k}: base ({:.3}, {:.3}, {:.1} deg) lift {:.3} arm {:.3} yaw {:.2} {}\n",
            b.x,
            b.y,
            b.yaw.to_degrees(),
            q.lift,
            q.arm,
            q.wrist_yaw,
            if w.reached { "" } else { "(not reached)" }
        );
    }
    text += &format!(
        "wrote {}, {} and {}\n",
        out.join("frame_0.png").display(),
        out.join("plan.png").display(),
        out.join("plan.json").display()
    );
    Ok(text)
}

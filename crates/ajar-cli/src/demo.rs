//! `ajar demo`: one attempt at opening a cabinet in the simulator, with a report to look at.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_control::Attempt;
use ajar_eval::{
    run_episode, Condition, Detections, Episode, EpisodeRecord, EpisodeRun, Injection, Perception,
    Suite,
};
use ajar_image::{upright, write_png_rgb8};
use ajar_robot::StretchModel;

#[derive(Serialize)]
struct DemoEpisode<'a> {
    #[serde(flatten)]
    record: &'a EpisodeRecord,
    plan: Option<&'a ajar_planning::Plan>,
}

pub fn demo(seed: u64, perception: Perception, model: Option<&Path>, out: &Path) -> Result<String> {
    let loaded = match perception {
        Perception::Model => Some(crate::detect::load_model(model)?),
        Perception::Gt2d => None,
    };
    let (detections, perception_text) = match &loaded {
        Some((detector, device, name)) => (
            Detections::Model(detector, device),
            format!("the learned detector ({name}) on the colour image, lifted by ajar's geometry"),
        ),
        None => (
            Detections::Gt2d,
            "ground-truth 2-D detections lifted by ajar's geometry".to_string(),
        ),
    };
    // One episode of `large` from this seed, under the default condition.
    let suite = Suite::build("large", Some(1), Some(seed))?;
    let condition = Condition {
        perception,
        model: model.map(|m| m.display().to_string()),
        ..Condition::default()
    };
    let run = EpisodeRun {
        spec: &suite.specs[0],
        index: 0,
        injection: Injection::default(),
        swept: false,
    };
    let Episode {
        attempt,
        robot,
        record,
    } = run_episode(&run, &condition, detections)?;
    let unit = robot
        .scene()
        .units
        .iter()
        .find(|u| u.fronts.iter().any(|f| f.id == record.aimed_target))
        .context("target unit missing")?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let figures = write_frames(out, &attempt)?;
    write_plan(out, &attempt, &robot.planning_scene_in_base(3.0))?;
    let episode = DemoEpisode {
        record: &record,
        plan: attempt.plan.as_ref(),
    };
    std::fs::write(
        out.join("episode.json"),
        serde_json::to_string_pretty(&episode)? + "\n",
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
        html_escape(&unit.id),
        record.kind,
        html_escape(&perception_text),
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
    Ok(format!(
        "{outcome} with {perception_text}; {} of 10 waypoints, {:.1} s; report {}\n",
        record.waypoints_executed,
        record.wall_s,
        out.join("report.html").display()
    ))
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
            let picture = crate::perceive::overlay(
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

/// Draws the attempt's plan, if it has one, into `out/plan.png` over `scene` (primitives in the
/// base frame).
pub fn write_plan(out: &Path, attempt: &Attempt, scene: &[ajar_core::Primitive]) -> Result<()> {
    if let Some(plan) = &attempt.plan {
        let picture = crate::plan::draw_plan(&StretchModel::builtin(), plan, scene);
        picture.write_png(&out.join("plan.png"))?;
    }
    Ok(())
}

/// Writes `out/report.html`.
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
         <h2>The head camera</h2>{figures}<h2>The plan</h2><img src=\"plan.png\" width=\"900\"><p><a href=\"{json}\">{json}</a></p></body></html>\n",
        html_escape(outcome),
    );
    std::fs::write(out.join("report.html"), html)?;
    Ok(())
}

pub fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

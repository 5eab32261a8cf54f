//! `ajar demo`: one attempt at opening a cabinet in the simulator, with a report to look at.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

use ajar_control::{open_front, Attempt, SkillSettings};
use ajar_core::ArticulationKind;
use ajar_image::{upright, write_png_rgb8};
use ajar_perception::Detection;
use ajar_robot::StretchModel;
use ajar_sim::generate::{generate, GenerateParams};
use ajar_sim::sim_robot::SimRobot;
use ajar_sim::view::sample_view;

#[derive(Serialize)]
struct Episode<'a> {
    seed: u64,
    success: bool,
    waypoints_executed: usize,
    opening: f64,
    opening_unit: &'static str,
    kind: ArticulationKind,
    target: String,
    stage: Option<ajar_control::Stage>,
    reason: Option<String>,
    perception: &'static str,
    contact_extension_m: Option<f64>,
    look_again_shift_m: Option<f64>,
    plan: Option<&'a ajar_planning::Plan>,
    wall_s: f64,
}

fn gt_detections(robot: &mut SimRobot) -> ajar_core::Result<Vec<Detection>> {
    let labels = robot.current_labels();
    labels
        .objects
        .iter()
        .map(|o| {
            Ok(Detection {
                kind: o.kind,
                mask: ajar_core::mask::decode_rle(&o.mask_rle, &o.id)?,
                handle_px: o.handle_px,
                handle_orientation: o.handle_orientation,
                score: 1.0,
                id: Some(o.id.clone()),
            })
        })
        .collect()
}

/// Runs one attempt; returns (attempt, robot, target front index).
pub fn run_attempt(seed: u64, settings: &SkillSettings) -> Result<(Attempt, SimRobot, usize, f64)> {
    let start = std::time::Instant::now();
    let scene = generate(seed, &GenerateParams::default());
    let (view, calibration) = sample_view(&scene, seed)?;
    let target_id = view
        .labels
        .target
        .clone()
        .context("the scene has no target")?;
    let target = scene
        .fronts()
        .position(|(_, f)| f.id == target_id)
        .context("target front missing")?;
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let mut robot = SimRobot::new(
        scene,
        true_model,
        believed.clone(),
        view.intrinsics.clone(),
        view.placement.base,
        view.placement.joints,
        seed,
    );
    let attempt = open_front(
        &mut robot,
        &believed,
        &mut gt_detections,
        &mut |r: &mut SimRobot| Ok(r.planning_scene_in_base(3.0)),
        settings,
    )?;
    Ok((attempt, robot, target, start.elapsed().as_secs_f64()))
}

pub fn demo(seed: u64, out: &Path) -> Result<String> {
    let (attempt, robot, target, wall_s) = run_attempt(seed, &SkillSettings::default())?;
    let (unit, front) = robot
        .scene()
        .fronts()
        .nth(target)
        .context("target front missing")?;
    let kind = ajar_sim::world::articulation_kind(front);
    let opening = robot.physics.state[target].q;
    let door = kind != ArticulationKind::Drawer;
    let success = attempt.waypoints_executed >= 7 && (!door || opening > 60f64.to_radians());
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut figures = String::new();
    for (k, (label, frame)) in attempt.frames.iter().enumerate() {
        let (w, h) = (
            frame.intrinsics.width as usize,
            frame.intrinsics.height as usize,
        );
        let name = format!("frame_{k}.png");
        write_png_rgb8(&out.join(&name), h, w, &upright(&frame.rgb, w, h, 3))?;
        let _ = write!(
            figures,
            "<figure><img src=\"{name}\" width=\"240\"><figcaption>{label}</figcaption></figure>"
        );
    }
    if let Some(plan) = &attempt.plan {
        let picture = crate::plan::draw_plan(
            &StretchModel::builtin(),
            plan,
            &robot.planning_scene_in_base(3.0),
        );
        picture.write_png(&out.join("plan.png"))?;
    }
    let episode = Episode {
        seed,
        success,
        waypoints_executed: attempt.waypoints_executed,
        opening: if door { opening.to_degrees() } else { opening },
        opening_unit: if door { "deg" } else { "m" },
        kind,
        target: front.id.clone(),
        stage: attempt.stage,
        reason: attempt.reason.clone(),
        perception: "gt2d",
        contact_extension_m: attempt.contact_extension_m,
        look_again_shift_m: attempt.look_again_shift_m,
        plan: attempt.plan.as_ref(),
        wall_s,
    };
    std::fs::write(
        out.join("episode.json"),
        serde_json::to_string_pretty(&episode)? + "\n",
    )?;
    let outcome = if success {
        format!(
            "opened {} ({:?}) to {:.2} {}",
            front.id, kind, episode.opening, episode.opening_unit
        )
    } else {
        format!(
            "failed at {:?}: {}",
            attempt.stage,
            attempt.reason.clone().unwrap_or_default()
        )
    };
    let html = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>ajar demo, seed {seed}</title>\
         <style>body{{font-family:sans-serif;margin:2em}} figure{{display:inline-block;margin:0.5em}}</style></head><body>\
         <h1>ajar demo: seed {seed}</h1><p><b>{}</b></p>\
         <p>Unit {} ({:?} front), perception: ground-truth 2-D detections lifted by ajar's geometry; \
         {} of 10 waypoints executed; opening {:.2} {}; contact found after {} cm; target seen {} cm from where it was expected after navigating.</p>\
         <h2>The head camera</h2>{figures}<h2>The plan</h2><img src=\"plan.png\" width=\"900\"><p><a href=\"episode.json\">episode.json</a></p></body></html>\n",
        html_escape(&outcome),
        html_escape(&unit.id),
        kind,
        attempt.waypoints_executed,
        episode.opening,
        episode.opening_unit,
        attempt.contact_extension_m.map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
        attempt.look_again_shift_m.map_or("-".into(), |e| format!("{:.1}", e * 100.0)),
    );
    std::fs::write(out.join("report.html"), html)?;
    Ok(format!(
        "{outcome}; {} of 10 waypoints, {:.1} s; report {}\n",
        attempt.waypoints_executed,
        wall_s,
        out.join("report.html").display()
    ))
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

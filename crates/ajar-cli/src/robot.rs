//! `ajar robot ...`: the kinematic model from the command line.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::Serialize;

use ajar_core::PoseJson;
use ajar_robot::Configuration;

use crate::common::load_robot_model;

/// What `ajar robot` was asked.
#[derive(clap::Args)]
pub(crate) struct RobotArgs {
    #[command(subcommand)]
    command: RobotCommand,
}

#[derive(clap::Subcommand)]
enum RobotCommand {
    /// Joints with types and limits; grasp-centre and camera poses at the zero configuration.
    Info {
        /// A Stretch URDF (nominal or a robot's calibrated stretch.urdf); default: built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Pose of every link in base_link, as JSON.
    Fk {
        /// A Stretch URDF; default: built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Joint values by driver name, e.g. joint_lift=0.5,joint_arm=0.3 (unnamed joints are 0).
        #[arg(long, default_value = "")]
        q: String,
    },
    /// Write the model (built-in or loaded) as URDF with its collision primitives.
    Urdf {
        /// A Stretch URDF to read instead of the built-in model.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Output file; default: standard output.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Runs `ajar robot ...`.
pub(crate) fn run(args: RobotArgs) -> Result<String> {
    match args.command {
        RobotCommand::Info { urdf, json } => info(urdf.as_deref(), json),
        RobotCommand::Fk { urdf, q } => fk(urdf.as_deref(), &q),
        RobotCommand::Urdf { urdf, out } => export(urdf.as_deref(), out.as_deref()),
    }
}

#[derive(Serialize)]
struct JointRow {
    name: &'static str,
    kind: ajar_robot::JointKind,
    present: bool,
    lower: f64,
    upper: f64,
    max_velocity: f64,
    default_velocity: f64,
    contact_effort_pct_default: Option<(f64, f64)>,
}

#[derive(Serialize)]
struct Info {
    model: String,
    name: String,
    links: usize,
    moving_joints: usize,
    dex_wrist: bool,
    joints: Vec<JointRow>,
    base_max_speed_m_s: f64,
    base_max_speed_arm_out_m_s: f64,
    base_max_yaw_rate_rad_s: f64,
    grasp_center_at_zero: PoseJson,
    camera_color_optical_frame_at_zero: PoseJson,
}

fn info(urdf: Option<&Path>, json: bool) -> Result<String> {
    let model = load_robot_model(urdf)?;
    let zero = Configuration::default();
    let base = ajar_robot::BASE_LIMITS;
    let info = Info {
        model: model.source().to_string(),
        name: model.tree().name.clone(),
        links: model.tree().links().len(),
        moving_joints: model.tree().dof_count(),
        dex_wrist: model.has_dex_wrist(),
        joints: model
            .joints()
            .iter()
            .map(|j| JointRow {
                name: j.name,
                kind: j.kind,
                present: j.present,
                lower: j.limits.lower,
                upper: j.limits.upper,
                max_velocity: j.motion.max_velocity,
                default_velocity: j.motion.default_velocity,
                contact_effort_pct_default: j.motion.contact_effort_pct.map(|c| c.default),
            })
            .collect(),
        base_max_speed_m_s: base.max_wheel_speed,
        base_max_speed_arm_out_m_s: base.max_speed_arm_out,
        base_max_yaw_rate_rad_s: base.max_yaw_rate(),
        grasp_center_at_zero: PoseJson::from(&model.grasp_center(&zero)),
        camera_color_optical_frame_at_zero: PoseJson::from(&model.base_from_camera(0.0, 0.0)),
    };
    if json {
        return Ok(serde_json::to_string_pretty(&info)? + "\n");
    }
    let mut out = String::new();
    writeln!(out, "model: {} ({})", info.name, info.model)?;
    writeln!(
        out,
        "{} links, {} moving joints, dex wrist: {}",
        info.links,
        info.moving_joints,
        if info.dex_wrist { "yes" } else { "no" }
    )?;
    writeln!(out)?;
    writeln!(
        out,
        "{:<28} {:<10} {:>9} {:>9} {:>10} {:>10}  contact effort_pct",
        "driver joint", "type", "lower", "upper", "max vel", "default"
    )?;
    for j in &info.joints {
        if !j.present {
            writeln!(out, "{:<28} (not in this model)", j.name)?;
            continue;
        }
        let unit = if matches!(j.kind, ajar_robot::JointKind::Prismatic) {
            "m"
        } else {
            "rad"
        };
        let kind = format!("{:?}", j.kind).to_lowercase();
        let effort = j
            .contact_effort_pct_default
            .map_or("-".to_string(), |(lo, hi)| format!("[{lo}, {hi}]"));
        writeln!(
            out,
            "{:<28} {:<10} {:>7.3}{unit:<2} {:>7.3}{unit:<2} {:>8.2}/s {:>8.2}/s  {effort}",
            j.name, kind, j.lower, j.upper, j.max_velocity, j.default_velocity
        )?;
    }
    writeln!(
        out,
        "{:<28} {:<10} max {:.2} m/s ({:.2} m/s with the arm out), {:.2} rad/s turning",
        "base",
        "diff-drive",
        info.base_max_speed_m_s,
        info.base_max_speed_arm_out_m_s,
        info.base_max_yaw_rate_rad_s
    )?;
    writeln!(out)?;
    for (name, pose) in [
        ("link_grasp_center", &info.grasp_center_at_zero),
        (
            "camera_color_optical_frame",
            &info.camera_color_optical_frame_at_zero,
        ),
    ] {
        let [x, y, z] = pose.translation;
        let [qx, qy, qz, qw] = pose.rotation_xyzw;
        writeln!(
            out,
            "{name} at zero, in base_link: xyz ({x:.4}, {y:.4}, {z:.4}) m, quaternion xyzw ({qx:.4}, {qy:.4}, {qz:.4}, {qw:.4})"
        )?;
    }
    Ok(out)
}

/// Parses `name=value,name=value`.
fn parse_assignments(text: &str) -> Result<Vec<(String, f64)>> {
    let mut pairs = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some((name, value)) = item.split_once('=') else {
            bail!("--q: {item:?} is not name=value");
        };
        let value: f64 = value
            .trim()
            .parse()
            .with_context(|| format!("--q: {name}: {value:?} is not a number"))?;
        pairs.push((name.trim().to_string(), value));
    }
    Ok(pairs)
}

#[derive(Serialize)]
struct FkOutput {
    links: BTreeMap<String, PoseJson>,
}

fn fk(urdf: Option<&Path>, q: &str) -> Result<String> {
    let model = load_robot_model(urdf)?;
    let positions = model
        .tree_positions_from_named(&parse_assignments(q)?)
        .context("--q")?;
    let poses = model.link_poses_at(&positions)?;
    let output = FkOutput {
        links: poses
            .into_iter()
            .map(|(name, pose)| (name.to_string(), PoseJson::from(&pose)))
            .collect(),
    };
    Ok(serde_json::to_string_pretty(&output)? + "\n")
}

fn export(urdf: Option<&Path>, out: Option<&Path>) -> Result<String> {
    let model = load_robot_model(urdf)?;
    let text = ajar_robot::write_urdf(model.tree());
    match out {
        Some(path) => {
            ajar_core::write_atomic(path, &text)?;
            Ok(format!("wrote {}\n", path.display()))
        }
        None => Ok(text),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_parse_and_reject_garbage() {
        let pairs = parse_assignments("joint_lift=0.5, joint_arm=0.3,").unwrap();
        assert_eq!(
            pairs,
            vec![("joint_lift".into(), 0.5), ("joint_arm".into(), 0.3)]
        );
        assert!(parse_assignments("joint_lift")
            .unwrap_err()
            .to_string()
            .contains("name=value"));
        assert!(parse_assignments("joint_lift=high")
            .unwrap_err()
            .to_string()
            .contains("not a number"));
        assert!(parse_assignments("").unwrap().is_empty());
    }
}

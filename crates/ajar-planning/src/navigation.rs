//! Where the base should stand to open a front.
//!
//! The authors' table gives, per articulation type, a base position in the handle frame
//! (lateral > 0 = left of the handle when facing the front, out = along the outward normal):
//! drawer (0.025, 0.725), left-hinged (0.65, 0.45), right-hinged (-0.125, 0.625). The robot stands
//! with its arm (which extends along base -y) pointing at the front, i.e. base +y along the
//! outward normal. Our planner moves the base only as a differential drive can (turn, then drive),
//! and keeps 8 cm of arm in reserve at the first waypoint for touch; from the authors' door
//! stances it runs out of arm as a door swings toward it. Its table ([`table_offset`]) was
//! refitted the authors' way, data-driven (`cargo run --release -p ajar-planning --example
//! fit_table`): the offsets whose plans reach all ten waypoints most often on 240 seeded cases
//! outside the benchmark set (seeds 100,000+): left-hinged 77 of 77 from (0.85, 0.95),
//! right-hinged 74 of 74 from (0.375, 0.825), where the authors' poses reach 0 of 77 and 13 of 74. When the table's pose collides or its plan falls short,
//! [`search`] tries a grid of nearby poses and keeps the one whose plan reaches the most waypoints
//! in a row.

use nalgebra::Point3;

use ajar_core::{Articulation, ArticulationKind, BasePose, Error, Result};

use crate::trajectory::handle_frame;

/// Our (lateral, out) offsets in the handle frame: the authors' for drawers, refitted for doors.
pub(crate) fn table_offset(kind: ArticulationKind) -> Result<(f64, f64)> {
    match kind {
        ArticulationKind::LeftHinged => Ok((0.85, 0.95)),
        ArticulationKind::RightHinged => Ok((0.375, 0.825)),
        other => authors_table_offset(other),
    }
}

/// The authors' (lateral, out) offsets in the handle frame.
pub fn authors_table_offset(kind: ArticulationKind) -> Result<(f64, f64)> {
    match kind {
        ArticulationKind::Drawer => Ok((0.025, 0.725)),
        ArticulationKind::LeftHinged => Ok((0.65, 0.45)),
        ArticulationKind::RightHinged => Ok((-0.125, 0.625)),
        other => Err(Error::Infeasible {
            what: format!("a navigation target for a {other:?} front").to_lowercase(),
            why: "top- and bottom-hinged flaps are not supported yet".into(),
        }),
    }
}

/// The base pose (start frame) at handle-frame offset (lateral, out) with a yaw offset (rad).
pub fn base_pose_at(
    articulation: &Articulation,
    lateral: f64,
    out: f64,
    yaw_offset: f64,
) -> Result<BasePose> {
    let s_from_h = handle_frame(articulation)?;
    let p = s_from_h * Point3::new(lateral, out, 0.0);
    let normal = s_from_h.rotation * nalgebra::Vector3::y();
    // Base +y along the outward normal: yaw = heading of the normal minus 90 degrees.
    let yaw = normal.y.atan2(normal.x) - std::f64::consts::FRAC_PI_2 + yaw_offset;
    Ok(BasePose::new(p.x, p.y, wrap(yaw)))
}

/// The table's base pose.
pub(crate) fn table_target(articulation: &Articulation) -> Result<BasePose> {
    let (lateral, out) = table_offset(articulation.kind)?;
    base_pose_at(articulation, lateral, out, 0.0)
}

/// The authors' navigation target, for their recipe.
pub(crate) fn authors_table_target(articulation: &Articulation) -> Result<BasePose> {
    let (lateral, out) = authors_table_offset(articulation.kind)?;
    base_pose_at(articulation, lateral, out, 0.0)
}

/// Candidate poses around the table's, nearest first: lateral and out offsets within 0.3 m in
/// 0.1 m steps, yaw within 20 degrees in 10 degree steps.
pub(crate) fn candidates(articulation: &Articulation) -> Result<Vec<BasePose>> {
    let (lateral, out) = table_offset(articulation.kind)?;
    let mut grid = Vec::new();
    for dl in [-0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3] {
        for dout in [-0.2, -0.1, 0.0, 0.1, 0.2, 0.3] {
            for dyaw in [-20.0f64, -10.0, 0.0, 10.0, 20.0] {
                let cost = f64::hypot(dl, dout) + dyaw.abs().to_radians() * 0.3;
                grid.push((cost, dl, dout, dyaw.to_radians()));
            }
        }
    }
    grid.sort_by(|a, b| a.0.total_cmp(&b.0));
    grid.into_iter()
        .filter(|(_, _, dout, _)| out + dout > 0.25)
        .map(|(_, dl, dout, dyaw)| base_pose_at(articulation, lateral + dl, out + dout, dyaw))
        .collect()
}

/// Tries candidates in order with `evaluate` (reached waypoints for a base pose) and keeps the
/// best, stopping at the first that reaches `enough`. Returns (pose, its score, tries).
pub(crate) fn search(
    candidates: &[BasePose],
    enough: usize,
    mut evaluate: impl FnMut(&BasePose) -> usize,
) -> Option<(BasePose, usize, usize)> {
    let mut best: Option<(BasePose, usize)> = None;
    for (tries, pose) in candidates.iter().enumerate() {
        let score = evaluate(pose);
        if best.as_ref().is_none_or(|(_, s)| score > *s) {
            best = Some((*pose, score));
        }
        if score >= enough {
            return Some((*pose, score, tries + 1));
        }
    }
    best.map(|(p, s)| (p, s, candidates.len()))
}

/// Wraps an angle to (-pi, pi].
pub(crate) fn wrap(angle: f64) -> f64 {
    let mut a = angle % std::f64::consts::TAU;
    if a > std::f64::consts::PI {
        a -= std::f64::consts::TAU;
    } else if a <= -std::f64::consts::PI {
        a += std::f64::consts::TAU;
    }
    a
}

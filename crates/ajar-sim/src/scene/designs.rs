//! Front designs of real furniture that the classic generator does not make, for
//! [`GenerateParams::wider_designs`](super::GenerateParams): a pass over a generated room that
//! restyles whole units, as a maker styles a whole cabinet.
//!
//! Per unit, with its own random stream (so the classic rooms stay byte for byte the same):
//!
//! ```text
//!   40%  as generated
//!   20%  doors with a bar along the edge away from the floor's reach limit: the top edge of a
//!        floor unit's door, the bottom edge of a wall unit's (horizontal, 50-85% of the width)
//!   20%  doors with a knob in the corner by the free edge (top corner, bottom on wall units)
//!   20%  tall pull-outs: every door at most 0.4 m wide and 0.5 m tall becomes a drawer that
//!        slides out, with a vertical bar in its middle (a larder or spice pull-out)
//! ```
//!
//! Not made (yet): centre stiles between door pairs, glass doors (the dataset's restyling adds
//! glass panels), drawers inside doors, fronts without handles (the robot needs a handle).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::format::{BarOrientation, FrontKind, HandleKind, Hinge, Scene};
use super::generate::random_recoil;

/// The random stream of the designs pass, apart from the room's own draws.
const DESIGNS_STREAM: u64 = 0x6465_7369_676e;
/// A unit whose bottom is this high hangs on the wall.
const WALL_UNIT_ELEVATION_M: f64 = 1.0;

/// One unit's restyling.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Design {
    AsGenerated,
    EdgeBar,
    CornerKnob,
    TallPullOut,
}

/// Restyles `scene`'s units (see the module docs), drawing from `seed`.
pub(super) fn widen(scene: &mut Scene, seed: u64, recoil_probability: f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ DESIGNS_STREAM);
    for unit in &mut scene.units {
        let design = match rng.random_range(0..10) {
            0..=3 => Design::AsGenerated,
            4 | 5 => Design::EdgeBar,
            6 | 7 => Design::CornerKnob,
            _ => Design::TallPullOut,
        };
        let wall_unit = unit.elevation > WALL_UNIT_ELEVATION_M;
        // Near the edge the robot reaches: the top of a floor unit, the bottom of a wall unit.
        let edge_v = if wall_unit { 0.08 } else { 0.92 };
        let bar_share = rng.random_range(0.5..0.85);
        let depth = unit.depth;
        for front in &mut unit.fronts {
            let Some(handle) = front.handle.as_mut() else {
                continue;
            };
            if front.kind != FrontKind::Door {
                continue;
            }
            let panel_width = front.width - front.gap;
            match design {
                Design::AsGenerated => {}
                Design::EdgeBar => {
                    handle.kind = HandleKind::Bar;
                    handle.orientation = BarOrientation::Horizontal;
                    handle.length = (bar_share * panel_width).max(0.08);
                    handle.u = 0.5;
                    handle.v = edge_v;
                }
                Design::CornerKnob => {
                    handle.kind = HandleKind::Knob;
                    handle.orientation = BarOrientation::Horizontal;
                    handle.length = handle.diameter * 2.2;
                    // By the free edge, as far in as a hand's width.
                    let inset = (0.05 / panel_width).min(0.2);
                    handle.u = match front.hinge {
                        Some(Hinge::Right) => inset,
                        _ => 1.0 - inset,
                    };
                    handle.v = edge_v;
                }
                Design::TallPullOut => {
                    if front.width > 0.4 || front.height < 0.5 {
                        continue;
                    }
                    front.kind = FrontKind::Drawer;
                    front.hinge = None;
                    front.id = front.id.replace("/door_", "/drawer_");
                    let tray = (depth - 0.05).clamp(0.2, 0.55);
                    front.drawer_depth = Some(tray);
                    front.joint.upper = tray * 0.85;
                    front.joint.damping = rng.random_range(2.0..8.0);
                    front.joint.friction = rng.random_range(1.0..4.0);
                    front.joint.recoil = random_recoil(&mut rng, true, recoil_probability);
                    handle.kind = HandleKind::Bar;
                    handle.orientation = BarOrientation::Vertical;
                    handle.length = (0.5 * front.height).clamp(0.12, 0.35);
                    handle.u = 0.5;
                    handle.v = if wall_unit { 0.3 } else { 0.65 };
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{generate, GenerateParams};
    use super::*;

    #[test]
    fn wider_designs_restyle_doors_and_leave_classic_rooms_alone() {
        let wide = GenerateParams {
            wider_designs: true,
            ..GenerateParams::default()
        };
        let (mut edge_bars, mut corner_knobs, mut pull_outs) = (0, 0, 0);
        for seed in 0..60 {
            let classic = generate(seed, &GenerateParams::default());
            let widened = generate(seed, &wide);
            assert!(widened.validate().is_ok(), "seed {seed}");
            assert_eq!(classic.units.len(), widened.units.len());
            for (a, b) in classic.fronts().zip(widened.fronts()) {
                let (before, after) = (a.1, b.1);
                let (Some(h0), Some(h1)) = (before.handle, after.handle) else {
                    continue;
                };
                if before.kind == FrontKind::Door && after.kind == FrontKind::Drawer {
                    pull_outs += 1;
                    assert!(after.drawer_depth.is_some() && after.hinge.is_none());
                    assert_eq!(h1.orientation, BarOrientation::Vertical);
                    assert!(after.id.contains("/drawer_"), "{}", after.id);
                } else if h0 != h1 {
                    assert_eq!(before.kind, FrontKind::Door, "only doors restyled");
                    match h1.kind {
                        HandleKind::Knob => corner_knobs += 1,
                        _ => {
                            assert_eq!(h1.orientation, BarOrientation::Horizontal);
                            edge_bars += 1;
                        }
                    }
                    assert!(h1.v < 0.1 || h1.v > 0.9, "at an edge: {}", h1.v);
                }
            }
        }
        assert!(
            edge_bars > 10 && corner_knobs > 10 && pull_outs > 3,
            "{edge_bars} {corner_knobs} {pull_outs}"
        );
    }
}

//! Front designs of real furniture that the classic generator does not make, for
//! [`GenerateParams::wider_designs`](super::GenerateParams): a pass over a generated room that
//! restyles whole units, as a maker styles a whole cabinet.
//!
//! Per unit, with its own random stream (so the classic rooms stay byte for byte the same):
//!
//! ```text
//!   20%  as generated
//!   10%  glass doors: every door over 0.4 m tall framed around a glass sheet (display cabinets)
//!   10%  door pairs with a centre stile: a fixed upright board 3-6 cm wide between the two
//!        doors of each pair, which narrow to make room for it
//!   20%  doors with a bar along the edge away from the floor's reach limit: the top edge of a
//!        floor unit's door, the bottom edge of a wall unit's (horizontal, 50-85% of the width)
//!   20%  doors with a knob in the corner by the free edge (top corner, bottom on wall units)
//!   20%  tall pull-outs: every door at most 0.4 m wide and 0.5 m tall becomes a drawer that
//!        slides out, with a vertical bar in its middle (a larder or spice pull-out)
//! ```
//!
//! The glass and stile designs draw their sizes from a second stream, so the units of the other
//! designs are the same as before they came.
//!
//! Not made (yet): drawers inside doors, fronts without handles (the robot needs a handle).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::format::{
    BarOrientation, FramedPanel, FrontKind, HandleKind, Hinge, Material, MaterialKind, PanelStyle,
    Scene, Stile, Unit,
};
use super::generate::random_recoil;

/// The random stream of the designs pass, apart from the room's own draws.
const DESIGNS_STREAM: u64 = 0x6465_7369_676e;
/// The random stream of the glass and stile designs' sizes.
const FRAMES_STREAM: u64 = 0x6672_616d_6573;
/// A unit whose bottom is this high hangs on the wall.
const WALL_UNIT_ELEVATION_M: f64 = 1.0;

/// One unit's restyling.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Design {
    AsGenerated,
    GlassDoors,
    CentreStile,
    EdgeBar,
    CornerKnob,
    TallPullOut,
}

/// Restyles `scene`'s units (see the module docs), drawing from `seed`.
pub(super) fn widen(scene: &mut Scene, seed: u64, recoil_probability: f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ DESIGNS_STREAM);
    let mut frames_rng = ChaCha8Rng::seed_from_u64(seed ^ FRAMES_STREAM);
    for unit in &mut scene.units {
        let design = match rng.random_range(0..10) {
            0 | 1 => Design::AsGenerated,
            2 => Design::GlassDoors,
            3 => Design::CentreStile,
            4 | 5 => Design::EdgeBar,
            6 | 7 => Design::CornerKnob,
            _ => Design::TallPullOut,
        };
        let wall_unit = unit.elevation > WALL_UNIT_ELEVATION_M;
        // Near the edge the robot reaches: the top of a floor unit, the bottom of a wall unit.
        let edge_v = if wall_unit { 0.08 } else { 0.92 };
        let bar_share = rng.random_range(0.5..0.85);
        match design {
            Design::GlassDoors => glaze_doors(unit, &mut frames_rng),
            Design::CentreStile => add_centre_stiles(unit, &mut frames_rng),
            _ => {}
        }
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
                Design::AsGenerated | Design::GlassDoors | Design::CentreStile => {}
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

/// Frames every door of `unit` over 0.4 m tall around a glass sheet; shorter doors get a plain
/// frame of the same rails, as a maker would.
fn glaze_doors(unit: &mut Unit, rng: &mut ChaCha8Rng) {
    let rail = rng.random_range(0.045..0.08);
    let proud = rng.random_range(0.006..0.012);
    let glass = Material {
        kind: MaterialKind::Glass,
        color: [rng.random_range(0.15..0.6); 3],
    };
    for front in &mut unit.fronts {
        if front.kind != FrontKind::Door {
            continue;
        }
        let tall = front.height - front.gap > 0.4;
        front.panel = Some(FramedPanel {
            style: if tall {
                PanelStyle::Glass
            } else {
                PanelStyle::Shaker
            },
            rail,
            proud,
            glass: tall.then_some(glass),
            glazing_bars: None,
        });
    }
}

/// Between the doors of each pair (a left-hinged door whose slot ends where a right-hinged one's
/// begins, same row), a stile 3-6 cm wide; both doors narrow by half of it at the meeting edge.
fn add_centre_stiles(unit: &mut Unit, rng: &mut ChaCha8Rng) {
    let width = rng.random_range(0.03..0.06);
    for k in 1..unit.fronts.len() {
        let (before, after) = unit.fronts.split_at_mut(k);
        let (a, b) = (&mut before[k - 1], &mut after[0]);
        let pair = a.hinge == Some(Hinge::Left)
            && b.hinge == Some(Hinge::Right)
            && (a.left + a.width - b.left).abs() < 1e-6
            && (a.bottom - b.bottom).abs() < 1e-6
            && (a.height - b.height).abs() < 1e-6
            && a.width.min(b.width) > width + 0.15;
        if !pair {
            continue;
        }
        a.width -= width / 2.0;
        b.left += width / 2.0;
        b.width -= width / 2.0;
        unit.stiles.push(Stile {
            left: a.left + a.width,
            bottom: a.bottom,
            width,
            height: a.height,
        });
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

    #[test]
    fn glass_doors_are_framed_and_stiles_sit_between_narrowed_pairs() {
        let wide = GenerateParams {
            wider_designs: true,
            ..GenerateParams::default()
        };
        let (mut glass, mut stiles) = (0, 0);
        for seed in 0..80 {
            let classic = generate(seed, &GenerateParams::default());
            let widened = generate(seed, &wide);
            for (before, unit) in classic.units.iter().zip(&widened.units) {
                for front in &unit.fronts {
                    if let Some(panel) = front.panel {
                        assert_eq!(front.kind, FrontKind::Door, "{}", front.id);
                        if panel.style == PanelStyle::Glass {
                            glass += 1;
                            assert!(front.height > 0.4 && panel.glass.is_some());
                        }
                    }
                }
                for stile in &unit.stiles {
                    stiles += 1;
                    // A left door ends where the stile begins, a right door begins where it ends.
                    let meets = |x: f64, hinge: Hinge, right_edge: bool| {
                        unit.fronts.iter().any(|f| {
                            f.hinge == Some(hinge)
                                && (f.bottom - stile.bottom).abs() < 1e-9
                                && ((if right_edge { f.left + f.width } else { f.left }) - x).abs()
                                    < 1e-9
                        })
                    };
                    assert!(meets(stile.left, Hinge::Left, true), "{}", unit.id);
                    assert!(meets(stile.left + stile.width, Hinge::Right, false));
                    assert!((0.03..0.06).contains(&stile.width));
                }
                if !unit.stiles.is_empty() {
                    // The unit's doors lost exactly the stiles' widths.
                    let span = |u: &Unit| u.fronts.iter().map(|f| f.width).sum::<f64>();
                    let taken: f64 = unit.stiles.iter().map(|s| s.width).sum();
                    assert!((span(before) - span(unit) - taken).abs() < 1e-9);
                }
            }
        }
        assert!(
            glass > 5 && stiles > 5,
            "{glass} glass doors, {stiles} stiles"
        );
    }
}

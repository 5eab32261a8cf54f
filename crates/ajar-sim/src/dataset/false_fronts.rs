//! Sink false fronts for dataset views: the fixed panel above a sink base's doors, which looks
//! like a drawer front and does not open.
//!
//! ```text
//!   +---------------------+   <- worktop
//!   |     false front     |   the full-width "drawer" of a drawer-over-doors base unit:
//!   +----------+----------+      no handle, no travel, never labelled
//!   |          |          |
//!   |   door   |   door   |
//!   +----------+----------+
//! ```
//!
//! Kitchens have one at every sink; real-dev's labels leave them out ("sink false fronts left
//! out"), and a robot that took one for a drawer would pull on a panel that does not move. The
//! generator's drawer-over-doors base units (`kitchen_base`) have the shape; in a share of them,
//! for one view, the drawer loses its handle and its travel and its label. The study's scenes
//! are not changed.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::scene::{FrontKind, Scene};

/// Share of drawer-over-doors base units whose drawer is made a false front.
pub(super) const FALSE_FRONT_SHARE: f64 = 0.35;

/// The draws of a view's false fronts: their own, so that views without a drawer over doors
/// draw what they drew before false fronts came.
pub(super) fn false_front_rng(look_seed: u64) -> ChaCha8Rng {
    use rand::SeedableRng;
    ChaCha8Rng::seed_from_u64(look_seed ^ 0x0066_616c_7365)
}

/// Makes the full-width top drawer of a share of `scene`'s drawer-over-doors base units a false
/// front (no handle, no travel); returns their ids, whose labels the view must drop.
pub(super) fn sink_false_fronts(scene: &mut Scene, rng: &mut ChaCha8Rng) -> Vec<String> {
    let mut ids = Vec::new();
    for unit in scene
        .units
        .iter_mut()
        .filter(|u| u.elevation < 0.1 && u.countertop.is_some())
    {
        let has_door = unit.fronts.iter().any(|f| f.kind == FrontKind::Door);
        let top = unit
            .fronts
            .iter()
            .map(|f| f.bottom + f.height)
            .fold(f64::NEG_INFINITY, f64::max);
        // The unit's one drawer, on top of everything and (nearly) as wide as the unit.
        let mut drawers = unit
            .fronts
            .iter()
            .enumerate()
            .filter(|(_, f)| f.kind == FrontKind::Drawer);
        let (Some((k, drawer)), None) = (drawers.next(), drawers.next()) else {
            continue;
        };
        let on_top = drawer.bottom + drawer.height >= top - 1e-6;
        if !has_door || !on_top || drawer.width < unit.width * 0.9 {
            continue;
        }
        if !rng.random_bool(FALSE_FRONT_SHARE) {
            continue;
        }
        let front = &mut unit.fronts[k];
        front.handle = None;
        front.joint.lower = front.joint.initial;
        front.joint.upper = front.joint.initial;
        ids.push(front.id.clone());
    }
    ids
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, Environment, GenerateParams};
    use rand::SeedableRng;

    #[test]
    fn false_fronts_are_the_handleless_fixed_drawers_over_sink_doors() {
        let params = GenerateParams {
            environment: Some(Environment::Kitchen),
            ..GenerateParams::default()
        };
        let (mut made, mut candidates) = (0, 0);
        for seed in 0..60u64 {
            let mut scene = generate(seed, &params);
            let before = scene.clone();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let ids = sink_false_fronts(&mut scene, &mut rng);
            made += ids.len();
            for (unit, original) in scene.units.iter().zip(&before.units) {
                let doors = unit
                    .fronts
                    .iter()
                    .filter(|f| f.kind == FrontKind::Door)
                    .count();
                let drawers = unit
                    .fronts
                    .iter()
                    .filter(|f| f.kind == FrontKind::Drawer)
                    .count();
                let base = unit.elevation < 0.1 && unit.countertop.is_some();
                if base && doors > 0 && drawers == 1 {
                    candidates += 1;
                }
                for (front, was) in unit.fronts.iter().zip(&original.fronts) {
                    if ids.contains(&front.id) {
                        assert_eq!(front.kind, FrontKind::Drawer);
                        assert!(base && doors > 0 && drawers == 1, "{}", front.id);
                        assert!(front.handle.is_none(), "{} keeps its handle", front.id);
                        assert_eq!(front.joint.lower, front.joint.upper);
                        assert!(front.width >= unit.width * 0.9);
                    } else {
                        assert_eq!(front, was, "{} changed", front.id);
                    }
                }
            }
        }
        assert!(
            candidates >= 10,
            "{candidates} drawer-over-doors units in 60 kitchens"
        );
        let share = made as f64 / candidates as f64;
        assert!(
            (0.15..0.6).contains(&share),
            "{made} of {candidates} made false fronts"
        );
    }
}

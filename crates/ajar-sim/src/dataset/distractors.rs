//! Things in real rooms that look like cabinet fronts but are not, for dataset views: framed
//! pictures, mirrors, TVs and windows on the walls, room doors with lever handles, fridges,
//! dishwashers, ovens, washers and dryers, microwaves on worktops, beds with footboards, sofas,
//! chairs with backs, tables, bookcases, radiators, bins, boxes and curtains.
//!
//! Every piece is a [`Solid`] of [`Part::Clutter`], so it is rendered, occludes fronts and casts
//! shadows, but is never labelled. Items stand along the walls the generator leaves bare (and
//! beside or above the cabinet run), each in its own *item frame*: origin on the floor at the
//! wall's surface, x into the room, z up, y = z x x, as a unit's frame. The scene itself is not
//! changed: the study never sees these.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use ajar_core::BasePose;

use super::furniture::{self, Parts};
use crate::render::FOOTPRINT_RADIUS;
use crate::scene::{Light, Part, Scene, Solid};

/// One distractor: its solids in the room, where it stands, and a point worth looking at.
#[derive(Debug, Clone)]
pub(super) struct Item {
    /// What it is, for people (`"picture"`, `"fridge"`...): read by test messages and `Debug`.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(super) name: &'static str,
    /// Its solids, room frame.
    pub(super) solids: Vec<Solid>,
    /// The item frame in the room.
    pub(super) room_from_item: Isometry3<f64>,
    /// For floor-standing items: depth into the room and width along the wall (m), the box
    /// `[0, depth] x [-width / 2, width / 2]` of the item frame the robot must keep out of.
    pub(super) footprint: Option<[f64; 2]>,
    /// A point on the item for the head to look at (room frame).
    pub(super) centre: Point3<f64>,
    /// A light the item brings (a window's daylight).
    pub(super) light: Option<Light>,
}

impl Item {
    /// Whether a robot footprint disc of `radius` about `centre` (room x, y) overlaps the item.
    pub(super) fn blocks(&self, centre: &Point3<f64>, radius: f64) -> bool {
        let Some([depth, width]) = self.footprint else {
            return false;
        };
        let local = self.room_from_item.inverse() * Point3::new(centre.x, centre.y, 0.0);
        let dx = (local.x - depth / 2.0).abs() - depth / 2.0;
        let dy = local.y.abs() - width / 2.0;
        dx.max(0.0).hypot(dy.max(0.0)) < radius
    }
}

/// A bare stretch of wall: where it starts, the direction items run along it (their y axis), its
/// length, and the yaw of its inward normal (their x axis).
struct Wall {
    start: [f64; 2],
    along: [f64; 2],
    length: f64,
    yaw: f64,
}

impl Wall {
    /// The cabinet run's wall (y = 0) at `x`, for an item centred there at t = -width / 2:
    /// above or on a unit of the run.
    fn behind_unit_at(x: f64) -> Self {
        Self {
            start: [x, 0.0],
            along: [-1.0, 0.0],
            length: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        }
    }

    fn frame(&self, t: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(
                self.start[0] + self.along[0] * t,
                self.start[1] + self.along[1] * t,
                0.0,
            ),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), self.yaw),
        )
    }
}

/// The walls of `scene` with the free intervals along each (start, end), in along-wall metres.
fn free_walls(scene: &Scene) -> Vec<(Wall, Vec<(f64, f64)>)> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let [sx, sy, _] = scene.room.size;
    // The generator's cabinets stand against the wall at y = 0; keep their span (and the side
    // walls' first 0.85 m, which their depth may reach) clear.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for unit in &scene.units {
        lo = lo.min(unit.pose.x - unit.width / 2.0 - 0.05);
        hi = hi.max(unit.pose.x + unit.width / 2.0 + 0.05);
    }
    let front_wall_free = if lo > hi {
        vec![(0.1, sx - 0.1)]
    } else {
        // Along this wall t runs from x = sx toward x = 0.
        vec![(0.1, sx - hi), (sx - lo, sx - 0.1)]
    };
    vec![
        (
            Wall {
                start: [sx, 0.0],
                along: [-1.0, 0.0],
                length: sx,
                yaw: FRAC_PI_2,
            },
            front_wall_free,
        ),
        (
            Wall {
                start: [0.0, sy],
                along: [1.0, 0.0],
                length: sx,
                yaw: -FRAC_PI_2,
            },
            vec![(0.1, sx - 0.1)],
        ),
        (
            Wall {
                start: [0.0, 0.0],
                along: [0.0, 1.0],
                length: sy,
                yaw: 0.0,
            },
            vec![(0.85, sy - 0.1)],
        ),
        (
            Wall {
                start: [sx, sy],
                along: [0.0, -1.0],
                length: sy,
                yaw: PI,
            },
            vec![(0.1, sy - 0.85)],
        ),
    ]
}

/// Distractors for `scene`, drawn from `rng`.
pub(super) fn distractors(scene: &Scene, rng: &mut ChaCha8Rng) -> Vec<Item> {
    let mut items = Vec::new();
    let ceiling = scene.room.size[2];
    for (wall, free) in free_walls(scene) {
        for (start, end) in free {
            let mut t = start + rng.random_range(0.0..0.6);
            while t < end {
                let kind = furniture::pick_kind(rng, wall.yaw == std::f64::consts::FRAC_PI_2);
                let parts = furniture::build(kind, rng, ceiling);
                if t + parts.width > end {
                    // Try a narrow wall item in what is left, then move on.
                    if end - t > 0.5 && rng.random_bool(0.5) {
                        let picture = furniture::build(furniture::Kind::Picture, rng, ceiling);
                        if t + picture.width <= end {
                            items.push(place(picture, &wall, t));
                        }
                    }
                    break;
                }
                let (low, width) = (parts.low, parts.width);
                let centre_t = t + width / 2.0;
                items.push(place(parts, &wall, t));
                // A picture, mirror or TV above what is low.
                if low && rng.random_bool(0.5) {
                    let above = furniture::build(furniture::Kind::Picture, rng, ceiling);
                    let t_above = centre_t - above.width / 2.0;
                    if t_above >= 0.0 && t_above + above.width <= wall.length {
                        items.push(place(above, &wall, t_above));
                    }
                }
                t += width + rng.random_range(0.05..0.8);
            }
        }
    }
    // A microwave on one worktop in four, against the wall.
    for unit in scene.units.iter().filter(|u| u.elevation < 0.1) {
        let Some(countertop) = unit.countertop else {
            continue;
        };
        if !rng.random_bool(0.25) {
            continue;
        }
        let mut parts = super::appliances::microwave(rng);
        if parts.width > unit.width - 0.05 {
            continue;
        }
        parts.raise(unit.height + countertop.thickness);
        let slack = (unit.width - parts.width) / 2.0 - 0.02;
        let wall = Wall::behind_unit_at(unit.pose.x + rng.random_range(-slack..=slack));
        let t = -parts.width / 2.0;
        let mut item = place(parts, &wall, t);
        // It stands on the unit, not on the floor: nothing for the robot to keep out of.
        item.footprint = None;
        items.push(item);
    }
    // Above low cabinets (dressers, sideboards, desks): a picture, mirror, TV or window.
    for unit in scene.units.iter().filter(|u| u.elevation < 0.1) {
        let top = unit.height + unit.countertop.map_or(0.0, |c| c.thickness);
        let covered = scene.units.iter().any(|w| {
            w.elevation > 0.5 && (w.pose.x - unit.pose.x).abs() < (w.width + unit.width) / 2.0
        });
        if covered || top > 1.25 || !rng.random_bool(0.4) {
            continue;
        }
        let mut parts = furniture::build(furniture::Kind::Picture, rng, ceiling);
        let lift = (top + 0.35 - parts.bottom).max(0.0);
        if parts.top + lift > ceiling - 0.1 || parts.width > unit.width + 0.2 {
            continue;
        }
        parts.raise(lift);
        let wall = Wall::behind_unit_at(unit.pose.x);
        let t = -parts.width / 2.0;
        items.push(place(parts, &wall, t));
    }
    items
}

/// `parts` (item frame, y from 0 to its width) placed on `wall` from `t`.
fn place(parts: Parts, wall: &Wall, t: f64) -> Item {
    let room_from_item = wall.frame(t + parts.width / 2.0);
    let solids = parts
        .pieces
        .iter()
        .map(|(shape, pose, material)| Solid {
            shape: *shape,
            room_from_shape: room_from_item * pose,
            material: *material,
            part: Part::Clutter,
            mesh: None,
        })
        .collect();
    Item {
        name: parts.name,
        solids,
        room_from_item,
        footprint: (!parts.on_wall).then_some([parts.depth, parts.width]),
        centre: room_from_item
            * Point3::new(parts.depth / 2.0, 0.0, (parts.bottom + parts.top) / 2.0),
        light: parts.light.map(|(p, intensity, color)| Light {
            position: {
                let q = room_from_item * Point3::from(p);
                [q.x, q.y, q.z]
            },
            intensity,
            color,
        }),
    }
}

/// Removes the items a robot at `base` would stand in; returns how many went.
pub(super) fn clear_around(items: &mut Vec<Item>, base: &BasePose) -> usize {
    let centre = base.world_from_base() * Point3::new(-0.12, 0.0, 0.0);
    let before = items.len();
    items.retain(|i| !i.blocks(&centre, FOOTPRINT_RADIUS + 0.05));
    before - items.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, GenerateParams};
    use rand::SeedableRng;

    #[test]
    fn rooms_get_many_distractors_clear_of_the_cabinets() {
        let mut total = 0;
        for seed in 0..20u64 {
            let scene = generate(seed, &GenerateParams::default());
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let items = distractors(&scene, &mut rng);
            assert!(items.len() >= 3, "seed {seed}: {} items", items.len());
            total += items.len();
            let [sx, sy, sz] = scene.room.size;
            for item in &items {
                for s in &item.solids {
                    let c = s.room_from_shape.translation.vector;
                    assert!(
                        c.x > -0.01 && c.y > -0.01 && c.x < sx + 0.01 && c.y < sy + 0.01,
                        "seed {seed}: {} outside the room at {c:?}",
                        item.name
                    );
                    assert!(c.z < sz, "seed {seed}: {} above the ceiling", item.name);
                }
                // Nothing stands in a cabinet.
                for unit in scene.units.iter().filter(|u| u.elevation < 0.1) {
                    let inside = item.blocks(
                        &Point3::new(unit.pose.x, unit.pose.y - unit.depth / 2.0, 0.0),
                        unit.width.min(unit.depth) / 2.0,
                    );
                    assert!(!inside, "seed {seed}: {} in {}", item.name, unit.id);
                }
            }
            let mut again = ChaCha8Rng::seed_from_u64(seed);
            let same = distractors(&scene, &mut again);
            assert_eq!(items.len(), same.len());
            assert!(items.iter().zip(&same).all(|(a, b)| a.solids == b.solids));
        }
        assert!(total > 100, "{total}");
    }

    #[test]
    fn kitchens_get_washers_and_microwaves_that_stand_on_a_worktop() {
        let params = GenerateParams {
            environment: Some(crate::scene::Environment::Kitchen),
            ..GenerateParams::default()
        };
        let (mut washers, mut microwaves) = (0, 0);
        for seed in 0..30u64 {
            let scene = generate(seed, &params);
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for item in distractors(&scene, &mut rng) {
                washers += usize::from(item.name.starts_with("washer"));
                if item.name != "microwave" {
                    continue;
                }
                microwaves += 1;
                assert!(item.footprint.is_none(), "a microwave blocks the floor");
                // Its body, the first solid, sits on the worktop.
                let body = &item.solids[0];
                let c = body.room_from_shape.translation.vector;
                let ajar_core::Shape::Box { half_extents } = body.shape else {
                    panic!("a microwave's body is {:?}", body.shape);
                };
                let bottom = c.z - half_extents.z;
                let standing_on = scene.units.iter().find(|u| {
                    let top = u.height + u.countertop.map_or(f64::NAN, |t| t.thickness);
                    (c.x - u.pose.x).abs() < u.width / 2.0 && (bottom - top).abs() < 1e-9
                });
                assert!(
                    standing_on.is_some(),
                    "seed {seed}: a microwave at {c:?} stands on no worktop"
                );
            }
        }
        assert!(washers >= 5, "{washers} washers in 30 kitchens");
        assert!(microwaves >= 5, "{microwaves} microwaves in 30 kitchens");
    }
}

//! Clearance between the robot and the planning scene.
//!
//! The robot is covered by spheres ([`ajar_robot::StretchModel::collision_spheres`]); the scene is
//! a list of primitives in the start frame. The target front (named [`PERCEIVED_TARGET`] in a
//! scene from the robot's map; else the primitives nearest the handle and those named like it)
//! moves along the trajectory, so each waypoint checks against the
//! front's pose at that waypoint's opening. The gripper may touch the target front (it holds its
//! handle and touch seeks its panel); everything else must stay clear. A broad phase on bounding
//! spheres keeps the check to the few primitives near each robot sphere.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use ajar_core::{distance_to_point, PERCEIVED_TARGET};
use ajar_core::{Articulation, ArticulationKind, BasePose, Primitive, Shape};
use ajar_robot::{CollisionSphere, Configuration, StretchModel, GRIPPER_LINKS};

/// A scene primitive prepared for clearance queries.
#[derive(Debug, Clone)]
struct Obstacle {
    name: String,
    shape: Shape,
    pose: Isometry3<f64>,
    /// Moves with the target front.
    moving: bool,
}

/// The closest approach found by a check.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Smallest signed distance (m, negative = penetrating) over the checked pairs.
    pub distance: f64,
    /// The robot link of that pair.
    pub link: String,
    /// The primitive of that pair.
    pub obstacle: String,
    /// Sphere index of that pair (for repulsion).
    pub sphere: usize,
    /// Outward normal of the obstacle at the closest point.
    pub normal: Vector3<f64>,
}

/// The spheres of one link and a sphere bounding them all (link frame).
#[derive(Debug, Clone)]
struct LinkGroup {
    link: usize,
    spheres: std::ops::Range<usize>,
    centre: Point3<f64>,
    radius: f64,
}

/// Robot spheres and scene obstacles, ready for repeated checks.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    spheres: Vec<CollisionSphere>,
    groups: Vec<LinkGroup>,
    gripper: Vec<bool>,
    obstacles: Vec<Obstacle>,
    link_names: Vec<String>,
    /// Motion of the target front: hinge (point, direction) or slide direction.
    front_motion: Option<FrontMotion>,
}

#[derive(Debug, Clone, Copy)]
enum FrontMotion {
    Hinge {
        point: Point3<f64>,
        direction: Unit<Vector3<f64>>,
    },
    Slide(Vector3<f64>),
}

impl CollisionModel {
    /// Prepares `scene` (start frame) for `model` and the target `articulation`. Primitives named
    /// `floor` are ignored (the base stands on it).
    pub fn new(
        model: &StretchModel,
        scene: &[Primitive],
        articulation: &Articulation,
    ) -> CollisionModel {
        let mut spheres = model.collision_spheres(&[], true);
        spheres.sort_by_key(|s| s.link);
        let mut groups: Vec<LinkGroup> = Vec::new();
        for (i, s) in spheres.iter().enumerate() {
            match groups.last_mut() {
                Some(g) if g.link == s.link => g.spheres.end = i + 1,
                _ => groups.push(LinkGroup {
                    link: s.link,
                    spheres: i..i + 1,
                    centre: Point3::origin(),
                    radius: 0.0,
                }),
            }
        }
        for g in &mut groups {
            let members = &spheres[g.spheres.clone()];
            let centre = members
                .iter()
                .fold(Vector3::zeros(), |a, s| a + s.centre.coords)
                / members.len() as f64;
            g.centre = Point3::from(centre);
            g.radius = members
                .iter()
                .map(|s| (s.centre.coords - centre).norm() + s.radius)
                .fold(0.0, f64::max);
        }
        let links = model.tree().links();
        let gripper = spheres
            .iter()
            .map(|s| GRIPPER_LINKS.contains(&links[s.link].name.as_str()))
            .collect();
        // The target: the primitive nearest the handle names the front (a handle primitive
        // within reach first, as a map's boxes around it may hold the grasp point deeper); its
        // siblings move too.
        let distance = |p: &Primitive| {
            distance_to_point(&p.shape, &p.frame_from_shape, &articulation.handle_position).0
        };
        let within = |p: &&Primitive| p.name != "floor" && distance(p) < 0.03;
        let nearest_of = |handles: bool| {
            scene
                .iter()
                .filter(within)
                .filter(|p| !handles || p.name.ends_with("/handle"))
                .min_by(|a, b| distance(a).total_cmp(&distance(b)))
        };
        // A scene from the robot's own map names its target front: the front the look saw,
        // which the plan's articulation came from, whatever the two say of the handle.
        let named = scene
            .iter()
            .any(|p| p.name == PERCEIVED_TARGET)
            .then(|| PERCEIVED_TARGET.to_string());
        let nearest = nearest_of(true).or_else(|| nearest_of(false));
        let target =
            named.or_else(|| nearest.map(|p| p.name.trim_end_matches("/handle").to_string()));
        let obstacles = scene
            .iter()
            .filter(|p| p.name != "floor")
            .map(|p| {
                let moving = target
                    .as_ref()
                    .is_some_and(|t| p.name == *t || p.name.starts_with(&format!("{t}/")));
                Obstacle {
                    name: p.name.clone(),
                    shape: p.shape,
                    pose: p.frame_from_shape,
                    moving,
                }
            })
            .collect();
        let front_motion = match (articulation.kind, articulation.hinge_axis) {
            (ArticulationKind::Drawer, _) => {
                Some(FrontMotion::Slide(articulation.surface_normal.into_inner()))
            }
            (ArticulationKind::LeftHinged, Some(axis))
            | (ArticulationKind::RightHinged, Some(axis)) => {
                // Opening turns the door toward the room: pick the axis sense that does.
                let r = articulation.handle_position - axis.point;
                let sense = if axis.direction.cross(&r).dot(&articulation.surface_normal) >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
                Some(FrontMotion::Hinge {
                    point: axis.point,
                    direction: Unit::new_normalize(axis.direction.into_inner() * sense),
                })
            }
            _ => None,
        };
        CollisionModel {
            spheres,
            groups,
            gripper,
            obstacles,
            link_names: links.iter().map(|l| l.name.clone()).collect(),
            front_motion,
        }
    }

    /// Number of robot spheres.
    pub fn sphere_count(&self) -> usize {
        self.spheres.len()
    }

    /// Whether the target front was found in the scene.
    pub fn has_moving_front(&self) -> bool {
        self.obstacles.iter().any(|o| o.moving)
    }

    fn front_transform(&self, opening: f64) -> Isometry3<f64> {
        match self.front_motion {
            Some(FrontMotion::Slide(d)) => {
                Isometry3::translation(d.x * opening, d.y * opening, d.z * opening)
            }
            Some(FrontMotion::Hinge { point, direction }) => {
                Isometry3::from_parts(
                    Translation3::from(point.coords),
                    UnitQuaternion::from_axis_angle(&direction, opening),
                ) * Isometry3::translation(-point.x, -point.y, -point.z)
            }
            None => Isometry3::identity(),
        }
    }

    /// World (start-frame) centres of every robot sphere at a whole-body configuration.
    pub fn sphere_centres(
        &self,
        model: &StretchModel,
        base: &BasePose,
        q: &Configuration,
    ) -> Vec<Point3<f64>> {
        let poses = model
            .tree()
            .link_poses(&model.tree_positions(q))
            .expect("positions fit the tree");
        let s_from_base = base.world_from_base();
        self.spheres
            .iter()
            .map(|s| s_from_base * (poses[s.link] * s.centre))
            .collect()
    }

    /// The closest approach between the robot at (`base`, `q`) and the scene with the target front
    /// open by `opening`, considering only pairs closer than `margin` (returns `None` if all pairs
    /// are clear by more than `margin`). All pairs within `margin` go to `near` when given.
    pub fn check(
        &self,
        model: &StretchModel,
        base: &BasePose,
        q: &Configuration,
        opening: f64,
        margin: f64,
        mut near: Option<&mut Vec<Clearance>>,
    ) -> Option<Clearance> {
        let poses = model
            .tree()
            .link_poses(&model.tree_positions(q))
            .expect("positions fit the tree");
        let s_from_base = base.world_from_base();
        let moved = self.front_transform(opening);
        let mut worst: Option<Clearance> = None;
        let posed: Vec<Isometry3<f64>> = self
            .obstacles
            .iter()
            .map(|o| if o.moving { moved * o.pose } else { o.pose })
            .collect();
        for group in &self.groups {
            let s_from_link = s_from_base * poses[group.link];
            let group_centre = s_from_link * group.centre;
            for (o, pose) in self.obstacles.iter().zip(&posed) {
                // Broad phase: the link's bounding sphere against the exact obstacle.
                let (d_group, _, _) = distance_to_point(&o.shape, pose, &group_centre);
                if d_group - group.radius >= margin {
                    continue;
                }
                for s in group.spheres.clone() {
                    // The gripper may touch the target front: touch seeks its panel, the fingers
                    // wrap its handle and reach past the bar to the panel behind it.
                    if o.moving && self.gripper[s] {
                        continue;
                    }
                    let sphere = &self.spheres[s];
                    let centre = s_from_link * sphere.centre;
                    let (d, normal, _) = distance_to_point(&o.shape, pose, &centre);
                    // The fingers work right beside the panels next to the target, coplanar with
                    // it: they keep no margin from them, only out of contact.
                    let allowance = if self.gripper[s] { margin } else { 0.0 };
                    let distance = d - sphere.radius + allowance;
                    if distance >= margin {
                        continue;
                    }
                    let found = Clearance {
                        distance,
                        link: self.link_names[sphere.link].clone(),
                        obstacle: o.name.clone(),
                        sphere: s,
                        normal,
                    };
                    if let Some(list) = near.as_deref_mut() {
                        list.push(found.clone());
                    }
                    if worst.as_ref().is_none_or(|w| distance < w.distance) {
                        worst = Some(found);
                    }
                }
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::trajectory::tests::door;

    fn box_at(name: &str, centre: Point3<f64>, half: Vector3<f64>) -> Primitive {
        Primitive {
            name: name.into(),
            shape: Shape::Box { half_extents: half },
            frame_from_shape: Isometry3::translation(centre.x, centre.y, centre.z),
        }
    }

    #[test]
    fn the_maps_target_moves_even_when_another_of_its_boxes_is_nearer_the_handle() {
        // The plan's handle at (1.5, 0, 0.8); the map's panel behind it, its handle box 5 cm
        // along the front, and one of the target's voxel boxes 2 cm from the handle (the look's
        // handle and the map's once disagreed so: a head still turning).
        let door = door(ArticulationKind::LeftHinged);
        let scene = vec![
            box_at(
                PERCEIVED_TARGET,
                Point3::new(1.56, 0.0, 0.8),
                Vector3::new(0.01, 0.3, 0.35),
            ),
            box_at(
                "target/handle",
                Point3::new(1.5, 0.05, 0.8),
                Vector3::repeat(0.01),
            ),
            box_at(
                "target/3",
                Point3::new(1.52, 0.0, 0.8),
                Vector3::repeat(0.01),
            ),
            box_at("map/0", Point3::new(1.6, 1.0, 0.8), Vector3::repeat(0.1)),
        ];
        let model = StretchModel::builtin();
        let collision = CollisionModel::new(&model, &scene, &door);
        let moving: Vec<(&str, bool)> = collision
            .obstacles
            .iter()
            .map(|o| (o.name.as_str(), o.moving))
            .collect();
        assert_eq!(
            moving,
            [
                ("target", true),
                ("target/handle", true),
                ("target/3", true),
                ("map/0", false)
            ]
        );
        // A truth scene names its fronts: the one nearest the handle moves.
        let truth = vec![
            box_at(
                "unit/door_0",
                Point3::new(1.56, 0.0, 0.8),
                Vector3::new(0.01, 0.3, 0.35),
            ),
            box_at(
                "unit/door_0/handle",
                Point3::new(1.5, 0.0, 0.8),
                Vector3::repeat(0.01),
            ),
            box_at(
                "unit/door_1",
                Point3::new(1.56, 0.65, 0.8),
                Vector3::new(0.01, 0.3, 0.35),
            ),
        ];
        let collision = CollisionModel::new(&model, &truth, &door);
        let moving: Vec<bool> = collision.obstacles.iter().map(|o| o.moving).collect();
        assert_eq!(moving, [true, true, false]);
    }
}

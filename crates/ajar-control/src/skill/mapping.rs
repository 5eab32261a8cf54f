//! The attempt's own map: every look's depth goes into a [`WorldMap`] in the odometry frame, and
//! each planning call gets its boxes in the base frame of the moment, with the target front as
//! the last look saw it (so the planner swings the panel the camera saw, not a true one).
//!
//! What it uses is what a robot has: the depth image, the joint state (head pan and tilt for the
//! camera, every joint for the robot's own body, which is not an obstacle) and wheel odometry.

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::{Primitive, Result, RgbdFrame};
use ajar_perception::{BodySphere, Lifted, MapSettings, MapUpdate, SeenFront, WorldMap};
use ajar_robot::{Configuration, Robot, StretchModel};

/// How far beyond the robot's own collision spheres a depth point is still the robot (m): the
/// spheres are fitted to the links, the depth edge of a link reads a little outside them.
const BODY_MARGIN_M: f64 = 0.04;

/// Planning scene radius around the base (m): what the planner looks at.
const MAP_RADIUS_M: f64 = 3.0;

/// The robot's own body at `q` in the odometry frame (the base at `odom_from_base`): its
/// collision spheres grown by a margin, which a map leaves out of what it sees.
pub fn body_spheres(
    model: &StretchModel,
    q: &Configuration,
    odom_from_base: &Isometry3<f64>,
) -> Result<Vec<BodySphere>> {
    let poses = model
        .tree()
        .link_poses(&model.tree_positions(q))
        .map_err(|e| ajar_core::Error::invalid("joint state", e.to_string()))?;
    Ok(model
        .collision_spheres(&[], false)
        .iter()
        .map(|s| {
            (
                odom_from_base * (poses[s.link] * s.centre),
                s.radius + BODY_MARGIN_M,
            )
        })
        .collect())
}

/// The map and the target as last seen (odometry frame).
pub(super) struct Mapping {
    map: WorldMap,
    target_in_odom: Option<SeenFront>,
}

impl Mapping {
    pub(super) fn new(settings: MapSettings) -> Mapping {
        Mapping {
            map: WorldMap::new(settings),
            target_in_odom: None,
        }
    }

    /// Adds a look: `frame` taken where the robot stands now, and `target` (camera frame) the
    /// front chosen in it.
    pub(super) fn add_look<R: Robot>(
        &mut self,
        robot: &mut R,
        model: &StretchModel,
        frame: &RgbdFrame,
        target: Option<&Lifted>,
    ) -> Result<MapUpdate> {
        let state = robot.joint_state()?;
        let q = model.configuration_from_joint_state(&state, "joint state")?;
        let odom_from_base = robot.base_odometry()?.world_from_base();
        let odom_from_camera = odom_from_base * model.base_from_camera(q.head_pan, q.head_tilt);
        let body = body_spheres(model, &q, &odom_from_base)?;
        let update =
            self.map
                .integrate(&frame.depth_mm, &frame.intrinsics, &odom_from_camera, &body)?;
        if let Some(t) = target {
            let a = &t.articulation;
            self.target_in_odom = Some(SeenFront {
                corners: t.corners.map(|p| odom_from_camera * p),
                surface_normal: odom_from_camera * a.surface_normal.into_inner(),
                handle: odom_from_camera * a.handle_position,
            });
        }
        Ok(update)
    }

    /// The map's boxes in the robot's current base frame, the target moved by `target_shift`
    /// (odometry frame: where the hand found the handle against where the camera saw it).
    pub(super) fn primitives<R: Robot>(
        &self,
        robot: &mut R,
        target_shift: Vector3<f64>,
    ) -> Result<Vec<Primitive>> {
        let base_from_odom = robot.base_odometry()?.world_from_base().inverse();
        let target = self.target_in_odom.as_ref().map(|t| {
            let to_base = |p: &Point3<f64>| base_from_odom * (p + target_shift);
            SeenFront {
                corners: t.corners.map(|p| to_base(&p)),
                surface_normal: base_from_odom * t.surface_normal,
                handle: to_base(&t.handle),
            }
        });
        Ok(self
            .map
            .primitives_in(&base_from_odom, MAP_RADIUS_M, target.as_ref()))
    }

    /// Looks integrated and voxels that are obstacles.
    pub(super) fn size(&self) -> (usize, usize) {
        (self.map.looks(), self.map.occupied())
    }
}

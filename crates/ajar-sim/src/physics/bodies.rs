//! The bodies of the physical world and what can be asked of them: fronts on their joints (with
//! their dynamics and collision parts), the robot as collision spheres (the arm and gripper, and
//! the rest of its body: base, mast, lift carriage, head), the fixed geometry they can touch,
//! the grasp, and the motor model's efforts. One step of the world is `step.rs`; the model itself is described in [`crate::physics`].

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};

use ajar_core::{BasePose, Shape};
use ajar_robot::{CollisionSphere, Configuration, StretchModel};

use crate::scene::{
    front_parts, front_truths, handle_grip, room_from_panel, solids, FrontKind, Part, Scene,
};

/// Tunable constants of the contact, motor and grasp models (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicsParams {
    /// Integration step (s).
    pub dt: f64,
    /// Penalty stiffness of robot-world contacts (N/m).
    pub contact_stiffness: f64,
    /// Penalty damping (N s/m).
    pub contact_damping: f64,
    /// Arm motor: force per amp (N/A, stretch_body's arm `force_N_per_A`).
    pub arm_force_per_amp: f64,
    /// Lift motor: force per amp (N/A).
    pub lift_force_per_amp: f64,
    /// Current drawn by a moving joint against its own friction (A).
    pub motion_current: f64,
    /// Current the lift draws to hold the arm up (A).
    pub lift_gravity_current: f64,
    /// Current the arm draws at full extension against its cable chain, which pulls it in (A).
    pub arm_cable_current: f64,
    /// Gripper squeeze force (N).
    pub squeeze_force: f64,
    /// Friction coefficient between finger pads and handles.
    pub pad_friction: f64,
    /// Stiffness of the grasp spring (N/m).
    pub grasp_stiffness: f64,
    /// Time constant of the effort filter (s).
    pub effort_filter_s: f64,
}

impl Default for PhysicsParams {
    fn default() -> Self {
        Self {
            dt: 0.001,
            contact_stiffness: 20_000.0,
            contact_damping: 80.0,
            arm_force_per_amp: 55.9,
            lift_force_per_amp: 75.0,
            motion_current: 0.25,
            lift_gravity_current: 0.9,
            arm_cable_current: 0.1,
            squeeze_force: 35.0,
            pad_friction: 1.0,
            grasp_stiffness: 3000.0,
            effort_filter_s: 0.02,
        }
    }
}

/// Full-scale motor current of the effort_pct scale (A).
pub const EFFORT_FULL_SCALE_A: f64 = 4.35;

/// How a front moves, in the room frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum JointAxis {
    /// Slides along a unit direction.
    Slide(Vector3<f64>),
    /// Turns about a line.
    Hinge {
        point: Point3<f64>,
        direction: Vector3<f64>,
    },
}

/// A front as the physics moves it: its joint, dynamics and collision parts.
#[derive(Debug, Clone)]
pub(super) struct FrontBody {
    axis: JointAxis,
    pub(super) inertia: f64,
    pub(super) stiffness: f64,
    pub(super) rest: f64,
    pub(super) damping: f64,
    pub(super) friction: f64,
    pub(super) lower: f64,
    pub(super) upper: f64,
    /// Collision parts in the panel frame, each flagged when it is the handle.
    pub(super) parts: Vec<(Shape, Isometry3<f64>, bool)>,
    unit: usize,
    /// `room_from_panel` when closed (q = 0).
    closed_panel: Isometry3<f64>,
    /// Handle grip axis ends in the panel frame and diameter.
    grip: Option<(Vector3<f64>, Vector3<f64>, f64)>,
}

/// The state of one front.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrontState {
    /// Joint position (m or rad).
    pub q: f64,
    /// Joint velocity.
    pub qd: f64,
}

/// A held handle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grasp {
    /// Which front (scene order).
    pub front: usize,
    /// The held point in the gripper's grasp frame (x toward the fingertips, y across the
    /// fingers, z along the pads).
    pub in_gripper: Vector3<f64>,
    /// The held point in the front's panel frame.
    pub in_panel: Vector3<f64>,
    /// Largest force friction holds (N).
    pub capacity_n: f64,
    /// How far the handle has slid in the fingers (m).
    pub slipped_m: f64,
    /// How far the fingers may slide along the grip before they come off its end (m).
    pub along_margin_m: f64,
}

/// What a robot link touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touched {
    /// Fixed geometry: a wall, a carcass, a countertop, clutter, or (for the base) a unit.
    Fixed,
    /// A front (scene order).
    Front(usize),
}

/// A link of the robot that started pressing on something it should not (past 10 N): any link
/// but the gripper on anything, the gripper on fixed geometry; or the base stopped by an
/// obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Simulated time (s).
    pub time_s: f64,
    /// The robot link (`base` for the base's footprint).
    pub link: String,
    /// What it touched.
    pub touched: Touched,
    /// The contact force when it started (N; 0 for the base, which is stopped, not pushed).
    pub force_n: f64,
}

/// What the robot's joints felt in the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct JointLoads {
    /// External force along the lift's motion (N, positive = pushing the lift up).
    pub lift_n: f64,
    /// External force along the arm's extension (N, positive = pulling the arm out).
    pub arm_n: f64,
    /// Largest single contact force this step (N).
    pub max_contact_n: f64,
    /// External torque about the wrist-yaw axis from contacts beyond it and the grasp (N m).
    pub wrist_yaw_nm: f64,
    /// Largest contact force on a finger from anything but a handle (N): a closing finger
    /// stalls on a panel it presses, and wraps a handle.
    pub finger_n: f64,
}

/// The physical world: scene fronts and the robot's body.
pub struct Physics {
    /// Constants.
    pub params: PhysicsParams,
    pub(super) fronts: Vec<FrontBody>,
    /// Front joint states (scene order).
    pub state: Vec<FrontState>,
    /// Fixed geometry the robot can touch (carcasses, countertops, clutter, walls, floor).
    pub(super) statics: Vec<StaticSolid>,
    /// The arm's and gripper's spheres ([`ARM_LINKS`]): their contacts load the lift, the arm
    /// and the wrist, and the fingers'.
    pub(super) spheres: Vec<CollisionSphere>,
    /// The rest of the body's spheres ([`BODY_LINKS`]): they push fronts and count collisions.
    pub(super) body_spheres: Vec<CollisionSphere>,
    /// Whether each body sphere rides on the lift (the carriage), whose motor feels it.
    pub(super) body_on_lift: Vec<bool>,
    pub(super) previous_body_world: Vec<Point3<f64>>,
    /// Whether each sphere's link lies beyond the wrist-yaw joint (loads that servo).
    pub(super) beyond_wrist_yaw: Vec<bool>,
    /// Whether each sphere covers a finger.
    pub(super) on_finger: Vec<bool>,
    /// Whether each sphere covers the gripper (fingers, their pads, the gripper's body).
    pub(super) on_gripper: Vec<bool>,
    /// (link, what) pairs pressing in the last step.
    pub(super) pressing: Vec<(usize, Touched)>,
    /// Every collision so far: a link that started pressing on something it should not.
    pub collisions: Vec<Collision>,
    /// The wrist-yaw joint: its child link and axis in that link.
    wrist_yaw: Option<(usize, Vector3<f64>)>,
    pub(super) previous_sphere_world: Vec<Point3<f64>>,
    /// The robot model the world moves (the true one).
    pub model: StretchModel,
    /// The robot's base pose in the room.
    pub base: BasePose,
    /// The robot's true joint positions.
    pub joints: Configuration,
    /// The current grasp, if any.
    pub grasp: Option<Grasp>,
    /// Loads from the last step.
    pub loads: JointLoads,
    /// Simulated time (s).
    pub time_s: f64,
}

/// A piece of fixed geometry, with its bounding box in the room for the broad phase.
#[derive(Debug, Clone, Copy)]
pub(super) struct StaticSolid {
    pub(super) shape: Shape,
    pub(super) pose: Isometry3<f64>,
    pub(super) centre: Point3<f64>,
    /// Half extents of its axis-aligned bounding box.
    pub(super) half: Vector3<f64>,
    /// The floor, which the body stands on (only the arm can press it).
    pub(super) floor: bool,
}

/// The moving arm's links, whose spheres touch the world.
const ARM_LINKS: [&str; 14] = [
    "link_arm_l0",
    "link_arm_l1",
    "link_arm_l2",
    "link_arm_l3",
    "link_arm_l4",
    "link_wrist_yaw",
    "link_wrist_pitch",
    "link_wrist_roll",
    "link_straight_gripper",
    "link_gripper_finger_left",
    "link_gripper_finger_right",
    "link_gripper_fingertip_left",
    "link_gripper_fingertip_right",
    "link_gripper",
];

/// The rest of the robot's body that can hit the world: the base (a door swung into it, a
/// drawer pulled over it), the laser on top of it, the mast, the lift carriage and the head.
/// The wheels and the caster roll on the floor and are left out; the base's footprint is also
/// checked against walls, low units and open fronts while driving (`SimRobot::base_blocked`).
const BODY_LINKS: [&str; 7] = [
    "base_link",
    "laser",
    "link_mast",
    "link_lift",
    "link_head",
    "link_head_pan",
    "link_head_tilt",
];

impl Physics {
    /// A world for `scene` with fronts at their initial values and the robot at `base` holding
    /// `joints`, simulated with `model` (the true robot).
    pub fn new(
        scene: &Scene,
        model: StretchModel,
        base: BasePose,
        joints: Configuration,
        params: PhysicsParams,
    ) -> Physics {
        let mut fronts = Vec::new();
        let mut state = Vec::new();
        let truths = front_truths(scene, &[]);
        for (index, (unit, front)) in scene.fronts().enumerate() {
            let u = scene
                .units
                .iter()
                .position(|x| std::ptr::eq(x, unit))
                .unwrap_or(0);
            let closed = room_from_panel(unit, front, 0.0);
            let axis = match (front.kind, truths[index].axis_room) {
                (FrontKind::Door, Some(a)) => JointAxis::Hinge {
                    point: a.point,
                    direction: a.direction.into_inner(),
                },
                _ => JointAxis::Slide(closed.rotation * Vector3::x()),
            };
            let width = front.width - front.gap;
            let inertia = match front.kind {
                FrontKind::Drawer => front.joint.mass,
                FrontKind::Door => front.joint.mass * width * width / 3.0,
            };
            let recoil = front.joint.recoil;
            fronts.push(FrontBody {
                axis,
                inertia,
                stiffness: recoil.map_or(0.0, |r| r.stiffness),
                rest: recoil.map_or(0.0, |r| r.rest),
                damping: front.joint.damping,
                friction: front.joint.friction,
                lower: front.joint.lower,
                upper: front.joint.upper,
                parts: front_parts(unit, front, index)
                    .into_iter()
                    .map(|(s, p, _, part)| (s, p, matches!(part, Part::Handle(_))))
                    .collect(),
                unit: u,
                closed_panel: room_from_panel(unit, front, 0.0),
                grip: handle_grip(unit, front),
            });
            state.push(FrontState {
                q: front.joint.initial,
                qd: 0.0,
            });
        }
        let statics = solids(scene, &[])
            .into_iter()
            .filter(|s| {
                matches!(
                    s.part,
                    Part::Carcass(_) | Part::Clutter | Part::Wall | Part::Floor
                )
            })
            .map(|s| StaticSolid {
                shape: s.shape,
                pose: s.room_from_shape,
                centre: Point3::from(s.room_from_shape.translation.vector),
                half: s.shape.aabb_half_extents(&s.room_from_shape.rotation),
                floor: s.part == Part::Floor,
            })
            .collect();
        let spheres = model.collision_spheres(&ARM_LINKS, false);
        let body_spheres = model.collision_spheres(&BODY_LINKS, false);
        let tree = model.tree();
        let lift_joint = tree.joint_index("joint_lift");
        let body_on_lift = body_spheres
            .iter()
            .map(|s| lift_joint.is_some_and(|j| tree.path_to(s.link).contains(&j)))
            .collect();
        let wrist_joint = tree.joint_index("joint_wrist_yaw");
        let wrist_yaw = wrist_joint.map(|j| {
            let joint = &tree.joints()[j];
            (joint.child, joint.axis.into_inner())
        });
        let beyond_wrist_yaw = spheres
            .iter()
            .map(|s| wrist_joint.is_some_and(|j| tree.path_to(s.link).contains(&j)))
            .collect();
        let links = model.tree().links();
        let on_finger = spheres
            .iter()
            .map(|s| links[s.link].name.contains("finger"))
            .collect();
        let on_gripper = spheres
            .iter()
            .map(|s| ajar_robot::GRIPPER_LINKS.contains(&links[s.link].name.as_str()))
            .collect();
        let mut physics = Physics {
            on_finger,
            on_gripper,
            pressing: Vec::new(),
            collisions: Vec::new(),
            beyond_wrist_yaw,
            wrist_yaw,
            params,
            fronts,
            state,
            statics,
            previous_sphere_world: Vec::new(),
            spheres,
            previous_body_world: Vec::new(),
            body_spheres,
            body_on_lift,
            model,
            base,
            joints,
            grasp: None,
            loads: JointLoads::default(),
            time_s: 0.0,
        };
        let poses = physics.link_poses();
        physics.previous_sphere_world = physics.place(&physics.spheres, &poses);
        physics.previous_body_world = physics.place(&physics.body_spheres, &poses);
        physics
    }

    /// Front joint positions (scene order).
    pub fn front_positions(&self) -> Vec<f64> {
        self.state.iter().map(|s| s.q).collect()
    }

    /// Index of the unit a front belongs to.
    pub fn front_unit(&self, front: usize) -> usize {
        self.fronts[front].unit
    }

    /// Every link's pose in base_link at the current joints.
    pub(super) fn link_poses(&self) -> Vec<Isometry3<f64>> {
        self.model
            .tree()
            .link_poses(&self.model.tree_positions(&self.joints))
            .expect("positions fit the tree")
    }

    /// A point on the wrist-yaw axis and its direction (room frame), from the link poses;
    /// vertical through the grasp centre for a model without the joint.
    pub(super) fn wrist_yaw_axis(&self, poses: &[Isometry3<f64>]) -> (Point3<f64>, Vector3<f64>) {
        let room_from_base = self.base.world_from_base();
        match self.wrist_yaw {
            Some((link, axis)) => {
                let room_from_link = room_from_base * poses[link];
                (
                    Point3::from(room_from_link.translation.vector),
                    room_from_link.rotation * axis,
                )
            }
            None => (
                room_from_base
                    * Point3::from(self.model.grasp_center(&self.joints).translation.vector),
                Vector3::z(),
            ),
        }
    }

    /// Centres of robot `spheres` in the room, from the link poses.
    pub(super) fn place(
        &self,
        spheres: &[CollisionSphere],
        poses: &[Isometry3<f64>],
    ) -> Vec<Point3<f64>> {
        let room_from_base = self.base.world_from_base();
        spheres
            .iter()
            .map(|s| room_from_base * (poses[s.link] * s.centre))
            .collect()
    }

    /// The open front (past 2 cm or 5 degrees) the base's footprint disc (`centre`, `radius`,
    /// at the base's height, up to 0.3 m) overlaps, if any: a door swung into the robot's path,
    /// a drawer pulled out over it.
    pub fn open_front_under(&self, centre: &Point3<f64>, radius: f64) -> Option<usize> {
        (0..self.fronts.len()).find(|&i| {
            let body = &self.fronts[i];
            let q = self.state[i].q;
            let open = match body.axis {
                JointAxis::Hinge { .. } => q.abs() > 5f64.to_radians(),
                JointAxis::Slide(_) => q.abs() > 0.02,
            };
            open && body.parts.iter().any(|(shape, panel_from_shape, _)| {
                let pose = self.room_from_panel_at(i, q) * panel_from_shape;
                [0.05, 0.15, 0.3].iter().any(|&z| {
                    let p = Point3::new(centre.x, centre.y, z);
                    ajar_core::distance_to_point(shape, &pose, &p).0 < radius
                })
            })
        })
    }

    /// `room_from_panel` of a front at joint value `q`.
    pub fn room_from_panel_at(&self, front: usize, q: f64) -> Isometry3<f64> {
        let body = &self.fronts[front];
        match body.axis {
            JointAxis::Slide(axis) => {
                Isometry3::translation(axis.x * q, axis.y * q, axis.z * q) * body.closed_panel
            }
            JointAxis::Hinge { point, direction } => {
                let rotation = UnitQuaternion::from_axis_angle(&Unit::new_normalize(direction), q);
                Isometry3::from_parts(Translation3::from(point.coords), rotation)
                    * Isometry3::translation(-point.x, -point.y, -point.z)
                    * body.closed_panel
            }
        }
    }

    /// `room_from_grasp`: the true grasp-centre frame in the room.
    pub fn room_from_grasp(&self) -> Isometry3<f64> {
        self.base.world_from_base() * self.model.grasp_center(&self.joints)
    }

    /// Generalised force on front `i` of a force `force` applied at `point` (room frame).
    pub(super) fn generalised(&self, i: usize, point: &Point3<f64>, force: &Vector3<f64>) -> f64 {
        match self.fronts[i].axis {
            JointAxis::Slide(axis) => force.dot(&axis),
            JointAxis::Hinge {
                point: a,
                direction,
            } => (point - a).cross(force).dot(&direction),
        }
    }

    /// Velocity of a point rigidly attached to front `i` (room frame).
    pub(super) fn point_velocity(&self, i: usize, point: &Point3<f64>) -> Vector3<f64> {
        let qd = self.state[i].qd;
        match self.fronts[i].axis {
            JointAxis::Slide(axis) => axis * qd,
            JointAxis::Hinge {
                point: a,
                direction,
            } => direction.cross(&(point - a)) * qd,
        }
    }

    /// The grasp the fingers would make if they closed now: a handle's grip lying between the
    /// pads, with a friction capacity from how well centred it is, and the grip's diameter (where
    /// the fingers stop). `capture_m`: how far across the fingers a grip may lie and still be
    /// swept to the middle by a closing finger (about half the aperture the close started from,
    /// less the finger's thickness); an off-centre grip is held less well.
    pub fn grasp_candidate(&self, capture_m: f64) -> Option<(Grasp, f64)> {
        let room_from_grasp = self.room_from_grasp();
        let mut best: Option<(f64, Grasp, f64)> = None;
        for (i, body) in self.fronts.iter().enumerate() {
            let Some((a, b, diameter)) = body.grip else {
                continue;
            };
            let room_from_panel = self.room_from_panel_at(i, self.state[i].q);
            let (a_room, b_room) = (
                room_from_panel * Point3::from(a),
                room_from_panel * Point3::from(b),
            );
            let g = Point3::from(room_from_grasp.translation.vector);
            let ab = b_room - a_room;
            let t = ((g - a_room).dot(&ab) / ab.norm_squared().max(1e-12)).clamp(0.0, 1.0);
            let on_axis = a_room + ab * t;
            let local = room_from_grasp.inverse_transform_point(&on_axis);
            // Between the pads: across the fingers within half the open span, along the approach
            // within the pads, and the grip not lying along the closing direction.
            let bar_dir = room_from_grasp.inverse_transform_vector(&ab.normalize());
            let across_ok = local.y.abs() < capture_m;
            // The fingers are long: a bar up to 10 cm toward the palm is still wrapped by them.
            let depth_ok = (-0.10..0.02).contains(&local.x);
            // And the grip must pass between the pads, not beside them.
            let between_pads = local.z.abs() < 0.03;
            let aligned = bar_dir.y.abs() < 0.7 || ab.norm() < 0.05;
            if !(across_ok && depth_ok && aligned && between_pads) {
                continue;
            }
            // Only a shallow grasp (the bar toward the fingertips) loses hold; a bar deeper toward
            // the palm still lies between the pads.
            let shallow = ((local.x - 0.005).max(0.0) / 0.015).min(1.0);
            let depth_quality = 1.0 - shallow;
            let end_distance = (t.min(1.0 - t) * ab.norm()).max(0.0);
            // A catch the hold would lose at once (past the pads' margin along the grip, as
            // the grasp spring judges it) is no catch: else the fingers catch and lose it at
            // every step.
            if local.z.abs() > end_distance.max(0.02) {
                continue;
            }
            let along_quality = if ab.norm() < 0.05 {
                1.0
            } else {
                (0.3 + 0.7 * (end_distance / (0.2 * ab.norm())).min(1.0)).min(1.0)
            };
            // Swept in from off-centre, the bar sits on the finger's curve, not square on the pads.
            let across_quality = 1.0 - 0.4 * (local.y.abs() / capture_m.max(1e-3)).min(1.0);
            let capacity = self.params.pad_friction
                * self.params.squeeze_force
                * depth_quality
                * along_quality
                * across_quality;
            // The closing fingers push the bar toward their middle with at most the servo's
            // squeeze; the rest of an off-centre catch stays where it was caught (the bar on a
            // finger's curve, `across_quality`), not a spring preload no gripper could apply.
            let pushed_m = self.params.squeeze_force / self.params.grasp_stiffness.max(1e-9);
            let held_y = local.y - local.y.clamp(-pushed_m, pushed_m);
            let score = local.coords.norm();
            if best.as_ref().is_none_or(|(s, _, _)| score < *s) {
                best = Some((
                    score,
                    Grasp {
                        front: i,
                        in_gripper: Vector3::new(local.x, held_y, local.z),
                        in_panel: room_from_panel.inverse_transform_point(&on_axis).coords,
                        capacity_n: capacity,
                        slipped_m: 0.0,
                        along_margin_m: end_distance.max(0.02),
                    },
                    diameter,
                ));
            }
        }
        best.map(|(_, grasp, diameter)| (grasp, diameter))
    }

    /// Opening between the fingertips across the gripper (m, from the true model). The URDF's
    /// rigid fingers cross past closed, which reads as a negative opening.
    pub fn gripper_aperture(&self) -> f64 {
        self.model.fingertip_opening(&self.joints).unwrap_or(0.0)
    }

    /// Lets go of any handle.
    pub fn release(&mut self) {
        self.grasp = None;
    }

    /// Effort on the driver's scale for the lift and arm given the velocities they moved at.
    pub fn efforts_pct(&self, lift_velocity: f64, arm_velocity: f64) -> (f64, f64) {
        let p = &self.params;
        let moving = |v: f64| {
            if v.abs() > 1e-6 {
                p.motion_current * v.signum()
            } else {
                0.0
            }
        };
        // The motor pushes against the external load: its current carries the load's opposite.
        let lift_a = p.lift_gravity_current + moving(lift_velocity)
            - self.loads.lift_n / p.lift_force_per_amp;
        // The cable chain's pull grows as the arm runs out (0.52 m at full extension).
        let cable_a = p.arm_cable_current * (self.joints.arm / 0.52).clamp(0.0, 1.0);
        let arm_a = moving(arm_velocity) + cable_a - self.loads.arm_n / p.arm_force_per_amp;
        (
            100.0 * lift_a / EFFORT_FULL_SCALE_A,
            100.0 * arm_a / EFFORT_FULL_SCALE_A,
        )
    }
}

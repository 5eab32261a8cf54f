//! The Stretch as the driver sees it, on top of a [`KinematicTree`].
//!
//! stretch_driver exposes eight joints: `joint_lift`, `joint_arm` (alias `wrist_extension`, the
//! sum of the four telescoping segments `joint_arm_l0..l3`, each moving a quarter of it),
//! `joint_wrist_yaw`, `joint_wrist_pitch`, `joint_wrist_roll`, the gripper
//! (`joint_gripper_finger_left`, driving both finger joints) and `joint_head_pan` / `joint_head_tilt`.
//! A [`Configuration`] holds one value per driver joint; the mobile base adds a planar
//! [`BasePose`]. Whole-body quantities use the order of [`WHOLE_BODY_DOFS`]: base translation
//! along its heading, base rotation, lift, arm, wrist yaw, pitch, roll.
//!
//! Frames: every pose returned here is in base_link unless its name says otherwise
//! (`world_from_grasp` is in the frame the [`BasePose`] is given in).

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Rotation3, SMatrix, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;

use ajar_core::{BasePose, Error, JointState, Result};

use crate::builtin::{builtin_tree, collision_shapes_at_zero};
use crate::calibration::Calibration;
use crate::chain::{Chain, ChainInput};
use crate::limits::{self, MotionLimits};
use crate::tree::{JointKind, KinematicTree, LinkShape, PositionLimits};

/// Whole-body degrees of freedom, in Jacobian column order.
pub const WHOLE_BODY_DOFS: [&str; 7] = [
    "base_translation",
    "base_rotation",
    "joint_lift",
    "joint_arm",
    "joint_wrist_yaw",
    "joint_wrist_pitch",
    "joint_wrist_roll",
];

/// Geometric Jacobian of the grasp centre over [`WHOLE_BODY_DOFS`]: rows are linear velocity
/// (m/s) then angular velocity (rad/s), in the world frame of the base pose.
pub type WholeBodyJacobian = SMatrix<f64, 6, 7>;

/// The joints stretch_driver commands and reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize)]
pub enum DriverJoint {
    /// `joint_lift`, m.
    Lift,
    /// `joint_arm`, m (sum of the four telescoping segments).
    Arm,
    /// `joint_wrist_yaw`, rad.
    WristYaw,
    /// `joint_wrist_pitch`, rad (dex wrist).
    WristPitch,
    /// `joint_wrist_roll`, rad (dex wrist).
    WristRoll,
    /// `joint_gripper_finger_left`, rad of finger opening (both fingers follow).
    Gripper,
    /// `joint_head_pan`, rad.
    HeadPan,
    /// `joint_head_tilt`, rad.
    HeadTilt,
}

impl DriverJoint {
    /// All driver joints in [`Configuration`] order.
    pub const ALL: [DriverJoint; 8] = [
        DriverJoint::Lift,
        DriverJoint::Arm,
        DriverJoint::WristYaw,
        DriverJoint::WristPitch,
        DriverJoint::WristRoll,
        DriverJoint::Gripper,
        DriverJoint::HeadPan,
        DriverJoint::HeadTilt,
    ];

    /// The driver's name.
    pub fn name(self) -> &'static str {
        match self {
            DriverJoint::Lift => "joint_lift",
            DriverJoint::Arm => "joint_arm",
            DriverJoint::WristYaw => "joint_wrist_yaw",
            DriverJoint::WristPitch => "joint_wrist_pitch",
            DriverJoint::WristRoll => "joint_wrist_roll",
            DriverJoint::Gripper => "joint_gripper_finger_left",
            DriverJoint::HeadPan => "joint_head_pan",
            DriverJoint::HeadTilt => "joint_head_tilt",
        }
    }

    /// Looks a driver joint up by its name or the driver's alias (`wrist_extension`).
    pub fn from_name(name: &str) -> Option<DriverJoint> {
        if name == "wrist_extension" {
            return Some(DriverJoint::Arm);
        }
        DriverJoint::ALL.into_iter().find(|j| j.name() == name)
    }

    /// The tree joints this driver joint moves, each with its share of the motion.
    fn tree_joints(self) -> &'static [(&'static str, f64)] {
        match self {
            DriverJoint::Lift => &[("joint_lift", 1.0)],
            DriverJoint::Arm => &[
                ("joint_arm_l0", 0.25),
                ("joint_arm_l1", 0.25),
                ("joint_arm_l2", 0.25),
                ("joint_arm_l3", 0.25),
            ],
            DriverJoint::WristYaw => &[("joint_wrist_yaw", 1.0)],
            DriverJoint::WristPitch => &[("joint_wrist_pitch", 1.0)],
            DriverJoint::WristRoll => &[("joint_wrist_roll", 1.0)],
            DriverJoint::Gripper => &[
                ("joint_gripper_finger_left", 1.0),
                ("joint_gripper_finger_right", 1.0),
            ],
            DriverJoint::HeadPan => &[("joint_head_pan", 1.0)],
            DriverJoint::HeadTilt => &[("joint_head_tilt", 1.0)],
        }
    }

    /// Speed and contact limits (stretch_body's figures, DESIGN.md §2).
    pub fn motion_limits(self) -> MotionLimits {
        match self {
            DriverJoint::Lift => limits::LIFT,
            DriverJoint::Arm => limits::ARM,
            DriverJoint::WristYaw => limits::WRIST_YAW,
            _ => limits::SERVO,
        }
    }

    /// Whether a model may lack this joint (a Stretch without the dex wrist or without a gripper).
    fn optional(self) -> bool {
        matches!(
            self,
            DriverJoint::WristPitch | DriverJoint::WristRoll | DriverJoint::Gripper
        )
    }
}

/// One value per driver joint (m or rad). Joints a model lacks stay at 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Configuration {
    /// Lift height above its lowest position, m.
    pub lift: f64,
    /// Arm extension, m.
    pub arm: f64,
    /// Wrist yaw, rad (positive turns the gripper counter-clockwise seen from above).
    pub wrist_yaw: f64,
    /// Wrist pitch, rad (negative points the gripper down).
    pub wrist_pitch: f64,
    /// Wrist roll, rad.
    pub wrist_roll: f64,
    /// Gripper finger angle, rad.
    pub gripper: f64,
    /// Head pan, rad.
    pub head_pan: f64,
    /// Head tilt, rad.
    pub head_tilt: f64,
}

impl Configuration {
    /// The value of one driver joint.
    pub fn get(&self, joint: DriverJoint) -> f64 {
        match joint {
            DriverJoint::Lift => self.lift,
            DriverJoint::Arm => self.arm,
            DriverJoint::WristYaw => self.wrist_yaw,
            DriverJoint::WristPitch => self.wrist_pitch,
            DriverJoint::WristRoll => self.wrist_roll,
            DriverJoint::Gripper => self.gripper,
            DriverJoint::HeadPan => self.head_pan,
            DriverJoint::HeadTilt => self.head_tilt,
        }
    }

    /// Sets one driver joint.
    pub fn set(&mut self, joint: DriverJoint, value: f64) {
        *match joint {
            DriverJoint::Lift => &mut self.lift,
            DriverJoint::Arm => &mut self.arm,
            DriverJoint::WristYaw => &mut self.wrist_yaw,
            DriverJoint::WristPitch => &mut self.wrist_pitch,
            DriverJoint::WristRoll => &mut self.wrist_roll,
            DriverJoint::Gripper => &mut self.gripper,
            DriverJoint::HeadPan => &mut self.head_pan,
            DriverJoint::HeadTilt => &mut self.head_tilt,
        } = value;
    }

    /// The five arm inputs of the grasp chain: lift, arm, wrist yaw, pitch, roll.
    fn arm_inputs(&self) -> [f64; 5] {
        [
            self.lift,
            self.arm,
            self.wrist_yaw,
            self.wrist_pitch,
            self.wrist_roll,
        ]
    }
}

/// A sphere covering part of a link, in the link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionSphere {
    /// Index of the link in the tree.
    pub link: usize,
    /// Centre in the link frame.
    pub centre: nalgebra::Point3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// What the model knows about one driver joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriverJointInfo {
    /// Which joint.
    pub joint: DriverJoint,
    /// Driver name.
    pub name: &'static str,
    /// Prismatic (m) or revolute (rad).
    pub kind: JointKind,
    /// Whether the loaded model has this joint.
    pub present: bool,
    /// Position limits of the driver joint (for the arm, the segments' limits summed).
    pub limits: PositionLimits,
    /// Velocity and effort limits.
    pub motion: MotionLimits,
}

/// A kinematic model of a Stretch RE2, nominal or calibrated.
#[derive(Debug, Clone)]
pub struct StretchModel {
    /// Where the model came from (`built-in model` or a file path).
    source: String,
    /// The tree as loaded, before any calibration overlay.
    uncalibrated: KinematicTree,
    calibration: Calibration,
    /// The tree the model computes with (calibration applied).
    tree: KinematicTree,
    joints: Vec<DriverJointInfo>,
    /// For every tree joint, the driver joint moving it and its share.
    drive: Vec<Option<(DriverJoint, f64)>>,
    grasp_link: usize,
    camera_link: usize,
    grasp_chain: Chain,
    camera_chain: Chain,
}

/// Name of the grasp-centre link.
pub const GRASP_LINK: &str = "link_grasp_center";
/// Name of the colour camera's optical frame.
pub const CAMERA_LINK: &str = "camera_color_optical_frame";

impl StretchModel {
    /// The built-in nominal Stretch RE2 with the dex wrist.
    pub fn builtin() -> StretchModel {
        StretchModel::from_tree(builtin_tree(), "built-in model")
            .expect("the built-in model is a valid Stretch")
    }

    /// Loads a Stretch URDF file (nominal or calibrated).
    pub fn from_urdf_file(path: &Path) -> Result<StretchModel> {
        let tree = crate::urdf::read_urdf_file(path)?;
        StretchModel::from_tree(tree, &path.display().to_string())
    }

    /// Loads a Stretch from URDF text; `source` names it in errors.
    pub fn from_urdf_str(text: &str, source: &str) -> Result<StretchModel> {
        let tree = crate::urdf::parse_urdf(text, source)?;
        StretchModel::from_tree(tree, source)
    }

    /// Wraps a tree, checking that it is a Stretch: root `base_link`, the driver's joints, the grasp
    /// centre and the camera frame, and that each joint lies on the chain it must move.
    pub fn from_tree(mut tree: KinematicTree, source: &str) -> Result<StretchModel> {
        if tree.root().name != "base_link" {
            return Err(Error::invalid(
                source,
                format!(
                    "the root link is {:?}; a Stretch model starts at \"base_link\"",
                    tree.root().name
                ),
            ));
        }
        let link = |name: &str| {
            tree.link_index(name).ok_or_else(|| {
                Error::invalid(
                    source,
                    format!("the model has no link {name:?}, which ajar needs"),
                )
            })
        };
        let grasp_link = link(GRASP_LINK)?;
        let camera_link = link(CAMERA_LINK)?;
        let grasp_path = tree.path_to(grasp_link);
        let camera_path = tree.path_to(camera_link);

        let mut drive = vec![None; tree.joints().len()];
        let mut joints = Vec::new();
        for joint in DriverJoint::ALL {
            let parts = joint.tree_joints();
            let found: Vec<Option<usize>> = parts
                .iter()
                .map(|(name, _)| tree.joint_index(name))
                .collect();
            let present = found.iter().all(Option::is_some);
            // An optional joint may be absent as a whole (no dex wrist), never in part.
            let absent_as_allowed = joint.optional() && found.iter().all(Option::is_none);
            if !present && !absent_as_allowed {
                let missing: Vec<&str> = parts
                    .iter()
                    .zip(&found)
                    .filter(|(_, f)| f.is_none())
                    .map(|((n, _), _)| *n)
                    .collect();
                return Err(Error::invalid(
                    source,
                    format!(
                        "the model has no joint {:?}, which {} needs",
                        missing.join(", "),
                        joint.name()
                    ),
                ));
            }
            let mut lower = 0.0;
            let mut upper = 0.0;
            let mut kind = JointKind::Fixed;
            if present {
                for (&(name, share), j) in parts.iter().zip(found.iter().flatten()) {
                    let tree_joint = &tree.joints()[*j];
                    let Some(l) = tree_joint
                        .limits
                        .filter(|_| tree_joint.kind != JointKind::Fixed)
                    else {
                        return Err(Error::invalid(
                            source,
                            format!("joint {name:?} must be revolute or prismatic with limits, found {:?}", tree_joint.kind),
                        ));
                    };
                    drive[*j] = Some((joint, share));
                    kind = tree_joint.kind;
                    if joint == DriverJoint::Arm {
                        lower += l.lower;
                        upper += l.upper;
                    } else if lower == 0.0 && upper == 0.0 {
                        (lower, upper) = (l.lower, l.upper);
                    }
                }
                let chain = match joint {
                    DriverJoint::HeadPan | DriverJoint::HeadTilt => {
                        Some((&camera_path, CAMERA_LINK))
                    }
                    DriverJoint::Gripper => None,
                    _ => Some((&grasp_path, GRASP_LINK)),
                };
                if let Some((path, tip)) = chain {
                    for j in found.iter().flatten() {
                        if !path.contains(j) {
                            return Err(Error::invalid(
                                source,
                                format!(
                                    "joint {:?} does not lie between base_link and {tip}",
                                    tree.joints()[*j].name
                                ),
                            ));
                        }
                    }
                }
            }
            joints.push(DriverJointInfo {
                joint,
                name: joint.name(),
                kind,
                present,
                limits: PositionLimits { lower, upper },
                motion: joint.motion_limits(),
            });
        }
        attach_default_collision(&mut tree)?;
        let mut model = StretchModel {
            source: source.to_string(),
            uncalibrated: tree.clone(),
            calibration: Calibration::default(),
            grasp_chain: Chain::compile(&tree, grasp_link, 5, |_| None),
            camera_chain: Chain::compile(&tree, camera_link, 2, |_| None),
            tree,
            joints,
            drive,
            grasp_link,
            camera_link,
        };
        model.compile_chains();
        Ok(model)
    }

    fn compile_chains(&mut self) {
        let drive = &self.drive;
        let arm_input = |joint: DriverJoint| match joint {
            DriverJoint::Lift => Some(0),
            DriverJoint::Arm => Some(1),
            DriverJoint::WristYaw => Some(2),
            DriverJoint::WristPitch => Some(3),
            DriverJoint::WristRoll => Some(4),
            _ => None,
        };
        let head_input = |joint: DriverJoint| match joint {
            DriverJoint::HeadPan => Some(0),
            DriverJoint::HeadTilt => Some(1),
            _ => None,
        };
        let via = |pick: &dyn Fn(DriverJoint) -> Option<usize>, j: usize| {
            drive[j].and_then(|(joint, scale)| pick(joint).map(|input| ChainInput { input, scale }))
        };
        self.grasp_chain = Chain::compile(&self.tree, self.grasp_link, 5, |j| via(&arm_input, j));
        self.camera_chain =
            Chain::compile(&self.tree, self.camera_link, 2, |j| via(&head_input, j));
    }

    /// The same robot with a calibration overlay on its nominal tree (replacing any earlier one).
    pub fn with_calibration(&self, calibration: &Calibration) -> Result<StretchModel> {
        let mut model = self.clone();
        model.tree = calibration.apply(&self.uncalibrated)?;
        model.calibration = *calibration;
        model.compile_chains();
        Ok(model)
    }

    /// Where the model came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The calibration overlay in effect.
    pub fn calibration(&self) -> &Calibration {
        &self.calibration
    }

    /// The kinematic tree (calibration applied).
    pub fn tree(&self) -> &KinematicTree {
        &self.tree
    }

    /// Limits and presence of every driver joint, in [`DriverJoint::ALL`] order.
    pub fn joints(&self) -> &[DriverJointInfo] {
        &self.joints
    }

    /// What the model knows about one driver joint.
    pub fn joint(&self, joint: DriverJoint) -> &DriverJointInfo {
        &self.joints[joint as usize]
    }

    /// Whether the model has the dex wrist's pitch and roll.
    pub fn has_dex_wrist(&self) -> bool {
        self.joint(DriverJoint::WristPitch).present && self.joint(DriverJoint::WristRoll).present
    }

    /// Errors naming the first driver joint outside its limits (or set on a joint the model lacks).
    pub fn check_limits(&self, q: &Configuration) -> Result<()> {
        for info in &self.joints {
            let value = q.get(info.joint);
            if !value.is_finite() {
                return Err(Error::invalid(
                    info.name,
                    format!("value {value} is not finite"),
                ));
            }
            if !info.present && value != 0.0 {
                return Err(Error::invalid(
                    info.name,
                    format!(
                        "the model ({}) has no such joint, so it must be 0, got {value}",
                        self.source
                    ),
                ));
            }
            if info.present && !info.limits.contains(value) {
                return Err(Error::invalid(
                    info.name,
                    format!(
                        "{value} is outside its limits [{}, {}]",
                        info.limits.lower, info.limits.upper
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Reads a configuration from a driver joint state (`/stretch/joint_states`): every joint the
    /// model has must be present (the arm as `joint_arm`, `wrist_extension`, or its four segments).
    pub fn configuration_from_joint_state(
        &self,
        state: &JointState,
        input: &str,
    ) -> Result<Configuration> {
        state.validate(input)?;
        let mut q = Configuration::default();
        for info in self.joints.iter().filter(|i| i.present) {
            let value = match info.joint {
                DriverJoint::Arm => state
                    .position_of("joint_arm")
                    .or_else(|| state.position_of("wrist_extension"))
                    .or_else(|| {
                        DriverJoint::Arm
                            .tree_joints()
                            .iter()
                            .map(|(n, _)| state.position_of(n))
                            .sum::<Option<f64>>()
                    }),
                joint => state.position_of(joint.name()),
            };
            let value = value.ok_or_else(|| {
                Error::invalid(input, format!("joint {:?} is missing", info.name))
            })?;
            q.set(info.joint, value);
        }
        self.check_limits(&q).map_err(|e| e.within(input))?;
        Ok(q)
    }

    /// Positions for every moving tree joint, from driver names (`joint_arm`, ...) and the URDF
    /// names of joints no driver joint moves (the wheels). Unnamed joints are 0; unknown names,
    /// repeated names, segments named directly and values outside limits are errors.
    pub fn tree_positions_from_named(&self, named: &[(String, f64)]) -> Result<Vec<f64>> {
        let mut q = Configuration::default();
        let mut extra = Vec::new();
        for (i, (name, value)) in named.iter().enumerate() {
            if named[..i].iter().any(|(n, _)| n == name) {
                return Err(Error::invalid(name.as_str(), "named twice"));
            }
            if let Some(joint) = DriverJoint::from_name(name) {
                q.set(joint, *value);
                continue;
            }
            let Some(j) = self
                .tree
                .joint_index(name)
                .filter(|&j| self.tree.joints()[j].kind.is_moving())
            else {
                let known: Vec<&str> = self
                    .joints
                    .iter()
                    .filter(|i| i.present)
                    .map(|i| i.name)
                    .collect();
                return Err(Error::invalid(
                    name.as_str(),
                    format!("unknown joint; the driver joints are {}", known.join(", ")),
                ));
            };
            if let Some((driver, _)) = self.drive[j] {
                return Err(Error::invalid(
                    name.as_str(),
                    format!(
                        "this joint is driven through {}; set that instead",
                        driver.name()
                    ),
                ));
            }
            let joint = &self.tree.joints()[j];
            if !value.is_finite() || joint.limits.is_some_and(|l| !l.contains(*value)) {
                return Err(Error::invalid(
                    name.as_str(),
                    format!("{value} is outside its limits {:?}", joint.limits),
                ));
            }
            extra.push((j, *value));
        }
        self.check_limits(&q)?;
        let mut positions = self.tree_positions(&q);
        for (j, value) in extra {
            if let Some(d) = self.tree.dof_index(j) {
                positions[d] = value;
            }
        }
        Ok(positions)
    }

    /// Positions of every moving tree joint for a configuration (unmapped joints at 0).
    pub fn tree_positions(&self, q: &Configuration) -> Vec<f64> {
        let mut positions = vec![0.0; self.tree.dof_count()];
        for (j, drive) in self.drive.iter().enumerate() {
            if let (Some((joint, share)), Some(d)) = (drive, self.tree.dof_index(j)) {
                positions[d] = q.get(*joint) * share;
            }
        }
        positions
    }

    /// Pose of every link in base_link, as (link name, base_from_link).
    pub fn link_poses(&self, q: &Configuration) -> Vec<(&str, Isometry3<f64>)> {
        self.link_poses_at(&self.tree_positions(q))
            .expect("tree_positions has one value per moving joint")
    }

    /// Pose of every link in base_link for explicit tree joint positions.
    pub fn link_poses_at(&self, tree_positions: &[f64]) -> Result<Vec<(&str, Isometry3<f64>)>> {
        let poses = self.tree.link_poses(tree_positions)?;
        Ok(self
            .tree
            .links()
            .iter()
            .map(|l| l.name.as_str())
            .zip(poses)
            .collect())
    }

    /// `base_from_grasp`: the grasp centre in base_link.
    pub fn grasp_center(&self, q: &Configuration) -> Isometry3<f64> {
        let (r, t) = self.grasp_chain.tip(&q.arm_inputs());
        isometry(r, t)
    }

    /// The grasp centre in the world frame of `base` (`world_from_grasp`) and its Jacobian over
    /// [`WHOLE_BODY_DOFS`] in that frame. This is the planner's inner loop.
    pub fn grasp_center_whole_body(
        &self,
        base: &BasePose,
        q: &Configuration,
    ) -> (Isometry3<f64>, WholeBodyJacobian) {
        let mut arm_jacobian = SMatrix::<f64, 6, 5>::zeros();
        let (r_base, t_base) = self
            .grasp_chain
            .tip_and_jacobian(&q.arm_inputs(), &mut arm_jacobian);
        let (s, c) = base.yaw.sin_cos();
        let world_from_base = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
        let t_world = world_from_base * t_base + Vector3::new(base.x, base.y, 0.0);
        let mut jacobian = WholeBodyJacobian::zeros();
        // Driving forward moves everything along the heading; turning sweeps the grasp centre
        // about the base's vertical axis (through base_link's origin).
        jacobian[(0, 0)] = c;
        jacobian[(1, 0)] = s;
        jacobian[(0, 1)] = -(t_world.y - base.y);
        jacobian[(1, 1)] = t_world.x - base.x;
        jacobian[(5, 1)] = 1.0;
        for k in 0..5 {
            let linear = world_from_base
                * Vector3::new(
                    arm_jacobian[(0, k)],
                    arm_jacobian[(1, k)],
                    arm_jacobian[(2, k)],
                );
            let angular = world_from_base
                * Vector3::new(
                    arm_jacobian[(3, k)],
                    arm_jacobian[(4, k)],
                    arm_jacobian[(5, k)],
                );
            for row in 0..3 {
                jacobian[(row, k + 2)] = linear[row];
                jacobian[(row + 3, k + 2)] = angular[row];
            }
        }
        (isometry(world_from_base * r_base, t_world), jacobian)
    }

    /// `base_from_camera`: the colour optical frame in base_link at a head pan and tilt.
    pub fn base_from_camera(&self, head_pan: f64, head_tilt: f64) -> Isometry3<f64> {
        let (r, t) = self.camera_chain.tip(&[head_pan, head_tilt]);
        isometry(r, t)
    }

    /// Head pan and tilt that put `target_base` (a point in base_link) on the camera's optical
    /// axis, clamped to the head's limits. Gauss-Newton on the target's normalised image
    /// coordinates, started from the pan that faces the target.
    pub fn head_angles_to_look_at(&self, target_base: &nalgebra::Point3<f64>) -> (f64, f64) {
        let pan_limits = self.joint(DriverJoint::HeadPan).limits;
        let tilt_limits = self.joint(DriverJoint::HeadTilt).limits;
        let clamp = |v: f64, l: PositionLimits| v.clamp(l.lower, l.upper);
        let residual = |pan: f64, tilt: f64| {
            let p = self.base_from_camera(pan, tilt).inverse() * target_base;
            nalgebra::Vector2::new(p.x.atan2(p.z), p.y.atan2(p.z))
        };
        let mut pan = clamp(target_base.y.atan2(target_base.x), pan_limits);
        let mut tilt = 0.0;
        for _ in 0..30 {
            let r = residual(pan, tilt);
            if r.norm() < 1e-10 {
                break;
            }
            let h = 1e-6;
            let d_pan = (residual(pan + h, tilt) - r) / h;
            let d_tilt = (residual(pan, tilt + h) - r) / h;
            let jacobian = nalgebra::Matrix2::from_columns(&[d_pan, d_tilt]);
            let Some(step) = jacobian.try_inverse().map(|inv| inv * r) else {
                break;
            };
            pan = clamp(pan - step.x, pan_limits);
            tilt = clamp(tilt - step.y, tilt_limits);
        }
        (pan, tilt)
    }

    /// Spheres covering the collision shapes of the named links (all links if `links` is empty),
    /// in their link frames.
    ///
    /// Each box is cut into a grid of cells no thicker than its thinnest dimension (its second
    /// thinnest when the two are within 30%, as for the nearly square telescoping tubes); a
    /// cylinder into slices along its axis. With `conservative`, each cell gets the sphere through
    /// its corners, so the spheres contain the shape (what clearance checks need); otherwise the
    /// sphere inscribed in the cell's cross-section, which hugs the faces (what contact needs).
    pub fn collision_spheres(&self, links: &[&str], conservative: bool) -> Vec<CollisionSphere> {
        let mut out = Vec::new();
        for (l, link) in self.tree.links().iter().enumerate() {
            if !links.is_empty() && !links.contains(&link.name.as_str()) {
                continue;
            }
            for shape in &link.collision {
                let (half, thickness) = match shape.shape {
                    ajar_core::Shape::Box { half_extents: h } => {
                        let mut sorted = [h.x, h.y, h.z];
                        sorted.sort_by(f64::total_cmp);
                        (
                            h,
                            if sorted[1] < 1.3 * sorted[0] {
                                sorted[1]
                            } else {
                                sorted[0]
                            },
                        )
                    }
                    ajar_core::Shape::Cylinder {
                        radius,
                        half_height,
                    } => (Vector3::new(radius, radius, half_height), radius),
                    ajar_core::Shape::Sphere { radius } => (Vector3::repeat(radius), radius),
                };
                if let ajar_core::Shape::Sphere { radius } = shape.shape {
                    out.push(CollisionSphere {
                        link: l,
                        centre: shape.link_from_shape * nalgebra::Point3::origin(),
                        radius,
                    });
                    continue;
                }
                let round = matches!(shape.shape, ajar_core::Shape::Cylinder { .. });
                // Cells per axis and their half sizes; a cylinder is one cell across.
                let counts = Vector3::from_fn(|axis, _| {
                    if round && axis < 2 {
                        1
                    } else {
                        (half[axis] / thickness - 1e-9).ceil().max(1.0) as usize
                    }
                });
                let cell = Vector3::from_fn(|axis, _| half[axis] / counts[axis] as f64);
                let radius = if conservative {
                    cell.norm()
                } else {
                    cell.iter().copied().fold(f64::INFINITY, f64::min)
                };
                let centre = |axis: usize, k: usize| -half[axis] + cell[axis] * (2 * k + 1) as f64;
                for i in 0..counts.x {
                    for j in 0..counts.y {
                        for k in 0..counts.z {
                            let local =
                                nalgebra::Point3::new(centre(0, i), centre(1, j), centre(2, k));
                            out.push(CollisionSphere {
                                link: l,
                                centre: shape.link_from_shape * local,
                                radius,
                            });
                        }
                    }
                }
            }
        }
        out
    }

    /// Collision shapes of every link placed in base_link at a configuration.
    pub fn collision_shapes(&self, q: &Configuration) -> Vec<ajar_core::Primitive> {
        let poses = self
            .tree
            .link_poses(&self.tree_positions(q))
            .expect("one value per moving joint");
        self.tree
            .links()
            .iter()
            .zip(poses)
            .flat_map(|(link, base_from_link)| {
                link.collision.iter().map(move |s| ajar_core::Primitive {
                    name: link.name.clone(),
                    shape: s.shape,
                    frame_from_shape: base_from_link * s.link_from_shape,
                })
            })
            .collect()
    }
}

fn isometry(r: Matrix3<f64>, t: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    )
}

/// Gives links that have no primitive collision geometry (the URDFs' are meshes) the built-in
/// shapes, authored in base_link at the zero configuration.
fn attach_default_collision(tree: &mut KinematicTree) -> Result<()> {
    let zero = tree.link_poses(&vec![0.0; tree.dof_count()])?;
    let bare: Vec<bool> = tree
        .links()
        .iter()
        .map(|l| l.collision.is_empty())
        .collect();
    for (link_name, shape, base_from_shape) in collision_shapes_at_zero() {
        let Some(l) = tree.link_index(link_name).filter(|&l| bare[l]) else {
            continue;
        };
        let link_from_shape = zero[l].inverse() * base_from_shape;
        tree.push_collision(
            l,
            LinkShape {
                shape,
                link_from_shape,
            },
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_core::JointState;

    fn pose_close(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) -> bool {
        (a.translation.vector - b.translation.vector).norm() < tol
            && a.rotation.angle_to(&b.rotation) < tol
    }

    #[test]
    fn builtin_zero_pose_matches_the_design_figures() {
        let model = StretchModel::builtin();
        let grasp = model
            .grasp_center(&Configuration::default())
            .translation
            .vector;
        assert!(
            (grasp - Vector3::new(-0.021, -0.409, 0.116)).norm() < 2e-3,
            "{grasp:?}"
        );
        let camera = model.base_from_camera(0.0, 0.0);
        assert!((camera.translation.vector - Vector3::new(0.045, -0.003, 1.322)).norm() < 2e-3);
        // Optical frame: z looks forward (base +x), image x points down, image y left.
        let r = camera.rotation;
        assert!((r * Vector3::z() - Vector3::x()).norm() < 1e-3);
        assert!((r * Vector3::x() - (-Vector3::z())).norm() < 1e-3);
        assert!((r * Vector3::y() - Vector3::y()).norm() < 1e-3);
        assert!(model.has_dex_wrist());
        assert!((model.joint(DriverJoint::Arm).limits.upper - 0.52).abs() < 1e-12);
    }

    #[test]
    fn directions_follow_the_design_conventions() {
        let model = StretchModel::builtin();
        let zero = Configuration::default();
        let at = |q: Configuration| model.grasp_center(&q).translation.vector;
        // The arm extends along -y; the lift raises z one for one (to the URDF's rounding of
        // pi/2 as 1.5708, which tilts the arm by 7e-6 rad).
        let out = at(Configuration { arm: 0.3, ..zero }) - at(zero);
        assert!(
            (out - Vector3::new(0.0, -0.3, 0.0)).norm() < 1e-5,
            "{out:?}"
        );
        let up = at(Configuration { lift: 0.5, ..zero }) - at(zero);
        assert!((up - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-5, "{up:?}");
        // Positive yaw turns the gripper counter-clockwise from above: its tip moves toward +x.
        let yawed = at(Configuration {
            wrist_yaw: 0.3,
            ..zero
        }) - at(zero);
        assert!(yawed.x > 0.05, "{yawed:?}");
        // Negative pitch points the gripper down.
        let pitched = at(Configuration {
            wrist_pitch: -0.8,
            ..zero
        }) - at(zero);
        assert!(pitched.z < -0.1, "{pitched:?}");
    }

    #[test]
    fn compiled_chains_match_the_tree_walk() {
        let model = StretchModel::builtin();
        let q = Configuration {
            lift: 0.8,
            arm: 0.4,
            wrist_yaw: 1.3,
            wrist_pitch: -1.0,
            wrist_roll: 2.0,
            gripper: 0.1,
            head_pan: -2.0,
            head_tilt: 0.5,
        };
        let poses = model.link_poses(&q);
        let find = |name: &str| poses.iter().find(|(n, _)| *n == name).unwrap().1;
        assert!(pose_close(
            &model.grasp_center(&q),
            &find(GRASP_LINK),
            1e-12
        ));
        assert!(pose_close(
            &model.base_from_camera(q.head_pan, q.head_tilt),
            &find(CAMERA_LINK),
            1e-12
        ));
        let (world_from_grasp, _) =
            model.grasp_center_whole_body(&BasePose::new(1.0, 2.0, 0.5), &q);
        let expected = BasePose::new(1.0, 2.0, 0.5).world_from_base() * find(GRASP_LINK);
        assert!(pose_close(&world_from_grasp, &expected, 1e-12));
    }

    #[test]
    fn the_head_looks_at_what_it_is_asked_to() {
        let model = StretchModel::builtin();
        for target in [
            nalgebra::Point3::new(1.5, 0.0, 0.8),
            nalgebra::Point3::new(1.0, 0.6, 0.3),
            nalgebra::Point3::new(0.8, -0.9, 1.2),
            nalgebra::Point3::new(-0.5, -1.5, 0.5),
        ] {
            let (pan, tilt) = model.head_angles_to_look_at(&target);
            let p = model.base_from_camera(pan, tilt).inverse() * target;
            assert!(
                p.z > 0.0 && (p.x / p.z).abs() < 1e-6 && (p.y / p.z).abs() < 1e-6,
                "{target:?}: {p:?}"
            );
        }
    }

    #[test]
    fn limits_are_checked_with_the_joint_named() {
        let model = StretchModel::builtin();
        let q = Configuration {
            lift: 1.3,
            ..Default::default()
        };
        let err = model.check_limits(&q).unwrap_err().to_string();
        assert!(err.contains("joint_lift") && err.contains("1.3"), "{err}");
        let q = Configuration {
            wrist_roll: f64::NAN,
            ..Default::default()
        };
        assert!(model
            .check_limits(&q)
            .unwrap_err()
            .to_string()
            .contains("joint_wrist_roll"));
    }

    #[test]
    fn joint_states_map_onto_configurations() {
        let model = StretchModel::builtin();
        let mut state = JointState::from_positions([
            ("joint_lift", 0.5),
            ("joint_arm_l0", 0.05),
            ("joint_arm_l1", 0.05),
            ("joint_arm_l2", 0.05),
            ("joint_arm_l3", 0.05),
            ("joint_wrist_yaw", 0.1),
            ("joint_wrist_pitch", -0.2),
            ("joint_wrist_roll", 0.3),
            ("joint_gripper_finger_left", 0.0),
            ("joint_head_pan", -1.5),
            ("joint_head_tilt", -0.5),
        ]);
        let q = model
            .configuration_from_joint_state(&state, "/stretch/joint_states")
            .unwrap();
        assert!((q.arm - 0.2).abs() < 1e-12 && q.head_pan == -1.5);
        state.name.remove(0);
        state.position.remove(0);
        let err = model
            .configuration_from_joint_state(&state, "/stretch/joint_states")
            .unwrap_err();
        assert!(
            err.to_string().contains("\"joint_lift\" is missing"),
            "{err}"
        );
    }

    #[test]
    fn named_positions_accept_driver_and_free_joints_and_reject_the_rest() {
        let model = StretchModel::builtin();
        let named = |pairs: &[(&str, f64)]| -> Vec<(String, f64)> {
            pairs.iter().map(|(n, v)| (n.to_string(), *v)).collect()
        };
        let q = model
            .tree_positions_from_named(&named(&[
                ("wrist_extension", 0.4),
                ("joint_left_wheel", 1.0),
            ]))
            .unwrap();
        let segment = model.tree().joint_index("joint_arm_l2").unwrap();
        assert!((q[model.tree().dof_index(segment).unwrap()] - 0.1).abs() < 1e-12);
        for (pairs, fault) in [
            (named(&[("joint_elbow", 0.1)]), "unknown joint"),
            (named(&[("joint_arm_l0", 0.1)]), "driven through joint_arm"),
            (named(&[("joint_arm", 0.9)]), "outside its limits"),
            (
                named(&[("joint_lift", 0.1), ("joint_lift", 0.2)]),
                "named twice",
            ),
        ] {
            let err = model
                .tree_positions_from_named(&pairs)
                .unwrap_err()
                .to_string();
            assert!(err.contains(fault), "{err}");
        }
    }

    #[test]
    fn calibration_offsets_move_what_they_should() {
        let nominal = StretchModel::builtin();
        assert!(pose_close(
            &nominal
                .with_calibration(&Calibration::default())
                .unwrap()
                .base_from_camera(0.3, -0.4),
            &nominal.base_from_camera(0.3, -0.4),
            1e-12
        ));
        // A head pan offset is the same as panning further.
        let pan = Calibration {
            head_pan_offset_rad: 3f64.to_radians(),
            ..Default::default()
        };
        let calibrated = nominal.with_calibration(&pan).unwrap();
        assert!(pose_close(
            &calibrated.base_from_camera(0.3, -0.4),
            &nominal.base_from_camera(0.3 + 3f64.to_radians(), -0.4),
            1e-12
        ));
        // 1.7 degrees of mast tilt moves a raised, extended grasp centre by centimetres but leaves
        // the base alone.
        let tilt = Calibration {
            mast_tilt_rad: [0.0, 1.7f64.to_radians()],
            ..Default::default()
        };
        let tilted = nominal.with_calibration(&tilt).unwrap();
        let q = Configuration {
            lift: 1.0,
            arm: 0.4,
            ..Default::default()
        };
        let shift = (tilted.grasp_center(&q).translation.vector
            - nominal.grasp_center(&q).translation.vector)
            .norm();
        assert!(shift > 0.02 && shift < 0.06, "{shift}");
        // The overlay replaces, not stacks.
        let again = tilted.with_calibration(&tilt).unwrap();
        assert!(pose_close(
            &again.grasp_center(&q),
            &tilted.grasp_center(&q),
            1e-12
        ));
        let bad = Calibration {
            camera_mount_xyz_m: [f64::NAN, 0.0, 0.0],
            ..Default::default()
        };
        assert!(nominal
            .with_calibration(&bad)
            .unwrap_err()
            .to_string()
            .contains("camera_mount_xyz_m"));
    }

    #[test]
    fn every_moving_link_of_the_builtin_has_collision_geometry() {
        let model = StretchModel::builtin();
        for name in [
            "base_link",
            "link_mast",
            "link_lift",
            "link_arm_l4",
            "link_arm_l0",
            "link_wrist_yaw",
            "link_wrist_pitch",
            "link_wrist_roll",
            "link_straight_gripper",
            "link_gripper_finger_left",
            "link_head_tilt",
        ] {
            let link = &model.tree().links()[model.tree().link_index(name).unwrap()];
            assert!(!link.collision.is_empty(), "{name}");
        }
        // Shapes follow their links: extending the arm moves the gripper's box by the same amount.
        let at = |arm: f64| {
            model
                .collision_shapes(&Configuration {
                    arm,
                    ..Default::default()
                })
                .into_iter()
                .find(|p| p.name == "link_straight_gripper")
                .unwrap()
                .frame_from_shape
                .translation
                .vector
        };
        assert!((at(0.5) - at(0.0) - Vector3::new(0.0, -0.5, 0.0)).norm() < 1e-5);
        // At zero the gripper's box surrounds the segment between wrist and grasp centre.
        let gripper = at(0.0);
        assert!((gripper - Vector3::new(-0.0214, -0.22, 0.1155)).norm() < 1e-6);
    }

    #[test]
    fn conservative_spheres_contain_the_shapes_and_tight_ones_stay_inside() {
        let model = StretchModel::builtin();
        let tree = model.tree();
        let loose = model.collision_spheres(&[], true);
        let tight = model.collision_spheres(&[], false);
        for (l, link) in tree.links().iter().enumerate() {
            for shape in &link.collision {
                let ajar_core::Shape::Box { half_extents: h } = shape.shape else {
                    continue;
                };
                // Every point of a 5 x 5 x 5 grid over the box lies in some conservative sphere.
                for i in 0..5 {
                    for j in 0..5 {
                        for k in 0..5 {
                            let f = |n: usize, e: f64| -e + 2.0 * e * n as f64 / 4.0;
                            let p = shape.link_from_shape
                                * nalgebra::Point3::new(f(i, h.x), f(j, h.y), f(k, h.z));
                            let covered = loose
                                .iter()
                                .filter(|s| s.link == l)
                                .any(|s| (s.centre - p).norm() <= s.radius + 1e-9);
                            assert!(covered, "{}: point {p:?} uncovered", link.name);
                        }
                    }
                }
                // Tight spheres do not stick out of their box by more than a hair.
                for s in tight.iter().filter(|s| s.link == l) {
                    let c = shape.link_from_shape.inverse_transform_point(&s.centre);
                    if c.x.abs() <= h.x + 1e-9 && c.y.abs() <= h.y + 1e-9 && c.z.abs() <= h.z + 1e-9
                    {
                        for axis in 0..3 {
                            assert!(
                                c[axis].abs() + s.radius <= h[axis] + 1e-6
                                    || h[axis] < s.radius + 1e-9,
                                "{}",
                                link.name
                            );
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn a_tree_that_is_not_a_stretch_is_rejected_by_name() {
        let err = StretchModel::from_urdf_str(
            r#"<robot name="x"><link name="base_link"/><link name="b"/>
               <joint name="j" type="fixed"><parent link="base_link"/><child link="b"/></joint></robot>"#,
            "other.urdf",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.starts_with("other.urdf") && err.contains("no link"),
            "{err}"
        );
    }
}

//! Building a [`StretchModel`]: from the built-in model, a URDF file or text, or a tree, checking
//! that it is a Stretch; compiling its fast chains; and the calibration overlay.

use std::path::Path;

use ajar_core::{Error, Result};

use super::collision::attach_default_collision;
use super::{DriverJoint, DriverJointInfo, StretchModel, CAMERA_LINK, GRASP_LINK};
use crate::builtin::builtin_tree;
use crate::calibration::Calibration;
use crate::chain::{Chain, ChainInput};
use crate::tree::{JointKind, KinematicTree, PositionLimits};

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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stretch::{pose_close, Configuration};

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

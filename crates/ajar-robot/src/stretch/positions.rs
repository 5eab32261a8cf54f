//! Driver joints and tree joints: limit checks, configurations read from joint states, and the
//! tree joint positions of a configuration (or of named values) with the link poses they give.

use nalgebra::Isometry3;

use ajar_core::{Error, JointState, Result};

use super::{Configuration, DriverJoint, StretchModel};

impl StretchModel {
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
        // Linear in the number of names, whatever a caller passes.
        let mut names = std::collections::HashSet::new();
        let mut driven: Vec<(DriverJoint, &str)> = Vec::new();
        for (name, value) in named {
            if !names.insert(name.as_str()) {
                return Err(Error::invalid(name.as_str(), "named twice"));
            }
            if let Some(joint) = DriverJoint::from_name(name) {
                // Two names of one joint (wrist_extension and joint_arm): which would win is
                // a guess, so neither does.
                if let Some((_, earlier)) = driven.iter().find(|(j, _)| *j == joint) {
                    return Err(Error::invalid(
                        name.as_str(),
                        format!("names the same joint as {earlier}; give one of them"),
                    ));
                }
                driven.push((joint, name));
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
}

#[cfg(test)]
mod tests {
    use super::*;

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
            (
                named(&[("wrist_extension", 0.1), ("joint_arm", 0.4)]),
                "names the same joint as wrist_extension",
            ),
        ] {
            let err = model
                .tree_positions_from_named(&pairs)
                .unwrap_err()
                .to_string();
            assert!(err.contains(fault), "{err}");
        }
    }
}

//! Joint states as the Stretch driver publishes them (`sensor_msgs/JointState`): parallel arrays of
//! names, positions, velocities and efforts, plus a timestamp.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// A snapshot of joint positions (m or rad), velocities and efforts, keyed by joint name.
///
/// Names are the driver's (`joint_lift`, `joint_arm`, `joint_wrist_yaw`, `joint_head_pan`, ...).
/// Velocities and efforts may be empty when the source does not report them; efforts for the lift
/// and arm are on the driver's `effort_pct` scale (100 x motor current / 4.35 A).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointState {
    /// Seconds since an arbitrary epoch (the source's clock).
    #[serde(default)]
    pub stamp_s: f64,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions, one per name.
    pub position: Vec<f64>,
    /// Velocities, one per name, or empty.
    #[serde(default)]
    pub velocity: Vec<f64>,
    /// Efforts, one per name, or empty.
    #[serde(default)]
    pub effort: Vec<f64>,
}

impl JointState {
    /// A state holding only positions.
    pub fn from_positions<'a>(pairs: impl IntoIterator<Item = (&'a str, f64)>) -> Self {
        let mut state = JointState::default();
        for (name, value) in pairs {
            state.name.push(name.to_string());
            state.position.push(value);
        }
        state
    }

    /// Position of a joint, if present.
    pub fn position_of(&self, joint: &str) -> Option<f64> {
        let i = self.name.iter().position(|n| n == joint)?;
        self.position.get(i).copied()
    }

    /// Effort of a joint, if present.
    pub fn effort_of(&self, joint: &str) -> Option<f64> {
        let i = self.name.iter().position(|n| n == joint)?;
        self.effort.get(i).copied()
    }

    /// Checks array lengths, duplicate names and finite values; `input` names the source.
    pub fn validate(&self, input: &str) -> Result<()> {
        let n = self.name.len();
        if self.position.len() != n {
            return Err(Error::invalid(
                input,
                format!("{} names but {} positions", n, self.position.len()),
            ));
        }
        for (field, values) in [("velocity", &self.velocity), ("effort", &self.effort)] {
            if !values.is_empty() && values.len() != n {
                return Err(Error::invalid(
                    input,
                    format!("{} names but {} {field} values", n, values.len()),
                ));
            }
        }
        for (i, name) in self.name.iter().enumerate() {
            if self.name[..i].contains(name) {
                return Err(Error::invalid(
                    input,
                    format!("joint {name:?} appears twice"),
                ));
            }
            let position = self.position[i];
            if !position.is_finite() {
                return Err(Error::invalid(
                    input,
                    format!("joint {name:?} has position {position}"),
                ));
            }
        }
        if !self.stamp_s.is_finite() {
            return Err(Error::invalid(input, "stamp_s is not finite"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_and_validation() {
        let state = JointState::from_positions([("joint_lift", 0.5), ("joint_arm", 0.1)]);
        assert_eq!(state.position_of("joint_arm"), Some(0.1));
        assert_eq!(state.position_of("joint_head_pan"), None);
        state.validate("state").unwrap();

        let mut nan = state.clone();
        nan.position[0] = f64::NAN;
        let err = nan
            .validate("/stretch/joint_states")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("/stretch/joint_states") && err.contains("joint_lift"),
            "{err}"
        );

        let mut dup = state.clone();
        dup.name[1] = "joint_lift".into();
        assert!(dup.validate("s").unwrap_err().to_string().contains("twice"));

        let mut short = state;
        short.effort = vec![1.0];
        assert!(short.validate("s").is_err());
    }

    #[test]
    fn json_rejects_unknown_fields() {
        let err =
            serde_json::from_str::<JointState>(r#"{"name": [], "position": [], "speed": []}"#)
                .unwrap_err()
                .to_string();
        assert!(err.contains("speed"), "{err}");
    }
}

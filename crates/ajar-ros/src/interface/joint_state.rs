//! Joint states: checked from messages (with the arm added under the name goals use), and
//! published as stretch_driver names its joints.

use ajar_core::{Error, JointState, Result};

use super::{finite, JOINT_STATES, KNOWN_JOINTS};
use crate::msgs::{time_s, Header, JointStateMsg};

/// A joint state message as ajar's [`JointState`], after checking it: known names, one position
/// per name, velocities and efforts empty or one per name, everything finite.
pub fn joint_state_from_msg(msg: &JointStateMsg) -> Result<JointState> {
    let input = JOINT_STATES;
    if let Some(unknown) = msg
        .name
        .iter()
        .find(|n| !KNOWN_JOINTS.contains(&n.as_str()))
    {
        return Err(Error::invalid(
            input,
            format!(
                "unknown joint {unknown:?} (a Stretch RE2's driver publishes {KNOWN_JOINTS:?})"
            ),
        ));
    }
    let n = msg.name.len();
    if msg.position.len() != n {
        return Err(Error::invalid(
            input,
            format!("{n} names but {} positions", msg.position.len()),
        ));
    }
    for (field, values) in [("velocity", &msg.velocity), ("effort", &msg.effort)] {
        if !values.is_empty() && values.len() != n {
            return Err(Error::invalid(
                input,
                format!("{n} names but {} {field} values", values.len()),
            ));
        }
    }
    finite(&format!("{input}.position"), &msg.position)?;
    finite(&format!("{input}.velocity"), &msg.velocity)?;
    finite(&format!("{input}.effort"), &msg.effort)?;
    let mut state = JointState {
        stamp_s: time_s(&msg.header.stamp),
        name: msg.name.clone(),
        position: msg.position.clone(),
        velocity: msg.velocity.clone(),
        effort: msg.effort.clone(),
    };
    // stretch_driver publishes the telescoping arm as `wrist_extension` (and its four links),
    // never as the `joint_arm` its trajectory goals take: add it under that name.
    if state.position_of(ARM_JOINT).is_none() {
        if let Some(k) = state.name.iter().position(|n| n == ARM_EXTENSION) {
            state.name.push(ARM_JOINT.into());
            state.position.push(state.position[k]);
            if let Some(&v) = state.velocity.get(k) {
                state.velocity.push(v);
            }
            if let Some(&e) = state.effort.get(k) {
                state.effort.push(e);
            }
        }
    }
    Ok(state)
}

/// The telescoping arm's name in trajectory goals.
const ARM_JOINT: &str = "joint_arm";
/// ... and in stretch_driver's joint states (the sum of `joint_arm_l0..l3`).
const ARM_EXTENSION: &str = "wrist_extension";

/// A joint state as stretch_driver publishes it: the arm as `wrist_extension` and its four
/// links `joint_arm_l0..l3` (a quarter each), not as `joint_arm`.
pub fn driver_joint_state(state: &JointState) -> JointState {
    let mut out = JointState {
        stamp_s: state.stamp_s,
        ..JointState::default()
    };
    for (k, name) in state.name.iter().enumerate() {
        let position = state.position[k];
        let velocity = state.velocity.get(k).copied();
        let effort = state.effort.get(k).copied();
        let mut push = |name: &str, share: f64| {
            out.name.push(name.to_string());
            out.position.push(position * share);
            out.velocity.extend(velocity.map(|v| v * share));
            out.effort.extend(effort);
        };
        if name == ARM_JOINT {
            push(ARM_EXTENSION, 1.0);
            for link in [
                "joint_arm_l0",
                "joint_arm_l1",
                "joint_arm_l2",
                "joint_arm_l3",
            ] {
                push(link, 0.25);
            }
        } else {
            push(name, 1.0);
        }
    }
    out
}

/// ajar's joint state as a message.
pub fn joint_state_msg(state: &JointState) -> JointStateMsg {
    JointStateMsg {
        header: Header::at(state.stamp_s, "base_link"),
        name: state.name.clone(),
        position: state.position.clone(),
        velocity: state.velocity.clone(),
        effort: state.effort.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state() -> JointStateMsg {
        JointStateMsg {
            header: Header::at(12.5, "base_link"),
            name: vec!["joint_lift".into(), "wrist_extension".into()],
            position: vec![0.5, 0.1],
            velocity: vec![],
            effort: vec![3.0, -2.0],
        }
    }

    #[test]
    fn joint_states_are_checked_and_named_faults_come_back() {
        let s = joint_state_from_msg(&state()).unwrap();
        assert_eq!(s.stamp_s, 12.5);
        assert_eq!(s.position_of("wrist_extension"), Some(0.1));
        let mut bad = state();
        bad.name[1] = "joint_elbow".into();
        let e = joint_state_from_msg(&bad).unwrap_err().to_string();
        assert!(e.contains("joint_elbow") && e.contains(JOINT_STATES), "{e}");
        let mut bad = state();
        bad.position[0] = f64::NAN;
        let e = joint_state_from_msg(&bad).unwrap_err().to_string();
        assert!(e.contains("position") && e.contains("NaN"), "{e}");
        let mut bad = state();
        bad.effort.pop();
        assert!(joint_state_from_msg(&bad).is_err());
    }

    #[test]
    fn the_arm_is_read_from_wrist_extension_and_published_as_the_driver_does() {
        // stretch_driver's names: the arm as wrist_extension and its four links.
        let ours = JointState {
            stamp_s: 1.0,
            name: vec!["joint_lift".into(), "joint_arm".into()],
            position: vec![0.5, 0.2],
            velocity: vec![0.0, 0.04],
            effort: vec![30.0, 12.0],
        };
        let published = driver_joint_state(&ours);
        assert_eq!(
            published.name,
            [
                "joint_lift",
                "wrist_extension",
                "joint_arm_l0",
                "joint_arm_l1",
                "joint_arm_l2",
                "joint_arm_l3"
            ]
        );
        assert_eq!(published.position[1], 0.2);
        assert_eq!(published.position[2], 0.05);
        let read = joint_state_from_msg(&joint_state_msg(&published)).unwrap();
        assert_eq!(read.position_of("joint_arm"), Some(0.2));
        assert_eq!(read.effort_of("joint_arm"), Some(12.0));
        assert_eq!(read.velocity.len(), read.name.len());
        // A state without the arm stays without it (the skill names what it misses).
        let mut no_arm = joint_state_msg(&ours);
        no_arm.name.truncate(1);
        no_arm.position.truncate(1);
        no_arm.velocity.clear();
        no_arm.effort.clear();
        assert_eq!(joint_state_from_msg(&no_arm).unwrap().name, ["joint_lift"]);
    }
}

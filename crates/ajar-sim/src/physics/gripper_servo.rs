//! The gripper's servo load as stretch_driver publishes it (`joint_gripper_finger_left`'s
//! effort): the Dynamixel's signed present load, negative while squeezing (stretch_body
//! `StretchGripper`), read with noise.
//!
//! The servo holds a position: fingers free to move track the command and read almost no
//! load; fingers held open of a closing command by whatever stops them (a handle, a panel,
//! each other) push on it with a load that grows with the position error and saturates at
//! the servo's limit within a few hundredths of a radian. A finger pressed back by a panel
//! before it stalls reads the contact force. Nothing here knows whether a handle is held:
//! a held handle, a finger on a panel and fingers closed on each other read the same.

use super::sim_robot::{GRIPPER_STALL_N, SERVO_LOAD_NOISE_PCT};
use crate::hashing::standard_normal;

/// Load (percent) of a servo squeezing at its limit.
pub(super) const SQUEEZE_LOAD_PCT: f64 = 35.0;

/// Position error (rad) past which the squeeze is at its limit.
const SATURATION_RAD: f64 = 0.05;

/// The published load: `blocked` when something stops the fingers, `target` and `position`
/// the commanded and measured finger joint (rad), `finger_n` the contact force pressing a
/// finger open (N); `seed` and `reading` pick the noise (the same reading reads the same).
pub(super) fn load_pct(
    blocked: bool,
    target: f64,
    position: f64,
    finger_n: f64,
    seed: u64,
    reading: u64,
) -> f64 {
    let squeeze = if blocked {
        ((target - position) / SATURATION_RAD).clamp(-1.0, 1.0) * SQUEEZE_LOAD_PCT
    } else {
        0.0
    };
    let pressed = -(finger_n / GRIPPER_STALL_N * SQUEEZE_LOAD_PCT).min(100.0);
    let load = if squeeze.abs() >= pressed.abs() {
        squeeze
    } else {
        pressed
    };
    load + SERVO_LOAD_NOISE_PCT * standard_normal(seed, reading)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn free_fingers_read_noise_and_stopped_ones_their_squeeze_whatever_stops_them() {
        let mean = |blocked: bool, target: f64, position: f64, finger_n: f64| {
            (0..400)
                .map(|k| load_pct(blocked, target, position, finger_n, 7, k))
                .sum::<f64>()
                / 400.0
        };
        // Arrived, nothing pressing: about zero.
        assert!(mean(false, -0.1, -0.1, 0.0).abs() < 0.3);
        // Stopped 0.1 rad short of a closing command: the full squeeze, negative.
        assert!((mean(true, -0.25, -0.15, 0.0) + SQUEEZE_LOAD_PCT).abs() < 0.3);
        // A little short: part of it.
        let part = mean(true, -0.25, -0.24, 0.0);
        assert!(part < -3.0 && part > -SQUEEZE_LOAD_PCT + 3.0, "{part}");
        // Pressed open by a panel at half the stall force, before stalling.
        let pressed = mean(false, -0.25, 0.1, GRIPPER_STALL_N / 2.0);
        assert!((pressed + SQUEEZE_LOAD_PCT / 2.0).abs() < 0.3, "{pressed}");
        // Readings differ from one to the next, by about a percent.
        let readings: Vec<f64> = (0..400)
            .map(|k| load_pct(true, -0.25, -0.15, 0.0, 7, k))
            .collect();
        let sd = (readings
            .iter()
            .map(|r| (r + SQUEEZE_LOAD_PCT).powi(2))
            .sum::<f64>()
            / 400.0)
            .sqrt();
        assert!((0.8..1.2).contains(&sd), "{sd}");
    }
}

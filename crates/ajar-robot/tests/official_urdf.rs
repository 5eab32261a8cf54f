//! The built-in model against the official Stretch URDFs in ../shared/robots (skipped, with a
//! message, where that folder is absent).

use std::path::PathBuf;

use ajar_core::BasePose;
use ajar_robot::{Configuration, DriverJoint, StretchModel};
use nalgebra::{Isometry3, Vector6};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn shared_robots() -> Option<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/robots");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipped: {} not found", dir.display());
        None
    }
}

fn dex_wrist_urdf(robots: &std::path::Path) -> PathBuf {
    robots.join("stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_dex_wrist.urdf")
}

fn random_configuration(model: &StretchModel, rng: &mut StdRng) -> Configuration {
    let mut q = Configuration::default();
    for info in model.joints().iter().filter(|i| i.present) {
        q.set(
            info.joint,
            rng.random_range(info.limits.lower..=info.limits.upper),
        );
    }
    q
}

fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation).to_degrees(),
    )
}

#[test]
fn builtin_agrees_with_official_dex_wrist_urdf_at_1000_configurations() {
    let Some(robots) = shared_robots() else {
        return;
    };
    let builtin = StretchModel::builtin();
    let official = StretchModel::from_urdf_file(&dex_wrist_urdf(&robots)).unwrap();
    let grasp = official.tree().link_index("link_grasp_center").unwrap();
    let camera = official
        .tree()
        .link_index("camera_color_optical_frame")
        .unwrap();
    let mut rng = StdRng::seed_from_u64(2);
    let (mut worst_mm, mut worst_deg) = (0.0f64, 0.0f64);
    for _ in 0..1000 {
        let q = random_configuration(&builtin, &mut rng);
        builtin.check_limits(&q).unwrap();
        // Built-in compiled chains against the URDF's generic tree walk: two independent paths.
        let poses = official
            .tree()
            .link_poses(&official.tree_positions(&q))
            .unwrap();
        for (ours, theirs) in [
            (builtin.grasp_center(&q), poses[grasp]),
            (
                builtin.base_from_camera(q.head_pan, q.head_tilt),
                poses[camera],
            ),
        ] {
            let (dist, angle) = pose_error(&ours, &theirs);
            worst_mm = worst_mm.max(dist * 1e3);
            worst_deg = worst_deg.max(angle);
        }
    }
    assert!(
        worst_mm < 1.0 && worst_deg < 0.1,
        "worst {worst_mm} mm, {worst_deg} deg"
    );
}

#[test]
fn every_link_of_the_official_urdf_is_in_the_builtin_model_at_the_same_pose() {
    let Some(robots) = shared_robots() else {
        return;
    };
    let builtin = StretchModel::builtin();
    let official = StretchModel::from_urdf_file(&dex_wrist_urdf(&robots)).unwrap();
    let q = Configuration {
        lift: 0.6,
        arm: 0.3,
        wrist_yaw: 0.4,
        wrist_pitch: -0.5,
        wrist_roll: 1.0,
        gripper: 0.2,
        head_pan: -1.0,
        head_tilt: -0.6,
    };
    let ours = builtin.link_poses(&q);
    let theirs = official.link_poses(&q);
    assert_eq!(ours.len(), theirs.len());
    for (name, pose) in &theirs {
        let (_, mine) = ours
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("{name} missing"));
        let (dist, angle) = pose_error(mine, pose);
        assert!(dist < 1e-9 && angle < 1e-6, "{name}: {dist} m, {angle} deg");
    }
}

#[test]
fn every_re2_urdf_loads_or_fails_with_a_named_reason() {
    let Some(robots) = shared_robots() else {
        return;
    };
    // (file, Ok(has dex wrist) or Err(text the error must contain))
    let expected: [(&str, Result<bool, &str>); 7] = [
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_dex_wrist.urdf",
            Ok(true),
        ),
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_eoa_wrist_dw3_tool_sg3.urdf",
            Ok(true),
        ),
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_gripper.urdf",
            Ok(false),
        ),
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_tool_none.urdf",
            Err("no link \"link_grasp_center\""),
        ),
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_eoa_wrist_dw3_tool_nil.urdf",
            Err("no link \"link_grasp_center\""),
        ),
        (
            "stretch_urdf/RE2V0/stretch_description_RE2V0_eoa_wrist_dw3_tool_tablet_12in.urdf",
            Err("no link \"link_grasp_center\""),
        ),
        (
            "stretch-open/calibration/stretch_uncalibrated.urdf",
            Ok(false),
        ),
    ];
    let mut seen = 0;
    for entry in std::fs::read_dir(robots.join("stretch_urdf/RE2V0")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "urdf") {
            let rel = path.strip_prefix(&robots).unwrap().to_str().unwrap();
            assert!(
                expected.iter().any(|(f, _)| *f == rel),
                "no expectation for {rel}"
            );
            seen += 1;
        }
    }
    assert_eq!(seen, 6);
    for (file, outcome) in expected {
        let path = robots.join(file);
        match (StretchModel::from_urdf_file(&path), outcome) {
            (Ok(model), Ok(dex)) => {
                assert_eq!(model.has_dex_wrist(), dex, "{file}");
                // The grasp centre sits ~0.4 m to the robot's right at zero, whatever the tool.
                let grasp = model
                    .grasp_center(&Configuration::default())
                    .translation
                    .vector;
                assert!(
                    grasp.y < -0.3 && grasp.y > -0.5,
                    "{file}: grasp centre {grasp:?}"
                );
            }
            (Err(e), Err(reason)) => {
                let msg = e.to_string();
                assert!(msg.contains(file.rsplit('/').next().unwrap()), "{msg}");
                assert!(msg.contains(reason), "{file}: {msg}");
            }
            (got, want) => panic!(
                "{file}: got {:?}, expected {want:?}",
                got.map(|m| m.has_dex_wrist())
            ),
        }
    }
}

/// Jacobian columns against central differences of the whole-body FK.
fn check_jacobian(model: &StretchModel, base: BasePose, q: Configuration) {
    let (_, jacobian) = model.grasp_center_whole_body(&base, &q);
    let h = 1e-6;
    for dof in 0..7 {
        let moved = |sign: f64| {
            let (mut b, mut c) = (base, q);
            let step = sign * h;
            match dof {
                0 => {
                    b.x += step * base.yaw.cos();
                    b.y += step * base.yaw.sin();
                }
                1 => b.yaw += step,
                2 => c.lift += step,
                3 => c.arm += step,
                4 => c.wrist_yaw += step,
                5 => c.wrist_pitch += step,
                _ => c.wrist_roll += step,
            }
            model.grasp_center_whole_body(&b, &c).0
        };
        let (plus, minus) = (moved(1.0), moved(-1.0));
        let linear = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
        let angular = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * h);
        let numeric = Vector6::new(
            linear.x, linear.y, linear.z, angular.x, angular.y, angular.z,
        );
        let analytic = jacobian.column(dof);
        assert!(
            (numeric - analytic).amax() < 1e-6,
            "dof {dof}: analytic {analytic:?} numeric {numeric:?}"
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
    #[test]
    fn whole_body_jacobian_matches_finite_differences(
        x in -3.0..3.0f64, y in -3.0..3.0f64, yaw in -3.1..3.1f64,
        lift in 0.0..1.1f64, arm in 0.0..0.52f64, wrist_yaw in -1.75..4.0f64,
        pitch in -1.57..0.56f64, roll in -3.0..3.0f64,
    ) {
        let q = Configuration { lift, arm, wrist_yaw, wrist_pitch: pitch, wrist_roll: roll, ..Default::default() };
        check_jacobian(&StretchModel::builtin(), BasePose::new(x, y, yaw), q);
    }
}

#[test]
fn jacobian_of_a_urdf_model_without_dex_wrist_has_empty_wrist_columns() {
    let Some(robots) = shared_robots() else {
        return;
    };
    let model = StretchModel::from_urdf_file(
        &robots.join("stretch-open/calibration/stretch_uncalibrated.urdf"),
    )
    .unwrap();
    let q = Configuration {
        lift: 0.5,
        arm: 0.2,
        wrist_yaw: 0.3,
        ..Default::default()
    };
    check_jacobian(&model, BasePose::new(0.2, -0.1, 0.7), q);
    let (_, jacobian) = model.grasp_center_whole_body(&BasePose::default(), &q);
    assert_eq!(jacobian.column(5).amax(), 0.0);
    assert_eq!(jacobian.column(6).amax(), 0.0);
    assert!(!model.joint(DriverJoint::WristPitch).present);
    let mut bad = q;
    bad.wrist_pitch = 0.1;
    assert!(model
        .check_limits(&bad)
        .unwrap_err()
        .to_string()
        .contains("joint_wrist_pitch"));
}

#[test]
fn edited_official_urdfs_fail_with_the_fault_named() {
    let Some(robots) = shared_robots() else {
        return;
    };
    let text = std::fs::read_to_string(dex_wrist_urdf(&robots)).unwrap();
    let cases = [
        (text.replace(r#"name="joint_lift""#, r#"name="joint_lift_renamed""#), "no joint \"joint_lift\""),
        (text.replace(r#"xyz="-0.037385 0.1666 0""#, r#"xyz="-0.037385 nan 0""#), "joint \"joint_lift\" origin"),
        (text.replace(r#"<child link="link_head"/>"#, r#"<child link="link_lift"/>"#), "child of both"),
        (text.replace("</robot>", "<joint name=\"loop\" type=\"fixed\"><parent link=\"link_grasp_center\"/><child link=\"base_link\"/></joint></robot>"), "cycle"),
        (text.replace("<robot", "<robt"), "not a valid URDF"),
    ];
    for (edited, fault) in cases {
        let err = StretchModel::from_urdf_str(&edited, "edited.urdf")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("edited.urdf"), "{err}");
        assert!(err.contains(fault), "expected {fault:?} in {err}");
    }
}

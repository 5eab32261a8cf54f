//! `ajar plan` and `ajar bench plan` through the real binary.

mod common;

use common::ajar;

fn example(name: &str) -> String {
    format!("{}/../../docs/examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn plan_writes_json_and_a_picture_for_both_solvers() {
    for solver in ["ajar", "baseline"] {
        let out = std::env::temp_dir().join(format!("ajar-plan-{solver}-{}", std::process::id()));
        let (ok, stdout, stderr) = ajar(&[
            "plan",
            "--articulation",
            &example("drawer.json"),
            "--solver",
            solver,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("waypoints reached"), "{stdout}");
        let plan: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("plan.json")).unwrap()).unwrap();
        for key in ["x", "y", "yaw"] {
            assert!(plan["navigation_target"][key].is_number());
        }
        let waypoints = plan["waypoints"].as_array().unwrap();
        assert_eq!(waypoints.len(), 10);
        for key in [
            "base_x",
            "base_y",
            "base_yaw",
            "joint_lift",
            "joint_arm",
            "joint_wrist_yaw",
            "joint_wrist_pitch",
            "joint_wrist_roll",
        ] {
            assert!(waypoints[0]["q"][key].is_number(), "{key}");
        }
        for key in ["target_base", "reached", "position_residual_m", "reason"] {
            assert!(waypoints[0].get(key).is_some(), "{key}");
        }
        assert!(plan["reached_count"].as_u64().unwrap() >= 7, "{solver}");
        assert!(std::fs::metadata(out.join("plan.png")).unwrap().len() > 1000);
        let _ = std::fs::remove_dir_all(out);
    }
}

#[test]
fn bad_articulations_and_solvers_are_named() {
    let dir = std::env::temp_dir().join(format!("ajar-plan-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("door.json");
    std::fs::write(&bad, r#"{"kind": "right_hinged", "handle_base": [1, 0, 0.5], "normal_base": [-1, 0, 0], "handle_orientation": "vertical", "axis_base": {"point": [1, -0.4, 0], "direction": [0, 0, 1]}}"#).unwrap();
    let (ok, _, stderr) = ajar(&[
        "plan",
        "--articulation",
        bad.to_str().unwrap(),
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("door.json") && stderr.contains("radius"),
        "{stderr}"
    );
    let (ok, _, stderr) = ajar(&[
        "plan",
        "--articulation",
        &example("drawer.json"),
        "--solver",
        "magic",
        "--out",
        dir.join("o").to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("magic"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bench_plan_reports_both_solvers() {
    let (ok, stdout, stderr) = ajar(&["bench", "plan", "--n", "5", "--json"]);
    assert!(ok, "{stderr}");
    let bench: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "ajar_success_rate",
        "baseline_success_rate",
        "ajar_median_ms",
        "baseline_median_ms",
    ] {
        assert!(bench[key].is_number(), "{key}");
    }
    assert_eq!(bench["n"], 5);
}

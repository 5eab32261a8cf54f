//! End-to-end tests of `ajar robot` and `ajar bench robot` through the real binary.

mod common;

use common::ajar;

const REACH: &str = "joint_lift=0.5,joint_arm=0.3,joint_wrist_yaw=0.2,joint_wrist_pitch=-0.4,\
                     joint_wrist_roll=1.0,joint_head_pan=-0.5,joint_head_tilt=-0.3";

/// Compares two JSON documents, numbers to 1e-9.
fn assert_json_close(a: &serde_json::Value, b: &serde_json::Value, path: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() < 1e-9, "{path}: {x} vs {y}");
        }
        (Value::Object(x), Value::Object(y)) => {
            let keys = |o: &serde_json::Map<String, Value>| o.keys().cloned().collect::<Vec<_>>();
            assert_eq!(keys(x), keys(y), "{path}");
            for (k, v) in x {
                assert_json_close(v, &y[k], &format!("{path}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                assert_json_close(v, w, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn fk_output_matches_the_golden_file() {
    let (ok, stdout, stderr) = ajar(&["robot", "fk", "--q", REACH]);
    assert!(ok, "{stderr}");
    let got: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let golden: serde_json::Value =
        serde_json::from_str(include_str!("golden/fk_reach.json")).unwrap();
    assert_json_close(&got, &golden, "");
    let links = got["links"].as_object().unwrap();
    assert_eq!(links.len(), 46);
    for name in [
        "base_link",
        "link_grasp_center",
        "camera_color_optical_frame",
        "link_arm_l0",
    ] {
        assert!(links.contains_key(name), "{name}");
    }
}

#[test]
fn fk_of_the_official_urdf_equals_the_builtin() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_dex_wrist.urdf"
    );
    if !std::path::Path::new(urdf).is_file() {
        eprintln!("skipped: {urdf} not found");
        return;
    }
    let (ok, stdout, stderr) = ajar(&["robot", "fk", "--urdf", urdf, "--q", REACH]);
    assert!(ok, "{stderr}");
    let got: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let golden: serde_json::Value =
        serde_json::from_str(include_str!("golden/fk_reach.json")).unwrap();
    assert_json_close(&got, &golden, "");
}

#[test]
fn bad_input_is_an_error_naming_it() {
    for (args, needle) in [
        (
            vec!["robot", "fk", "--q", "joint_lift=1.5"],
            "joint_lift: 1.5 is outside its limits",
        ),
        (
            vec!["robot", "fk", "--q", "joint_knee=0.1"],
            "joint_knee: unknown joint",
        ),
        (vec!["robot", "fk", "--q", "joint_lift=NaN"], "joint_lift"),
        (
            vec!["robot", "info", "--urdf", "/no/such/stretch.urdf"],
            "/no/such/stretch.urdf",
        ),
    ] {
        let (ok, _, stderr) = ajar(&args);
        assert!(!ok, "{args:?} succeeded");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn info_reports_the_design_poses_and_limits() {
    let (ok, stdout, stderr) = ajar(&["robot", "info", "--json"]);
    assert!(ok, "{stderr}");
    let info: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let grasp = &info["grasp_center_at_zero"]["translation"];
    assert!((grasp[1].as_f64().unwrap() + 0.409).abs() < 1e-3);
    let arm = info["joints"]
        .as_array()
        .unwrap()
        .iter()
        .find(|j| j["name"] == "joint_arm")
        .unwrap();
    assert_eq!(arm["upper"].as_f64().unwrap(), 0.52);
    let (ok, text, _) = ajar(&["robot", "info"]);
    assert!(ok && text.contains("joint_wrist_roll") && text.contains("camera_color_optical_frame"));
}

#[test]
fn bench_prints_the_figures_as_json() {
    let (ok, stdout, stderr) = ajar(&["bench", "robot", "--json", "--samples", "3"]);
    assert!(ok, "{stderr}");
    let bench: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "fk_jacobian_median_us",
        "fk_jacobian_urdf_median_us",
        "camera_pose_median_us",
    ] {
        assert!(bench[key].as_f64().unwrap() > 0.0, "{key}");
    }
}

#[test]
fn urdf_export_loads_back() {
    let path = std::env::temp_dir().join(format!("ajar-export-{}.urdf", std::process::id()));
    let (ok, _, stderr) = ajar(&["robot", "urdf", "--out", path.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    let (ok, stdout, stderr) = ajar(&[
        "robot",
        "fk",
        "--urdf",
        path.to_str().unwrap(),
        "--q",
        REACH,
    ]);
    assert!(ok, "{stderr}");
    let got: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let golden: serde_json::Value =
        serde_json::from_str(include_str!("golden/fk_reach.json")).unwrap();
    assert_json_close(&got, &golden, "");
    let _ = std::fs::remove_file(path);
}

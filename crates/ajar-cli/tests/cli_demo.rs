//! `ajar demo`: the README's main command opens the default scene's target with the shipped
//! detector and writes a report.

mod common;

use common::ajar;

#[test]
fn the_demo_opens_the_default_door_and_writes_its_report() {
    let out = std::env::temp_dir().join(format!("ajar-demo-{}", std::process::id()));
    let (ok, stdout, stderr) = ajar(&["demo", "--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("opened"), "{stdout}");
    let episode: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("episode.json")).unwrap()).unwrap();
    assert_eq!(episode["success"], true);
    assert!(episode["waypoints_executed"].as_u64().unwrap() >= 7);
    // Seed 45: a left-hinged kitchen base-unit door on carpet, opened past the paper's 60 degrees.
    assert_eq!(episode["kind"], "left_hinged");
    assert_eq!(episode["opening_unit"], "deg");
    assert!(
        episode["opening"].as_f64().unwrap() > 60.0,
        "{}",
        episode["opening"]
    );
    assert_eq!(episode["limit_violations"].as_array().unwrap().len(), 0);
    for key in ["kind", "stage", "reason", "perception"] {
        assert!(episode.get(key).is_some(), "{key}");
    }
    // The demo perceives with the shipped detector, and says so.
    assert_eq!(episode["perception"], "model");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("learned detector"), "{html}");
    assert!(html.contains("frame_0.png") && html.contains("plan.png"));
    assert!(out.join("plan.png").is_file() && out.join("frame_0.png").is_file());
    let _ = std::fs::remove_dir_all(out);
}

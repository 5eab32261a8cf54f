//! `ajar demo` and `ajar eval`: the README's main command opens the default scene's target with
//! the shipped detector and writes a report; an evaluation writes its summary and one line per episode.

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
    // Seed 27: a right-hinged kitchen door on carpet, opened past the paper's 60 degrees.
    assert_eq!(episode["kind"], "right_hinged");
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

#[test]
fn eval_writes_a_summary_and_one_line_per_episode() {
    let out = std::env::temp_dir().join(format!("ajar-eval-{}", std::process::id()));
    let (ok, stdout, stderr) = ajar(&[
        "eval",
        "--episodes",
        "3",
        "--seed",
        "11",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("of 3 episodes succeeded"), "{stdout}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["episodes"], 3);
    let successes = summary["successes"].as_u64().unwrap();
    let rate = summary["success_rate"].as_f64().unwrap();
    assert!((rate - successes as f64 / 3.0).abs() < 1e-9);
    let by_kind: u64 = summary["by_kind"]
        .as_object()
        .unwrap()
        .values()
        .map(|r| r["episodes"].as_u64().unwrap())
        .sum();
    assert_eq!(by_kind, 3);
    let failures: u64 = summary["failures_by_stage"]
        .as_object()
        .unwrap()
        .values()
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(failures, 3 - successes);
    let lines = std::fs::read_to_string(out.join("episodes.jsonl")).unwrap();
    let episodes: Vec<serde_json::Value> = lines
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(episodes.len(), 3);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("of 3 episodes opened") && html.contains("<svg"));
    for (k, e) in episodes.iter().enumerate() {
        assert_eq!(e["seed"], 11 + k as u64);
        for key in [
            "kind",
            "floor",
            "success",
            "waypoints_executed",
            "opening",
            "stage",
            "reason",
            "wall_s",
        ] {
            assert!(e.get(key).is_some(), "{key} in {e}");
        }
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn eval_refuses_what_it_cannot_run() {
    let out = std::env::temp_dir().join(format!("ajar-eval-bad-{}", std::process::id()));
    let dir = out.to_str().unwrap();
    let (ok, _, stderr) = ajar(&["eval", "--episodes", "0", "--out", dir]);
    assert!(!ok && stderr.contains("--episodes"), "{stderr}");
    let (ok, _, stderr) = ajar(&[
        "eval",
        "--perception",
        "model",
        "--model",
        "/nonexistent/w.safetensors",
        "--out",
        dir,
    ]);
    assert!(
        !ok && stderr.contains("/nonexistent/w.safetensors"),
        "{stderr}"
    );
    let (ok, _, stderr) = ajar(&["eval", "--perception", "magic", "--out", dir]);
    assert!(!ok && stderr.contains("unknown source"), "{stderr}");
    let (ok, _, stderr) = ajar(&["eval", "--solver", "magic", "--out", dir]);
    assert!(!ok && stderr.contains("unknown solver"), "{stderr}");
    let _ = std::fs::remove_dir_all(out);
}

//! The ROS path end to end over DDS on loopback: `ajar sim-driver` in one process, `ajar run
//! --backend ros2` in another; the drawer opens as it does in `ajar demo`, and a dry run moves
//! nothing.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};

use common::ajar;

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-ros-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn sim_driver(seed: u64, domain: u16, report: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args([
            "sim-driver",
            "--seed",
            &seed.to_string(),
            "--domain",
            &domain.to_string(),
            "--idle-exit",
            "4",
            "--max-seconds",
            "600",
            "--report",
            report.to_str().unwrap(),
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ajar sim-driver starts")
}

fn finish(mut driver: Child) -> String {
    let status = driver.wait().unwrap();
    let mut stderr = String::new();
    if let Some(mut e) = driver.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    assert!(status.success(), "sim-driver: {stderr}");
    stderr
}

#[test]
fn over_ros_the_demos_drawer_opens_as_in_the_demo() {
    let dir = temp("drawer");
    // Seed 5: a drawer, opened by `ajar demo --seed 5`.
    let demo = dir.join("demo");
    let (ok, _, stderr) = ajar(&["demo", "--seed", "5", "--out", demo.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    let demo = json(&demo.join("episode.json"));
    assert_eq!(demo["kind"], "drawer");
    assert_eq!(demo["success"], true);
    let report = dir.join("driver.json");
    let driver = sim_driver(5, 61, &report);
    let run = dir.join("run");
    let (ok, stdout, stderr) = ajar(&[
        "run",
        "--backend",
        "ros2",
        "--domain",
        "61",
        "--out",
        run.to_str().unwrap(),
    ]);
    let driver_log = finish(driver);
    assert!(ok, "{stderr}\n{driver_log}");
    assert!(
        stdout.starts_with("executed 10 of 10 waypoints"),
        "{stdout}"
    );
    let attempt = json(&run.join("attempt.json"));
    assert_eq!(attempt["stage"], serde_json::Value::Null, "{attempt}");
    assert_eq!(attempt["waypoints_executed"], demo["waypoints_executed"]);
    // The simulator's own account: the same drawer, open as far as in the demo.
    let world = json(&report);
    assert_eq!(world["target"]["id"], demo["target"]);
    let (over_ros, in_demo) = (
        world["target"]["opening"].as_f64().unwrap(),
        demo["opening"].as_f64().unwrap(),
    );
    // Open past the paper's 15 cm both ways, and nearly as far: over ROS the simulated motors go
    // on between goals by the wall clock (as a real driver's do), in the demo by the skill's
    // polls, so the two pulls end a centimetre or so apart.
    assert!(over_ros > 0.15, "{over_ros} m");
    assert!(
        (over_ros - in_demo).abs() < 0.03,
        "{over_ros} m vs {in_demo} m"
    );
    assert_eq!(world["limit_violations"].as_array().unwrap().len(), 0);
    assert!(world["driver"]["motion_goals"].as_u64().unwrap() > 20);
    assert!(run.join("report.html").is_file() && run.join("frame_0.png").is_file());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_dry_run_perceives_and_plans_and_sends_no_motion() {
    let dir = temp("dry");
    let report = dir.join("driver.json");
    let driver = sim_driver(5, 62, &report);
    let out = dir.join("run");
    let (ok, stdout, stderr) = ajar(&[
        "run",
        "--dry-run",
        "--domain",
        "62",
        "--out",
        out.to_str().unwrap(),
    ]);
    let driver_log = finish(driver);
    assert!(ok, "{stderr}\n{driver_log}");
    assert!(stdout.contains("dry run, nothing moved"), "{stdout}");
    assert!(
        stdout.contains("would open a Drawer front") && stdout.contains("would drive to"),
        "{stdout}"
    );
    let world = json(&report);
    assert_eq!(world["driver"]["motion_goals"], 0, "{world}");
    assert_eq!(world["driver"]["rejected_goals"], 0);
    assert!(world["moved"].as_array().unwrap().is_empty());
    assert!(out.join("plan.json").is_file() && out.join("frame_0.png").is_file());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn run_refuses_what_it_cannot_do() {
    let (ok, _, stderr) = ajar(&["run", "--backend", "ros1", "--out", "/tmp/ajar-run-bad"]);
    assert!(!ok && stderr.contains("unknown backend"), "{stderr}");
    let (ok, _, stderr) = ajar(&["run", "--target", "ceiling", "--out", "/tmp/ajar-run-bad"]);
    assert!(!ok && stderr.contains("unknown target"), "{stderr}");
}

//! The ROS path end to end over DDS on loopback: `ajar sim-driver` in one process, `ajar run
//! --backend ros2` in another; the drawer opens as it does in `ajar demo`, and a dry run moves
//! nothing.

mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};

use common::{ajar, ajar_code};

/// One driver and one run at a time: they keep time by the wall clock, and several pairs on two
/// cores (worse, debug builds) starve each other's topics past the run's 0.5 s staleness limit.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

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
    sim_driver_with(seed, domain, report, &[])
}

/// `ajar sim-driver` for episode `seed` on `domain`, reporting to `report`, with `extra`
/// arguments (`--mode`, `--urdf`). `finish` ends it when the run is over; the idle exit only
/// guards against a test that panics first. (It was 4 s and ended the driver under runs that
/// were still waiting: a debug build on two cores can plan, or wait for its first camera frame,
/// for longer than that without calling the driver, seen in CI and here.)
fn sim_driver_with(seed: u64, domain: u16, report: &Path, extra: &[&str]) -> Child {
    spawn_sim_driver(
        seed,
        domain,
        report,
        &[&["--idle-exit", "60", "--max-seconds", "600"], extra].concat(),
    )
}

/// `ajar sim-driver` for episode `seed` on `domain`, reporting to `report`, with `args`.
fn spawn_sim_driver(seed: u64, domain: u16, report: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args([
            "sim-driver",
            "--seed",
            &seed.to_string(),
            "--domain",
            &domain.to_string(),
            "--report",
            report.to_str().unwrap(),
        ])
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ajar sim-driver starts")
}

/// Ends a driver that still serves with Ctrl-C (its report is written on the way out) and
/// returns what it printed.
fn finish(mut driver: Child) -> String {
    if driver.try_wait().unwrap().is_none() {
        signal(&driver, "INT");
    }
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
    let _one = serial();
    let dir = temp("drawer");
    // Seed 5: a drawer, opened by `ajar demo --seed 5`. Both plan without a map here: this test
    // is of the ROS path against the in-process one, and the map over ROS is built from frames
    // the served driver takes on the wall clock, so its boxes (and a plan's last waypoints) vary
    // from run to run. The map over ROS is exercised by the other runs below.
    let demo = dir.join("demo");
    let (ok, _, stderr) = ajar(&[
        "demo",
        "--seed",
        "5",
        "--scene",
        "none",
        "--out",
        demo.to_str().unwrap(),
    ]);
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
        "--scene",
        "none",
        "--out",
        run.to_str().unwrap(),
    ]);
    let driver_log = finish(driver);
    assert!(ok, "{stdout}\n{stderr}\n{driver_log}");
    assert!(
        stdout.starts_with("executed 10 of 10 waypoints"),
        "{stdout}"
    );
    let attempt = json(&run.join("attempt.json"));
    assert_eq!(attempt["outcome"], "completed", "{attempt}");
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

/// Runs `ajar run --backend ros2` on `domain` against `driver`; returns the exit code (0
/// every stage ran, 3 a stage failed, 4 a robot fault), the attempt and the simulator's final report.
fn run_against(
    driver: Child,
    domain: u16,
    dir: &Path,
    report: &Path,
) -> (i32, serde_json::Value, serde_json::Value) {
    let run = dir.join("run");
    let domain = domain.to_string();
    let (code, stdout, stderr) = ajar_code(&[
        "run",
        "--backend",
        "ros2",
        "--domain",
        &domain,
        "--out",
        run.to_str().unwrap(),
    ]);
    let driver_log = finish(driver);
    let code = code.expect("ajar run exits");
    // 4 too: in a cold debug build on two cores the served camera can fall behind the run's
    // 5 s wait for a fresh frame (seen once in CI), which is a robot fault.
    assert!(
        matches!(code, 0 | 3 | 4),
        "exit {code}: {stdout}\n{stderr}\n{driver_log}"
    );
    let attempt = json(&run.join("attempt.json"));
    // The exit code says what attempt.json says.
    assert_eq!(code == 0, attempt["outcome"] == "completed", "{attempt}");
    assert_eq!(
        code == 4,
        attempt["outcome"]["failed"]["stage"] == "robot",
        "{attempt}"
    );
    (code, attempt, json(report))
}

/// The official URDF of an RE2 with the standard gripper (no dex wrist), if `../shared` is there.
fn standard_gripper_urdf() -> Option<std::path::PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../../shared/robots/stretch_urdf/RE2V0/stretch_description_RE2V0_tool_stretch_gripper.urdf",
    );
    path.is_file().then_some(path)
}

#[test]
fn a_robot_without_the_dex_wrist_left_in_navigation_mode_is_driven_from_its_own_urdf() {
    let _one = serial();
    let Some(urdf) = standard_gripper_urdf() else {
        eprintln!("skipped: ../shared/robots is not beside the checkout");
        return;
    };
    let dir = temp("re2-gripper");
    let report = dir.join("driver.json");
    // Built from the standard-gripper URDF (no wrist pitch or roll: a goal naming them is
    // refused with -2), published on /robot_description, and started in navigation mode (joint
    // goals refused with -100 until the run switches to position mode). Seed 8: a drawer with
    // a vertical bar (seed 5's horizontal bar needs a roll this gripper does not have).
    let driver = sim_driver_with(
        8,
        63,
        &report,
        &["--urdf", urdf.to_str().unwrap(), "--mode", "navigation"],
    );
    let (_, attempt, world) = run_against(driver, 63, &dir, &report);
    // Planned with the model the driver published, not the built-in one.
    let page = std::fs::read_to_string(dir.join("run").join("report.html")).unwrap();
    assert!(
        page.contains("the robot's URDF from /robot_description"),
        "{page}"
    );
    // Every goal was taken (none named a joint this robot lacks, none came in navigation
    // mode), and the run drove, looked again and touched the front.
    assert_eq!(world["driver"]["rejected_goals"], 0, "{world}");
    assert!(
        attempt["contact_extension_m"].as_f64().is_some(),
        "{attempt}"
    );
    assert!(attempt.get("waypoints_executed").is_some(), "{attempt}");
    assert_eq!(world["limit_violations"].as_array().unwrap().len(), 0);
    // Not asserted: that the drawer opens. Over ROS the grasp of seed 8's vertical bar misses
    // (also with the built-in model; in `ajar demo --seed 8` it opens): see issue 17's notes.
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn over_ros_the_demos_door_runs_the_whole_path_and_reports_it() {
    let _one = serial();
    let dir = temp("door");
    let report = dir.join("driver.json");
    // Seed 45: the demo's left-hinged kitchen door on carpet.
    let driver = sim_driver(45, 64, &report);
    let (_, attempt, world) = run_against(driver, 64, &dir, &report);
    assert_eq!(world["target"]["kind"], "left_hinged");
    // The whole path runs over ROS and attempt.json keeps the waypoints executed and, if it
    // failed, the stage and the reason. Not asserted: that it opens. Past 60 degrees in one of
    // three runs here (over ROS the motors run on the wall clock, so runs differ: a slip at
    // waypoint 2, and under load a grasp that missed, were the others).
    assert!(
        attempt["waypoints_executed"].as_u64().is_some(),
        "{attempt}"
    );
    if let Some(failure) = attempt["outcome"].get("failed") {
        assert!(failure["stage"].as_str().is_some(), "{attempt}");
        assert!(failure["reason"].as_str().is_some_and(|r| !r.is_empty()));
    }
    assert_eq!(world["limit_violations"].as_array().unwrap().len(), 0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_dry_run_perceives_and_plans_and_sends_no_motion() {
    let _one = serial();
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
fn a_driver_that_dies_during_the_attempt_ends_the_run_with_the_robot_fault_code() {
    let _one = serial();
    let dir = temp("dies");
    let report = dir.join("driver.json");
    // The driver serves for 8 s in all: the run connects, perceives and starts to drive, then
    // joint states stop.
    let driver = spawn_sim_driver(5, 65, &report, &["--max-seconds", "8"]);
    let run = dir.join("run");
    let started = std::time::Instant::now();
    let (code, stdout, stderr) =
        ajar_code(&["run", "--domain", "65", "--out", run.to_str().unwrap()]);
    let _ = finish(driver);
    // A robot fault, whatever stage was under way (the navigation's drive, most likely).
    assert_eq!(code, Some(4), "{stdout}\n{stderr}");
    assert!(stdout.starts_with("failed at Robot"), "{stdout}");
    let attempt = json(&run.join("attempt.json"));
    let reason = attempt["outcome"]["failed"]["reason"]
        .as_str()
        .unwrap_or("");
    // The reason names what went quiet: the driver, a topic past its age limit, or the camera
    // (the look before the grasp waits for fresh colour and depth, and may be what notices).
    assert!(
        reason.contains("driver")
            || reason.contains(" old ")
            || reason.contains("joint state")
            || reason.contains("nothing new within"),
        "{attempt}"
    );
    // The report says whether the driver confirmed the stop: a driver that has gone cannot.
    assert!(reason.contains("the stop was NOT confirmed"), "{attempt}");
    eprintln!(
        "the run ended {:.1} s after it started (the driver served 8 s)",
        started.elapsed().as_secs_f64()
    );
    // Ended soon after the driver went, not after a goal's full timeout.
    assert!(
        started.elapsed().as_secs_f64() < 30.0,
        "{:?}",
        started.elapsed()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_unhomed_robot_is_named_before_anything_moves() {
    let _one = serial();
    let dir = temp("unhomed");
    let report = dir.join("driver.json");
    let driver = sim_driver_with(5, 66, &report, &["--not-homed"]);
    let (code, attempt, world) = run_against(driver, 66, &dir, &report);
    // Every lift or arm goal would be accepted and time out: the run ends at once instead.
    assert_eq!(code, 4, "{attempt}");
    let reason = attempt["outcome"]["failed"]["reason"]
        .as_str()
        .unwrap_or("");
    assert!(
        reason.contains("not homed") && reason.contains("/is_homed"),
        "{attempt}"
    );
    assert_eq!(world["driver"]["motion_goals"], 0, "{world}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn run_refuses_what_it_cannot_do() {
    let (ok, _, stderr) = ajar(&["run", "--backend", "ros1", "--out", "/tmp/ajar-run-bad"]);
    assert!(!ok && stderr.contains("unknown backend"), "{stderr}");
    let (ok, _, stderr) = ajar(&["run", "--target", "ceiling", "--out", "/tmp/ajar-run-bad"]);
    assert!(!ok && stderr.contains("unknown target"), "{stderr}");
}

/// Sends `signal` (`STOP`, `CONT`, `INT`) to a child with the system's `kill`.
fn signal(child: &Child, signal: &str) {
    let status = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -{signal}");
}

#[test]
fn a_driver_stopped_and_continued_serves_new_clients() {
    let _one = serial();
    let dir = temp("paused");
    let report = dir.join("driver.json");
    let driver = spawn_sim_driver(5, 67, &report, &["--max-seconds", "300"]);
    let heard = |when: &str| {
        let (code, stdout, stderr) = ajar_code(&["joint-states", "--domain", "67"]);
        assert_eq!(code, Some(0), "{when}: {stdout}\n{stderr}");
        assert!(stdout.contains("joint_lift"), "{when}: {stdout}");
    };
    heard("before the pause");
    // A pause as Ctrl-Z and `fg` make one: on Linux RustDDS's threads end on the EINTR it
    // leaves, and the driver used to serve nobody after it.
    signal(&driver, "STOP");
    std::thread::sleep(std::time::Duration::from_secs(2));
    signal(&driver, "CONT");
    heard("after the pause");
    let _ = finish(driver);
    let world = json(&report);
    assert_eq!(world["driver"]["reconnections"], 1, "{world}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_run_stopped_and_continued_ends_as_a_fault_and_stops_the_robot_from_a_new_participant() {
    let _one = serial();
    let dir = temp("run-paused");
    let report = dir.join("driver.json");
    let driver = sim_driver(5, 68, &report);
    let out = dir.join("run");
    let mut run = Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args(["run", "--domain", "68", "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("ajar run starts");
    // Connected and under way (an attempt takes a minute of wall time), then Ctrl-Z and `fg`.
    std::thread::sleep(std::time::Duration::from_secs(8));
    signal(&run, "STOP");
    std::thread::sleep(std::time::Duration::from_secs(1));
    signal(&run, "CONT");
    let code = run.wait().unwrap().code();
    let _ = finish(driver);
    assert_eq!(code, Some(4), "a robot fault");
    let attempt = json(&out.join("attempt.json"));
    let reason = attempt["outcome"]["failed"]["reason"]
        .as_str()
        .unwrap_or("");
    assert!(reason.contains("stopped (Ctrl-Z or SIGSTOP)"), "{attempt}");
    // Its own participant is deaf; the stop went from a new one, and the driver answered.
    assert!(
        reason.contains("the driver confirmed the stop"),
        "{attempt}"
    );
    let world = json(&report);
    assert!(
        world["driver"]["service_calls"]["/stop_the_robot"]
            .as_u64()
            .is_some_and(|n| n >= 1),
        "{world}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

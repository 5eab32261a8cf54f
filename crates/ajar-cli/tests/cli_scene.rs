//! `ajar scene render|show` and `ajar bench sim` through the real binary.

use std::path::PathBuf;
mod common;

use common::ajar;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

const FILES: [&str; 6] = [
    "scene.json",
    "rgb.png",
    "depth.png",
    "intrinsics.json",
    "labels.json",
    "overlay.png",
];

#[test]
fn render_writes_every_file_and_the_same_seed_gives_the_same_bytes() {
    let (a, b) = (temp("render-a"), temp("render-b"));
    for dir in [&a, &b] {
        let (ok, stdout, stderr) = ajar(&[
            "scene",
            "render",
            "--seed",
            "7",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("target"), "{stdout}");
    }
    for file in FILES {
        let (x, y) = (
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
        );
        assert!(x == y, "{file} differs between two runs of the same seed");
    }
    let intrinsics: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("intrinsics.json")).unwrap()).unwrap();
    for key in ["width", "height", "fx", "fy", "cx", "cy", "distortion"] {
        assert!(intrinsics.get(key).is_some(), "intrinsics.json lacks {key}");
    }
    assert_eq!(intrinsics["width"], 640);
    let labels: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("labels.json")).unwrap()).unwrap();
    let object = &labels["objects"][0];
    for key in [
        "id",
        "kind",
        "handle_orientation",
        "handle_px",
        "handle_camera",
        "handle_base",
        "normal_camera",
        "axis_camera",
        "radius",
        "corners_px",
        "mask_rle",
        "visible_fraction",
    ] {
        assert!(object.get(key).is_some(), "labels.json objects lack {key}");
    }
    // A saved scene shows the same way.
    let c = temp("show");
    let scene = a.join("scene.json");
    let (ok, _, stderr) = ajar(&[
        "scene",
        "show",
        "--scene",
        scene.to_str().unwrap(),
        "--seed",
        "7",
        "--out",
        c.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert_eq!(
        std::fs::read(a.join("rgb.png")).unwrap(),
        std::fs::read(c.join("rgb.png")).unwrap()
    );
    for dir in [a, b, c] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn scene_show_lists_what_a_urdf_object_became() {
    let cabinet = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../ajar-sim/tests/data/cabinet/cabinet.urdf");
    let out = temp("urdf");
    let (ok, stdout, stderr) = ajar(&[
        "scene",
        "show",
        "--scene",
        cabinet.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("0.60 m wide, 0.50 m deep, 0.80 m tall, 2 fronts"),
        "{stdout}"
    );
    assert!(
        stdout.contains("door hinged right, opens 0 to 103 degrees"),
        "{stdout}"
    );
    assert!(
        stdout.contains("drawer, slides out 0 to 0.35 m"),
        "{stdout}"
    );
    assert!(stdout.contains("horizontal handle 0.20 m long"), "{stdout}");
    // What the import guessed, and no reach warning for a floor cabinet.
    assert!(
        stdout.contains("guessed: joint \"drawer_slide\" has no <dynamics>"),
        "{stdout}"
    );
    assert!(!stdout.contains("the gripper reaches"), "{stdout}");
    // Mounted 0.8 m up, the drawer's handle (1.48 m) is out of reach, and said so; the door's
    // is not.
    let (ok, stdout, stderr) = ajar(&[
        "scene",
        "show",
        "--scene",
        cabinet.to_str().unwrap(),
        "--elevation",
        "0.8",
        "--out",
        out.join("high").to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("cabinet/drawer_slide_1's handle is 1.48 m above the floor")
            && stdout.contains("no episode aims at it")
            && !stdout.contains("door_hinge_0's handle"),
        "{stdout}"
    );
    // --up and --scale are for URDF objects only.
    let (ok, _, stderr) = ajar(&[
        "scene",
        "show",
        "--scene",
        out.join("scene.json").to_str().unwrap(),
        "--scale",
        "2",
        "--out",
        out.join("again").to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("--scale"), "{stderr}");
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn a_bad_scene_file_is_an_error_naming_the_field() {
    let dir = temp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good");
    assert!(
        ajar(&[
            "scene",
            "render",
            "--seed",
            "2",
            "--out",
            good.to_str().unwrap()
        ])
        .0
    );
    let text = std::fs::read_to_string(good.join("scene.json")).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, text.replacen("\"width\": ", "\"width\": -", 1)).unwrap();
    let (ok, _, stderr) = ajar(&[
        "scene",
        "show",
        "--scene",
        bad.to_str().unwrap(),
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("bad.json") && stderr.contains("width") && !stderr.contains("panicked"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bench_sim_reports_both_figures() {
    let (ok, stdout, stderr) = ajar(&["bench", "sim", "--json", "--frames", "2"]);
    assert!(ok, "{stderr}");
    let bench: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert!(bench["render_fps"].as_f64().unwrap() > 0.0);
    assert!(bench["physics_realtime_factor"].as_f64().unwrap() > 0.0);
    assert!(bench["physics_fronts"].as_u64().unwrap() >= 12);
}

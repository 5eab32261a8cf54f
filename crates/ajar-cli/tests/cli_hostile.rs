//! Hostile input to the binary (issue 20): each is a clean error that names the input and the
//! fault, never a panic.

mod common;

use common::ajar;

/// Runs `ajar args`, which must fail naming `says`, without a panic.
fn refused(args: &[&str], says: &str) {
    let (ok, _, stderr) = ajar(args);
    assert!(!ok, "{args:?} was accepted");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    assert!(stderr.contains(says), "{args:?}: {stderr}");
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn durations_and_domains_out_of_range_are_refused_before_anything_runs() {
    for bad in ["nan", "inf", "1e30", "-1", "0"] {
        refused(&["sim-driver", "--idle-exit", bad], "--idle-exit");
        refused(&["sim-driver", "--max-seconds", bad], "--max-seconds");
    }
    refused(
        &["sim-driver", "--idle-exit", "soon"],
        "not a number of seconds",
    );
    refused(&["sim-driver", "--domain", "65535"], "not a ROS domain id");
    refused(&["sim-driver", "--domain", "233"], "above 232");
    refused(&["joint-states", "--domain", "300"], "--domain");
    refused(&["run", "--backend", "ros2", "--domain", "999"], "--domain");
}

#[test]
fn a_negative_injected_error_is_a_value_not_a_flag() {
    // Parsed as a value: the run then stops at the bad suite, not at "unexpected argument".
    let out = temp("radius");
    refused(
        &[
            "eval",
            "--radius-error",
            "-0.05",
            "--suite",
            "paper32",
            "--out",
            out.to_str().unwrap(),
        ],
        "unknown suite",
    );
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn two_names_of_one_joint_are_refused() {
    refused(
        &["robot", "fk", "--q", "wrist_extension=0.1,joint_arm=0.4"],
        "names the same joint as wrist_extension",
    );
}

#[test]
fn a_scene_primitive_with_a_negative_size_or_a_zero_rotation_is_named() {
    let dir = temp("plan");
    let articulation =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/drawer.json");
    for (name, shape, rotation, fault) in [
        (
            "negative",
            "[-0.5, 0.1, 1.0]",
            "[0, 0, 0, 1]",
            "finite and positive",
        ),
        (
            "zero_rotation",
            "[0.5, 0.1, 1.0]",
            "[0, 0, 0, 0]",
            "unit quaternion",
        ),
    ] {
        let scene = dir.join(format!("{name}.json"));
        std::fs::write(
            &scene,
            format!(
                r#"[{{"name": "wall", "shape": {{"type": "box", "half_extents": {shape}}},
                    "frame_from_shape": {{"rotation": {rotation}, "translation": [1, 0, 0]}}}}]"#
            ),
        )
        .unwrap();
        refused(
            &[
                "plan",
                "--articulation",
                articulation.to_str().unwrap(),
                "--scene",
                scene.to_str().unwrap(),
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
            fault,
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_detector_evaluation_on_no_images_is_refused_not_reported_as_nan() {
    let dir = temp("no-images");
    let empty = ajar_core::CocoDataset {
        info: ajar_core::CocoInfo {
            version: ajar_core::DATASET_VERSION.into(),
            description: "no images".into(),
        },
        images: Vec::new(),
        annotations: Vec::new(),
        categories: ajar_core::dataset_categories(),
    };
    std::fs::write(
        dir.join("annotations.json"),
        serde_json::to_string(&empty).unwrap(),
    )
    .unwrap();
    refused(
        &["detect-eval", "--data", dir.to_str().unwrap()],
        "has no images to evaluate on",
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_batch_that_cannot_fit_in_memory_is_refused() {
    refused(
        &[
            "train",
            "--batch",
            "100000000",
            "--out",
            "/tmp/never.safetensors",
        ],
        "--batch",
    );
}

#[test]
fn a_plan_for_a_handle_out_of_reach_or_an_impossible_radius_is_refused() {
    let dir = temp("reach");
    let door = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/left_door.json"),
    )
    .unwrap();
    for (name, from, to, fault) in [
        (
            "huge_radius",
            "\"radius\": 0.4",
            "\"radius\": 1e6",
            "outside",
        ),
        (
            "tiny_radius",
            "\"radius\": 0.4",
            "\"radius\": 1e-12",
            "outside",
        ),
        (
            "far",
            "[1.3, 0.1, 0.8]",
            "[1000.0, 0.1, 0.8]",
            "1000.00 m away",
        ),
        (
            "high",
            "[1.3, 0.1, 0.8]",
            "[1.3, 0.1, 30.0]",
            "above the floor",
        ),
    ] {
        let changed = door.replace(from, to);
        assert_ne!(changed, door, "{name}");
        let file = dir.join(format!("{name}.json"));
        std::fs::write(&file, changed).unwrap();
        refused(
            &[
                "plan",
                "--articulation",
                file.to_str().unwrap(),
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
            fault,
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// Seed 3's view rendered into `dir/scene` (rgb, depth, intrinsics, labels).
fn rendered_scene(dir: &std::path::Path) -> std::path::PathBuf {
    let scene = dir.join("scene");
    let (ok, _, stderr) = ajar(&[
        "scene",
        "render",
        "--seed",
        "3",
        "--out",
        scene.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    scene
}

/// `ajar perceive` on `scene`'s images with these intrinsics and detections must be refused
/// naming `says`.
fn perceive_refused(
    scene: &std::path::Path,
    intrinsics: &std::path::Path,
    detections: &std::path::Path,
    says: &str,
) {
    refused(
        &[
            "perceive",
            "--rgb",
            scene.join("rgb.png").to_str().unwrap(),
            "--depth",
            scene.join("depth.png").to_str().unwrap(),
            "--intrinsics",
            intrinsics.to_str().unwrap(),
            "--detections",
            detections.to_str().unwrap(),
        ],
        says,
    );
}

#[test]
fn intrinsics_no_lens_could_have_are_blamed_on_the_intrinsics_file() {
    let dir = temp("intrinsics");
    let scene = rendered_scene(&dir);
    let text = std::fs::read_to_string(scene.join("intrinsics.json")).unwrap();
    let mut k: serde_json::Value = serde_json::from_str(&text).unwrap();
    k["fx"] = serde_json::json!(1e300);
    let bad = dir.join("fx.json");
    std::fs::write(&bad, k.to_string()).unwrap();
    perceive_refused(&scene, &bad, &scene.join("labels.json"), "fx.json");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn labels_and_annotations_that_would_fill_memory_are_refused_by_count_and_size() {
    let dir = temp("memory");
    let scene = rendered_scene(&dir);
    // 1,001 full-frame detections (20,000 took 6 GB before the cap).
    let text = std::fs::read_to_string(scene.join("labels.json")).unwrap();
    let mut labels: serde_json::Value = serde_json::from_str(&text).unwrap();
    let first = labels["objects"][0].clone();
    labels["objects"] = serde_json::Value::Array(vec![first; 1001]);
    let many = dir.join("many.json");
    std::fs::write(&many, labels.to_string()).unwrap();
    perceive_refused(
        &scene,
        &scene.join("intrinsics.json"),
        &many,
        "1001 objects",
    );
    // A dataset whose image claims 100000x100000 px (10 GB of masks before the cap).
    let data = dir.join("data");
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "1",
        "--seed",
        "5",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let path = data.join("annotations.json");
    let mut annotations: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    annotations["images"][0]["width"] = serde_json::json!(100000);
    annotations["images"][0]["height"] = serde_json::json!(100000);
    std::fs::write(&path, annotations.to_string()).unwrap();
    refused(
        &["dataset", "check", data.to_str().unwrap()],
        "over the limit of 8192",
    );
    let _ = std::fs::remove_dir_all(dir);
}

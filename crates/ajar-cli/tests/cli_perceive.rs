//! `ajar perceive` on a simulated view (with the simulator's labels and with the shipped
//! detector), and `ajar bench lift`.

mod common;

use common::ajar;

/// Distance between two entries' `handle_camera` points (m).
fn handle_distance(a: &serde_json::Value, b: &serde_json::Value) -> f64 {
    (0..3)
        .map(|i| {
            (a["handle_camera"][i].as_f64().unwrap() - b["handle_camera"][i].as_f64().unwrap())
                .powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn perceive_lifts_the_simulators_labels_close_to_the_truth() {
    let dir = std::env::temp_dir().join(format!("ajar-perceive-{}", std::process::id()));
    let view = dir.join("view");
    assert!(
        ajar(&[
            "scene",
            "render",
            "--seed",
            "12",
            "--out",
            view.to_str().unwrap()
        ])
        .0
    );
    let f = |name: &str| view.join(name).to_str().unwrap().to_string();
    let out = dir.join("out");
    // The joint state the robot reported for this view (from view.json).
    let view_file: serde_json::Value =
        serde_json::from_slice(&std::fs::read(view.join("view.json")).unwrap()).unwrap();
    let joints = &view_file["joints"];
    let state = serde_json::json!({
        "name": ["joint_lift", "joint_arm", "joint_wrist_yaw", "joint_wrist_pitch", "joint_wrist_roll", "joint_gripper_finger_left", "joint_head_pan", "joint_head_tilt"],
        "position": [joints["lift"], joints["arm"], joints["wrist_yaw"], joints["wrist_pitch"], joints["wrist_roll"], joints["gripper"], joints["head_pan"], joints["head_tilt"]],
    });
    std::fs::write(view.join("joint_state.json"), state.to_string()).unwrap();
    // Perceives the view into `out`, from the labels or (without them) with the shipped model.
    let perceive = |detections: Option<&str>, out: &std::path::Path| {
        let (rgb, depth, k, js) = (
            f("rgb.png"),
            f("depth.png"),
            f("intrinsics.json"),
            f("joint_state.json"),
        );
        let mut args = vec![
            "perceive",
            "--rgb",
            &rgb,
            "--depth",
            &depth,
            "--intrinsics",
            &k,
        ];
        args.extend(["--joint-state", &js, "--out", out.to_str().unwrap()]);
        if let Some(d) = detections {
            args.extend(["--detections", d]);
        }
        let (ok, stdout, stderr) = ajar(&args);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("lifted"), "{stdout}");
    };
    perceive(Some(&f("labels.json")), &out);
    let result: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("articulations.json")).unwrap()).unwrap();
    let labels: serde_json::Value =
        serde_json::from_slice(&std::fs::read(view.join("labels.json")).unwrap()).unwrap();
    let lifted = result["articulations"].as_array().unwrap();
    let skipped = result["skipped"].as_array().unwrap();
    let truth: Vec<&serde_json::Value> = labels["objects"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|o| {
            let (u, v) = (
                o["handle_px"][0].as_f64().unwrap(),
                o["handle_px"][1].as_f64().unwrap(),
            );
            (0.0..=639.0).contains(&u) && (0.0..=479.0).contains(&v)
        })
        .collect();
    assert_eq!(lifted.len(), truth.len());
    let truth_in_image = truth.len();
    assert_eq!(
        lifted.len() + skipped.len(),
        labels["objects"].as_array().unwrap().len()
    );
    let (mut close, mut checked) = (0, 0);
    for (a, t) in lifted.iter().zip(truth) {
        for key in [
            "kind",
            "score",
            "handle_orientation",
            "handle_camera",
            "normal_camera",
            "axis_camera",
            "radius",
            "corners_camera",
        ] {
            assert!(a.get(key).is_some(), "{key}");
        }
        let d = handle_distance(a, t);
        // Fronts cut by the image border or with a hidden handle are lifted but not scored.
        if t["handle_visible"].as_bool().unwrap() && t["visible_fraction"].as_f64().unwrap() > 0.6 {
            checked += 1;
            close += usize::from(d < 0.03);
        }
    }
    assert!(
        checked >= 1 && close == checked,
        "only {close} of {checked} visible handles within 3 cm"
    );
    assert!(std::fs::metadata(out.join("overlay.png")).unwrap().len() > 1000);
    // Without --detections the shipped detector runs: its handles land near the labelled ones.
    let model_out = dir.join("model_out");
    perceive(None, &model_out);
    let by_model: serde_json::Value =
        serde_json::from_slice(&std::fs::read(model_out.join("articulations.json")).unwrap())
            .unwrap();
    let found = by_model["articulations"].as_array().unwrap();
    let near_a_label = found
        .iter()
        .filter(|a| {
            lifted
                .iter()
                .any(|t| handle_distance(a, t) < 0.05 && a["kind"] == t["kind"])
        })
        .count();
    assert!(
        near_a_label * 2 >= found.len() && near_a_label >= 1,
        "{near_a_label} of {} model detections within 5 cm of a labelled front of their type",
        found.len()
    );
    // A frame whose depth has no valid reading (0xFFFF, a driver's "no return"): every front
    // is skipped with its reason, and the command still writes what it has.
    let (dw, dh, mut depth) = ajar_image::read_png_gray16(&view.join("depth.png")).unwrap();
    depth.iter_mut().for_each(|d| *d = u16::MAX);
    let holed = view.join("depth_holed.png");
    ajar_image::write_png_gray16(&holed, dw, dh, &depth).unwrap();
    let holed_out = dir.join("holed_out");
    let (ok, stdout, stderr) = ajar(&[
        "perceive",
        "--rgb",
        &f("rgb.png"),
        "--depth",
        holed.to_str().unwrap(),
        "--intrinsics",
        &f("intrinsics.json"),
        "--detections",
        &f("labels.json"),
        "--out",
        holed_out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let holed_result: serde_json::Value =
        serde_json::from_slice(&std::fs::read(holed_out.join("articulations.json")).unwrap())
            .unwrap();
    let kept = holed_result["articulations"].as_array().unwrap().len();
    let reasons: Vec<String> = holed_result["skipped"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["reason"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(kept, 0);
    let for_depth = reasons
        .iter()
        .filter(|r| r.contains("objects[") && r.contains("depth"))
        .count();
    assert_eq!(for_depth, truth_in_image, "{reasons:?}");
    assert_eq!(reasons.len(), labels["objects"].as_array().unwrap().len());
    assert!(stdout.contains("skipped"), "{stdout}");
    // Images of different sizes are refused with both names.
    let (ok, _, stderr) = ajar(&[
        "perceive",
        "--rgb",
        &f("overlay.png"),
        "--depth",
        &f("depth.png"),
        "--intrinsics",
        &f("intrinsics.json"),
        "--detections",
        &f("labels.json"),
    ]);
    assert!(
        !ok && stderr.contains("overlay.png") && stderr.contains("depth.png"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bench_lift_reports_both_methods() {
    let (ok, stdout, stderr) = ajar(&["bench", "lift", "--n", "3", "--json"]);
    assert!(ok, "{stderr}");
    let bench: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(bench["n"], 3);
    for method in ["ours", "authors"] {
        for key in [
            "handle_err_m",
            "normal_err_deg",
            "axis_err_deg",
            "radius_err_m",
        ] {
            assert!(bench[method][key].get("median").is_some(), "{method}.{key}");
        }
    }
    assert!(bench["lift_ms_median"].as_f64().unwrap() > 0.0);
}

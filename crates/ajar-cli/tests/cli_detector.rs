//! The detector's commands: `ajar train` writes weights, a log and loss curves and resumes from
//! its checkpoint; `ajar detect-eval` reports the JSON keys on a held-out dataset with the
//! shipped model; `ajar perceive` without `--detections` runs the model; training refuses
//! evaluation seeds; `ajar model average` writes a mean that loads.

mod common;

use common::ajar;

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn train_writes_weights_log_and_curves_and_resumes() {
    let dir = temp("train");
    let data = dir.join("data");
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "2",
        "--seed",
        "70",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let config = dir.join("tiny.toml");
    std::fs::write(
        &config,
        "input_long_side = 160\nwidths = [8, 8, 16, 16, 16]\nfpn_channels = 16\nnorm_groups = 4\n\
         box_head_width = 32\nmask_head_channels = 8\nmask_head_convs = 1\n",
    )
    .unwrap();
    let weights = dir.join("m.safetensors");
    let args = |steps: &'static str, resume: bool| {
        let mut a = vec![
            "train".to_string(),
            "--data".into(),
            data.display().to_string(),
            "--out".into(),
            weights.display().to_string(),
            "--config".into(),
            config.display().to_string(),
            "--steps".into(),
            steps.into(),
            "--batch".into(),
            "1".into(),
        ];
        if resume {
            a.extend(["--resume".to_string(), weights.display().to_string()]);
        }
        a
    };
    let run = |a: Vec<String>| {
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        ajar(&refs)
    };
    let (ok, stdout, stderr) = run(args("2", false));
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("2 steps"), "{stdout}");
    assert!(dir.join("m.loss.png").is_file());
    let (ok, stdout, stderr) = run(args("3", true));
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("3 steps"), "{stdout}");
    let log: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("m.train.json")).unwrap()).unwrap();
    assert_eq!(log["steps"].as_array().unwrap().len(), 3);
    // The trained tiny model evaluates through the same command as the shipped one.
    let (ok, stdout, stderr) = ajar(&[
        "detect-eval",
        "--data",
        data.to_str().unwrap(),
        "--model",
        weights.to_str().unwrap(),
        "--json",
    ]);
    assert!(ok, "{stderr}");
    let metrics: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    for key in [
        "mask_ap50",
        "box_ap50",
        "type_accuracy",
        "keypoint_median_px",
        "orientation_accuracy",
    ] {
        assert!(metrics.get(key).is_some(), "{key}: {stdout}");
    }
    // Evaluation seeds are never trained on.
    let held = dir.join("held");
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "1",
        "--seed",
        "1000000",
        "--out",
        held.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let (ok, _, stderr) = ajar(&[
        "train",
        "--data",
        held.to_str().unwrap(),
        "--out",
        dir.join("x.safetensors").to_str().unwrap(),
        "--steps",
        "1",
    ]);
    assert!(!ok && stderr.contains("for evaluation"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_model_finds_fronts_in_held_out_views() {
    let dir = temp("detect-eval");
    let data = dir.join("held");
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "8",
        "--seed",
        "1200000",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let out = dir.join("eval");
    let (ok, stdout, stderr) = ajar(&[
        "detect-eval",
        "--data",
        data.to_str().unwrap(),
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let m: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // Eight views are too few for the shipped figures (see models/README.md), but a working
    // model finds most fronts and types them.
    assert!(m["mask_ap50"].as_f64().unwrap() > 0.5, "{stdout}");
    assert!(m["type_accuracy"].as_f64().unwrap() > 0.8, "{stdout}");
    assert!(out.join("metrics.json").is_file());
    // One row per true front, agreeing with the recall at the accept score.
    let rows: Vec<serde_json::Value> = std::fs::read_to_string(out.join("fronts.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(rows.len() as u64, m["accepted"]["truths"].as_u64().unwrap());
    let found = rows.iter().filter(|r| r["found_accepted"] == true).count();
    let recall = m["accepted"]["recall_iou50"].as_f64().unwrap();
    assert!(
        (found as f64 / rows.len() as f64 - recall).abs() < 1e-9,
        "{found} {recall}"
    );
    assert!(rows
        .iter()
        .all(|r| r["file_name"].as_str().unwrap().ends_with(".png")));
    // One row per detection, its verdict as the per-class AP counts it; the counts in
    // metrics.json agree, and every true front of known type is hit at most once.
    let detections: Vec<serde_json::Value> = std::fs::read_to_string(out.join("detections.jsonl"))
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(
        detections.len() as u64,
        m["detections"].as_u64().unwrap(),
        "{stdout}"
    );
    let hits = detections.iter().filter(|d| d["verdict"] == "hit").count();
    let counted: u64 = m["verdicts"]
        .as_object()
        .unwrap()
        .values()
        .filter_map(|by_verdict| by_verdict["hit"].as_u64())
        .sum();
    assert_eq!(hits as u64, counted);
    assert!(hits > 0 && hits <= rows.len(), "{hits} of {}", rows.len());
    assert!(detections.iter().all(|d| {
        let verdict = d["verdict"].as_str().unwrap();
        let overlap = d["best_overlap"].as_f64().unwrap();
        match verdict {
            "hit" | "duplicate" | "wrong_type" => overlap >= 0.5,
            "localisation" => (0.1..0.5).contains(&overlap),
            "background" => overlap < 0.1,
            _ => false,
        }
    }));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn model_average_writes_a_loadable_mean_and_refuses_a_single_model() {
    let dir = temp("average");
    let shipped = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../models/ajar-detector.safetensors");
    let shipped = shipped.to_str().unwrap();
    let out = dir.join("mean.safetensors");
    let out = out.to_str().unwrap();
    let (ok, stdout, stderr) = ajar(&[
        "model", "average", "--model", shipped, "--model", shipped, "--out", out,
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("the mean of 2 models"), "{stdout}");
    // The mean loads as a model (`model set` reads it whole).
    let again = dir.join("again.safetensors");
    let (ok, _, stderr) = ajar(&[
        "model",
        "set",
        "--model",
        out,
        "--mirror-test",
        "off",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let (ok, _, stderr) = ajar(&["model", "average", "--model", shipped, "--out", out]);
    assert!(!ok);
    assert!(stderr.contains("1 models given"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

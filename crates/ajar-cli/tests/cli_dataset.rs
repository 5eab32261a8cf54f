//! `ajar dataset` writes a COCO dataset that `ajar dataset check` accepts, and the check names
//! the fault in a damaged one.

mod common;

use common::ajar;

#[test]
fn a_rendered_dataset_checks_and_damage_is_named() {
    let dir = std::env::temp_dir().join(format!("ajar-cli-dataset-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let (ok, stdout, stderr) = ajar(&["dataset", "--n", "3", "--seed", "7", "--out", out]);
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("3 images"), "{stdout}");
    let (ok, stdout, stderr) = ajar(&["dataset", "check", out]);
    assert!(ok && stdout.contains("valid"), "{stdout}{stderr}");

    let annotations = dir.join("annotations.json");
    let text = std::fs::read_to_string(&annotations).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();

    // A box outside its image.
    json["annotations"][0]["bbox"][0] = serde_json::json!(5000.0);
    std::fs::write(&annotations, json.to_string()).unwrap();
    let (ok, _, stderr) = ajar(&["dataset", "check", out]);
    assert!(
        !ok && stderr.contains("annotations[0]") && stderr.contains("bbox"),
        "{stderr}"
    );

    // A truncated file.
    std::fs::write(&annotations, &text[..text.len() / 2]).unwrap();
    let (ok, _, stderr) = ajar(&["dataset", "check", out]);
    assert!(!ok && stderr.contains("annotations.json"), "{stderr}");

    // An image of the wrong size, then a missing one.
    std::fs::write(&annotations, &text).unwrap();
    let first: serde_json::Value = serde_json::from_str(&text).unwrap();
    let name = first["images"][0]["file_name"]
        .as_str()
        .unwrap()
        .to_string();
    ajar_image::write_png_rgb8(&dir.join(&name), 10, 10, &[0u8; 300]).unwrap();
    let (ok, _, stderr) = ajar(&["dataset", "check", out]);
    assert!(
        !ok && stderr.contains(&name) && stderr.contains("10x10"),
        "{stderr}"
    );
    std::fs::remove_file(dir.join(&name)).unwrap();
    let (ok, _, stderr) = ajar(&["dataset", "check", out]);
    assert!(!ok && stderr.contains(&name), "{stderr}");

    // Evaluation seeds are not for training.
    let (ok, _, stderr) = ajar(&["dataset", "--n", "10", "--seed", "999995", "--out", out]);
    assert!(!ok && stderr.contains("evaluation seeds"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn environment_makes_every_room_that_kind_and_says_so() {
    let dir = std::env::temp_dir().join(format!("ajar-cli-dataset-env-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "2",
        "--seed",
        "7",
        "--environment",
        "kitchen",
        "--out",
        out,
    ]);
    assert!(ok, "{stderr}");
    let text = std::fs::read_to_string(dir.join("annotations.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let description = json["info"]["description"].as_str().unwrap();
    assert!(
        description.ends_with("every generated room a kitchen"),
        "{description}"
    );
    // Kitchens are built of base and wall units; an office has neither.
    let fronts: Vec<&str> = json["annotations"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|a| a["front"].as_str())
        .collect();
    assert!(
        !fronts.is_empty()
            && fronts
                .iter()
                .all(|f| f.starts_with("base_") || f.starts_with("wall_")),
        "{fronts:?}"
    );
    let (ok, _, stderr) = ajar(&["dataset", "--environment", "garage", "--out", out]);
    assert!(!ok && stderr.contains("garage"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn photos_are_landscape_views_and_their_share_is_checked() {
    let dir = std::env::temp_dir().join(format!("ajar-cli-dataset-photos-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    let (ok, stdout, stderr) = ajar(&[
        "dataset", "--n", "4", "--seed", "7", "--photos", "1", "--out", out,
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("4 images"), "{stdout}");
    let (ok, stdout, stderr) = ajar(&["dataset", "check", out]);
    assert!(ok && stdout.contains("valid"), "{stdout}{stderr}");
    let text = std::fs::read_to_string(dir.join("annotations.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    for image in json["images"].as_array().unwrap() {
        assert_eq!(
            (image["width"].as_u64(), image["height"].as_u64()),
            (Some(640), Some(480))
        );
    }
    let description = json["info"]["description"].as_str().unwrap();
    assert!(
        description.contains("a share 1 of views photos"),
        "{description}"
    );
    for bad in ["1.5", "-0.1", "NaN"] {
        for (flag, what) in [("--photos", "photo share"), ("--fitted", "fitted share")] {
            let share = format!("{flag}={bad}");
            let (ok, _, stderr) = ajar(&["dataset", "--n", "1", &share, "--out", out]);
            assert!(
                !ok && stderr.contains(flag) && stderr.contains(what),
                "{share}: {stderr}"
            );
        }
    }
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "--n",
        "2",
        "--environment",
        "kitchen",
        "--fitted",
        "1",
        "--out",
        out,
    ]);
    assert!(ok, "{stderr}");
    let text = std::fs::read_to_string(dir.join("annotations.json")).unwrap();
    assert!(
        text.contains("a share 1 of head views in fitted kitchens"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// The README's path for one's own photos: import, keep a part back, check both parts. On
/// `../shared/real-dev` (skipped where absent): its 33 photos and 195 fronts in two parts.
#[test]
fn real_photos_split_into_a_part_to_train_on_and_one_kept_back() {
    let real_dev =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/real-dev");
    if !real_dev.join("annotations.coco.json").is_file() {
        println!("skipped: ../shared/real-dev absent");
        return;
    }
    let dir = std::env::temp_dir().join(format!("ajar-cli-split-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "import",
        "--coco",
        real_dev.join("annotations.coco.json").to_str().unwrap(),
        "--images",
        real_dev.join("images").to_str().unwrap(),
        "--out",
        &path("all"),
    ]);
    assert!(ok, "{stderr}");
    let split = |seed: &str| {
        ajar(&[
            "dataset",
            "split",
            &path("all"),
            "--share",
            "0.5",
            "--seed",
            seed,
            "--train",
            &path("train"),
            "--heldout",
            &path("heldout"),
        ])
    };
    let (ok, stdout, stderr) = split("1");
    assert!(ok, "{stderr}");
    let mut images = 0;
    let mut fronts = 0;
    for part in ["train", "heldout"] {
        let (ok, stdout, stderr) = ajar(&["dataset", "check", &path(part)]);
        assert!(ok && stdout.contains("valid"), "{stdout}{stderr}");
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join(part).join("annotations.json")).unwrap(),
        )
        .unwrap();
        images += json["images"].as_array().unwrap().len();
        fronts += json["annotations"].as_array().unwrap().len();
    }
    assert!(
        stdout.contains("17 images") && stdout.contains("16 images"),
        "{stdout}"
    );
    assert_eq!((images, fronts), (33, 195));
    // The same seed, the same split.
    let before = std::fs::read(dir.join("heldout/annotations.json")).unwrap();
    assert!(split("1").0);
    assert_eq!(
        std::fs::read(dir.join("heldout/annotations.json")).unwrap(),
        before
    );
    // A part may not overwrite the dataset it comes from.
    let (ok, _, stderr) = ajar(&[
        "dataset",
        "split",
        &path("all"),
        "--train",
        &path("all"),
        "--heldout",
        &path("heldout"),
    ]);
    assert!(!ok && stderr.contains("two folders other than"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

/// `ajar dataset select`: the views holding a kind of front, as a dataset `check` accepts, that
/// may not overwrite its source.
#[test]
fn select_writes_the_views_holding_a_kind_of_front_and_guards_its_source() {
    let dir = std::env::temp_dir().join(format!("ajar-cli-select-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let (ok, _, stderr) = ajar(&["dataset", "--n", "6", "--seed", "7", "--out", &path("all")]);
    assert!(ok, "{stderr}");
    let select = |out: &str| {
        ajar(&[
            "dataset",
            "select",
            "--from",
            &path("all"),
            "--kind",
            "drawer",
            "--out",
            out,
        ])
    };
    let (ok, stdout, stderr) = select(&path("drawers"));
    assert!(ok, "{stderr}");
    let read = |part: &str| -> serde_json::Value {
        serde_json::from_str(
            &std::fs::read_to_string(dir.join(part).join("annotations.json")).unwrap(),
        )
        .unwrap()
    };
    let all = read("all");
    let with_drawer: std::collections::BTreeSet<u64> = all["annotations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| a["category_id"] == 1)
        .map(|a| a["image_id"].as_u64().unwrap())
        .collect();
    assert!(
        stdout.contains(&format!("{} of the 6 images", with_drawer.len())),
        "{stdout}"
    );
    assert_eq!(
        read("drawers")["images"].as_array().unwrap().len(),
        with_drawer.len()
    );
    let (ok, stdout, stderr) = ajar(&["dataset", "check", &path("drawers")]);
    assert!(ok && stdout.contains("valid"), "{stdout}{stderr}");
    let (ok, _, stderr) = select(&path("all"));
    assert!(!ok && stderr.contains("other than each --from"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

//! `ajar eval`: a run writes a valid summary, one line per episode, a report with plots and
//! thumbnails; the shards of a run merge into the run; suites and folders that cannot run say
//! which and why.

mod common;

use std::path::{Path, PathBuf};

use common::{ajar, ajar_with_env};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ajar-eval-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

fn lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

/// A value with every wall-clock field (`wall_s`) removed: the only fields two runs of the same
/// episodes may differ in.
fn without_wall_times(value: &serde_json::Value) -> serde_json::Value {
    match value {
        serde_json::Value::Object(map) => map
            .iter()
            .filter(|(k, _)| k.as_str() != "wall_s")
            .map(|(k, v)| (k.clone(), without_wall_times(v)))
            .collect(),
        serde_json::Value::Array(items) => items.iter().map(without_wall_times).collect(),
        other => other.clone(),
    }
}

/// Tags of an HTML text that must open and close in pairs.
fn assert_balanced(html: &str) {
    assert!(html.starts_with("<!doctype html>") && html.trim_end().ends_with("</html>"));
    for tag in ["html", "body", "table", "svg", "tr", "h1", "h2", "p"] {
        let opened =
            html.matches(&format!("<{tag}>")).count() + html.matches(&format!("<{tag} ")).count();
        let closed = html.matches(&format!("</{tag}>")).count();
        assert_eq!(opened, closed, "<{tag}> opened {opened}, closed {closed}");
    }
}

#[test]
fn a_three_episode_run_writes_valid_json_html_and_frames() {
    let out = temp("three");
    let (ok, stdout, stderr) = ajar(&[
        "eval",
        "--suite",
        "large",
        "--episodes",
        "3",
        "--seed",
        "11",
        "--perception",
        "gt2d",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("of 3 episodes opened"), "{stdout}");
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["episodes"], 3);
    assert_eq!(summary["suite"]["name"], "large");
    assert_eq!(summary["condition"]["perception"], "gt2d");
    assert_eq!(summary["condition"]["floor"], "mixed");
    let successes = summary["successes"].as_u64().unwrap();
    let rate = summary["success_rate"].as_f64().unwrap();
    assert!((rate - successes as f64 / 3.0).abs() < 1e-9);
    let [lo, hi] = [0, 1].map(|k| summary["wilson_95"][k].as_f64().unwrap());
    assert!(lo <= rate && rate <= hi && lo >= 0.0 && hi <= 1.0);
    for group in ["by_kind", "by_environment", "by_floor"] {
        let n: u64 = summary[group]
            .as_object()
            .unwrap()
            .values()
            .map(|r| r["episodes"].as_u64().unwrap())
            .sum();
        assert_eq!(n, 3, "{group}");
    }
    for failures in ["failures_by_stage", "failures_by_cause"] {
        let n: u64 = summary[failures]
            .as_object()
            .unwrap()
            .values()
            .map(|s| s["count"].as_u64().unwrap())
            .sum();
        assert_eq!(n, 3 - successes, "{failures}");
    }
    assert_eq!(summary["time_per_step"][0]["step"], "perceive");
    assert_eq!(summary["time_per_step"][0]["episodes"], 3);
    let episodes = lines(&out.join("episodes.jsonl"));
    assert_eq!(episodes.len(), 3);
    for (k, e) in episodes.iter().enumerate() {
        assert_eq!(e["seed"], 11 + k as u64);
        assert_eq!(e["index"], k as u64);
        for key in [
            "kind", "floor", "success", "opening", "stage", "cause", "reason", "belief", "timings",
            "wall_s",
        ] {
            assert!(e.get(key).is_some(), "{key} in {e}");
        }
        let id = e["id"].as_str().unwrap();
        let frames = out.join("episodes").join(id);
        for file in ["strip.png", "index.html", "before_navigation.png"] {
            assert!(frames.join(file).is_file(), "{id}/{file}");
        }
        let (w, h, _) = ajar_image::read_png_rgb8(&frames.join("strip.png")).unwrap();
        assert!(w == 360 && h == 160, "{w}x{h}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert_balanced(&html);
    assert!(html.contains("of 3 opened") && html.contains("Failures by root cause"));
    assert!(html.contains("episodes/seed-11/index.html"));
    assert!(html.contains("episodes/seed-12/strip.png"));
    assert_balanced(&std::fs::read_to_string(out.join("episodes/seed-13/index.html")).unwrap());
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn merging_the_shards_of_a_two_way_split_equals_the_whole_run_whatever_the_threads() {
    let root = temp("shards");
    let run = |extra: &[&str], threads: &str, out: &Path| {
        let mut args = vec![
            "eval",
            "--suite",
            "large",
            "--episodes",
            "2",
            "--seed",
            "30",
            "--perception",
            "gt2d",
            "--radius-error",
            "0,0.1",
            "--frames",
            "strip",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (ok, _, stderr) = ajar_with_env(&args, &[("RAYON_NUM_THREADS", threads)]);
        assert!(ok, "{stderr}");
    };
    // The whole run on one thread, the shards on two: the same episodes all the same.
    let whole = root.join("whole");
    run(&[], "1", &whole);
    let shards = [root.join("0"), root.join("1")];
    run(&["--shard", "0/2"], "2", &shards[0]);
    run(&["--shard", "1/2"], "2", &shards[1]);
    assert_eq!(lines(&shards[0].join("episodes.jsonl")).len(), 2);
    assert_eq!(json(&shards[1].join("summary.json"))["shard"], "1/2");
    let merged = root.join("merged");
    let (ok, stdout, stderr) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("merged 2 shards"), "{stdout}");
    let summary = json(&whole.join("summary.json"));
    assert_eq!(summary["episodes"], 4);
    assert_eq!(summary["by_radius_error"].as_array().unwrap().len(), 2);
    assert_eq!(
        without_wall_times(&json(&merged.join("summary.json"))),
        without_wall_times(&summary)
    );
    let episodes: Vec<_> = lines(&whole.join("episodes.jsonl"))
        .iter()
        .map(without_wall_times)
        .collect();
    let merged_episodes: Vec<_> = lines(&merged.join("episodes.jsonl"))
        .iter()
        .map(without_wall_times)
        .collect();
    assert_eq!(merged_episodes, episodes);
    assert!(merged
        .join("episodes/seed-31-r10cm-h0cm/strip.png")
        .is_file());
    // One shard alone is not the run.
    let (ok, _, stderr) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        "--out",
        root.join("half").to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("2 of the run's 4 episodes"),
        "{stderr}"
    );
    // A shard named twice holds its episodes twice.
    let (ok, _, stderr) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        shards[0].to_str().unwrap(),
        "--out",
        root.join("twice").to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("twice in the shards"), "{stderr}");
    // Merging into a shard's own folder would copy its frames onto themselves.
    let (ok, _, stderr) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        "--out",
        &format!("{}/.", shards[1].display()),
    ]);
    assert!(
        !ok && stderr.contains("is inside the shard folder"),
        "{stderr}"
    );
    let (ok, _, stderr) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        shards[1].to_str().unwrap(),
        "--out",
        shards[0].join("merged").to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("is inside the shard folder"),
        "{stderr}"
    );
    // A failing merge into an earlier merge's folder leaves it exactly as it was.
    let before = std::fs::read(merged.join("summary.json")).unwrap();
    let strip = merged.join("episodes/seed-31-r10cm-h0cm/strip.png");
    let strip_before = std::fs::read(&strip).unwrap();
    let (ok, _, _) = ajar(&[
        "eval",
        "merge",
        shards[0].to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert_eq!(std::fs::read(merged.join("summary.json")).unwrap(), before);
    assert_eq!(std::fs::read(&strip).unwrap(), strip_before);
    assert!(shards[1]
        .join("episodes/seed-31-r10cm-h0cm/strip.png")
        .metadata()
        .is_ok_and(|m| m.len() > 0));
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn a_folder_of_scenes_and_urdf_objects_runs_and_a_bad_file_is_named() {
    let dir = temp("dir");
    std::fs::create_dir_all(&dir).unwrap();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../ajar-sim/tests/data/cabinet");
    for file in ["cabinet.urdf", "handle.obj"] {
        std::fs::copy(data.join(file), dir.join(file)).unwrap();
    }
    let scene = ajar_sim::generate(5, &Default::default());
    std::fs::write(dir.join("kitchen.json"), scene.to_json()).unwrap();
    let out = dir.join("out");
    let (ok, stdout, stderr) = ajar(&[
        "eval",
        "--suite",
        &format!("dir:{}", dir.display()),
        "--perception",
        "gt2d",
        "--frames",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("of 2 episodes"), "{stdout}");
    let episodes = lines(&out.join("episodes.jsonl"));
    assert_eq!(episodes[0]["environment"], "imported");
    assert!(episodes[0]["source"]
        .as_str()
        .unwrap()
        .ends_with("cabinet.urdf"));
    assert!(episodes[1]["source"]
        .as_str()
        .unwrap()
        .ends_with("kitchen.json"));
    assert!(!out.join("episodes").exists());
    // A scene with a misspelt field is named and skipped; the rest run.
    let mut broken = scene.to_json().replacen("\"units\"", "\"unitz\"", 1);
    broken.push('\n');
    std::fs::write(dir.join("broken.json"), broken).unwrap();
    let (ok, stdout, stderr) = ajar(&[
        "eval",
        "--suite",
        &format!("dir:{}", dir.display()),
        "--perception",
        "gt2d",
        "--frames",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(
        stdout.contains("of 2 episodes")
            && stdout.contains("skipped")
            && stdout.contains("broken.json"),
        "{stdout}"
    );
    let summary = json(&out.join("summary.json"));
    assert!(summary["suite"]["skipped"][0]
        .as_str()
        .unwrap()
        .contains("unitz"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn eval_refuses_what_it_cannot_run() {
    let out = temp("bad");
    let dir = out.to_str().unwrap();
    let refuse = |args: &[&str], says: &str| {
        let mut all = vec!["eval"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--out", dir]);
        let (ok, _, stderr) = ajar(&all);
        assert!(!ok && stderr.contains(says), "{args:?}: {stderr}");
    };
    refuse(&["--suite", "paper32"], "unknown suite \"paper32\"");
    refuse(&["--suite", "dir:/no/such/folder"], "/no/such/folder");
    refuse(&["--suite", "large", "--episodes", "0"], "--episodes");
    refuse(
        &["--model", "/nonexistent/w.safetensors"],
        "/nonexistent/w.safetensors",
    );
    refuse(&["--perception", "magic"], "unknown source");
    refuse(&["--planner", "magic"], "unknown planner");
    refuse(&["--floor", "grass"], "unknown floor");
    refuse(&["--radius-error", "0,ten"], "--radius-error");
    refuse(&["--shard", "2/2"], "--shard");
    refuse(&["--depth-noise=-1"], "--depth-noise");
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn an_interrupted_run_resumes_from_its_journal_and_only_the_same_run_resumes() {
    let out = temp("resume");
    let args = |extra: &[&str]| {
        let mut a = vec![
            "eval",
            "--suite",
            "large",
            "--episodes",
            "2",
            "--seed",
            "40",
            "--perception",
            "gt2d",
            "--frames",
            "none",
            "--out",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let call = |a: Vec<String>| ajar(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let (ok, _, stderr) = call(args(&[]));
    assert!(ok, "{stderr}");
    assert!(
        !out.join("journal.jsonl").exists(),
        "a finished run leaves no journal"
    );
    let whole = lines(&out.join("episodes.jsonl"));
    let summary = json(&out.join("summary.json"));
    // As an interruption after the first episode leaves it: the journal's header and one
    // record (marked, to tell a kept record from a re-run one), no summary.
    let header = serde_json::json!({
        "suite": summary["suite"],
        "condition": summary["condition"],
        "shard": null,
    });
    let mut kept = whole[0].clone();
    kept["wall_s"] = serde_json::json!(12345.0);
    std::fs::write(
        out.join("journal.jsonl"),
        format!("{header}\n{kept}\n{{\"index\": 1, \"id\": \"cut sh"),
    )
    .unwrap();
    std::fs::remove_file(out.join("summary.json")).unwrap();
    let (ok, _, stderr) = call(args(&["--resume"]));
    assert!(ok, "{stderr}");
    let resumed = lines(&out.join("episodes.jsonl"));
    assert_eq!(
        resumed[0]["wall_s"], 12345.0,
        "the journal's record is kept, not run again"
    );
    assert_eq!(
        resumed.iter().map(without_wall_times).collect::<Vec<_>>(),
        whole.iter().map(without_wall_times).collect::<Vec<_>>()
    );
    assert_eq!(
        without_wall_times(&json(&out.join("summary.json"))),
        without_wall_times(&summary)
    );
    // Another condition does not resume this run's journal; nothing to resume is said so.
    std::fs::write(out.join("journal.jsonl"), format!("{header}\n")).unwrap();
    let (ok, _, stderr) = call(args(&["--resume", "--no-recoil"]));
    assert!(
        !ok && stderr.contains("another suite, condition or shard"),
        "{stderr}"
    );
    std::fs::remove_file(out.join("journal.jsonl")).unwrap();
    let (ok, _, stderr) = call(args(&["--resume"]));
    assert!(!ok && stderr.contains("no interrupted run"), "{stderr}");
    let _ = std::fs::remove_dir_all(out);
}

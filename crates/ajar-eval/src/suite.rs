//! Suites: the lists of episodes a study runs.
//!
//! - `paper31`: 31 objects in 13 rooms of the paper's kinds (offices, classrooms, apartments,
//!   office kitchenettes, lounges), 11 drawers, 11 left- and 9 right-hinged doors, the robot
//!   1.5 m in front of each, facing it straight, slightly left or slightly right. Rooms come
//!   from seeds reserved for it ([`PAPER31_SEED`], inside the evaluation range the detector's
//!   training refuses); nothing was tuned on them.
//! - `large`: `N` generated rooms from a first seed (default: the first evaluation seed), the
//!   target and the robot's placement drawn from each seed (as `ajar scene render` does).
//! - `wide`: the rooms of `large` with the wider front designs of real furniture
//!   ([`GenerateParams::wider_designs`]: bars along door edges, corner knobs, tall pull-outs).
//! - `dir:PATH`: every scene file (`.json`, `.toml`) in a folder as it is, and every URDF object
//!   (`.urdf`) placed against a wall of a generated room.
//!
//! A suite is built once, before any episode runs, so a bad file fails the run at the start
//! with its name; `large` holds only its seeds and builds each room as its episode runs.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};

use ajar_core::ArticulationKind;
use ajar_robot::StretchModel;
use ajar_sim::{
    front_truths, generate, generated_environment, handle_height_range, initial_joints,
    place_facing, Environment, FrontTruth, GenerateParams, Scene,
};

use crate::condition::Injection;
use crate::episode::EpisodeRun;

/// First seed of the paper31 rooms (and, from `PAPER31_SEED + 50_000`, of its episodes).
pub(crate) const PAPER31_SEED: u64 = 2_000_000;
/// Default first seed of `large`: the first room the detector was never trained on.
pub(crate) const LARGE_SEED: u64 = ajar_sim::EVALUATION_SEEDS_FROM;
/// How far the robot stands from each paper31 object (m), as in the paper.
pub(crate) const PAPER31_DISTANCE_M: f64 = 1.5;
/// The yaw offsets of the paper31 placements, cycled: straight, slightly left, slightly right.
pub(crate) const PAPER31_YAW_OFFSETS: [f64; 3] = [0.0, 0.2, -0.2];

use ArticulationKind::{Drawer as D, LeftHinged as L, RightHinged as R};

/// The paper31 rooms: the paper's kind of place, the generator that builds it, the objects.
const PAPER31_ROOMS: [(&str, Environment, &[ArticulationKind]); 13] = [
    // The generator's offices hold filing cabinets and desks: drawers only.
    ("office", Environment::Office, &[D, D, D]),
    ("office", Environment::Office, &[D, D]),
    ("office", Environment::Office, &[D, D]),
    ("classroom", Environment::Classroom, &[L, R, D]),
    ("classroom", Environment::Classroom, &[L, R]),
    ("apartment", Environment::Kitchen, &[D, L, R]),
    ("apartment", Environment::Bedroom, &[D, L]),
    ("apartment", Environment::Kitchen, &[L, R]),
    ("kitchenette", Environment::Kitchen, &[L, R, D]),
    ("kitchenette", Environment::Kitchen, &[L, R]),
    ("kitchenette", Environment::Kitchen, &[R, L]),
    ("lounge", Environment::Lounge, &[L, R, L]),
    ("lounge", Environment::Lounge, &[R, L]),
];

/// Room seeds tried per paper31 room before giving up.
const ROOM_TRIES: u64 = 200;

/// One episode to run: a scene, what to open in it, and the seed of everything random.
#[derive(Debug, Clone)]
pub struct EpisodeSpec {
    /// Unique within the suite, safe as a folder name.
    pub id: String,
    /// Seed of the episode's calibration error, camera, sensor noise and (when not fixed) target
    /// and placement.
    pub seed: u64,
    /// The kind of place, as reported (the paper's words for paper31).
    pub environment: String,
    /// Where the scene came from.
    pub source: String,
    /// The world.
    pub scene: SceneSource,
    /// The front to face; `None` lets the seed choose among the reachable fronts with handles.
    pub target: Option<String>,
    /// Distance (m), yaw offset (rad), lateral shift (m); `None` lets the seed choose.
    pub placement: Option<(f64, f64, f64)>,
}

/// Where an episode's world comes from.
///
/// A `large` run holds only seeds and builds each room when its episode runs (about 300 kB a
/// room: 10^4 rooms held up front took 3 GB); paper31 and `dir:` hold their few scenes, shared
/// between the episodes of one room.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneSource {
    /// A scene built when the suite was (a paper31 room, a file of a `dir:` suite).
    Held(Arc<Scene>),
    /// The generated room of this seed, built on demand.
    Generated(u64),
    /// The same room with the wider front designs ([`GenerateParams::wider_designs`]).
    GeneratedWide(u64),
}

impl SceneSource {
    /// The scene, built now if it is generated.
    pub fn build(&self) -> Scene {
        match self {
            SceneSource::Held(scene) => Scene::clone(scene),
            SceneSource::Generated(seed) => generate(*seed, &GenerateParams::default()),
            SceneSource::GeneratedWide(seed) => generate(
                *seed,
                &GenerateParams {
                    wider_designs: true,
                    ..GenerateParams::default()
                },
            ),
        }
    }
}

/// The most episodes one `large` run holds: its records (about 2 kB each, kept for the
/// summary) stay in tens of MB.
pub(crate) const MAX_LARGE_EPISODES: usize = 100_000;

/// A named list of episodes.
#[derive(Debug, Clone)]
pub struct Suite {
    /// As given on the command line (`paper31`, `large`, `dir:PATH`).
    pub name: String,
    /// First seed.
    pub seed: u64,
    /// The episodes.
    pub specs: Vec<EpisodeSpec>,
    /// Files of a `dir:` suite left out, each with why (`path: reason`).
    pub skipped: Vec<String>,
}

/// What `summary.json` records of the suite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuiteInfo {
    /// Its name.
    pub name: String,
    /// First seed.
    pub seed: u64,
    /// Objects (episodes per injected-error combination).
    pub objects: usize,
    /// Distinct scenes.
    pub scenes: usize,
    /// Files of a `dir:` suite left out, each with why.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub skipped: Vec<String>,
}

impl Suite {
    /// Builds the suite `name` (`paper31`, `large`, `dir:PATH`); `episodes` and `seed` are for
    /// `large` (and `seed` for the rooms `dir:` places URDF objects in).
    pub fn build(name: &str, episodes: Option<usize>, seed: Option<u64>) -> Result<Suite> {
        if let Some(path) = name.strip_prefix("dir:") {
            let repeats = episodes.unwrap_or(1);
            if repeats == 0 || repeats > MAX_DIR_REPEATS {
                bail!("--episodes: a dir: suite repeats each file 1 to {MAX_DIR_REPEATS} times, not {repeats}");
            }
            let seed = seed.unwrap_or(LARGE_SEED);
            let (specs, skipped) = dir_suite(Path::new(path), seed, repeats)?;
            return Ok(Suite {
                name: name.to_string(),
                seed,
                specs,
                skipped,
            });
        }
        match name {
            "paper31" => {
                if episodes.is_some() || seed.is_some() {
                    bail!("--suite paper31 is a fixed list: --episodes and --seed do not apply");
                }
                Ok(Suite {
                    name: name.into(),
                    seed: PAPER31_SEED,
                    specs: paper31()?,
                    skipped: Vec::new(),
                })
            }
            "large" | "wide" => {
                let n = episodes.unwrap_or(300);
                if n == 0 {
                    bail!("--episodes: must be at least 1");
                }
                // Rooms are built as their episodes run; the records are kept for the
                // summary, so a bigger study runs in shards of seeds.
                if n > MAX_LARGE_EPISODES {
                    bail!(
                        "--episodes: {n} is more than the {MAX_LARGE_EPISODES} one run holds; \
                         run several with --seed (or --shard) and join them with ajar eval merge"
                    );
                }
                let seed = seed.unwrap_or(LARGE_SEED);
                if seed.checked_add(n as u64).is_none() {
                    bail!("--seed: {seed} + {n} episodes passes the largest seed");
                }
                Ok(Suite {
                    name: name.into(),
                    seed,
                    specs: (0..n as u64)
                        .map(|k| large_spec(seed + k, name == "wide"))
                        .collect(),
                    skipped: Vec::new(),
                })
            }
            other => bail!(
                "--suite: unknown suite {other:?}; use paper31, large or wide (with --episodes N) \
                 or dir:PATH"
            ),
        }
    }

    /// What `summary.json` records of it.
    pub fn info(&self) -> SuiteInfo {
        let mut scenes: Vec<&str> = self.specs.iter().map(|s| s.source.as_str()).collect();
        scenes.sort_unstable();
        scenes.dedup();
        SuiteInfo {
            name: self.name.clone(),
            seed: self.seed,
            objects: self.specs.len(),
            scenes: scenes.len(),
            skipped: self.skipped.clone(),
        }
    }
}

/// The most times a `dir:` suite repeats each file (`--episodes`).
pub(crate) const MAX_DIR_REPEATS: usize = 1000;

/// The demo's episode of a seed S: the one episode of suite `large` from seed S, without
/// injected errors. `ajar demo --seed S` runs it, `ajar sim-driver --seed S` serves its robot.
#[derive(Debug, Clone)]
pub struct DemoEpisode {
    spec: EpisodeSpec,
}

impl DemoEpisode {
    /// The demo's episode of `seed`.
    pub fn of_seed(seed: u64) -> Result<Self> {
        let suite = Suite::build("large", Some(1), Some(seed))?;
        let spec = suite
            .specs
            .into_iter()
            .next()
            .context("suite large of one episode is empty")?;
        Ok(Self { spec })
    }

    /// The run of it: alone in its run, nothing injected, not swept.
    pub fn run(&self) -> EpisodeRun<'_> {
        EpisodeRun {
            spec: &self.spec,
            index: 0,
            injection: Injection::default(),
            swept: false,
        }
    }
}

fn environment_name(environment: Environment) -> String {
    match serde_json::to_value(environment) {
        Ok(serde_json::Value::String(s)) => s,
        _ => format!("{environment:?}").to_lowercase(),
    }
}

/// An episode of `large` (or `wide`, its rooms with the wider front designs): everything from
/// the seed, as `ajar eval` always did.
fn large_spec(seed: u64, wide: bool) -> EpisodeSpec {
    let environment = generated_environment(seed, &GenerateParams::default());
    EpisodeSpec {
        id: format!("seed-{seed}"),
        seed,
        environment: environment_name(environment),
        source: if wide {
            format!("generated room {seed}, wider designs")
        } else {
            format!("generated room {seed}")
        },
        scene: if wide {
            SceneSource::GeneratedWide(seed)
        } else {
            SceneSource::Generated(seed)
        },
        target: None,
        placement: None,
    }
}

/// Fronts the robot can be sent to: a handle within the lift's reach.
fn reachable(truths: &[FrontTruth]) -> impl Iterator<Item = &FrontTruth> {
    let (low, high) = handle_height_range(&StretchModel::builtin());
    truths
        .iter()
        .filter(|t| t.handle_orientation.is_some())
        .filter(move |t| (low..=high).contains(&t.handle_room.z))
}

/// The paper31 suite: for each room, the first seed whose room holds the objects asked for,
/// each with room to stand 1.5 m in front of it at its yaw offset.
pub(crate) fn paper31() -> Result<Vec<EpisodeSpec>> {
    let believed = StretchModel::builtin();
    let mut specs = Vec::new();
    for (k, (label, environment, kinds)) in PAPER31_ROOMS.iter().enumerate() {
        let first_object = specs.len();
        let found = (0..ROOM_TRIES).find_map(|attempt| {
            let room_seed = PAPER31_SEED + 1000 * k as u64 + attempt;
            let scene = generate(
                room_seed,
                &GenerateParams {
                    environment: Some(*environment),
                    ..GenerateParams::default()
                },
            );
            let truths = front_truths(&scene, &initial_joints(&scene));
            let mut order: Vec<&FrontTruth> = reachable(&truths).collect();
            order.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(room_seed));
            let mut chosen: Vec<(usize, f64)> = Vec::new();
            for (j, kind) in kinds.iter().enumerate() {
                let yaw = PAPER31_YAW_OFFSETS[(first_object + j) % PAPER31_YAW_OFFSETS.len()];
                let pick = order.iter().find(|t| {
                    t.kind == *kind
                        && !chosen.iter().any(|(i, _)| *i == t.index)
                        && place_facing(
                            &scene,
                            &truths,
                            t.index,
                            PAPER31_DISTANCE_M,
                            yaw,
                            0.0,
                            &believed,
                        )
                        .is_ok()
                })?;
                chosen.push((pick.index, yaw));
            }
            Some((room_seed, scene, truths, chosen))
        });
        let (room_seed, scene, truths, chosen) = found.with_context(|| {
            format!(
                "building paper31: no {environment:?} room among seeds {}.. holds {kinds:?}",
                PAPER31_SEED + 1000 * k as u64
            )
        })?;
        let scene = Arc::new(scene);
        for (index, yaw) in chosen {
            let n = specs.len();
            specs.push(EpisodeSpec {
                id: format!("paper31-{:02}", n + 1),
                seed: PAPER31_SEED + 50_000 + n as u64,
                environment: label.to_string(),
                source: format!("generated room {room_seed}"),
                scene: SceneSource::Held(Arc::clone(&scene)),
                target: Some(truths[index].id.clone()),
                placement: Some((PAPER31_DISTANCE_M, yaw, 0.0)),
            });
        }
    }
    Ok(specs)
}

/// A URDF object in the room generated from `seed` ([`ajar_sim::urdf_in_generated_room`]).
pub(crate) fn urdf_in_generated_room(path: &Path, seed: u64) -> Result<Scene> {
    Ok(ajar_sim::urdf_in_generated_room(path, seed)?)
}

/// Every scene and URDF object in `dir`, sorted by file name.
fn dir_suite(dir: &Path, seed: u64, repeats: usize) -> Result<(Vec<EpisodeSpec>, Vec<String>)> {
    let files = dir_files(dir)?;
    if files.is_empty() {
        bail!(
            "--suite dir:{}: no scenes (.json, .toml) or URDF objects (.urdf) in the folder",
            dir.display()
        );
    }
    let episodes = (files.len() as u64).saturating_mul(repeats as u64);
    if seed.checked_add(episodes).is_none() {
        bail!("--seed: {seed} + {episodes} episodes passes the largest seed");
    }
    let (mut specs, mut skipped) = (Vec::new(), Vec::new());
    for (k, path) in files.iter().enumerate() {
        for repeat in 0..repeats {
            // A URDF object gets a new room per repeat; a scene file its own room, with a new
            // calibration error, sensor and placement drawn from the seed.
            let episode_seed = seed + (k * repeats + repeat) as u64;
            match dir_spec(path, k, repeat, repeats, episode_seed) {
                Ok(spec) => specs.push(spec),
                Err(e) => {
                    skipped.push(format!("{}: {e:#}", path.display()));
                    // A scene file fails the same way every repeat; a URDF object too, as the
                    // import does not depend on the room.
                    break;
                }
            }
        }
    }
    if specs.is_empty() {
        bail!(
            "--suite dir:{}: no file could be run:\n  {}",
            dir.display(),
            skipped.join("\n  ")
        );
    }
    Ok((specs, skipped))
}

/// The files a `dir:` suite runs, sorted: scene files (`.json`, `.toml`) and URDF objects in the
/// folder, and URDF objects laid out as other projects publish them one or two folders down
/// (PartNet-Mobility's `ID/mobility.urdf`, a ROS package's `PKG/urdf/NAME.urdf`).
/// `NAME.import.toml` says how `NAME.urdf` is read; it is not a scene.
fn dir_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let listing = |folder: &Path| -> Result<Vec<PathBuf>> {
        let entries = std::fs::read_dir(folder)
            .with_context(|| format!("--suite dir:{}: cannot read the folder", folder.display()))?;
        let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
        paths.sort();
        Ok(paths)
    };
    let extension = |p: &Path| p.extension().and_then(|e| e.to_str()).map(str::to_string);
    let is_sidecar = |p: &Path| {
        p.file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.ends_with(".import.toml"))
    };
    let mut files = Vec::new();
    for path in listing(dir)? {
        if path.is_file() {
            if matches!(extension(&path).as_deref(), Some("json" | "toml" | "urdf"))
                && !is_sidecar(&path)
            {
                files.push(path);
            }
        } else if path.is_dir() {
            // One object's folder: its URDFs, or its package's urdf/ folder's.
            for inner in [path.clone(), path.join("urdf")] {
                if inner.is_dir() {
                    files.extend(
                        listing(&inner)?
                            .into_iter()
                            .filter(|p| p.is_file() && extension(p).as_deref() == Some("urdf")),
                    );
                }
            }
        }
    }
    Ok(files)
}

/// The episode of file `path` (the `k`-th of its folder), repeat `repeat` of `repeats`.
fn dir_spec(
    path: &Path,
    k: usize,
    repeat: usize,
    repeats: usize,
    episode_seed: u64,
) -> Result<EpisodeSpec> {
    let urdf = path.extension().and_then(|e| e.to_str()) == Some("urdf");
    let scene = if urdf {
        urdf_in_generated_room(path, episode_seed)?
    } else {
        Scene::load(path).with_context(|| format!("scene {}", path.display()))?
    };
    let truths = front_truths(&scene, &initial_joints(&scene));
    if reachable(&truths).next().is_none() {
        bail!(
            "no front has a handle the robot can reach (handles between {:.2} and {:.2} m)",
            handle_height_range(&StretchModel::builtin()).0,
            handle_height_range(&StretchModel::builtin()).1
        );
    }
    // PartNet-Mobility names every object `mobility.urdf`: its folder names it.
    let named = match path.file_stem().and_then(|s| s.to_str()) {
        Some("mobility") => path.parent().and_then(|p| p.file_name()),
        _ => path.file_stem(),
    };
    let stem = named
        .and_then(|s| s.to_str())
        .unwrap_or("scene")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect::<String>();
    let id = if repeats > 1 {
        format!("{:03}-{stem}-{:02}", k + 1, repeat + 1)
    } else {
        format!("{:03}-{stem}", k + 1)
    };
    Ok(EpisodeSpec {
        id,
        seed: episode_seed,
        environment: if urdf {
            "imported".into()
        } else {
            environment_name(scene.environment)
        },
        source: path.display().to_string(),
        scene: SceneSource::Held(Arc::new(scene)),
        target: None,
        placement: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn imported_fronts_spring_shut_as_generated_ones_do_drawn_from_the_room_seed() {
        let cabinet = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../ajar-sim/tests/data/cabinet/cabinet.urdf");
        let springs = |seed: u64| -> Vec<Option<f64>> {
            let scene = urdf_in_generated_room(&cabinet, seed).unwrap();
            scene.units[0]
                .fronts
                .iter()
                .map(|f| f.joint.recoil.as_ref().map(|r| r.stiffness))
                .collect()
        };
        let rooms: Vec<Vec<Option<f64>>> = (0..12).map(springs).collect();
        // The same room, the same springs; over rooms, most fronts sprung, some not.
        assert_eq!(rooms[3], springs(3));
        let fronts: Vec<Option<f64>> = rooms.concat();
        let sprung = fronts.iter().filter(|s| s.is_some()).count();
        assert!(
            (12..fronts.len()).contains(&sprung),
            "{sprung} of {} sprung",
            fronts.len()
        );
        // The generator's ranges: the door (first) 0.5-2.5 N m/rad, the drawer 5-20 N/m.
        for room in &rooms {
            assert!(room[0].is_none_or(|k| (0.5..2.5).contains(&k)), "{room:?}");
            assert!(room[1].is_none_or(|k| (5.0..20.0).contains(&k)), "{room:?}");
        }
    }

    #[test]
    fn paper31_has_the_papers_shape() {
        let specs = paper31().unwrap();
        assert_eq!(specs.len(), 31);
        let rooms: std::collections::BTreeSet<&str> =
            specs.iter().map(|s| s.source.as_str()).collect();
        assert_eq!(rooms.len(), 13);
        let kinds: Vec<ArticulationKind> = specs
            .iter()
            .map(|s| {
                let id = s.target.as_deref().unwrap();
                let scene = s.scene.build();
                let (_, front) = scene.fronts().find(|(_, f)| f.id == id).unwrap();
                ajar_sim::articulation_kind(front)
            })
            .collect();
        let count = |k| kinds.iter().filter(|&&x| x == k).count();
        assert_eq!((count(D), count(L), count(R)), (11, 11, 9));
        let places: std::collections::BTreeSet<&str> =
            specs.iter().map(|s| s.environment.as_str()).collect();
        assert_eq!(places.len(), 5, "{places:?}");
        // Every seed, of the episodes and of their rooms, is outside what the detector may
        // train on; episode seeds are unique.
        let mut seeds: Vec<u64> = specs.iter().map(|s| s.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), 31);
        let room_seeds: Vec<u64> = rooms
            .iter()
            .map(|r| r.strip_prefix("generated room ").unwrap().parse().unwrap())
            .collect();
        assert!(seeds
            .iter()
            .chain(&room_seeds)
            .all(|&s| s >= ajar_sim::EVALUATION_SEEDS_FROM));
        // Fixed: built twice, the same.
        let again = paper31().unwrap();
        assert!(specs
            .iter()
            .zip(&again)
            .all(|(a, b)| a.target == b.target && a.scene == b.scene));
    }

    #[test]
    fn a_folder_of_objects_in_three_conventions_runs_each_once_and_its_import_toml_is_no_scene() {
        let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/objects");
        let suite = Suite::build(&format!("dir:{}", examples.display()), None, None).unwrap();
        let ids: Vec<&str> = suite.specs.iter().map(|s| s.id.as_str()).collect();
        // cupboard.urdf; kitchen_cabinet_description/urdf/kitchen_cabinet.urdf (a ROS
        // package); partnet_dresser/mobility.urdf (named by its folder).
        assert_eq!(
            ids,
            vec!["001-cupboard", "002-kitchen_cabinet", "003-partnet_dresser"]
        );
        assert!(suite.skipped.is_empty(), "{:?}", suite.skipped);
    }

    #[test]
    fn unknown_suites_and_bad_folders_are_named() {
        let e = Suite::build("paper32", None, None).unwrap_err();
        assert!(format!("{e:#}").contains("paper32"), "{e:#}");
        let e = Suite::build("dir:/no/such/folder", None, None).unwrap_err();
        assert!(format!("{e:#}").contains("/no/such/folder"), "{e:#}");
        assert!(Suite::build("paper31", Some(5), None).is_err());
        assert!(Suite::build("large", Some(0), None).is_err());
        let e = Suite::build("dir:.", Some(0), None).unwrap_err();
        assert!(format!("{e:#}").contains("--episodes"), "{e:#}");
        let e = Suite::build("large", Some(2), Some(u64::MAX)).unwrap_err();
        assert!(format!("{e:#}").contains("--seed"), "{e:#}");
        // A folder with one good URDF object and one broken file: the broken one is named and
        // skipped, the good one repeated on two rooms.
        let dir = std::env::temp_dir().join(format!("ajar-dir-suite-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cabinet = Path::new(env!("CARGO_MANIFEST_DIR")).join("../ajar-sim/tests/data/cabinet");
        for name in ["cabinet.urdf", "handle.obj"] {
            std::fs::copy(cabinet.join(name), dir.join(name)).unwrap();
        }
        std::fs::write(dir.join("broken.urdf"), "<robot name=\"b\">").unwrap();
        let suite = Suite::build(&format!("dir:{}", dir.display()), Some(2), None).unwrap();
        let ids: Vec<&str> = suite.specs.iter().map(|s| s.id.as_str()).collect();
        assert_eq!(ids, vec!["002-cabinet-01", "002-cabinet-02"]);
        assert_ne!(suite.specs[0].seed, suite.specs[1].seed);
        assert_eq!(suite.skipped.len(), 1);
        assert!(
            suite.skipped[0].contains("broken.urdf"),
            "{:?}",
            suite.skipped
        );
        assert_eq!(suite.info().skipped, suite.skipped);
        std::fs::remove_file(dir.join("cabinet.urdf")).unwrap();
        let e = Suite::build(&format!("dir:{}", dir.display()), None, None).unwrap_err();
        assert!(format!("{e:#}").contains("no file could be run"), "{e:#}");
        std::fs::remove_dir_all(&dir).ok();
        // Refused before a single room is built (10^8 rooms took 33.6 GB).
        let e = Suite::build("large", Some(100_000_000), None).unwrap_err();
        assert!(format!("{e:#}").contains("ajar eval merge"), "{e:#}");
    }

    #[test]
    fn large_draws_everything_from_consecutive_seeds() {
        let suite = Suite::build("large", Some(3), Some(40)).unwrap();
        let seeds: Vec<u64> = suite.specs.iter().map(|s| s.seed).collect();
        assert_eq!(seeds, vec![40, 41, 42]);
        assert_eq!(
            suite.specs[1].scene.build(),
            generate(41, &GenerateParams::default())
        );
        assert_eq!(suite.info().scenes, 3);
    }

    #[test]
    fn wide_is_large_with_the_wider_designs() {
        let (large, wide) = (
            Suite::build("large", Some(40), Some(0)).unwrap(),
            Suite::build("wide", Some(40), Some(0)).unwrap(),
        );
        let mut restyled = 0;
        for (a, b) in large.specs.iter().zip(&wide.specs) {
            assert_eq!((a.seed, &a.environment), (b.seed, &b.environment));
            assert!(matches!(b.scene, SceneSource::GeneratedWide(seed) if seed == b.seed));
            let (classic, widened) = (a.scene.build(), b.scene.build());
            assert_eq!(classic.units.len(), widened.units.len());
            restyled += usize::from(classic != widened);
        }
        // Rooms of drawers only (filing cabinets, dressers) have no door to restyle.
        assert!(restyled > 10, "{restyled} of 40 rooms restyled");
    }

    #[test]
    fn the_largest_large_run_holds_seeds_not_rooms() {
        // 10^5 rooms built up front would take about 30 GB; the suite holds only their seeds.
        let suite = Suite::build("large", Some(MAX_LARGE_EPISODES), Some(7)).unwrap();
        assert_eq!(suite.specs.len(), MAX_LARGE_EPISODES);
        assert!(suite
            .specs
            .iter()
            .all(|s| matches!(s.scene, SceneSource::Generated(seed) if seed == s.seed)));
        let last = suite.specs.last().unwrap();
        assert_eq!(
            last.environment,
            environment_name(last.scene.build().environment)
        );
    }
}

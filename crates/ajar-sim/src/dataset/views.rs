//! Detector training data: simulated head-camera views in ajar's COCO format
//! ([`ajar_core::coco`]).
//!
//! View `k` of a dataset with seed `S` comes from seed `S + k`: a generated room (its own layout,
//! materials, colours, clutter and front states), a seeded D435 sensor and a calibration error
//! between the believed and the true robot, and a [`DatasetLook`] drawn from the seed (domain
//! randomisation, `randomise.rs`): most views re-draw the materials from wide palettes (dark
//! fronts, white on white, lacquer, glass, oak, brushed steel), put shaker, raised or glass panels
//! on fronts, leave some fronts ajar, fill the bare walls with distractors that are never labelled
//! (pictures, mirrors, TVs, windows, room doors, fridges, dishwashers and ovens, beds, sofas,
//! tables and chairs, bookcases, radiators, bins, boxes, curtains: `distractors.rs`), light
//! the room with one to four lights of random colour temperature plus daylight from windows, cast
//! the main light's shadows, and pass the colour image through a camera pipeline (white balance,
//! vignetting, blur, noise, JPEG blocks: [`crate::render::CameraEffects`]); depth is never touched by
//! it. Where the robot stands: 0.8-2.5 m from a front with a handle, facing it straight or
//! turned up to 35 degrees, the head aimed near (not at) the handle so fronts are also cut by the
//! image border; or (one view in ten) 0.45-0.9 m away with the head on the handle, as the look
//! again after navigating sees it; or (one in four) 0.8-4 m away with the head aimed loosely; or
//! (one in ten) anywhere in the room looking at a distractor or a bare wall, so some views hold no
//! front and are written with no annotations. About one view in five of the first and third kinds
//! looks up instead, 1-3 m from a wall cabinet, at a handle above the arm's reach (`Aim::Up`:
//! real kitchens are photographed with their wall cabinets, handles by the bottom edge); rooms
//! without wall units, all but kitchens, look as before. `ajar dataset --environment kitchen`
//! makes every room a kitchen. One view in ten is plain ([`DatasetLook::PLAIN`]: no
//! randomisation). Seeds of 1,000,000 and above are reserved for evaluation; [`write_dataset`]
//! refuses to mix the two ranges.
//!
//! Not yet: handle designs beyond the generator's (cup, ring, recessed, handle-less push-open
//! fronts), top- and bottom-hinged flaps, soft shadows and shadows of the other lights.

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ajar_core::{
    category_id, dataset_categories, CocoAnnotation, CocoDataset, CocoImage, CocoInfo, CocoTruth,
    DATASET_VERSION,
};
use ajar_core::{decode_rle, encode_rle};
use ajar_core::{BasePose, Error, Result};
use ajar_image::{upright, upright_from_raw, write_png_gray16, write_png_rgb8};
use ajar_robot::{Configuration, DriverJoint, StretchModel};

use super::distractors::{clear_around, distractors, Item};
use super::randomise::{ajar_joints, frame_fronts, random_lights, restyle, Aim, DatasetLook};
use crate::render::{
    base_fits, d435_intrinsics, handle_height_range, place_facing, random_calibration_error,
    render_view_with, travel_posture, Placement, RenderSettings, SensorNoise, View, ViewRequest,
    FOOTPRINT_RADIUS,
};
use crate::scene::{
    front_truths, generate, initial_joints, urdf_in_generated_room, Environment, GenerateParams,
    Light, Scene,
};

/// How far outside the arm's reach (below the lowest, above the highest grasp) a handle still
/// counts as a front to aim at (m); handles higher than that are wall cabinets' (`Aim::Up`).
const REACH_MARGIN_M: f64 = 0.3;

/// First seed reserved for evaluation data.
pub const EVALUATION_SEEDS_FROM: u64 = 1_000_000;

/// One dataset view from `seed`, with the look drawn from it ([`DatasetLook::draw`]).
pub fn dataset_view(seed: u64) -> Result<View> {
    dataset_view_with(seed, &DatasetLook::draw(seed))
}

/// One dataset view from `seed` with the given look. [`DatasetLook::PLAIN`] gives the view
/// without domain randomisation.
pub fn dataset_view_with(seed: u64, look: &DatasetLook) -> Result<View> {
    generated_view(seed, look, None)
}

/// A view of the room generated from `seed`, of the kind `environment` where given, else of the
/// kind the seed draws.
fn generated_view(seed: u64, look: &DatasetLook, environment: Option<Environment>) -> Result<View> {
    let params = GenerateParams {
        wider_designs: look.wider_designs,
        environment,
        ..GenerateParams::default()
    };
    dataset_view_of(generate(seed, &params), seed, look)
}

/// How often a dataset with imported objects shows one: every view whose seed is a multiple
/// of this (one in five).
pub const OBJECT_VIEW_EVERY: u64 = 5;

/// One dataset view from `seed`: of an imported object (one of `objects`, in turn) in the
/// room generated from the seed when the seed is a multiple of [`OBJECT_VIEW_EVERY`], else of
/// the generated room. An object view keeps the object's own looks (its meshes and colours:
/// no restyling, no added panels); lights, distractors and camera effects are drawn as for any
/// view. `environment`, where given, is the kind of every generated room shown for itself (an
/// object's room is drawn as `urdf_in_generated_room` draws it).
pub fn dataset_view_among(
    seed: u64,
    objects: &[PathBuf],
    environment: Option<Environment>,
) -> Result<View> {
    let look = DatasetLook::draw(seed);
    if objects.is_empty() || !seed.is_multiple_of(OBJECT_VIEW_EVERY) {
        return generated_view(seed, &look, environment);
    }
    let object = &objects[((seed / OBJECT_VIEW_EVERY) % objects.len() as u64) as usize];
    let scene = urdf_in_generated_room(object, seed)?;
    let own_looks = DatasetLook {
        restyle: false,
        panels: 0.0,
        ..look
    };
    dataset_view_of(scene, seed, &own_looks)
        .map_err(|e| e.within(&format!("a view of {}", object.display())))
}

/// One dataset view of `scene` (seed `seed`) with the given look.
fn dataset_view_of(mut scene: Scene, seed: u64, look: &DatasetLook) -> Result<View> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6461_7461);
    // The look's own draws, so a plain look leaves the view's draws as they were.
    let mut look_rng = ChaCha8Rng::seed_from_u64(look.seed ^ 0x7261_6e64);
    if look.restyle {
        restyle(&mut scene, &mut look_rng);
    }
    let mut items = if look.distractors {
        distractors(&scene, &mut look_rng)
    } else {
        Vec::new()
    };
    if look.lights {
        let daylight: Vec<Light> = items.iter().filter_map(|i| i.light).collect();
        scene.lights = random_lights(&scene, &mut look_rng, &daylight);
    }
    let intrinsics = d435_intrinsics(&mut rng);
    let calibration = random_calibration_error(&mut rng, 1.0);
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let joints = ajar_joints(&scene, &initial_joints(&scene), look.ajar, &mut look_rng);
    let truths = front_truths(&scene, &joints);
    frame_fronts(&mut scene, &truths, look.panels, &mut look_rng);
    let (low, high) = handle_height_range(&believed);
    let with_handle_where = |keep: &dyn Fn(f64) -> bool| -> Vec<usize> {
        truths
            .iter()
            .filter(|t| t.handle_orientation.is_some() && keep(t.handle_room.z))
            .map(|t| t.index)
            .collect()
    };
    let within_reach =
        with_handle_where(&|z| (low - REACH_MARGIN_M..=high + REACH_MARGIN_M).contains(&z));
    let above_reach = with_handle_where(&|z| z > high + REACH_MARGIN_M);
    let aim = match look.aim {
        Aim::Up if above_reach.is_empty() => Aim::Front,
        aim => aim,
    };
    let candidates = if aim == Aim::Up {
        above_reach
    } else {
        within_reach
    };
    let mut last_error = None;
    for attempt in 0..12 {
        let (placement, target) = if aim == Aim::Away && attempt < 8 {
            match place_away(&scene, &items, &believed, &mut look_rng) {
                Ok(placement) => (placement, None),
                Err(e) => {
                    last_error = Some(e);
                    continue;
                }
            }
        } else {
            let Some(&target) = candidates.get(rng.random_range(0..candidates.len().max(1))) else {
                break;
            };
            let distance = match aim {
                Aim::Room => rng.random_range(0.8..4.0),
                Aim::Close => rng.random_range(0.45..0.9),
                Aim::Up => rng.random_range(1.0..3.0),
                _ => rng.random_range(0.8..2.5),
            };
            let yaw = rng.random_range(-0.6..0.6);
            let lateral = rng.random_range(-0.3..0.3);
            match place_facing(&scene, &truths, target, distance, yaw, lateral, &believed) {
                Ok(mut placement) => {
                    // Aim near the handle, not at it: fronts cut by the border, the target off
                    // centre (from further away, more loosely).
                    let (pan, tilt) = match aim {
                        Aim::Room => (0.45, 0.25),
                        Aim::Close => (0.1, 0.08),
                        Aim::Up => (0.3, 0.12),
                        _ => (0.25, 0.15),
                    };
                    jitter_head(&mut placement.joints, (pan, tilt), &believed, &mut rng);
                    (placement, Some(target))
                }
                Err(e) => {
                    last_error = Some(e);
                    continue;
                }
            }
        };
        // Distractors where the robot stands are not there.
        clear_around(&mut items, &placement.base);
        let settings = RenderSettings {
            exposure: rng.random_range(look.exposure.0..look.exposure.1),
            ambient: look.ambient,
            shadows: look.shadows,
            ..RenderSettings::default()
        };
        let extra: Vec<_> = items.into_iter().flat_map(|i| i.solids).collect();
        let request = ViewRequest {
            scene: &scene,
            front_joints: &joints,
            placement: &placement,
            true_model: &true_model,
            intrinsics: &intrinsics,
            noise: &SensorNoise::REALISTIC,
            settings: &settings,
            noise_seed: seed,
            target_front: target,
        };
        let mut view = render_view_with(request, extra);
        let (w, h) = (view.rendered.width, view.rendered.height);
        look.camera.apply(&mut view.rgb, w, h, seed ^ 0x6566_6663);
        return Ok(view);
    }
    Err(last_error.unwrap_or_else(|| Error::Infeasible {
        what: format!("a dataset view from seed {seed}"),
        why: "the room has no front with a handle within reach".into(),
    }))
}

/// The robot somewhere in the room, 0.8-4 m from a distractor (or a bare wall) and looking at it.
fn place_away(
    scene: &Scene,
    items: &[Item],
    believed: &StretchModel,
    rng: &mut ChaCha8Rng,
) -> Result<Placement> {
    let [sx, sy, _] = scene.room.size;
    let look_at = match items.get(rng.random_range(0..items.len().max(1))) {
        Some(item) if rng.random_bool(0.85) => item.centre,
        _ => {
            // A bare wall: the back wall or a side wall, away from the cabinets.
            let z = rng.random_range(0.3..1.8);
            match rng.random_range(0..3) {
                0 => Point3::new(rng.random_range(0.3..sx - 0.3), sy, z),
                1 => Point3::new(0.0, rng.random_range(1.0..sy - 0.3), z),
                _ => Point3::new(sx, rng.random_range(1.0..sy - 0.3), z),
            }
        }
    };
    for _ in 0..20 {
        let (x, y) = (
            rng.random_range(0.4..sx - 0.4),
            rng.random_range(0.9..sy - 0.4),
        );
        let distance = (look_at.x - x).hypot(look_at.y - y);
        if !(0.8..=4.0).contains(&distance) {
            continue;
        }
        let yaw = (look_at.y - y).atan2(look_at.x - x) + rng.random_range(-0.6..0.6);
        let base = BasePose::new(x, y, yaw);
        let centre = base.world_from_base() * Point3::new(-0.12, 0.0, 0.0);
        let blocked = items.iter().any(|i| i.blocks(&centre, FOOTPRINT_RADIUS));
        if blocked || base_fits(scene, &base).is_err() {
            continue;
        }
        let mut joints = travel_posture();
        let target = base.world_from_base().inverse() * look_at;
        (joints.head_pan, joints.head_tilt) = believed.head_angles_to_look_at(&target);
        jitter_head(&mut joints, (0.2, 0.15), believed, rng);
        return Ok(Placement { base, joints });
    }
    Err(Error::Infeasible {
        what: format!("a view away from the fronts in {:?}", scene.name),
        why: "no free spot 0.8-4 m from what to look at".into(),
    })
}

/// Turns the head by up to `(pan, tilt)` radians either way from where it looks, stopping at
/// its limits as the driver would.
fn jitter_head(
    joints: &mut Configuration,
    (pan, tilt): (f64, f64),
    believed: &StretchModel,
    rng: &mut ChaCha8Rng,
) {
    let limits = |joint| believed.joint(joint).limits;
    joints.head_pan =
        limits(DriverJoint::HeadPan).clamp(joints.head_pan + rng.random_range(-pan..pan));
    joints.head_tilt =
        limits(DriverJoint::HeadTilt).clamp(joints.head_tilt + rng.random_range(-tilt..tilt));
}

fn depth_file_name(id: u64) -> String {
    format!("depth/{id:07}.png")
}

/// The view's images (upright) and annotations, image id `id`, files named after it.
fn annotate(
    view: &View,
    id: u64,
    seed: u64,
    first_annotation: u64,
) -> Result<(CocoImage, Vec<CocoAnnotation>)> {
    let (w, h) = (view.rendered.width, view.rendered.height);
    // Upright: width and height swap.
    let (uw, uh) = (h, w);
    let image = CocoImage {
        id,
        file_name: format!("rgb/{id:07}.png"),
        width: uw,
        height: uh,
        depth_file: Some(depth_file_name(id)),
        intrinsics: Some(view.intrinsics.clone()),
        seed: Some(seed),
    };
    let mut annotations = Vec::new();
    for object in &view.labels.objects {
        let Some(category_id) = category_id(object.kind) else {
            continue;
        };
        let mask = upright(&decode_rle(&object.mask_rle, &object.id)?, w, h, 1);
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        let mut area = 0usize;
        for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
            let (x, y) = (i % uw, i / uw);
            (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
            area += 1;
        }
        let (u, v) = upright_from_raw(object.handle_px[0], object.handle_px[1], h);
        if area == 0 || !(0.0..uw as f64).contains(&u) || !(0.0..uh as f64).contains(&v) {
            continue;
        }
        annotations.push(CocoAnnotation {
            id: first_annotation + annotations.len() as u64,
            image_id: id,
            category_id,
            segmentation: Some(encode_rle(&mask, uw, uh)),
            area: area as f64,
            bbox: [
                x0 as f64,
                y0 as f64,
                (x1 - x0 + 1) as f64,
                (y1 - y0 + 1) as f64,
            ],
            iscrowd: 0,
            keypoints: [u, v, if object.handle_visible { 2.0 } else { 1.0 }],
            num_keypoints: 1,
            handle_orientation: Some(object.handle_orientation),
            truth: Some(CocoTruth {
                handle_camera: object.handle_camera,
                normal_camera: object.normal_camera,
                axis_camera: object.axis_camera.as_ref().map(|a| [a.point, a.direction]),
                radius: object.radius,
            }),
            front: Some(object.id.clone()),
        });
    }
    Ok((image, annotations))
}

/// Renders `n` views from `seed` into `out` (`rgb/`, `depth/`, `annotations.json`); `progress`
/// is called after each view. Views render in parallel; the files do not depend on the thread
/// count.
pub fn write_dataset(
    n: usize,
    seed: u64,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<CocoDataset> {
    write_dataset_among(n, seed, &[], None, out, progress)
}

/// [`write_dataset`] with imported URDF objects in one view of five ([`dataset_view_among`]).
/// Each object is imported once first, so a file that does not import fails before any view.
pub fn write_dataset_among(
    n: usize,
    seed: u64,
    objects: &[PathBuf],
    environment: Option<Environment>,
    out: &Path,
    progress: &(dyn Fn() + Sync),
) -> Result<CocoDataset> {
    for object in objects {
        urdf_in_generated_room(object, seed)?;
    }
    let last = seed
        .checked_add(n as u64)
        .ok_or_else(|| Error::invalid("dataset seed", format!("{seed} + {n} overflows")))?;
    if seed < EVALUATION_SEEDS_FROM && last > EVALUATION_SEEDS_FROM {
        return Err(Error::invalid(
            "dataset seeds",
            format!(
                "{seed}..{last} mixes training seeds with the evaluation seeds from {EVALUATION_SEEDS_FROM}"
            ),
        ));
    }
    for dir in ["rgb", "depth"] {
        std::fs::create_dir_all(out.join(dir)).map_err(|e| Error::io(out.join(dir), e))?;
    }
    use rayon::prelude::*;
    let results: Vec<Result<(CocoImage, Vec<CocoAnnotation>)>> = (0..n as u64)
        .into_par_iter()
        .map(|k| {
            let view = dataset_view_among(seed + k, objects, environment)?;
            // Ids are unique without coordination: 1,000 annotations per image at most.
            let (image, annotations) = annotate(&view, k, seed + k, k * 1000)?;
            let (w, h) = (view.rendered.width, view.rendered.height);
            write_png_rgb8(
                &out.join(&image.file_name),
                h,
                w,
                &upright(&view.rgb, w, h, 3),
            )?;
            write_png_gray16(
                &out.join(depth_file_name(k)),
                h,
                w,
                &upright(&view.depth_mm, w, h, 1),
            )?;
            progress();
            Ok((image, annotations))
        })
        .collect();
    let mut dataset = CocoDataset {
        info: CocoInfo {
            version: DATASET_VERSION.into(),
            description: {
                let mut text = format!("ajar simulated views, seeds {seed}..{last}");
                if let Some(environment) = environment {
                    text += &format!(", every generated room a {environment:?}").to_lowercase();
                }
                if !objects.is_empty() {
                    let names: Vec<String> =
                        objects.iter().map(|p| p.display().to_string()).collect();
                    text += &format!(
                        ", imported objects in one view of {OBJECT_VIEW_EVERY}: {}",
                        names.join(", ")
                    );
                }
                text
            },
        },
        images: Vec::with_capacity(n),
        annotations: Vec::new(),
        categories: dataset_categories(),
    };
    for r in results {
        let (image, annotations) = r?;
        dataset.images.push(image);
        dataset.annotations.extend(annotations);
    }
    let path = out.join("annotations.json");
    let text =
        serde_json::to_string(&dataset).map_err(|e| Error::invalid("dataset", e.to_string()))?;
    ajar_core::write_atomic(&path, text)?;
    Ok(dataset)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dataset_is_valid_coco_and_deterministic() {
        let dir = std::env::temp_dir().join(format!("ajar-dataset-{}", std::process::id()));
        let a = write_dataset(2, 40, &dir, &|| {}).unwrap();
        let summary = ajar_core::validate_dataset(&a, "dataset").unwrap();
        assert_eq!(summary.images, 2);
        assert!(summary.annotations >= 2, "{summary:?}");
        let again = write_dataset(2, 40, &dir.join("again"), &|| {}).unwrap();
        assert_eq!(a, again);
        assert!(dir.join("rgb/0000000.png").is_file() && dir.join("depth/0000001.png").is_file());
        // Keypoints lie in their masks' boxes, in upright pixels.
        for ann in &a.annotations {
            let [x, y, w, h] = ann.bbox;
            let [u, v, _] = ann.keypoints;
            assert!(
                u >= x - 2.0 && u <= x + w + 2.0 && v >= y - 2.0 && v <= y + h + 2.0,
                "{ann:?}"
            );
        }
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn distractors_are_seen_and_never_labelled() {
        use crate::render::NO_SOLID;
        use crate::scene::Part;
        let (mut seen, mut pixels) = (0usize, 0usize);
        for seed in 0..6u64 {
            let look = DatasetLook {
                distractors: true,
                aim: if seed % 2 == 0 { Aim::Away } else { Aim::Room },
                ..DatasetLook::draw(seed)
            };
            let view = dataset_view_with(seed, &look).unwrap();
            // Extras (front panels, then distractors) follow the robot's links.
            let first_extra = view
                .solids
                .iter()
                .rposition(|s| matches!(s.part, Part::Robot(_)))
                .unwrap()
                + 1;
            let distractor = |id: u32| {
                id != NO_SOLID
                    && id as usize >= first_extra
                    && view.solids[id as usize].part == Part::Clutter
            };
            let masks: Vec<Vec<bool>> = view
                .labels
                .objects
                .iter()
                .map(|o| decode_rle(&o.mask_rle, &o.id).unwrap())
                .collect();
            for (i, &id) in view.rendered.solid.iter().enumerate() {
                if distractor(id) {
                    seen += 1;
                    assert!(
                        masks.iter().all(|m| !m[i]),
                        "seed {seed}: a distractor in a mask"
                    );
                }
            }
            pixels += view.rendered.solid.len();
            for object in &view.labels.objects {
                assert!(
                    view.solids.iter().any(|s| s.part.front().is_some()),
                    "{}",
                    object.id
                );
            }
        }
        assert!(
            seen * 20 > pixels,
            "distractors cover {seen} of {pixels} pixels"
        );
    }

    #[test]
    fn close_views_see_their_target_from_under_a_metre_as_after_navigating() {
        let seeds: Vec<u64> = (0..200u64)
            .filter(|&s| DatasetLook::draw(s).aim == Aim::Close)
            .take(4)
            .collect();
        assert_eq!(seeds.len(), 4, "close views are drawn");
        for seed in seeds {
            let view = dataset_view(seed).unwrap();
            let nearest = view
                .labels
                .objects
                .iter()
                .map(|o| o.handle_camera[2])
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 1.1, "seed {seed}: nearest handle {nearest} m");
        }
    }

    #[test]
    fn imported_objects_are_in_one_view_of_five_drawn_from_their_meshes() {
        let objects =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/objects");
        let objects = vec![
            objects.join("cupboard.urdf"),
            objects.join("partnet_dresser/mobility.urdf"),
        ];
        let dir = std::env::temp_dir().join(format!("ajar-objects-{}", std::process::id()));
        // Seeds 40..46: 40 and 45 show the cupboard and the dresser, in turn.
        let dataset = write_dataset_among(6, 40, &objects, None, &dir, &|| {}).unwrap();
        let fronts_of = |image: u64| -> Vec<String> {
            dataset
                .annotations
                .iter()
                .filter(|a| a.image_id == dataset.images[image as usize].id)
                .filter_map(|a| a.front.clone())
                .collect()
        };
        assert!(fronts_of(0).iter().all(|f| f.starts_with("cupboard/")));
        assert!(!fronts_of(0).is_empty());
        assert!(fronts_of(5).iter().all(|f| f.starts_with("mobility/")));
        assert!(!fronts_of(5).is_empty());
        assert!(fronts_of(1).iter().all(|f| !f.starts_with("cupboard/")));
        assert!(dataset.info.description.contains("cupboard.urdf"));
        // The object's meshes are what the camera saw.
        let view = dataset_view_among(45, &objects, None).unwrap();
        assert!(view.solids.iter().any(|s| s.mesh.is_some()));
        // A file that does not import fails before any view is drawn.
        let err =
            write_dataset_among(1, 41, &[dir.join("none.urdf")], None, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("none.urdf"), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_view_with_no_front_is_written_with_no_annotations() {
        let seed = (0..400u64)
            .filter(|&s| DatasetLook::draw(s).aim == Aim::Away)
            .take(12)
            .find(|&s| dataset_view(s).is_ok_and(|v| v.labels.objects.is_empty()))
            .expect("an away view with no front among the first twelve");
        let dir = std::env::temp_dir().join(format!("ajar-dataset-empty-{}", std::process::id()));
        let dataset = write_dataset(1, seed, &dir, &|| {}).unwrap();
        assert_eq!(dataset.images.len(), 1);
        assert!(dataset.annotations.is_empty());
        ajar_core::validate_dataset(&dataset, "dataset").unwrap();
        assert!(dir.join("rgb/0000000.png").is_file() && dir.join("depth/0000000.png").is_file());
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn camera_effects_change_colour_only() {
        use crate::render::CameraEffects;
        let base = DatasetLook {
            camera: CameraEffects::NONE,
            ..DatasetLook::draw(12)
        };
        let strong = DatasetLook {
            camera: CameraEffects {
                gain: [1.1, 1.0, 0.9],
                vignetting: 0.3,
                blur_sigma: 1.2,
                noise_sigma: 4.0,
                jpeg_quality: Some(30),
            },
            ..base
        };
        let (a, b) = (
            dataset_view_with(12, &base).unwrap(),
            dataset_view_with(12, &strong).unwrap(),
        );
        assert_eq!(a.depth_mm, b.depth_mm);
        assert_eq!(a.rendered, b.rendered);
        assert_eq!(a.labels, b.labels);
        assert_ne!(a.rgb, b.rgb);
        let again = dataset_view_with(12, &strong).unwrap();
        assert_eq!(again.rgb, b.rgb);
    }

    #[test]
    fn training_and_evaluation_seeds_do_not_mix() {
        let dir = std::env::temp_dir().join("ajar-dataset-mixed");
        let err = write_dataset(10, EVALUATION_SEEDS_FROM - 5, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("evaluation seeds"), "{err}");
    }

    #[test]
    fn up_views_of_kitchens_show_wall_cabinets_with_their_handles() {
        let believed = StretchModel::builtin();
        let (_, high) = handle_height_range(&believed);
        let up_seeds: Vec<u64> = (0..200)
            .filter(|&s| DatasetLook::draw(s).aim == Aim::Up)
            .take(3)
            .collect();
        assert_eq!(up_seeds.len(), 3, "one look in five or so is Up");
        for seed in up_seeds {
            let look = DatasetLook::draw(seed);
            let view = generated_view(seed, &look, Some(Environment::Kitchen)).unwrap();
            let (w, h) = (view.rendered.width as f64, view.rendered.height as f64);
            let wall_handles_seen = view
                .labels
                .objects
                .iter()
                .filter(|o| o.id.starts_with("wall_") && o.handle_visible)
                .filter(|o| o.handle_base[2] > high + REACH_MARGIN_M)
                .filter(|o| {
                    (0.0..w).contains(&o.handle_px[0]) && (0.0..h).contains(&o.handle_px[1])
                })
                .count();
            assert!(
                wall_handles_seen >= 1,
                "seed {seed}: no wall cabinet handle in view: {:?}",
                view.labels
                    .objects
                    .iter()
                    .map(|o| &o.id)
                    .collect::<Vec<_>>()
            );
        }
        // A room without wall units falls back to a front within reach.
        let seed = (0..200)
            .find(|&s| DatasetLook::draw(s).aim == Aim::Up)
            .unwrap();
        let look = DatasetLook::draw(seed);
        let view = generated_view(seed, &look, Some(Environment::Office)).unwrap();
        assert!(!view.labels.objects.is_empty());
    }
}

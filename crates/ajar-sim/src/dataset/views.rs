//! Detector training data: the simulated views a dataset is made of (`write.rs` writes them in
//! ajar's COCO format).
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
//! makes every room a kitchen; `ajar dataset --photos SHARE` takes that share of views as photos
//! instead (`photos.rs`: landscape, a wider lens, whole runs from across the room, as real
//! photographs of kitchens show them). One view in ten is plain ([`DatasetLook::PLAIN`]: no
//! randomisation). Seeds of 1,000,000 and above are reserved for evaluation
//! ([`super::write_dataset`] refuses to mix the two ranges).
//!
//! Not yet: handle designs beyond the generator's (cup, ring, recessed, handle-less push-open
//! fronts), top- and bottom-hinged flaps, soft shadows and shadows of the other lights.

use std::path::PathBuf;

use nalgebra::Point3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ajar_core::{BasePose, Error, Result};
use ajar_robot::{Configuration, DriverJoint, StretchModel};

use super::distractors::{clear_around, distractors, Item};
use super::false_fronts::{false_front_rng, sink_false_fronts};
use super::photos::{fitted_look, photo_look, place_for_photo};
use super::randomise::{ajar_joints, frame_fronts, random_lights, restyle, Aim, DatasetLook};
use crate::render::{
    base_fits, d435_intrinsics, handle_height_range, photo_intrinsics, place_facing,
    random_calibration_error, render_view_with, travel_posture, Placement, RenderSettings,
    SensorNoise, View, ViewRequest, FOOTPRINT_RADIUS,
};
use crate::scene::{
    front_truths, generate, initial_joints, urdf_in_generated_room, Environment, GenerateParams,
    Light, Scene,
};

/// How far outside the arm's reach (below the lowest, above the highest grasp) a handle still
/// counts as a front to aim at (m); handles higher than that are wall cabinets' (`Aim::Up`).
const REACH_MARGIN_M: f64 = 0.3;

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
    dataset_view_of(generate(seed, &room_params(look, environment)), seed, look)
}

/// What the generator is asked for a view with `look`, of kind `environment` where given.
fn room_params(look: &DatasetLook, environment: Option<Environment>) -> GenerateParams {
    GenerateParams {
        wider_designs: look.wider_designs,
        fitted_wall_units: look.fitted_wall_units,
        environment,
        ..GenerateParams::default()
    }
}

/// How often a dataset with imported objects shows one: every view whose seed is a multiple
/// of this (one in five).
pub const OBJECT_VIEW_EVERY: u64 = 5;

/// What a dataset shows besides what its seeds draw. The default is `ajar dataset` without
/// options: generated rooms of every kind, head-camera views only.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DatasetParams {
    /// Imported objects (URDF files), one of them in turn in one view of [`OBJECT_VIEW_EVERY`].
    pub objects: Vec<PathBuf>,
    /// The kind of every generated room, where given.
    pub environment: Option<Environment>,
    /// Share (0-1) of views taken as photos instead of head-camera views ([`Aim::Photo`]).
    pub photo_share: f64,
    /// Share (0-1) of head-camera views whose room is a fitted kitchen, a wall unit as wide over
    /// every base unit ([`crate::GenerateParams::fitted_wall_units`]); photos draw their own.
    pub fitted_share: f64,
}

impl DatasetParams {
    /// Checks what a dataset cannot be made with: a photo or fitted share outside 0-1 (or NaN).
    pub fn validate(&self) -> Result<()> {
        for (what, share) in [
            ("dataset photo share", self.photo_share),
            ("dataset fitted share", self.fitted_share),
        ] {
            if !(0.0..=1.0).contains(&share) {
                return Err(Error::invalid(
                    what,
                    format!("{share} is not a share between 0 and 1"),
                ));
            }
        }
        Ok(())
    }
}

/// One dataset view from `seed`: of an imported object (one of `params.objects`, in turn) in
/// the room generated from the seed when the seed is a multiple of [`OBJECT_VIEW_EVERY`], else
/// of the generated room; a photo ([`Aim::Photo`]) at the share `params.photo_share`, drawn
/// per seed, and a head-camera view of a fitted kitchen at the share `params.fitted_share`. An
/// object view keeps the object's own looks (its meshes and colours: no restyling, no added
/// panels); lights, distractors and camera effects are drawn as for any view.
/// `params.environment`, where given, is the kind of every generated room shown for itself (an
/// object's room is drawn as `urdf_in_generated_room` draws it).
pub fn dataset_view_among(seed: u64, params: &DatasetParams) -> Result<View> {
    let look = fitted_look(
        seed,
        params.fitted_share,
        photo_look(seed, params.photo_share, DatasetLook::draw(seed)),
    );
    let objects = &params.objects;
    if objects.is_empty() || !seed.is_multiple_of(OBJECT_VIEW_EVERY) {
        return generated_view(seed, &look, params.environment);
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
    let false_fronts = if look.distractors {
        sink_false_fronts(&mut scene, &mut false_front_rng(look.seed))
    } else {
        Vec::new()
    };
    let mut items = if look.distractors {
        distractors(&scene, &mut look_rng)
    } else {
        Vec::new()
    };
    if look.lights {
        let daylight: Vec<Light> = items.iter().filter_map(|i| i.light).collect();
        scene.lights = random_lights(&scene, &mut look_rng, &daylight);
    }
    let intrinsics = if look.aim == Aim::Photo {
        photo_intrinsics(&mut rng)
    } else {
        d435_intrinsics(&mut rng)
    };
    let calibration = random_calibration_error(&mut rng, 1.0);
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let joints = ajar_joints(&scene, &initial_joints(&scene), look.ajar, &mut look_rng);
    let truths = front_truths(&scene, &joints);
    let mut glass_rng = ChaCha8Rng::seed_from_u64(look.seed ^ 0x67_6c61_7373);
    frame_fronts(
        &mut scene,
        &truths,
        look.panels,
        &mut look_rng,
        &mut glass_rng,
    );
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
    let candidates = match aim {
        Aim::Up => above_reach,
        Aim::Photo => with_handle_where(&|_| true),
        _ => within_reach,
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
            let placed = if aim == Aim::Photo {
                place_for_photo(&scene, &truths, target, &believed, &mut rng)
            } else {
                let distance = match aim {
                    Aim::Room => rng.random_range(0.8..4.0),
                    Aim::Close => rng.random_range(0.45..0.9),
                    Aim::Up => rng.random_range(1.0..3.0),
                    _ => rng.random_range(0.8..2.5),
                };
                let yaw = rng.random_range(-0.6..0.6);
                let lateral = rng.random_range(-0.3..0.3);
                place_facing(&scene, &truths, target, distance, yaw, lateral, &believed).map(
                    |mut placement| {
                        // Aim near the handle, not at it: fronts cut by the border, the target
                        // off centre (from further away, more loosely).
                        let (pan, tilt) = match aim {
                            Aim::Room => (0.45, 0.25),
                            Aim::Close => (0.1, 0.08),
                            Aim::Up => (0.3, 0.12),
                            _ => (0.25, 0.15),
                        };
                        jitter_head(&mut placement.joints, (pan, tilt), &believed, &mut rng);
                        placement
                    },
                )
            };
            match placed {
                Ok(placement) => (placement, Some(target)),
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
        // A false front is not a front: its pixels are background.
        view.labels
            .objects
            .retain(|object| !false_fronts.contains(&object.id));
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

/// How far the nearest labelled handle is from the camera (m; infinite in a view without one).
#[cfg(test)]
pub(super) fn nearest_handle_m(view: &View) -> f64 {
    view.labels
        .objects
        .iter()
        .map(|o| o.handle_camera[2])
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_core::decode_rle;

    #[test]
    fn sink_false_fronts_are_seen_and_never_labelled() {
        use crate::scene::Part;
        let (mut seen, mut labelled) = (0usize, 0usize);
        for seed in 0..24u64 {
            let look = DatasetLook {
                distractors: true,
                aim: Aim::Photo,
                ..DatasetLook::draw(seed)
            };
            let environment = Some(Environment::Kitchen);
            let view = generated_view(seed, &look, environment).unwrap();
            let mut scene = generate(seed, &room_params(&look, environment));
            let ids = sink_false_fronts(&mut scene, &mut false_front_rng(look.seed));
            for (k, (_, front)) in scene.fronts().enumerate() {
                if !ids.contains(&front.id) {
                    continue;
                }
                assert!(
                    view.labels.objects.iter().all(|o| o.id != front.id),
                    "seed {seed}: false front {} labelled",
                    front.id
                );
                seen += view
                    .rendered
                    .solid
                    .iter()
                    .filter(|&&id| {
                        view.solids
                            .get(id as usize)
                            .is_some_and(|s| s.part == Part::Front(k))
                    })
                    .count();
            }
            labelled += view.labels.objects.len();
        }
        assert!(seen > 1000, "false fronts seen in {seen} pixels");
        assert!(labelled > 100, "{labelled} fronts labelled");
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
            let nearest = nearest_handle_m(&dataset_view(seed).unwrap());
            assert!(nearest < 1.1, "seed {seed}: nearest handle {nearest} m");
        }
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

//! One camera view of a scene from the simulated Stretch: where the robot stands, where its head
//! looks, the rendered RGB-D frame with sensor noise, the labels, and a picture for people.
//!
//! The simulator holds two robot models: the *true* one it renders with (the nominal model plus a
//! seeded calibration error) and the *believed* nominal one the rest of ajar plans with. The head
//! is aimed with the believed model, as a real robot would; the image comes from the true one.

use nalgebra::{Isometry3, Point3, Vector2};
use rand::Rng;
use serde::{Deserialize, Serialize};

use ajar_core::{BasePose, CameraIntrinsics, Error, Result};
use ajar_image::{
    blend_mask, draw_disc, draw_polygon, draw_text, upright, upright_from_raw, RgbImage,
};
use ajar_robot::{Calibration, Configuration, StretchModel};

use super::camera::{capture, d435_intrinsics, SensorNoise};
use super::labels::{label_view, Labels};
use super::raster::{render, RenderSettings, Rendered};
use crate::scene::{
    front_truths, initial_joints, room_from_unit, visible_solids, FrontTruth, Material,
    MaterialKind, Part, Scene, Solid,
};

/// Where the robot is and how it holds itself for a view.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Placement {
    /// Base pose in the room.
    pub base: BasePose,
    /// Lift, arm, wrist and head.
    pub joints: Configuration,
}

/// A realistic calibration error of `level` (1 = a typical uncalibrated Stretch: ~3 degrees head
/// pan, ~1.7 degrees mast tilt, ~9 mm at the arm mount).
pub fn random_calibration_error(rng: &mut impl Rng, level: f64) -> Calibration {
    let deg =
        |rng: &mut dyn rand::RngCore, max: f64| rng.random_range(-max..=max).to_radians() * level;
    let mm = |rng: &mut dyn rand::RngCore, max: f64| rng.random_range(-max..=max) * 1e-3 * level;
    Calibration {
        head_pan_offset_rad: deg(rng, 3.0),
        head_tilt_offset_rad: deg(rng, 1.5),
        mast_tilt_rad: [deg(rng, 1.7), deg(rng, 1.7)],
        camera_mount_xyz_m: [mm(rng, 5.0), mm(rng, 5.0), mm(rng, 5.0)],
        camera_mount_rpy_rad: [deg(rng, 1.0), deg(rng, 1.0), deg(rng, 1.0)],
        arm_mount_offset_m: [mm(rng, 9.0), mm(rng, 9.0), mm(rng, 9.0)],
    }
}

/// Heights (m above the floor) of handles the Stretch can grasp with a level gripper: the grasp
/// centre's height over the lift's travel, 3 cm inside either end. Episodes aim only at these,
/// as the paper's objects were all within reach; higher wall cabinets are scenery.
pub fn handle_height_range(model: &StretchModel) -> (f64, f64) {
    let lift = model.joint(ajar_robot::DriverJoint::Lift).limits;
    let at = |lift: f64| {
        model
            .grasp_center(&Configuration {
                lift,
                ..Default::default()
            })
            .translation
            .z
    };
    (at(lift.lower) + 0.03, at(lift.upper) - 0.03)
}

/// The arm posture the robot drives and looks around in: lift low, arm in, gripper to the side.
pub fn travel_posture() -> Configuration {
    Configuration {
        lift: 0.4,
        ..Default::default()
    }
}

/// Places the robot `distance` metres in front of front `target`, facing it with a yaw offset
/// `yaw_offset` (rad, positive = turned left), shifted `lateral` metres along the front, with the
/// head aimed at the handle by the `believed` model. Errors when the spot is outside the room or
/// inside furniture.
pub fn place_facing(
    scene: &Scene,
    truths: &[FrontTruth],
    target: usize,
    distance: f64,
    yaw_offset: f64,
    lateral: f64,
    believed: &StretchModel,
) -> Result<Placement> {
    let truth = &truths[target];
    let n = Vector2::new(truth.normal_room.x, truth.normal_room.y);
    if n.norm() < 0.5 {
        return Err(Error::Infeasible {
            what: format!("standing in front of {}", truth.id),
            why: "the front does not face sideways".into(),
        });
    }
    let n = n.normalize();
    let side = Vector2::new(-n.y, n.x);
    let handle = Vector2::new(truth.handle_room.x, truth.handle_room.y);
    let spot = handle + n * distance + side * lateral;
    let yaw = (-n.y).atan2(-n.x) + yaw_offset;
    let base = BasePose::new(spot.x, spot.y, yaw);
    base_fits(scene, &base).map_err(|why| Error::Infeasible {
        what: format!("standing {distance:.2} m in front of {}", truth.id),
        why,
    })?;
    let mut joints = travel_posture();
    let handle_base = base.world_from_base().inverse() * truth.handle_room;
    (joints.head_pan, joints.head_tilt) = believed.head_angles_to_look_at(&handle_base);
    Ok(Placement { base, joints })
}

/// Radius of a disc that covers the Stretch's footprint about base_link (m).
pub const FOOTPRINT_RADIUS: f64 = 0.36;

/// Whether a base pose keeps the robot's footprint inside the room and clear of furniture.
pub fn base_fits(scene: &Scene, base: &BasePose) -> std::result::Result<(), String> {
    // The footprint disc is centred 12 cm behind base_link (the base's bulk is behind the wheels).
    let centre = base.world_from_base() * Point3::new(-0.12, 0.0, 0.0);
    let r = FOOTPRINT_RADIUS - 0.1;
    let [sx, sy, _] = scene.room.size;
    if centre.x < r || centre.y < r || centre.x > sx - r || centre.y > sy - r {
        return Err(format!(
            "({:.2}, {:.2}) is too close to a wall or outside the room",
            base.x, base.y
        ));
    }
    for unit in scene.units.iter().filter(|u| u.elevation < 0.3) {
        let local =
            room_from_unit(unit).inverse() * Point3::new(centre.x, centre.y, unit.elevation);
        let dx = (local.x - (-unit.depth / 2.0)).abs() - unit.depth / 2.0;
        let dy = local.y.abs() - unit.width / 2.0;
        let outside = Vector2::new(dx.max(0.0), dy.max(0.0)).norm();
        if dx.max(dy) < 0.0 || outside < r + 0.02 {
            return Err(format!("the base would hit {}", unit.id));
        }
    }
    Ok(())
}

/// Everything one view produced.
#[derive(Debug, Clone)]
pub struct View {
    /// Intrinsics of the colour (and aligned depth) image.
    pub intrinsics: CameraIntrinsics,
    /// Where the robot was.
    pub placement: Placement,
    /// The true colour optical frame in the room.
    pub room_from_camera: Isometry3<f64>,
    /// The clean render (depth, solid ids).
    pub rendered: Rendered,
    /// What the sensor delivered: RGB8.
    pub rgb: Vec<u8>,
    /// What the sensor delivered: depth in mm, 0 = none.
    pub depth_mm: Vec<u16>,
    /// Ground truth.
    pub labels: Labels,
    /// The solids that were rendered (scene and robot).
    pub solids: Vec<Solid>,
}

/// The robot's own links as solids in the room (the head, which holds the camera, is left out).
pub(super) fn robot_solids(model: &StretchModel, placement: &Placement) -> Vec<Solid> {
    let room_from_base = placement.base.world_from_base();
    let robot_material = Material {
        kind: MaterialKind::Plastic,
        color: [0.12, 0.12, 0.13],
    };
    let links = model.tree().links();
    model
        .collision_shapes(&placement.joints)
        .into_iter()
        .filter(|p| !p.name.starts_with("link_head"))
        .map(|p| Solid {
            shape: p.shape,
            room_from_shape: room_from_base * p.frame_from_shape,
            material: robot_material,
            part: Part::Robot(links.iter().position(|l| l.name == p.name).unwrap_or(0)),
            mesh: None,
        })
        .collect()
}

/// What to render for one view: the world at some front joint values, the robot placed in it,
/// the camera and its sensor, and which front the labels name as the target.
#[derive(Debug, Clone, Copy)]
pub struct ViewRequest<'a> {
    /// The world.
    pub scene: &'a Scene,
    /// Each front's joint value (m for drawers, rad for doors) in the scene's front order;
    /// missing ones are at their initial values.
    pub front_joints: &'a [f64],
    /// Where the robot stands (room frame) and how it holds itself.
    pub placement: &'a Placement,
    /// The model the image comes from (the nominal model plus any calibration error).
    pub true_model: &'a StretchModel,
    /// The head camera's intrinsics.
    pub intrinsics: &'a CameraIntrinsics,
    /// How the sensor corrupts the clean render.
    pub noise: &'a SensorNoise,
    /// Renderer settings (exposure, ambient light, shadows).
    pub settings: &'a RenderSettings,
    /// Seeds the sensor noise.
    pub noise_seed: u64,
    /// Index of the front (in [`front_truths`] order) the labels name as the target, if any.
    pub target_front: Option<usize>,
}

/// Renders the view `request` describes, as its `true_model` robot sees it.
pub fn render_view(request: ViewRequest<'_>) -> View {
    render_view_with(request, Vec::new())
}

/// [`render_view`] with `extra` solids after the scene's and the robot's (dataset views'
/// distractors and front panels; a [`Part::Front`] among them belongs to that front's label).
pub fn render_view_with(request: ViewRequest<'_>, extra: Vec<Solid>) -> View {
    let ViewRequest {
        scene,
        front_joints,
        placement,
        true_model,
        intrinsics,
        noise,
        settings,
        noise_seed: seed,
        target_front: target,
    } = request;
    let mut all = visible_solids(scene, front_joints);
    all.extend(robot_solids(true_model, placement));
    all.extend(extra);
    let room_from_base = placement.base.world_from_base();
    let room_from_camera = room_from_base
        * true_model.base_from_camera(placement.joints.head_pan, placement.joints.head_tilt);
    let rendered = render(&all, &scene.lights, intrinsics, &room_from_camera, settings);
    let (rgb, depth_mm) = capture(&rendered, &all, noise, seed);
    let truths = front_truths(scene, front_joints);
    let labels = label_view(
        &rendered,
        &all,
        &truths,
        intrinsics,
        &room_from_camera.inverse(),
        &room_from_base.inverse(),
        target,
    );
    View {
        intrinsics: intrinsics.clone(),
        placement: *placement,
        room_from_camera,
        rendered,
        rgb,
        depth_mm,
        labels,
        solids: all,
    }
}

/// Distinct colours for instances.
const PALETTE: [[u8; 3]; 8] = [
    [230, 25, 75],
    [60, 180, 75],
    [255, 225, 25],
    [0, 130, 200],
    [245, 130, 48],
    [145, 30, 180],
    [70, 240, 240],
    [240, 50, 230],
];

/// The view for people: upright, masks tinted, quadrilaterals, handle keypoints and names drawn.
pub fn overlay(view: &View) -> RgbImage {
    let (w, h) = (view.rendered.width, view.rendered.height);
    let mut img =
        RgbImage::from_raw(h, w, upright(&view.rgb, w, h, 3)).expect("rotation keeps the size");
    for (k, object) in view.labels.objects.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        if let Ok(mask) = ajar_core::decode_rle(&object.mask_rle, &object.id) {
            blend_mask(&mut img, &upright(&mask, w, h, 1), colour, 0.35);
        }
        let corners: Vec<(f64, f64)> = object
            .corners_px
            .iter()
            .map(|c| upright_from_raw(c[0], c[1], h))
            .collect();
        draw_polygon(&mut img, &corners, colour, 2);
        let handle = upright_from_raw(object.handle_px[0], object.handle_px[1], h);
        draw_disc(&mut img, handle, 5.0, [255, 255, 255]);
        draw_disc(&mut img, handle, 3.0, colour);
        let is_target = view.labels.target.as_deref() == Some(object.id.as_str());
        let name = format!(
            "{}{} {:?}",
            if is_target { "* " } else { "" },
            object.id,
            object.kind
        )
        .to_lowercase();
        let (x, y) = corners[0];
        draw_text(
            &mut img,
            x.max(0.0) as i64 + 3,
            y.max(0.0) as i64 + 3,
            &name,
            [255, 255, 255],
            1,
        );
    }
    img
}

/// A depth image for people: upright, near = bright, holes black.
pub fn depth_picture(view: &View) -> RgbImage {
    let (w, h) = (view.rendered.width, view.rendered.height);
    let grey: Vec<u8> = view
        .depth_mm
        .iter()
        .flat_map(|&d| {
            let v = if d == 0 {
                0
            } else {
                (255.0 * (1.0 - (d as f64 / 4000.0)).clamp(0.05, 1.0)) as u8
            };
            [v, v, v]
        })
        .collect();
    RgbImage::from_raw(h, w, upright(&grey, w, h, 3)).expect("rotation keeps the size")
}

/// What [`sample_view_with`] may fix; `None` and the defaults let the seed decide as
/// [`sample_view`] does (the same seed then gives the same view, whatever is fixed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewOptions {
    /// The front to stand in front of (an index in [`Scene::fronts`] order).
    pub target: Option<usize>,
    /// Where to stand: distance (m), yaw offset (rad, positive = turned left), lateral shift
    /// along the front (m); see [`place_facing`].
    pub placement: Option<(f64, f64, f64)>,
    /// Calibration error level (1 = a typical uncalibrated Stretch, 0 = perfect).
    pub calibration_level: f64,
    /// The sensor of this first view.
    pub noise: SensorNoise,
}

impl Default for ViewOptions {
    fn default() -> Self {
        Self {
            target: None,
            placement: None,
            calibration_level: 1.0,
            noise: SensorNoise::REALISTIC,
        }
    }
}

/// A view as `ajar scene render` makes it: the robot ~1.5 m in front of a randomly chosen front
/// with a handle, facing it straight, slightly left or slightly right, the head aimed at the handle,
/// with a seeded calibration error, camera jitter and a realistic sensor.
pub fn sample_view(scene: &Scene, seed: u64) -> Result<(View, Calibration)> {
    sample_view_with(scene, seed, &ViewOptions::default())
}

/// [`sample_view`] with the target, the placement, the calibration error level or the sensor
/// fixed. The seed's random draws are made whatever is fixed, so two calls that fix different
/// things still share everything else (the camera, the direction of the calibration error).
pub fn sample_view_with(
    scene: &Scene,
    seed: u64,
    options: &ViewOptions,
) -> Result<(View, Calibration)> {
    use rand::seq::SliceRandom;
    use rand::SeedableRng;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x7669_6577);
    let intrinsics = d435_intrinsics(&mut rng);
    let calibration = random_calibration_error(&mut rng, options.calibration_level);
    let believed = StretchModel::builtin();
    let true_model = believed.with_calibration(&calibration)?;
    let joints = initial_joints(scene);
    let truths = front_truths(scene, &joints);
    let (reach_low, reach_high) = handle_height_range(&believed);
    let mut candidates: Vec<usize> = truths
        .iter()
        .filter(|t| t.handle_orientation.is_some())
        .filter(|t| (reach_low..=reach_high).contains(&t.handle_room.z))
        .map(|t| t.index)
        .collect();
    candidates.shuffle(&mut rng);
    if let Some(target) = options.target {
        let truth = truths.get(target).ok_or_else(|| Error::Infeasible {
            what: format!("placing the robot in scene {:?}", scene.name),
            why: format!(
                "there is no front {target} (the scene has {})",
                truths.len()
            ),
        })?;
        if truth.handle_orientation.is_none() {
            return Err(Error::Infeasible {
                what: format!("placing the robot in front of {}", truth.id),
                why: "the front has no handle".into(),
            });
        }
        candidates = vec![target];
    }
    let mut last_error = None;
    for &target in &candidates {
        let distance = 1.5 + rng.random_range(-0.1..0.1);
        let yaw_offset = match rng.random_range(0..3) {
            0 => 0.0,
            1 => rng.random_range(0.1..0.35),
            _ => -rng.random_range(0.1..0.35),
        };
        let lateral = rng.random_range(-0.1..0.1);
        let (distance, yaw_offset, lateral) =
            options.placement.unwrap_or((distance, yaw_offset, lateral));
        match place_facing(
            scene, &truths, target, distance, yaw_offset, lateral, &believed,
        ) {
            Ok(placement) => {
                let settings = RenderSettings {
                    exposure: rng.random_range(0.8..1.25),
                    ..RenderSettings::default()
                };
                let view = render_view(ViewRequest {
                    scene,
                    front_joints: &joints,
                    placement: &placement,
                    true_model: &true_model,
                    intrinsics: &intrinsics,
                    noise: &options.noise,
                    settings: &settings,
                    noise_seed: seed,
                    target_front: Some(target),
                });
                return Ok((view, calibration));
            }
            Err(e) => last_error = Some(e),
        }
    }
    Err(last_error.unwrap_or_else(|| Error::Infeasible {
        what: format!("placing the robot in scene {:?}", scene.name),
        why: "the scene has no front with a handle".into(),
    }))
}

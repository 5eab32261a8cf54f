//! Photo views: dataset views as people photograph rooms, not as the head camera sees them.
//!
//! Real photographs of kitchens (stock and phone photos, most of real-dev and DoorDetect) show a
//! whole run of cabinets, base and wall units together, in landscape through a lens of 60-75
//! degrees from across the room, so a 0.4 m door is 25-45 px wide at the detector's 384-px
//! input. The head camera, portrait and 42 degrees across, frames a run like that only from
//! 5-7 m, further than the generated rooms allow: head views almost never hold such doors (5 of
//! 370 held-out simulated doors are narrower than a tenth of the image, against 27 of real-dev's
//! 70 doors).
//!
//! A photo view is a dataset view of the same room, look, lights and distractors through another
//! camera:
//!
//! ```text
//!   wall of fronts  ==========[target]==========     base and wall units, 0.8-1.5 m aimed at
//!                              \      .
//!                     lateral   \    . normal          61-77 degrees across, landscape
//!                    (+-1.2 m)   \  .
//!                                 [o] camera, 1.8 m to the far wall - 0.6 m, head height
//! ```
//!
//! [`photo_intrinsics`](crate::render::photo_intrinsics) (480 x 640 raw, so the upright image
//! is 640 x 480) on the robot's head, the robot standing on the target front's normal, shifted
//! along the front so the run is often seen at a slant, the head turned to a point 0.8-1.5 m up
//! on the front's wall. The camera height is the head's, about 1.3 m, a little under a standing
//! photographer's eye.
//!
//! Which views are photos is drawn from the view's seed by a stream of its own, so a dataset
//! with no photos (the default) holds the views it held before photos existed.

use nalgebra::{Point3, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use ajar_core::Result;
use ajar_robot::StretchModel;

use super::randomise::{Aim, DatasetLook};
use crate::render::{place_facing, Placement};
use crate::scene::{FrontTruth, Scene};

/// The look of view `seed` of a dataset asking for a share `share` of photos: `look` itself, or,
/// for the views drawn to be photos, `look` with the aim [`Aim::Photo`] and, in
/// [`FITTED_SHARE`] of them, fitted kitchens.
pub(super) fn photo_look(seed: u64, share: f64, look: DatasetLook) -> DatasetLook {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7068_6f74_6f73);
    if share <= 0.0 || !rng.random_bool(share.min(1.0)) {
        return look;
    }
    DatasetLook {
        aim: Aim::Photo,
        fitted_wall_units: rng.random_bool(FITTED_SHARE),
        ..look
    }
}

/// `look` (of view `seed`) in a fitted kitchen at the share `share` where it is a head-camera
/// view; a photo keeps the kitchen [`photo_look`] drew. Drawn from a stream of its own, so share
/// 0 leaves every view as it was.
pub(super) fn fitted_look(seed: u64, share: f64, look: DatasetLook) -> DatasetLook {
    if look.aim == Aim::Photo || share <= 0.0 {
        return look;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6669_7474_6564);
    DatasetLook {
        fitted_wall_units: rng.random_bool(share.min(1.0)),
        ..look
    }
}

/// Share of photos whose kitchens are fitted, a wall unit over every base unit
/// ([`crate::GenerateParams::fitted_wall_units`]): most photographed kitchens are.
const FITTED_SHARE: f64 = 0.6;

/// Closest a photo is taken to the target front (m).
const NEAREST_M: f64 = 1.8;
/// Room kept between the spot and the wall behind it (m): the footprint's reach behind
/// base_link and a margin.
const WALL_MARGIN_M: f64 = 0.6;

/// Where the robot stands and looks for a photo of the run holding front `target`: on the
/// front's normal, from [`NEAREST_M`] to the wall behind, shifted up to 1.2 m along the front,
/// the head turned to 0.8-1.5 m up on the front's wall.
pub(super) fn place_for_photo(
    scene: &Scene,
    truths: &[FrontTruth],
    target: usize,
    believed: &StretchModel,
    rng: &mut ChaCha8Rng,
) -> Result<Placement> {
    let truth = &truths[target];
    let handle = Vector2::new(truth.handle_room.x, truth.handle_room.y);
    let normal = Vector2::new(truth.normal_room.x, truth.normal_room.y);
    let free = free_distance(scene, &handle, &normal) - WALL_MARGIN_M;
    let distance = rng.random_range(NEAREST_M..free.max(NEAREST_M + 0.1));
    let lateral = rng.random_range(-1.2..1.2);
    let yaw = rng.random_range(-0.35..0.35);
    let mut placement = place_facing(scene, truths, target, distance, yaw, lateral, believed)?;
    let along = Vector2::new(-normal.y, normal.x).normalize() * rng.random_range(-0.6..0.6);
    let look_room = Point3::new(
        handle.x + along.x,
        handle.y + along.y,
        rng.random_range(0.8..1.5),
    );
    let look_base = placement.base.world_from_base().inverse() * look_room;
    (placement.joints.head_pan, placement.joints.head_tilt) =
        believed.head_angles_to_look_at(&look_base);
    Ok(placement)
}

/// How far one can go from `from` along `direction` (room plane) before leaving the room (m).
fn free_distance(scene: &Scene, from: &Vector2<f64>, direction: &Vector2<f64>) -> f64 {
    let [sx, sy, _] = scene.room.size;
    let d = direction.normalize();
    let along = |p: f64, v: f64, size: f64| {
        if v > 1e-9 {
            (size - p) / v
        } else if v < -1e-9 {
            -p / v
        } else {
            f64::INFINITY
        }
    };
    along(from.x, d.x, sx).min(along(from.y, d.y, sy))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::views::{
        dataset_view, dataset_view_among, nearest_handle_m, DatasetParams,
    };
    use crate::dataset::write::write_dataset_among;
    use crate::scene::{generate, Environment, GenerateParams};

    #[test]
    fn photos_are_drawn_at_the_share_asked_and_never_without_one() {
        let is_photo =
            |seed, share| photo_look(seed, share, DatasetLook::draw(seed)).aim == Aim::Photo;
        assert!((0..500).all(|s| !is_photo(s, 0.0)));
        assert!((0..500).all(|s| is_photo(s, 1.0)));
        let some = (0..2000).filter(|&s| is_photo(s, 0.3)).count();
        assert!((500..700).contains(&some), "{some} of 2000 at 0.3");
        assert_eq!(is_photo(77, 0.5), is_photo(77, 0.5));
        // Not a photo: the look as drawn. A photo: the look but its aim and kitchens.
        assert_eq!(
            photo_look(5, 0.0, DatasetLook::draw(5)),
            DatasetLook::draw(5)
        );
        let fitted = (0..200)
            .filter(|&s| photo_look(s, 1.0, DatasetLook::draw(s)).fitted_wall_units)
            .count();
        assert!((90..150).contains(&fitted), "{fitted} of 200 photos fitted");
        let photo = photo_look(5, 1.0, DatasetLook::draw(5));
        assert_eq!(
            DatasetLook {
                aim: Aim::Photo,
                fitted_wall_units: photo.fitted_wall_units,
                ..DatasetLook::draw(5)
            },
            photo
        );
    }

    #[test]
    fn fitted_kitchens_are_drawn_for_head_views_at_the_share_asked() {
        let look = |seed, photos, fitted| {
            fitted_look(
                seed,
                fitted,
                photo_look(seed, photos, DatasetLook::draw(seed)),
            )
        };
        // Share 0: every look as drawn.
        assert!((0..300).all(|s| look(s, 0.0, 0.0) == DatasetLook::draw(s)));
        assert!((0..300).all(|s| look(s, 0.0, 1.0).fitted_wall_units));
        let some = (0..2000)
            .filter(|&s| look(s, 0.0, 0.4).fitted_wall_units)
            .count();
        assert!((700..900).contains(&some), "{some} of 2000 at 0.4");
        // Photos keep the kitchens they drew; only the fitted flag changes in head views.
        for s in 0..100 {
            assert_eq!(look(s, 1.0, 1.0), photo_look(s, 1.0, DatasetLook::draw(s)));
            assert_eq!(
                look(s, 0.0, 1.0),
                DatasetLook {
                    fitted_wall_units: true,
                    ..DatasetLook::draw(s)
                }
            );
        }
    }

    #[test]
    fn the_free_distance_is_to_the_wall_the_direction_meets() {
        let scene = generate(
            3,
            &GenerateParams {
                environment: Some(Environment::Kitchen),
                ..GenerateParams::default()
            },
        );
        let [sx, sy, _] = scene.room.size;
        let from = Vector2::new(1.0, 0.6);
        let up = free_distance(&scene, &from, &Vector2::new(0.0, 1.0));
        assert!((up - (sy - 0.6)).abs() < 1e-9);
        let slant = free_distance(&scene, &from, &Vector2::new(1.0, 1.0));
        let expected = ((sx - 1.0) * 2f64.sqrt()).min((sy - 0.6) * 2f64.sqrt());
        assert!(
            (slant - expected).abs() < 1e-9,
            "{slant} against {expected}"
        );
        let left = free_distance(&scene, &from, &Vector2::new(-2.0, 0.0));
        assert!((left - 1.0).abs() < 1e-9);
    }

    #[test]
    fn photos_are_landscape_views_of_whole_runs_and_leave_other_views_alone() {
        let kitchens = |photo_share| DatasetParams {
            environment: Some(Environment::Kitchen),
            photo_share,
            ..DatasetParams::default()
        };
        let (mut in_photos, mut in_head_views) = (0, 0);
        for seed in 800..804u64 {
            let photo = dataset_view_among(seed, &kitchens(1.0)).unwrap();
            // Raw 480 x 640: upright, landscape 640 x 480.
            assert_eq!((photo.rendered.width, photo.rendered.height), (480, 640));
            assert_eq!(photo.rgb.len(), 480 * 640 * 3);
            let nearest = nearest_handle_m(&photo);
            assert!(nearest > 1.2, "seed {seed}: a handle {nearest} m away");
            in_photos += photo.labels.objects.len();
            let head = dataset_view_among(seed, &kitchens(0.0)).unwrap();
            assert_eq!((head.rendered.width, head.rendered.height), (640, 480));
            in_head_views += head.labels.objects.len();
        }
        assert!(
            in_photos > 2 * in_head_views,
            "photos hold {in_photos} fronts, head views {in_head_views}"
        );
        // No share asked: the seed's own view, as before photos existed.
        let plain = dataset_view_among(9, &DatasetParams::default()).unwrap();
        assert_eq!(plain.rgb, dataset_view(9).unwrap().rgb);
        let dir = std::env::temp_dir().join(format!("ajar-photos-{}", std::process::id()));
        let err = write_dataset_among(1, 0, &kitchens(1.5), &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("photo share"), "{err}");
        let fitted = DatasetParams {
            fitted_share: f64::NAN,
            ..DatasetParams::default()
        };
        let err = write_dataset_among(1, 0, &fitted, &dir, &|| {}).unwrap_err();
        assert!(err.to_string().contains("fitted share"), "{err}");
    }
}

//! Lifting a 2-D detection to 3-D with the aligned depth image.
//!
//! Ours, per detection:
//! 1. depth points inside the mask (averaged over the given frames, subsampled) -> RANSAC plane,
//!    least-squares refit on its inliers; the normal turned toward the camera and made horizontal
//!    (fronts are upright);
//! 2. quadrilateral corners from the mask's hull, lifted as rays meeting that plane (depth at a
//!    corner pixel is usually missing or belongs to the carcass);
//! 3. the handle from its own depth pixels near the keypoint (those standing proud of the plane),
//!    moved back by the bar's radius to its axis; without any, the keypoint ray meets the plane
//!    and the point stands off by a typical 3.5 cm;
//! 4. doors: the hinge axis through the two corners on the hinge side, the radius as the handle's
//!    distance to that line, and a check of the hinge side against where the handle sits on the
//!    front (handles are on the free edge).
//!
//! The authors' recipe ([`lift_paper_recipe`]): total least squares on at most 1,000 sampled
//! points with 5 refits on inliers within 1 cm, vertical component of the normal zeroed, corners
//! and handle read from the depth at their pixels, axis through the hinge-side corners, radius =
//! horizontal distance from the handle to the hinge-side edge midpoint.

use nalgebra::{Point3, Unit, Vector3};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use ajar_core::quantile;
use ajar_core::{Articulation, ArticulationKind, CameraIntrinsics, Error, HingeAxis, Result};

use crate::detection::Detection;
use crate::plane::{self, Plane};
use crate::quad::{quad_paper_recipe, Px};

/// Stand-off assumed when the handle's own depth is missing (m).
const TYPICAL_STANDOFF_M: f64 = 0.035;
/// Radius of a typical bar handle (m): the visible surface is this far in front of its axis.
const BAR_RADIUS_M: f64 = 0.006;

/// Settings of the lifting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftSettings {
    /// World up in the camera frame (from the robot model at the current head pose). `None`
    /// when unknown: the normal is then not made horizontal, and corners are ordered with the
    /// Stretch's raw mounting (image -x is up at zero tilt) projected onto the front.
    pub up_camera: Option<Vector3<f64>>,
    /// RANSAC inlier threshold (m).
    pub plane_threshold: f64,
    /// RANSAC iterations.
    pub ransac_iterations: usize,
    /// Points sampled from the mask.
    pub max_points: usize,
    /// Seed of the sampling.
    pub seed: u64,
}

impl Default for LiftSettings {
    fn default() -> Self {
        Self {
            up_camera: None,
            plane_threshold: 0.01,
            ransac_iterations: 150,
            max_points: 2000,
            seed: 0,
        }
    }
}

/// A lifted detection in the camera optical frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Lifted {
    /// The articulation (frame `camera_color_optical_frame`).
    pub articulation: Articulation,
    /// Front corners: top-left, top-right, bottom-right, bottom-left as seen from the room.
    pub corners: [Point3<f64>; 4],
    /// Detector score.
    pub score: f64,
    /// The detection's id, if it had one.
    pub id: Option<String>,
    /// Whether the hinge side was changed because the handle sat on the hinge edge.
    pub hinge_side_corrected: bool,
}

/// The farthest depth reading taken as a measurement (mm). A D435 reads reliably to about 10 m;
/// past this a value is a sensor's "no return" code (0xFFFF on some drivers) or garbage, and a
/// plane fitted to it puts a front tens of metres away.
pub const MAX_VALID_DEPTH_MM: u16 = 16_000;

/// Mean of the valid depths (m) at a pixel over the frames (0 and readings past
/// [`MAX_VALID_DEPTH_MM`] are invalid), `None` if none is valid.
fn depth_at(frames: &[&[u16]], i: usize) -> Option<f64> {
    let (sum, n) = frames.iter().fold((0u32, 0u32), |(s, n), f| {
        if f[i] > 0 && f[i] <= MAX_VALID_DEPTH_MM {
            (s + f[i] as u32, n + 1)
        } else {
            (s, n)
        }
    });
    (n > 0).then(|| sum as f64 / n as f64 * 1e-3)
}

fn ray(k: &CameraIntrinsics, u: f64, v: f64) -> Vector3<f64> {
    Vector3::new((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0)
}

fn check_inputs(
    frames: &[&[u16]],
    k: &CameraIntrinsics,
    detection: &Detection,
) -> Result<(usize, usize, Bounds)> {
    let (w, h) = (k.width as usize, k.height as usize);
    if frames.is_empty() {
        return Err(Error::invalid("depth", "no depth frame given"));
    }
    if let Some(f) = frames.iter().find(|f| f.len() != w * h) {
        return Err(Error::invalid(
            "depth",
            format!(
                "a depth frame has {} pixels, the intrinsics say {w}x{h}",
                f.len()
            ),
        ));
    }
    if detection.mask.len() != w * h {
        return Err(Error::invalid(
            "detection mask",
            format!("{} pixels for a {w}x{h} image", detection.mask.len()),
        ));
    }
    let Some(bounds) = crate::quad::mask_bounds(&detection.mask, w) else {
        return Err(Error::invalid("detection mask", "is empty"));
    };
    let [u, v] = detection.handle_px;
    if !(u.is_finite() && v.is_finite())
        || u < 0.0
        || v < 0.0
        || u > w as f64 - 1.0
        || v > h as f64 - 1.0
    {
        return Err(Error::invalid(
            "detection handle_px",
            format!("({u}, {v}) lies outside the {w}x{h} image"),
        ));
    }
    Ok((w, h, bounds))
}

type Bounds = (usize, usize, usize, usize);

fn mask_points(
    frames: &[&[u16]],
    k: &CameraIntrinsics,
    mask: &[bool],
    (u0, v0, u1, v1): Bounds,
    max: usize,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Point3<f64>>> {
    let w = k.width as usize;
    let mut indices: Vec<usize> = (v0..=v1)
        .flat_map(|v| (u0..=u1).map(move |u| v * w + u))
        .filter(|&i| mask[i] && depth_at(frames, i).is_some())
        .collect();
    if indices.len() < 10 {
        return Err(Error::invalid(
            "depth",
            format!(
                "only {} valid depth readings inside the mask (the depth is missing there)",
                indices.len()
            ),
        ));
    }
    // An even spread over the mask (every k-th valid pixel), then a light shuffle so that any
    // prefix is itself spread out (RANSAC scores hypotheses on a prefix).
    if indices.len() > max {
        let stride = indices.len() as f64 / max as f64;
        indices = (0..max)
            .map(|k| indices[(k as f64 * stride) as usize])
            .collect();
    }
    indices.shuffle(rng);
    Ok(indices
        .iter()
        .map(|&i| {
            let z = depth_at(frames, i).expect("filtered to valid");
            let (u, v) = ((i % w) as f64, (i / w) as f64);
            Point3::from(ray(k, u, v) * z)
        })
        .collect())
}

/// Turns the normal toward the camera and, when up is known, makes it horizontal.
fn upright_normal(
    plane: &Plane,
    up: Option<&Vector3<f64>>,
    toward_camera_from: &Point3<f64>,
) -> Unit<Vector3<f64>> {
    let mut n = plane.normal.into_inner();
    if n.dot(&(-toward_camera_from.coords)) < 0.0 {
        n = -n;
    }
    if let Some(up) = up {
        let horizontal = n - up * n.dot(up);
        if horizontal.norm() > 0.3 {
            return Unit::new_normalize(horizontal);
        }
    }
    Unit::new_normalize(n)
}

/// The up direction used to order corners: the given one, or the Stretch's raw mounting (image -x
/// at zero tilt), in both cases projected onto the front's plane.
fn ordering_up(up: Option<&Vector3<f64>>, normal: &Vector3<f64>) -> Vector3<f64> {
    let up = up.copied().unwrap_or(-Vector3::x());
    let on_plane = up - normal * up.dot(normal);
    if on_plane.norm() > 1e-6 {
        on_plane.normalize()
    } else {
        up
    }
}

/// Orders four 3-D corners as top-left, top-right, bottom-right, bottom-left seen from the room
/// (looking along -normal).
fn order_corners(
    corners: [Point3<f64>; 4],
    normal: &Vector3<f64>,
    up: &Vector3<f64>,
) -> [Point3<f64>; 4] {
    let right = (-normal).cross(up);
    let centre = corners.iter().fold(Vector3::zeros(), |a, c| a + c.coords) / 4.0;
    let mut c = corners.to_vec();
    // The two highest are the top pair.
    c.sort_by(|a, b| {
        (b.coords - centre)
            .dot(up)
            .total_cmp(&(a.coords - centre).dot(up))
    });
    let (mut top, mut bottom) = ([c[0], c[1]], [c[2], c[3]]);
    let x = |p: &Point3<f64>| (p.coords - centre).dot(&right);
    top.sort_by(|a, b| x(a).total_cmp(&x(b)));
    bottom.sort_by(|a, b| x(a).total_cmp(&x(b)));
    [top[0], top[1], bottom[1], bottom[0]]
}

fn hinge_for(
    kind: ArticulationKind,
    corners: &[Point3<f64>; 4],
) -> Option<(Point3<f64>, Point3<f64>)> {
    match kind {
        ArticulationKind::LeftHinged => Some((corners[3], corners[0])),
        ArticulationKind::RightHinged => Some((corners[2], corners[1])),
        _ => None,
    }
}

/// The segment of the line along `up` through the midpoint of `a`-`b`, as long as `a`-`b`
/// reaches along it, and pointing the same way.
fn plumb_through(
    a: &Point3<f64>,
    b: &Point3<f64>,
    up: &Vector3<f64>,
) -> (Point3<f64>, Point3<f64>) {
    let mid = Point3::from((a.coords + b.coords) / 2.0);
    let half = up * ((b - a).dot(up) / 2.0);
    (mid - half, mid + half)
}

fn distance_to_line(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let d = (b - a).normalize();
    let v = p - a;
    (v - d * v.dot(&d)).norm()
}

fn articulation(
    kind: ArticulationKind,
    detection: &Detection,
    handle: Point3<f64>,
    normal: Unit<Vector3<f64>>,
    axis: Option<(Point3<f64>, Point3<f64>)>,
    radius: Option<f64>,
) -> Articulation {
    Articulation {
        frame: "camera_color_optical_frame".into(),
        kind,
        handle_position: handle,
        handle_orientation: detection.handle_orientation,
        surface_normal: normal,
        hinge_axis: axis.map(|(bottom, top)| HingeAxis {
            point: bottom,
            direction: Unit::new_normalize(top - bottom),
        }),
        radius,
    }
}

/// How far the bar's readings spread below the highest (m): the sensor's noise at a
/// couple of metres, less than a bar's stand-off.
const BAR_SURFACE_BAND_M: f64 = 0.015;

/// The visible surface's height above the face from the heights of the pixels at a handle's
/// keypoint: the median of those within [`BAR_SURFACE_BAND_M`] of the highest (its 90th
/// percentile, so that one stray reading does not lead). Panel pixels beside a thin bar and
/// flying pixels between bar and panel (the stereo window straddling the edge) lie below it
/// and are left out; a plain median was pulled toward the panel by them.
fn bar_surface_height(heights: &[f64]) -> Option<f64> {
    let top = quantile(heights, 0.9)?;
    let near_top: Vec<f64> = heights
        .iter()
        .copied()
        .filter(|h| *h >= top - BAR_SURFACE_BAND_M)
        .collect();
    quantile(&near_top, 0.5)
}

/// Ours: a RANSAC plane, the quadrilateral's corners on it, the handle from its own depth (see
/// the module docs). `frames` are one or more aligned depth images (mm).
pub fn lift_plane_quad(
    frames: &[&[u16]],
    k: &CameraIntrinsics,
    detection: &Detection,
    settings: &LiftSettings,
) -> Result<Lifted> {
    let (w, h, bounds) = check_inputs(frames, k, detection)?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let points = mask_points(
        frames,
        k,
        &detection.mask,
        bounds,
        settings.max_points,
        &mut rng,
    )?;
    let plane = plane::ransac(
        &points,
        settings.plane_threshold,
        settings.ransac_iterations,
        &mut rng,
    )
    .ok_or_else(|| Error::invalid("depth", "the points inside the mask do not span a plane"))?;
    let centroid = Point3::from(
        points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64,
    );
    let normal = upright_normal(&plane, settings.up_camera.as_ref(), &centroid);
    let up = ordering_up(settings.up_camera.as_ref(), &normal);
    // Re-anchor the (now upright) plane on the RANSAC inliers' centroid.
    let inliers: Vec<&Point3<f64>> = points
        .iter()
        .filter(|p| plane.distance(p).abs() < settings.plane_threshold)
        .collect();
    let anchor =
        inliers.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / inliers.len().max(1) as f64;
    let face = Plane {
        normal,
        offset: normal.dot(&anchor),
    };
    let quad = crate::quad::quad_largest_on_hull_within(&detection.mask, w, h, bounds)
        .ok_or_else(|| Error::invalid("detection mask", "too small to have four corners"))?;
    let mut lifted = [Point3::origin(); 4];
    for (c, px) in lifted.iter_mut().zip(quad.iter()) {
        *c = face.intersect_ray(&ray(k, px[0], px[1])).ok_or_else(|| {
            Error::invalid("detection mask", "a corner's ray misses the front's plane")
        })?;
    }
    let corners = order_corners(lifted, &normal, &up);
    // The handle: its own depth pixels right at the keypoint (a 5 px disc, which a bar fills at
    // these distances). Their height above the face is read from the highest of them
    // ([`bar_surface_height`]): the disc also holds panel pixels beside a thin bar and flying
    // pixels between bar and panel. The grip axis lies a bar's radius behind the visible
    // surface.
    let [hu, hv] = detection.handle_px;
    let mut heights: Vec<f64> = Vec::new();
    let r = 2i64;
    for dv in -r..=r {
        for du in -r..=r {
            let (u, v) = (hu.round() as i64 + du, hv.round() as i64 + dv);
            if u < 0 || v < 0 || u >= w as i64 || v >= h as i64 || du * du + dv * dv > r * r {
                continue;
            }
            if let Some(z) = depth_at(frames, v as usize * w + u as usize) {
                heights.push(face.distance(&Point3::from(ray(k, u as f64, v as f64) * z)));
            }
        }
    }
    let measured = (heights.len() >= 4)
        .then(|| bar_surface_height(&heights))
        .flatten()
        .filter(|h| (0.01..0.1).contains(h));
    let standoff = measured.map_or(TYPICAL_STANDOFF_M, |h| {
        (h - BAR_RADIUS_M).clamp(0.008, 0.09)
    });
    let keypoint_ray = ray(k, hu, hv).normalize();
    let lifted_plane = Plane {
        normal,
        offset: face.offset + standoff,
    };
    let handle = lifted_plane
        .intersect_ray(&keypoint_ray)
        .ok_or_else(|| Error::invalid("detection handle_px", "its ray misses the front's plane"))?;
    // Hinge side: the handle sits near the free edge. Left-to-right position on the front.
    let right = (-normal.into_inner()).cross(&up);
    let left_x = ((corners[0].coords + corners[3].coords) / 2.0).dot(&right);
    let right_x = ((corners[1].coords + corners[2].coords) / 2.0).dot(&right);
    let s = (handle.coords.dot(&right) - left_x) / (right_x - left_x).abs().max(1e-6);
    let mut kind = detection.kind;
    let mut corrected = false;
    if kind == ArticulationKind::LeftHinged && s < 0.3 {
        kind = ArticulationKind::RightHinged;
        corrected = true;
    } else if kind == ArticulationKind::RightHinged && s > 0.7 {
        kind = ArticulationKind::LeftHinged;
        corrected = true;
    }
    // Cabinet hinges are plumb: with gravity known, the axis runs along it through the hinge
    // edge's midpoint, instead of through two corners a few millimetres of depth noise tilt.
    let axis = hinge_for(kind, &corners).map(|(a, b)| match settings.up_camera {
        Some(_) => plumb_through(&a, &b, &up),
        None => (a, b),
    });
    let radius = axis.map(|(a, b)| distance_to_line(&handle, &a, &b));
    Ok(Lifted {
        articulation: articulation(kind, detection, handle, normal, axis, radius),
        corners,
        score: detection.score,
        id: detection.id.clone(),
        hinge_side_corrected: corrected,
    })
}

/// The authors' recipe (see the module docs).
pub fn lift_paper_recipe(
    frames: &[&[u16]],
    k: &CameraIntrinsics,
    detection: &Detection,
    settings: &LiftSettings,
) -> Result<Lifted> {
    let (w, h, bounds) = check_inputs(frames, k, detection)?;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let points = mask_points(frames, k, &detection.mask, bounds, 1000, &mut rng)?;
    let mut plane = plane::fit(&points)
        .ok_or_else(|| Error::invalid("depth", "the points inside the mask do not span a plane"))?;
    for _ in 0..5 {
        let inliers: Vec<Point3<f64>> = points
            .iter()
            .filter(|p| plane.distance(p).abs() < 0.01)
            .copied()
            .collect();
        plane = plane::fit(&inliers).unwrap_or(plane);
    }
    let centroid = Point3::from(
        points.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / points.len() as f64,
    );
    let normal = upright_normal(&plane, settings.up_camera.as_ref(), &centroid);
    let up = ordering_up(settings.up_camera.as_ref(), &normal);
    let at_pixel = |px: Px| -> Option<Point3<f64>> {
        let (u, v) = (
            px[0].round().clamp(0.0, w as f64 - 1.0),
            px[1].round().clamp(0.0, h as f64 - 1.0),
        );
        depth_at(frames, v as usize * w + u as usize).map(|z| Point3::from(ray(k, u, v) * z))
    };
    let quad = quad_paper_recipe(&detection.mask, w, h)
        .ok_or_else(|| Error::invalid("detection mask", "too small to have four corners"))?;
    // Depth read at the corner pixels; a missing reading leaves the corner on the plane's ray
    // (the authors' code would fail there; this keeps the comparison running).
    let mut lifted = [Point3::origin(); 4];
    for (c, px) in lifted.iter_mut().zip(quad.iter()) {
        *c = at_pixel(*px)
            .or_else(|| plane.intersect_ray(&ray(k, px[0], px[1])))
            .ok_or_else(|| Error::invalid("detection mask", "a corner has no depth"))?;
    }
    let corners = order_corners(lifted, &normal, &up);
    let handle = at_pixel(detection.handle_px)
        .or_else(|| plane.intersect_ray(&ray(k, detection.handle_px[0], detection.handle_px[1])))
        .ok_or_else(|| Error::invalid("detection handle_px", "no depth at the keypoint"))?;
    let axis = hinge_for(detection.kind, &corners);
    let radius = axis.map(|(a, b)| {
        let mid = (a.coords + b.coords) / 2.0;
        let d = handle.coords - mid;
        (d - up * d.dot(&up)).norm()
    });
    Ok(Lifted {
        articulation: articulation(detection.kind, detection, handle, normal, axis, radius),
        corners,
        score: detection.score,
        id: detection.id.clone(),
        hinge_side_corrected: false,
    })
}

//! The robot's own map: what the depth camera has seen, as occupied voxels in the odometry frame,
//! turned into the boxes the planner checks against.
//!
//! Each look's depth pixels (every `stride_px`-th, out to `max_range_m`) are lifted with the
//! camera's pose in the odometry frame (`odom_from_camera`: odometry times the head's forward
//! kinematics, what a robot knows) and counted into cubes of `voxel_m`. Points on the floor and
//! inside the robot's own body (spheres the caller gives) are not obstacles. A voxel counts once
//! `min_hits` points fell in it, so a lone flying pixel does not block the arm.
//!
//! Looks taken after a drive carry the odometry's drift. Rather than trust an old voxel against a
//! new look, each look re-registers the map where it sees: an old voxel in front of what the new
//! depth reads along that pixel's ray (by more than `carve_m`) was looked through, so it goes;
//! what the new look sees is added. Old voxels out of view stay.
//!
//! ```text
//!   camera ----ray----> [old voxel]  ......  surface seen now (depth d)
//!                         depth < d - carve_m: seen through, removed
//! ```
//!
//! For the planner ([`WorldMap::primitives_in`]) occupied voxels within a radius of the base are
//! merged into few boxes: runs up each column, then equal runs side by side along x. The target
//! front (its quadrilateral and handle from the look) becomes a panel `target` with a handle
//! `target/handle`, and every voxel on it is named `target/...`, so the planner swings them with
//! the front; everything else is `map/...` and stays put. Space never seen is free to the planner:
//! the head looks where the arm will go, and what it did not see is a risk this map does not
//! remove (the README says so).
//!
//! Not for: localisation (the map never corrects odometry), moving objects other than the target,
//! or anything the simulator knows and the camera did not see.

use std::collections::{BTreeMap, HashMap};

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

use ajar_core::{CameraIntrinsics, Error, Primitive, Result, Shape, PERCEIVED_TARGET};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::lift::MAX_VALID_DEPTH_MM;
use crate::plane::{ransac, Plane};

/// How the map is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapSettings {
    /// Voxel edge (m).
    pub voxel_m: f64,
    /// Every this many pixels along each image axis is lifted.
    pub stride_px: usize,
    /// Depth beyond which a reading is not mapped (m): a D435's error grows with the square of
    /// the distance (about 2.5 cm at 3.5 m).
    pub max_range_m: f64,
    /// Points this close above the floor are floor, not obstacles (m).
    pub floor_m: f64,
    /// Where a look searches for the floor: points below this odometry height (m). The floor is
    /// the plane fitted to them (a head calibrated a degree off tilts the floor it sees by 3 cm
    /// at 2 m), or odometry z = 0 when they hold no level plane.
    pub floor_search_m: f64,
    /// Points a voxel needs before it is an obstacle.
    pub min_hits: u32,
    /// How far in front of a new reading an old voxel must lie to be seen through (m).
    pub carve_m: f64,
    /// How far off the camera may point from where the joint state says (rad): the robot's
    /// own body spheres grow by their range times this. The camera sees its arm through the
    /// head's true pose, the body is placed from the believed one, so under a head calibrated
    /// off by a few degrees a gripper 0.8 m away reads several centimetres from where it is
    /// modelled (and entered the map as an obstacle beside the arm: cli_ros, seed 8).
    pub body_pointing_margin_rad: f64,
}

impl Default for MapSettings {
    fn default() -> Self {
        MapSettings {
            voxel_m: 0.04,
            stride_px: 3,
            max_range_m: 3.5,
            floor_m: 0.05,
            floor_search_m: 0.25,
            min_hits: 2,
            carve_m: 0.08,
            // The simulator's head offsets are up to 3 degrees on pan and tilt, plus the
            // camera mount's: 5 degrees covers both.
            body_pointing_margin_rad: 5f64.to_radians(),
        }
    }
}

/// A neighbour this much nearer or farther (a fraction of the depth, at least
/// [`EDGE_JUMP_MIN_M`]) puts a reading on a depth edge.
const EDGE_JUMP_FRACTION: f64 = 0.03;
/// The least depth jump to a neighbour that makes an edge (m).
const EDGE_JUMP_MIN_M: f64 = 0.03;

/// The target front as one look saw it (base frame at the time of planning).
#[derive(Debug, Clone, PartialEq)]
pub struct SeenFront {
    /// Corners: top-left, top-right, bottom-right, bottom-left as seen from the room.
    pub corners: [Point3<f64>; 4],
    /// Outward normal (toward the room).
    pub surface_normal: Vector3<f64>,
    /// The grasp point on the handle.
    pub handle: Point3<f64>,
}

/// What one [`WorldMap::integrate`] did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MapUpdate {
    /// Points counted into voxels.
    pub points: usize,
    /// Points left out as the robot's own body.
    pub on_robot: usize,
    /// Old voxels removed as seen through.
    pub carved: usize,
    /// Voxels held after the update.
    pub voxels: usize,
}

/// Occupied voxels in the odometry frame, with hit counts.
#[derive(Debug, Clone)]
pub struct WorldMap {
    settings: MapSettings,
    hits: HashMap<[i32; 3], u32>,
    looks: usize,
}

/// A sphere of the robot's own body (odometry frame).
pub type BodySphere = (Point3<f64>, f64);

impl WorldMap {
    /// An empty map.
    pub fn new(settings: MapSettings) -> WorldMap {
        WorldMap {
            settings,
            hits: HashMap::new(),
            looks: 0,
        }
    }

    /// Looks integrated so far.
    pub fn looks(&self) -> usize {
        self.looks
    }

    /// Voxels that count as obstacles.
    pub fn occupied(&self) -> usize {
        self.hits
            .values()
            .filter(|&&n| n >= self.settings.min_hits)
            .count()
    }

    fn key(&self, p: &Point3<f64>) -> [i32; 3] {
        let s = self.settings.voxel_m;
        [
            (p.x / s).floor() as i32,
            (p.y / s).floor() as i32,
            (p.z / s).floor() as i32,
        ]
    }

    /// Adds one look: `depth_mm` (row-major, 0 = no reading) taken by a camera with intrinsics
    /// `k` at `odom_from_camera`; points inside `body` (the robot's own spheres, grown by
    /// [`MapSettings::body_pointing_margin_rad`] at their range) are left out.
    pub fn integrate(
        &mut self,
        depth_mm: &[u16],
        k: &CameraIntrinsics,
        odom_from_camera: &Isometry3<f64>,
        body: &[BodySphere],
    ) -> Result<MapUpdate> {
        let (w, h) = (k.width as usize, k.height as usize);
        if depth_mm.len() != w * h {
            return Err(Error::invalid(
                "depth image for the map",
                format!("{} values for a {w}x{h} image", depth_mm.len()),
            ));
        }
        let depth_m = |u: usize, v: usize| {
            let d = depth_mm[v * w + u];
            (d > 0 && d <= MAX_VALID_DEPTH_MM).then(|| d as f64 / 1000.0)
        };
        let mut update = MapUpdate {
            carved: self.carve(k, odom_from_camera, &depth_m),
            ..MapUpdate::default()
        };
        let s = self.settings;
        let stride = s.stride_px.max(1);
        let mut points = Vec::with_capacity((w / stride + 1) * (h / stride + 1));
        // A reading across a depth edge from its neighbours may be a flying pixel (the stereo
        // window straddled the edge and read in between): left out, with the true edge pixels
        // beside it, which the neighbouring surfaces' own readings cover.
        let on_edge = |u: usize, v: usize, z: f64| {
            let jump = (EDGE_JUMP_FRACTION * z).max(EDGE_JUMP_MIN_M);
            [
                (u + 1 < w).then(|| (u + 1, v)),
                u.checked_sub(1).map(|x| (x, v)),
                (v + 1 < h).then(|| (u, v + 1)),
                v.checked_sub(1).map(|y| (u, y)),
            ]
            .into_iter()
            .flatten()
            .any(|(x, y)| depth_m(x, y).is_some_and(|zn| (zn - z).abs() > jump))
        };
        for v in (0..h).step_by(stride) {
            for u in (0..w).step_by(stride) {
                if let Some(z) = depth_m(u, v)
                    .filter(|z| *z <= s.max_range_m)
                    .filter(|z| !on_edge(u, v, *z))
                {
                    points.push(odom_from_camera * k.unproject(u as f64 + 0.5, v as f64 + 0.5, z));
                }
            }
        }
        let floor = self.floor_plane(&points);
        let camera = odom_from_camera.translation.vector;
        let pointing = s.body_pointing_margin_rad.tan();
        let body: Vec<BodySphere> = body
            .iter()
            .map(|(c, r)| (*c, r + (c.coords - camera).norm() * pointing))
            .collect();
        for p in points {
            if floor.distance(&p) < s.floor_m {
                continue;
            }
            if body.iter().any(|(c, r)| (p - c).norm_squared() < r * r) {
                update.on_robot += 1;
                continue;
            }
            let key = self.key(&p);
            *self.hits.entry(key).or_default() += 1;
            update.points += 1;
        }
        self.looks += 1;
        update.voxels = self.hits.len();
        Ok(update)
    }

    /// The floor in this look: the level plane (within 10 degrees) most low points lie on, with
    /// its normal up; odometry z = 0 when there is none.
    fn floor_plane(&self, points: &[Point3<f64>]) -> Plane {
        let level = Plane {
            normal: Vector3::z_axis(),
            offset: 0.0,
        };
        let low: Vec<Point3<f64>> = points
            .iter()
            .filter(|p| p.z < self.settings.floor_search_m)
            .step_by(1 + points.len() / 20_000)
            .copied()
            .collect();
        if low.len() < 100 {
            return level;
        }
        // Seeded by the look's number: a map is built the same way every run.
        let mut rng = ChaCha8Rng::seed_from_u64(self.looks as u64);
        let Some(mut plane) = ransac(&low, 0.02, 60, &mut rng) else {
            return level;
        };
        if plane.normal.z < 0.0 {
            plane = Plane {
                normal: -plane.normal,
                offset: -plane.offset,
            };
        }
        let support = low
            .iter()
            .filter(|p| plane.distance(p).abs() < 0.02)
            .count();
        if plane.normal.z < 10f64.to_radians().cos() || support * 3 < low.len() {
            return level;
        }
        plane
    }

    /// Removes the voxels this look sees through (the nearest reading in a small window around
    /// the voxel's pixel lies beyond it by more than `carve_m`); returns how many went.
    fn carve(
        &mut self,
        k: &CameraIntrinsics,
        odom_from_camera: &Isometry3<f64>,
        depth_m: &dyn Fn(usize, usize) -> Option<f64>,
    ) -> usize {
        let camera_from_odom = odom_from_camera.inverse();
        let (w, h) = (k.width as i64, k.height as i64);
        let carve_m = self.settings.carve_m;
        let max_range = self.settings.max_range_m;
        let voxel_m = self.settings.voxel_m;
        let before = self.hits.len();
        self.hits.retain(|key, _| {
            let p = camera_from_odom * voxel_centre(key, voxel_m);
            if p.z < 0.2 || p.z > max_range {
                return true;
            }
            let Some(px) = k.project(&p) else {
                return true;
            };
            let (u, v) = (px.x.floor() as i64, px.y.floor() as i64);
            if u < 1 || v < 1 || u >= w - 1 || v >= h - 1 {
                return true;
            }
            // The nearest reading around the pixel: an edge's near side keeps the voxel.
            let mut nearest = f64::INFINITY;
            for dv in -1..=1 {
                for du in -1..=1 {
                    if let Some(d) = depth_m((u + du) as usize, (v + dv) as usize) {
                        nearest = nearest.min(d);
                    }
                }
            }
            !(nearest.is_finite() && nearest > p.z + carve_m)
        });
        before - self.hits.len()
    }

    /// The planning scene: occupied voxels within `radius_m` (horizontally) of the base, as
    /// merged boxes in the base frame (`base_from_odom` is the inverse of the odometry pose),
    /// with the target front's voxels, panel and handle named `target...` when it is given.
    pub fn primitives_in(
        &self,
        base_from_odom: &Isometry3<f64>,
        radius_m: f64,
        target: Option<&SeenFront>,
    ) -> Vec<Primitive> {
        let s = self.settings.voxel_m;
        let odom_from_base = base_from_odom.inverse();
        let base_in_odom = odom_from_base.translation.vector;
        let panel = target.map(|t| TargetSlab::new(t, &odom_from_base, s));
        // Columns of occupied voxels, split into the target's and the rest.
        let mut columns: [BTreeMap<(i32, i32), Vec<i32>>; 2] = [BTreeMap::new(), BTreeMap::new()];
        for (key, &n) in &self.hits {
            if n < self.settings.min_hits {
                continue;
            }
            let c = voxel_centre(key, s);
            if (c.x - base_in_odom.x).hypot(c.y - base_in_odom.y) > radius_m {
                continue;
            }
            let on_target = panel.as_ref().is_some_and(|p| p.contains(&c));
            columns[usize::from(on_target)]
                .entry((key[1], key[0]))
                .or_default()
                .push(key[2]);
        }
        let mut out = Vec::new();
        for (which, name) in [(0, "map"), (1, PERCEIVED_TARGET)] {
            for (n, b) in merge_boxes(&mut columns[which]).into_iter().enumerate() {
                let lo = Vector3::new(b.x0 as f64, b.y0 as f64, b.z0 as f64) * s;
                let hi = Vector3::new((b.x1 + 1) as f64, (b.y1 + 1) as f64, (b.z1 + 1) as f64) * s;
                out.push(Primitive {
                    name: format!("{name}/{n}"),
                    shape: Shape::Box {
                        half_extents: (hi - lo) / 2.0,
                    },
                    frame_from_shape: base_from_odom
                        * Isometry3::from_parts(
                            Translation3::from((lo + hi) / 2.0),
                            UnitQuaternion::identity(),
                        ),
                });
            }
        }
        if let Some(t) = target {
            out.extend(target_primitives(t));
        }
        out
    }
}

/// The centre of voxel `key` of edge `voxel_m`.
fn voxel_centre(key: &[i32; 3], voxel_m: f64) -> Point3<f64> {
    Point3::new(
        (key[0] as f64 + 0.5) * voxel_m,
        (key[1] as f64 + 0.5) * voxel_m,
        (key[2] as f64 + 0.5) * voxel_m,
    )
}

/// A merged box of voxels, `x0..=x1`, `y0..=y1`, `z0..=z1`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct VoxelBox {
    x0: i32,
    x1: i32,
    y0: i32,
    y1: i32,
    z0: i32,
    z1: i32,
}

/// Consecutive integers in `values` (sorted here) as inclusive ranges.
fn ranges(values: &mut [i32]) -> Vec<(i32, i32)> {
    values.sort_unstable();
    let mut out: Vec<(i32, i32)> = Vec::new();
    for &v in values.iter() {
        match out.last_mut() {
            Some((_, last)) if v == *last + 1 => *last = v,
            Some((_, last)) if v == *last => {}
            _ => out.push((v, v)),
        }
    }
    out
}

/// Runs up each column (keyed (y, x)); equal runs at consecutive x merged into strips; equal
/// strips at consecutive y merged into boxes. A wall along either axis becomes a few boxes.
fn merge_boxes(columns: &mut BTreeMap<(i32, i32), Vec<i32>>) -> Vec<VoxelBox> {
    let mut runs: BTreeMap<(i32, i32, i32), Vec<i32>> = BTreeMap::new();
    for (&(y, x), zs) in columns.iter_mut() {
        for (z0, z1) in ranges(zs) {
            runs.entry((y, z0, z1)).or_default().push(x);
        }
    }
    let mut strips: BTreeMap<(i32, i32, i32, i32), Vec<i32>> = BTreeMap::new();
    for ((y, z0, z1), mut xs) in runs {
        for (x0, x1) in ranges(&mut xs) {
            strips.entry((x0, x1, z0, z1)).or_default().push(y);
        }
    }
    let mut out = Vec::new();
    for ((x0, x1, z0, z1), mut ys) in strips {
        for (y0, y1) in ranges(&mut ys) {
            out.push(VoxelBox {
                x0,
                x1,
                y0,
                y1,
                z0,
                z1,
            });
        }
    }
    out
}

/// The region of the target front in the odometry frame: within the quadrilateral (grown by a
/// voxel) and from a voxel behind its face to the handle's reach in front of it.
struct TargetSlab {
    origin: Point3<f64>,
    across: Vector3<f64>,
    up: Vector3<f64>,
    normal: Vector3<f64>,
    half: (f64, f64),
    depth: (f64, f64),
}

impl TargetSlab {
    fn new(t: &SeenFront, odom_from_base: &Isometry3<f64>, voxel_m: f64) -> TargetSlab {
        let c = t.corners.map(|p| odom_from_base * p);
        let origin = Point3::from((c[0].coords + c[1].coords + c[2].coords + c[3].coords) / 4.0);
        let across_v = (c[1] - c[0]) + (c[2] - c[3]);
        let up_v = (c[0] - c[3]) + (c[1] - c[2]);
        let normal = odom_from_base * t.surface_normal.normalize();
        let across = across_v.normalize();
        let up = (up_v - normal * up_v.dot(&normal)).normalize();
        let handle_out = (odom_from_base * t.handle - origin).dot(&normal).max(0.0);
        TargetSlab {
            origin,
            across,
            up,
            normal,
            half: (across_v.norm() / 4.0 + voxel_m, up_v.norm() / 4.0 + voxel_m),
            depth: (-1.5 * voxel_m, handle_out + 1.5 * voxel_m),
        }
    }

    fn contains(&self, p: &Point3<f64>) -> bool {
        let r = p - self.origin;
        let d = r.dot(&self.normal);
        r.dot(&self.across).abs() <= self.half.0
            && r.dot(&self.up).abs() <= self.half.1
            && (self.depth.0..=self.depth.1).contains(&d)
    }
}

/// The front's panel (2 cm thick, behind its face) and a handle box at the grasp point, in the
/// frame the corners are in.
fn target_primitives(t: &SeenFront) -> Vec<Primitive> {
    let c = &t.corners;
    let centre = Point3::from((c[0].coords + c[1].coords + c[2].coords + c[3].coords) / 4.0);
    let across_v = ((c[1] - c[0]) + (c[2] - c[3])) / 2.0;
    let up_v = ((c[0] - c[3]) + (c[1] - c[2])) / 2.0;
    let normal = t.surface_normal.normalize();
    let across = across_v.normalize();
    let up = normal.cross(&across).normalize();
    let panel_thickness = 0.02;
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
        across, up, normal,
    ]));
    let panel = Primitive {
        name: PERCEIVED_TARGET.into(),
        shape: Shape::Box {
            half_extents: Vector3::new(
                (across_v.norm() / 2.0).max(0.01),
                (up_v.norm() / 2.0).max(0.01),
                panel_thickness / 2.0,
            ),
        },
        frame_from_shape: Isometry3::from_parts(
            Translation3::from(centre.coords - normal * (panel_thickness / 2.0)),
            rotation,
        ),
    };
    let handle = Primitive {
        name: format!("{PERCEIVED_TARGET}/handle"),
        shape: Shape::Box {
            half_extents: Vector3::repeat(0.01),
        },
        frame_from_shape: Isometry3::from_parts(Translation3::from(t.handle.coords), rotation),
    };
    vec![panel, handle]
}

#[cfg(test)]
mod tests {
    use super::*;
    use ajar_core::distance_to_point;

    /// Every pixel lifted: the test images are small.
    fn settings() -> MapSettings {
        MapSettings {
            stride_px: 1,
            ..MapSettings::default()
        }
    }

    fn camera() -> CameraIntrinsics {
        CameraIntrinsics {
            width: 160,
            height: 120,
            fx: 120.0,
            fy: 120.0,
            cx: 80.0,
            cy: 60.0,
            distortion: vec![],
            distortion_model: Default::default(),
        }
    }

    /// A camera 1 m up looking along odometry +x (optical z forward, x right, y down).
    fn odom_from_camera(x: f64) -> Isometry3<f64> {
        let rotation =
            Rotation3::from_basis_unchecked(&[-Vector3::y(), -Vector3::z(), Vector3::x()]);
        Isometry3::from_parts(
            Translation3::new(x, 0.0, 1.0),
            UnitQuaternion::from_rotation_matrix(&rotation),
        )
    }

    /// Depth of a wall at odometry x = `wall_x`, seen from `camera_x`.
    fn wall(wall_x: f64, camera_x: f64) -> Vec<u16> {
        vec![((wall_x - camera_x) * 1000.0) as u16; 160 * 120]
    }

    #[test]
    fn a_wall_seen_becomes_few_boxes_on_the_wall() {
        let mut map = WorldMap::new(settings());
        let update = map
            .integrate(&wall(2.02, 0.0), &camera(), &odom_from_camera(0.0), &[])
            .unwrap();
        assert!(update.points > 1000, "{update:?}");
        let boxes = map.primitives_in(&Isometry3::identity(), 3.0, None);
        assert!(
            !boxes.is_empty() && boxes.len() < 60,
            "{} boxes",
            boxes.len()
        );
        // On the wall: a point on it is inside a box; a point 10 cm in front is clear.
        let on = Point3::new(2.01, 0.1, 1.2);
        let near = boxes
            .iter()
            .map(|b| distance_to_point(&b.shape, &b.frame_from_shape, &on).0)
            .fold(f64::INFINITY, f64::min);
        assert!(near <= 0.0, "{near}");
        let before = Point3::new(1.88, 0.1, 1.2);
        assert!(boxes
            .iter()
            .all(|b| distance_to_point(&b.shape, &b.frame_from_shape, &before).0 > 0.05));
    }

    #[test]
    fn a_later_look_removes_what_it_sees_through_and_the_floor_and_body_are_no_obstacles() {
        let mut map = WorldMap::new(settings());
        map.integrate(&wall(2.02, 0.0), &camera(), &odom_from_camera(0.0), &[])
            .unwrap();
        let first = map.occupied();
        // The wall was really 30 cm further: the new look sees through the old voxels.
        let update = map
            .integrate(&wall(2.3, 0.0), &camera(), &odom_from_camera(0.0), &[])
            .unwrap();
        assert!(update.carved >= first * 9 / 10, "{update:?} of {first}");
        let boxes = map.primitives_in(&Isometry3::identity(), 3.0, None);
        let old = Point3::new(2.01, 0.0, 1.0);
        assert!(boxes
            .iter()
            .all(|b| distance_to_point(&b.shape, &b.frame_from_shape, &old).0 > 0.1));
        // A body sphere over the whole view: nothing is added.
        let mut empty = WorldMap::new(settings());
        let u = empty
            .integrate(
                &wall(2.0, 0.0),
                &camera(),
                &odom_from_camera(0.0),
                &[(Point3::new(2.0, 0.0, 1.0), 5.0)],
            )
            .unwrap();
        assert_eq!((u.points, empty.occupied()), (0, 0));
        assert!(u.on_robot > 1000);
        // The floor (a camera looking at z = 0) is not an obstacle.
        let down = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, 1.0),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_basis_unchecked(&[
                -Vector3::y(),
                -Vector3::x(),
                -Vector3::z(),
            ])),
        );
        let mut floor = WorldMap::new(settings());
        floor
            .integrate(&vec![1000; 160 * 120], &camera(), &down, &[])
            .unwrap();
        assert_eq!(floor.occupied(), 0);
    }

    #[test]
    fn the_target_fronts_voxels_move_with_it_and_a_short_depth_image_is_refused() {
        let mut map = WorldMap::new(settings());
        map.integrate(&wall(1.0, 0.0), &camera(), &odom_from_camera(0.0), &[])
            .unwrap();
        let front = SeenFront {
            corners: [
                Point3::new(1.0, 0.2, 1.2),
                Point3::new(1.0, -0.2, 1.2),
                Point3::new(1.0, -0.2, 0.8),
                Point3::new(1.0, 0.2, 0.8),
            ],
            surface_normal: -Vector3::x(),
            handle: Point3::new(0.96, -0.15, 1.0),
        };
        let boxes = map.primitives_in(&Isometry3::identity(), 3.0, Some(&front));
        let named = |prefix: &str| boxes.iter().filter(|b| b.name.starts_with(prefix)).count();
        assert!(named("target/") >= 2, "{}", named("target/"));
        assert!(named("map/") >= 1);
        assert!(boxes.iter().any(|b| b.name == "target"));
        // A voxel in the front's middle is the target's, one far to its side is not.
        let inside = Point3::new(1.0, 0.0, 1.0);
        let owner = boxes
            .iter()
            .filter(|b| !b.name.starts_with("target/handle") && b.name != "target")
            .find(|b| distance_to_point(&b.shape, &b.frame_from_shape, &inside).0 <= 0.0)
            .map(|b| b.name.clone());
        assert!(owner.is_some_and(|n| n.starts_with("target/")));
        let err = map
            .integrate(&[0; 10], &camera(), &odom_from_camera(0.0), &[])
            .unwrap_err();
        assert!(err.to_string().contains("depth image for the map"), "{err}");
    }
}

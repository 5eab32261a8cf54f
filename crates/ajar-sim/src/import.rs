//! Importing articulated objects from URDF (PartNet-Mobility style cabinets, or your own).
//!
//! An object is read as a carcass plus fronts, the form the rest of the simulator works with:
//!
//! * every link that no revolute or prismatic joint moves is part of the carcass, whose bounding
//!   box (at q = 0, in the object's root frame) becomes the unit's box;
//! * every link moved by a revolute or prismatic joint (with the links fixed to it) is a front:
//!   its largest shape is the panel, shapes standing proud of the panel are the handle;
//! * the face the fronts sit on gives the unit's outward normal; a prismatic front is a drawer, a
//!   revolute one a door hinged left, right, top or bottom depending on where its axis lies, and
//!   joint limits are flipped where the file opens toward negative values.
//!
//! Geometry: boxes, cylinders and spheres are used as they are; meshes (OBJ or STL, relative to
//! the URDF's folder) are reduced to their bounding boxes. Imported objects therefore render as
//! boxes, which keeps sizes, positions, joints and dynamics but not the exact shape.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::pose::isometry_from_xyz_rpy;
use ajar_core::{Error, Result};

use crate::scene::*;

/// An axis-aligned box (in the object's root frame).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Aabb {
    lo: Vector3<f64>,
    hi: Vector3<f64>,
}

impl Aabb {
    fn empty() -> Self {
        Self {
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
        }
    }
    fn add(&mut self, p: &Vector3<f64>) {
        self.lo = self.lo.inf(p);
        self.hi = self.hi.sup(p);
    }
    fn merge(&mut self, other: &Aabb) {
        self.lo = self.lo.inf(&other.lo);
        self.hi = self.hi.sup(&other.hi);
    }
    fn is_empty(&self) -> bool {
        self.lo.x > self.hi.x
    }
    fn size(&self) -> Vector3<f64> {
        self.hi - self.lo
    }
    fn centre(&self) -> Vector3<f64> {
        (self.lo + self.hi) / 2.0
    }
}

/// How far a box reaches along the axis direction `n`.
fn outer(b: &Aabb, n: &Vector3<f64>) -> f64 {
    b.lo.dot(n).max(b.hi.dot(n))
}

/// Bounding box of a mesh file's vertices (OBJ `v` lines, ASCII or binary STL).
fn mesh_bounds(path: &Path, scale: Vector3<f64>) -> Result<Aabb> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|e| Error::invalid(&name, format!("cannot read the mesh: {e}")))?;
    let mut bounds = Aabb::empty();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension.as_deref() {
        Some("obj") => {
            let text = String::from_utf8_lossy(&bytes);
            for line in text.lines() {
                let mut words = line.split_whitespace();
                if words.next() != Some("v") {
                    continue;
                }
                let v: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                if v.len() == 3 && v.iter().all(|x| x.is_finite()) {
                    bounds.add(&Vector3::new(v[0], v[1], v[2]).component_mul(&scale));
                }
            }
        }
        Some("stl") => {
            let ascii =
                bytes.starts_with(b"solid") && String::from_utf8_lossy(&bytes).contains("vertex");
            if ascii {
                for line in String::from_utf8_lossy(&bytes).lines() {
                    let mut words = line.split_whitespace();
                    if words.next() != Some("vertex") {
                        continue;
                    }
                    let v: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                    if v.len() == 3 {
                        bounds.add(&Vector3::new(v[0], v[1], v[2]).component_mul(&scale));
                    }
                }
            } else {
                if bytes.len() < 84 {
                    return Err(Error::invalid(name, "binary STL shorter than its header"));
                }
                let count =
                    u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
                if bytes.len() < 84 + count * 50 {
                    return Err(Error::invalid(
                        name,
                        format!("binary STL says {count} triangles but is truncated"),
                    ));
                }
                for t in 0..count {
                    for k in 0..3 {
                        let at = 84 + t * 50 + 12 + k * 12;
                        let f = |o: usize| {
                            f32::from_le_bytes([
                                bytes[at + o],
                                bytes[at + o + 1],
                                bytes[at + o + 2],
                                bytes[at + o + 3],
                            ]) as f64
                        };
                        bounds.add(&Vector3::new(f(0), f(4), f(8)).component_mul(&scale));
                    }
                }
            }
        }
        other => {
            return Err(Error::invalid(
                name,
                format!("mesh type {other:?} is not supported; use OBJ or STL"),
            ))
        }
    }
    if bounds.is_empty() {
        return Err(Error::invalid(name, "the mesh has no vertices"));
    }
    Ok(bounds)
}

/// Bounding boxes (object root frame) of one link's geometry, one per element.
fn link_boxes(
    link: &urdf_rs::Link,
    root_from_link: &Isometry3<f64>,
    folder: &Path,
    source: &str,
) -> Result<Vec<Aabb>> {
    let mut out = Vec::new();
    // Collision geometry when present (what a robot touches), else the visuals.
    let elements: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if !link.collision.is_empty() {
        link.collision
            .iter()
            .map(|c| (&c.origin, &c.geometry))
            .collect()
    } else {
        link.visual
            .iter()
            .map(|v| (&v.origin, &v.geometry))
            .collect()
    };
    for (origin, geometry) in elements {
        let local = match geometry {
            urdf_rs::Geometry::Box { size } => {
                let h = Vector3::from(size.0) / 2.0;
                Aabb { lo: -h, hi: h }
            }
            urdf_rs::Geometry::Cylinder { radius, length }
            | urdf_rs::Geometry::Capsule { radius, length } => {
                let h = Vector3::new(*radius, *radius, length / 2.0);
                Aabb { lo: -h, hi: h }
            }
            urdf_rs::Geometry::Sphere { radius } => Aabb {
                lo: Vector3::repeat(-radius),
                hi: Vector3::repeat(*radius),
            },
            urdf_rs::Geometry::Mesh { filename, scale } => {
                let file = filename.strip_prefix("package://").unwrap_or(filename);
                let path: PathBuf = folder.join(file);
                let scale = scale
                    .as_ref()
                    .map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0));
                mesh_bounds(&path, scale)
                    .map_err(|e| e.within(&format!("{source}: link {:?}", link.name)))?
            }
        };
        let frame = root_from_link * isometry_from_xyz_rpy(origin.xyz.0, origin.rpy.0);
        let mut world = Aabb::empty();
        for corner in 0..8 {
            let pick = |bit: usize, lo: f64, hi: f64| if corner & bit == 0 { lo } else { hi };
            let p = Point3::new(
                pick(1, local.lo.x, local.hi.x),
                pick(2, local.lo.y, local.hi.y),
                pick(4, local.lo.z, local.hi.z),
            );
            world.add(&(frame * p).coords);
        }
        out.push(world);
    }
    Ok(out)
}

/// Reads a URDF object as a [`Unit`] standing at `pose` (its face's bottom centre on the floor
/// plan, facing `pose.yaw`). `id` names the unit and prefixes its fronts.
pub fn import_urdf_unit(path: &Path, id: &str, pose: UnitPose) -> Result<Unit> {
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let tree = ajar_robot::urdf::parse_urdf(&text, &source)?;
    let robot =
        urdf_rs::read_from_string(&text).map_err(|e| Error::invalid(&source, e.to_string()))?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let poses = tree.link_poses(&vec![0.0; tree.dof_count()])?;

    // Which moving joint (if any) each link hangs from.
    let mut mover: Vec<Option<usize>> = vec![None; tree.links().len()];
    for (l, _) in tree.links().iter().enumerate() {
        for j in tree.path_to(l) {
            if tree.joints()[j].kind.is_moving() {
                mover[l] = Some(j);
            }
        }
    }
    let mut carcass = Aabb::empty();
    let mut parts: Vec<(usize, Vec<Aabb>)> = Vec::new();
    for (l, link) in tree.links().iter().enumerate() {
        let Some(urdf_link) = robot.links.iter().find(|u| u.name == link.name) else {
            continue;
        };
        let boxes = link_boxes(urdf_link, &poses[l], folder, &source)?;
        match mover[l] {
            None => boxes.iter().for_each(|b| carcass.merge(b)),
            Some(j) => match parts.iter_mut().find(|(joint, _)| *joint == j) {
                Some((_, list)) => list.extend(boxes),
                None => parts.push((j, boxes)),
            },
        }
    }
    if carcass.is_empty() {
        return Err(Error::invalid(
            &source,
            "no fixed link has geometry to form the carcass",
        ));
    }
    parts.retain(|(_, boxes)| !boxes.is_empty());
    if parts.is_empty() {
        return Err(Error::invalid(
            &source,
            "no revolute or prismatic joint moves a link with geometry",
        ));
    }
    // The face: the horizontal side of the carcass the moving parts stick out of most.
    let faces = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()];
    let outward = faces
        .iter()
        .copied()
        .max_by(|a, b| {
            let score = |n: &Vector3<f64>| {
                parts
                    .iter()
                    .map(|(_, boxes)| {
                        boxes
                            .iter()
                            .map(|b| b.centre().dot(n))
                            .fold(f64::MIN, f64::max)
                    })
                    .sum::<f64>()
                    - carcass.centre().dot(n) * parts.len() as f64
            };
            score(a).total_cmp(&score(b))
        })
        .unwrap_or(Vector3::x());
    // Unit frame: x = outward, z = up, y = z x x (right hand of a viewer facing the unit).
    let right = Vector3::z().cross(&outward);
    let width_extent = |b: &Aabb| {
        let (a, c) = (b.lo.dot(&right), b.hi.dot(&right));
        (a.min(c), a.max(c))
    };
    let (carcass_left, carcass_right) = width_extent(&carcass);
    let width = carcass_right - carcass_left;
    let depth = (carcass.hi - carcass.lo).dot(&outward).abs();
    let height = carcass.size().z;
    let bottom_z = carcass.lo.z;

    let mut fronts = Vec::new();
    for (k, (j, boxes)) in parts.iter().enumerate() {
        let joint = &tree.joints()[*j];
        let urdf_joint = robot.joints.iter().find(|u| u.name == joint.name);
        // The panel: the box with the largest face area seen from the front.
        let face_area = |b: &Aabb| {
            let s = b.size();
            (s.dot(&right)).abs() * s.z
        };
        let panel = boxes
            .iter()
            .copied()
            .max_by(|a, b| face_area(a).total_cmp(&face_area(b)))
            .unwrap_or(boxes[0]);
        let panel_outer = outer(&panel, &outward);
        let thickness = (panel.size().dot(&outward)).abs().max(0.005);
        let (p_left, p_right) = width_extent(&panel);
        let slot_left = (p_left - carcass_left).max(0.0);
        let slot_width = (p_right - p_left).min(width - slot_left).max(0.02);
        let slot_bottom = (panel.lo.z - bottom_z).max(0.0);
        let slot_height = panel.size().z.min(height - slot_bottom).max(0.02);
        // Handle: shapes standing proud of the panel's outer face.
        let proud: Vec<&Aabb> = boxes
            .iter()
            .filter(|b| outer(b, &outward) > panel_outer + 0.005 && **b != panel)
            .collect();
        let handle = proud.iter().fold(None::<Aabb>, |acc, b| {
            let mut merged = acc.unwrap_or_else(Aabb::empty);
            merged.merge(b);
            Some(merged)
        });
        let handle = handle.map(|h| {
            let across = (h.size().dot(&right)).abs();
            let up = h.size().z;
            let proud_by = outer(&h, &outward) - panel_outer;
            let (kind, orientation, length, diameter) = if across.max(up) < 2.5 * across.min(up) {
                (
                    HandleKind::Knob,
                    BarOrientation::Horizontal,
                    across.max(up),
                    across.min(up),
                )
            } else if up > across {
                (
                    HandleKind::Bar,
                    BarOrientation::Vertical,
                    up,
                    across.min(proud_by).max(0.005),
                )
            } else {
                (
                    HandleKind::Bar,
                    BarOrientation::Horizontal,
                    across,
                    up.min(proud_by).max(0.005),
                )
            };
            let centre = h.centre();
            Handle {
                kind,
                orientation,
                length: length.max(0.01),
                diameter: diameter.max(0.005),
                standoff: (proud_by - diameter / 2.0).max(0.005),
                u: ((centre.dot(&right) - p_left) / (p_right - p_left).max(1e-6)).clamp(0.0, 1.0),
                v: ((centre.z - panel.lo.z) / panel.size().z.max(1e-6)).clamp(0.0, 1.0),
                material: Material {
                    kind: MaterialKind::Metal,
                    color: [0.7, 0.7, 0.72],
                },
            }
        });
        // Which way opens: a small positive motion must carry the panel outward.
        let root_from_parent = poses[joint.parent];
        let axis_root = (root_from_parent * joint.origin).rotation * joint.axis.into_inner();
        let axis_point = (root_from_parent * joint.origin).translation.vector;
        let panel_centre = panel.centre();
        let outward_motion = match joint.kind {
            ajar_robot::JointKind::Prismatic => axis_root.dot(&outward),
            _ => axis_root.cross(&(panel_centre - axis_point)).dot(&outward),
        };
        let flip = outward_motion < 0.0;
        let limits = joint.limits.unwrap_or(ajar_robot::PositionLimits {
            lower: 0.0,
            upper: std::f64::consts::FRAC_PI_2,
        });
        let (lower, upper) = if flip {
            (-limits.upper, -limits.lower)
        } else {
            (limits.lower, limits.upper)
        };
        let (lower, upper) = (lower.max(0.0), upper.max(0.0));
        let (kind, hinge, drawer_depth, upper) = match joint.kind {
            ajar_robot::JointKind::Prismatic => {
                let d = (depth - 0.02).max(0.05);
                (FrontKind::Drawer, None, Some(d), upper.min(d))
            }
            _ => {
                let hinge = if axis_root.z.abs() > 0.7 {
                    if (axis_point - panel_centre).dot(&right) < 0.0 {
                        Hinge::Left
                    } else {
                        Hinge::Right
                    }
                } else if axis_point.z > panel_centre.z {
                    Hinge::Top
                } else {
                    Hinge::Bottom
                };
                (
                    FrontKind::Door,
                    Some(hinge),
                    None,
                    upper.min(std::f64::consts::PI),
                )
            }
        };
        let dynamics = urdf_joint.and_then(|u| u.dynamics.clone());
        let mass = robot
            .links
            .iter()
            .find(|u| u.name == tree.links()[joint.child].name)
            .map(|u| u.inertial.mass.value)
            .filter(|m| *m > 0.0)
            .unwrap_or(2.0);
        fronts.push(Front {
            id: format!("{id}/{}_{k}", joint.name),
            kind,
            hinge,
            left: slot_left,
            bottom: slot_bottom,
            width: slot_width,
            height: slot_height,
            gap: 0.002,
            thickness,
            material: Material {
                kind: MaterialKind::Paint,
                color: [0.8, 0.78, 0.72],
            },
            handle,
            joint: FrontJoint {
                lower: 0.0,
                upper: upper.max(lower + 1e-3),
                initial: 0.0,
                damping: dynamics.as_ref().map_or(2.0, |d| d.damping.max(0.0)),
                friction: dynamics.as_ref().map_or(0.5, |d| d.friction.max(0.0)),
                recoil: None,
                mass,
            },
            drawer_depth,
        });
    }
    let unit = Unit {
        id: id.to_string(),
        pose,
        width,
        depth,
        height,
        elevation: bottom_z.max(0.0),
        carcass_material: Material {
            kind: MaterialKind::Wood,
            color: [0.55, 0.4, 0.28],
        },
        plinth: 0.0,
        countertop: None,
        fronts,
    };
    Ok(unit)
}

/// A scene holding one imported object against the wall y = 0 of a plain room.
pub fn scene_with_urdf_object(path: &Path) -> Result<Scene> {
    let id = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("object")
        .to_string();
    let mut unit = import_urdf_unit(
        path,
        &id,
        UnitPose {
            x: 2.0,
            y: 0.0,
            yaw: std::f64::consts::FRAC_PI_2,
        },
    )?;
    unit.pose.y = unit.depth;
    let width = unit.width.max(1.0);
    let scene = Scene {
        schema_version: SCHEMA_VERSION,
        name: format!("imported {id}"),
        environment: Environment::Custom,
        room: Room {
            size: [4.0 + width, 4.5, 2.7],
            floor: FloorType::Tile,
            floor_material: Material {
                kind: MaterialKind::Tile,
                color: [0.75, 0.73, 0.7],
            },
            wall_material: Material {
                kind: MaterialKind::Plaster,
                color: [0.9, 0.9, 0.88],
            },
        },
        lights: vec![
            Light {
                position: [1.5, 2.0, 2.55],
                intensity: 3.5,
                color: [1.0, 0.97, 0.92],
            },
            Light {
                position: [3.0, 3.0, 2.55],
                intensity: 3.0,
                color: [1.0, 0.97, 0.92],
            },
        ],
        units: vec![unit],
        clutter: vec![],
    };
    scene
        .validate()
        .map_err(|e| e.within(&format!("{} as a scene", path.display())))?;
    Ok(scene)
}

//! Importing articulated objects from URDF (PartNet-Mobility style cabinets, or your own).
//!
//! An object is read as a carcass plus fronts, the form the rest of the simulator works with:
//!
//! * every link that no revolute or prismatic joint moves is part of the carcass, whose bounding
//!   box (at q = 0, in the object's root frame) becomes the unit's box;
//! * every link moved by a revolute or prismatic joint (with the links fixed to it) is a front:
//!   its panel and handle are the parts named so where the file names them (PartNet-Mobility's
//!   `drawer_front-5` and `handle-3` visuals, a `door_handle` link), else its largest shape
//!   (the outermost of near-equals: a drawer's back is as large as its front) and the shapes
//!   standing proud of it;
//! * the face the fronts sit on gives the unit's outward normal; a prismatic front sliding along
//!   it is a drawer (one sliding along the face, a sliding door, is refused by name), a revolute
//!   one a door hinged left, right, top or bottom depending on where its axis lies, and joint
//!   limits are flipped where the file opens toward negative values;
//! * `<dynamics>` gives each front's damping and friction; URDF has no spring, so an imported
//!   front has none (the `dir:` suite draws the generator's recoil for it, per room).
//!
//! Two geometries. What the robot touches and plans around: each front's panel, tray and handle
//! as boxes measured from its links' shapes (boxes, cylinders and spheres as they are, meshes
//! (OBJ or STL, relative to the URDF's folder, or `package://` through the ROS package's
//! `package.xml`: see `urdf_files`) by their bounding boxes), and the carcass as boxes computed
//! from its collision geometry's triangles (`collision.rs`: every piece of a decomposition the
//! file gives, voxelised at 2 cm and merged). What the camera sees: every `<visual>` as
//! triangles (`visuals.rs`), in its MTL or `<material>` colour or its MTL texture, else cream
//! paint, metal and wood. A door's mesh is drawn where its panel box is, so the two move
//! together.

use std::path::Path;

use nalgebra::{Isometry3, Vector3};

use ajar_core::{Error, Result};

use super::format::{
    BarOrientation, Front, FrontJoint, FrontKind, Handle, HandleKind, Material, MaterialKind, Unit,
    UnitPose,
};
use super::mesh_file::MeshFiles;
use super::urdf_boxes::{link_boxes, outer, Aabb, LinkPart, PartName};
use super::urdf_files::fill_missing_limit_velocity;

mod collision;
mod opening;
mod placed;
mod visuals;
use opening::{opening, MIN_DOOR_OPENING_RAD, MIN_DRAWER_TRAVEL_M};
pub use placed::{
    scene_with_urdf_object, scene_with_urdf_object_noted, scene_with_urdf_object_with,
    urdf_in_generated_room,
};

/// Which axis of a URDF file points up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    /// +z up (ROS's convention, REP 103).
    #[default]
    Z,
    /// +y up (many mesh exports, PartNet-Mobility's normalised objects): turned +90 degrees
    /// about x, so +y becomes +z.
    Y,
}

/// How a URDF object is read: its up axis and a uniform scale (PartNet-Mobility normalises its
/// objects to about a unit; `scale` gives them their real size). A file may carry its own in a
/// TOML file beside it ([`UrdfImport::beside`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UrdfImport {
    /// The file's up axis.
    pub up: UpAxis,
    /// Every length multiplied by this (0.01 to 100).
    pub scale: f64,
    /// Where the carcass's bottom is mounted above the floor (m, 0 to 2.5: a wall cabinet at
    /// 1.4); `None`: where the file puts it (on the floor for most).
    pub elevation: Option<f64>,
}

impl Default for UrdfImport {
    fn default() -> Self {
        UrdfImport {
            up: UpAxis::Z,
            scale: 1.0,
            elevation: None,
        }
    }
}

impl UrdfImport {
    /// How to read the URDF at `path`: from `NAME.import.toml` beside `NAME.urdf` where there is
    /// one (`up = "y"`, `scale = 0.8`, `elevation = 1.4`; any may be left out), else the default
    /// (z up, scale 1, mounted where the file puts it). So one `dir:` suite runs a folder of
    /// objects in several conventions.
    pub fn beside(path: &Path) -> Result<UrdfImport> {
        let sidecar = path.with_extension("import.toml");
        if !sidecar.is_file() {
            return Ok(UrdfImport::default());
        }
        let name = sidecar.display().to_string();
        let text = ajar_core::read_text(&sidecar, ajar_core::MAX_TEXT_BYTES)?;
        let how: UrdfImport =
            toml::from_str(&text).map_err(|e| Error::invalid(&name, e.to_string()))?;
        how.validate(&name)?;
        Ok(how)
    }

    fn validate(&self, input: &str) -> Result<()> {
        if !self.scale.is_finite() || !(0.01..=100.0).contains(&self.scale) {
            return Err(Error::invalid(
                input,
                format!("scale {} is outside 0.01 to 100", self.scale),
            ));
        }
        if let Some(e) = self
            .elevation
            .filter(|e| !e.is_finite() || !(0.0..=2.5).contains(e))
        {
            return Err(Error::invalid(
                input,
                format!("elevation {e} m is outside 0 to 2.5 m"),
            ));
        }
        Ok(())
    }
}

/// Reads a URDF object as a [`Unit`] standing at `pose` (its face's bottom centre on the floor
/// plan, facing `pose.yaw`). `id` names the unit and prefixes its fronts.
pub fn import_urdf_unit(path: &Path, id: &str, pose: UnitPose) -> Result<Unit> {
    import_urdf_unit_with(path, id, pose, &UrdfImport::default())
}

/// [`import_urdf_unit`] with the file's up axis and scale given.
pub fn import_urdf_unit_with(
    path: &Path,
    id: &str,
    pose: UnitPose,
    how: &UrdfImport,
) -> Result<Unit> {
    import_urdf_unit_noted(path, id, pose, how).map(|(unit, _)| unit)
}

/// [`import_urdf_unit_with`], and what was guessed: each thing the file left to a default (a
/// `continuous` joint's range, a missing `<dynamics>` or mass) or gave beyond what the unit holds
/// (motion past closed, a slide longer than the carcass), one line each.
pub fn import_urdf_unit_noted(
    path: &Path,
    id: &str,
    pose: UnitPose,
    how: &UrdfImport,
) -> Result<(Unit, Vec<String>)> {
    how.validate("--scale and --elevation")?;
    let object = UrdfObject::read(path, how)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let Parts {
        carcass,
        carcass_color,
        moving: parts,
        mut looks,
        looks_unread,
        carcass_shapes,
    } = carcass_and_moving_parts(&object, folder)?;
    let frame = UnitFrame::new(&carcass, outward_face(&carcass, &parts));
    let mut guessed: Vec<String> = looks_unread
        .map(|why| format!("the visuals are not drawn (the object is drawn as its boxes): {why}"))
        .into_iter()
        .collect();
    let mut fronts = Vec::new();
    for (k, (j, boxes)) in parts.iter().enumerate() {
        let front_looks = looks
            .iter()
            .position(|(joint, _)| *joint == Some(*j))
            .map(|at| looks.swap_remove(at).1)
            .unwrap_or_default();
        let (front, notes) = import_front(&object, &frame, (id, k), (*j, boxes), &front_looks)?;
        fronts.push(front);
        guessed.extend(notes);
    }
    let carcass_material = Material {
        kind: MaterialKind::Wood,
        color: carcass_color.unwrap_or([0.55, 0.4, 0.28]),
    };
    // Every link no moving joint moves (a moving link without collision geometry too: it
    // formed no front, so it is drawn with the carcass).
    let carcass_looks: Vec<visuals::VisualPart> =
        looks.into_iter().flat_map(|(_, parts)| parts).collect();
    let unit_owner = visuals::Owner {
        axes: [frame.outward, frame.right, Vector3::z()],
        origin: [
            outer(&carcass, &frame.outward),
            frame.carcass_left + frame.width / 2.0,
            frame.bottom_z,
        ],
    };
    let unit_visuals = visuals::owned_meshes(
        &carcass_looks,
        &unit_owner,
        None,
        (carcass_material, carcass_material),
    )?;
    let carcass_triangles: Vec<_> = carcass_shapes
        .iter()
        .flat_map(|part| part.triangles_in(&unit_owner))
        .collect();
    let collision = collision::carcass_boxes(&carcass_triangles).unwrap_or_else(|| {
        guessed.push(format!(
            "the carcass's collision geometry needs more than {} boxes: it touches as a box \
             of boards",
            collision::MAX_COLLISION_BOXES
        ));
        Vec::new()
    });
    let unit = Unit {
        id: id.to_string(),
        pose,
        width: frame.width,
        depth: frame.depth,
        height: frame.height,
        elevation: how.elevation.unwrap_or(frame.bottom_z.max(0.0)),
        carcass_material,
        plinth: 0.0,
        countertop: None,
        fronts,
        stiles: Vec::new(),
        collision,
        visuals: unit_visuals,
    };
    Ok((unit, guessed))
}

/// A URDF file read twice: as ajar's kinematic tree (link poses, which joints move) and as
/// urdf-rs's model (geometry, dynamics, masses), with every link's pose at q = 0.
struct UrdfObject {
    /// The file, for errors.
    source: String,
    tree: ajar_robot::KinematicTree,
    robot: urdf_rs::Robot,
    /// Every link's pose in the object's root frame at q = 0 (tree order), turned z-up; the
    /// translations are the file's, unscaled.
    poses: Vec<Isometry3<f64>>,
    /// The uniform scale every length is multiplied by.
    scale: f64,
}

impl UrdfObject {
    fn read(path: &Path, how: &UrdfImport) -> Result<UrdfObject> {
        let source = path.display().to_string();
        let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
        // PartNet-Mobility's limits name no velocity, which urdf-rs requires; a cabinet's joint
        // has no motor, so none is lost.
        let (text, _filled) = fill_missing_limit_velocity(&text);
        let tree = ajar_robot::parse_urdf(&text, &source)?;
        let robot =
            urdf_rs::read_from_string(&text).map_err(|e| Error::invalid(&source, e.to_string()))?;
        let up = match how.up {
            UpAxis::Z => Isometry3::identity(),
            UpAxis::Y => Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2),
        };
        let poses = tree
            .link_poses(&vec![0.0; tree.dof_count()])?
            .into_iter()
            .map(|p| up * p)
            .collect();
        Ok(UrdfObject {
            source,
            tree,
            robot,
            poses,
            scale: how.scale,
        })
    }
}

/// Per moving joint (its index in the tree), the boxes of the links it moves, with what their
/// names say.
type MovingParts = Vec<(usize, Vec<LinkPart>)>;

/// What an object is made of: the carcass's box (every link no moving joint moves) and its
/// colour where the file gives one, and the parts each moving joint moves.
struct Parts {
    carcass: Aabb,
    carcass_color: Option<[f64; 3]>,
    moving: MovingParts,
    /// Every link's visuals by the moving joint that moves it (`None`: the carcass's).
    looks: Vec<(Option<usize>, Vec<visuals::VisualPart>)>,
    /// Why the visuals could not be read, if they could not (then `looks` is empty).
    looks_unread: Option<String>,
    /// The carcass links' collision geometry as triangles (root frame).
    carcass_shapes: Vec<visuals::VisualPart>,
}

/// The carcass's bounding box (every link no moving joint moves) and, per moving joint, the boxes
/// of the links it moves (joints in the order their first link appears; none without geometry).
fn carcass_and_moving_parts(object: &UrdfObject, folder: &Path) -> Result<Parts> {
    let (tree, source) = (&object.tree, &object.source);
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
    let mut carcass_color = None;
    let mut parts: MovingParts = Vec::new();
    let mut looks: Vec<(Option<usize>, Vec<visuals::VisualPart>)> = Vec::new();
    let mut looks_unread: Option<String> = None;
    let mut carcass_shapes = Vec::new();
    // Each mesh file and texture is read once, however many elements name it.
    let mut files = MeshFiles::default();
    for (l, link) in tree.links().iter().enumerate() {
        let Some(urdf_link) = object.robot.links.iter().find(|u| u.name == link.name) else {
            continue;
        };
        // Scaled about the root: a uniform scale of the root-frame boxes is exact.
        let materials = &object.robot.materials;
        let boxes: Vec<LinkPart> = link_boxes(
            urdf_link,
            &object.poses[l],
            (folder, source),
            materials,
            &mut files,
        )?
        .into_iter()
        .map(|part| LinkPart {
            aabb: Aabb {
                lo: part.aabb.lo * object.scale,
                hi: part.aabb.hi * object.scale,
            },
            ..part
        })
        .collect();
        // A visual that cannot be read (a broken or missing file) leaves the whole object drawn
        // as its boxes: half an object's meshes would look worse than none. What it touches
        // comes from the collision geometry, which must read.
        if looks_unread.is_none() {
            match visuals::link_visuals(
                urdf_link,
                &object.poses[l],
                object.scale,
                (folder, source),
                materials,
                &mut files,
            ) {
                Ok(seen) => match looks.iter_mut().find(|(joint, _)| *joint == mover[l]) {
                    Some((_, list)) => list.extend(seen),
                    None => looks.push((mover[l], seen)),
                },
                Err(e) => looks_unread = Some(e.to_string()),
            }
        }
        if mover[l].is_none() {
            carcass_shapes.extend(visuals::link_collision_shapes(
                urdf_link,
                &object.poses[l],
                object.scale,
                (folder, source),
                &mut files,
            )?);
        }
        match mover[l] {
            None => boxes.iter().for_each(|part| {
                carcass.merge(&part.aabb);
                carcass_color = carcass_color.or(part.color);
            }),
            Some(j) => match parts.iter_mut().find(|(joint, _)| *joint == j) {
                Some((_, list)) => list.extend(boxes),
                None => parts.push((j, boxes)),
            },
        }
    }
    if carcass.is_empty() {
        return Err(Error::invalid(
            source,
            "no fixed link has geometry to form the carcass",
        ));
    }
    parts.retain(|(_, boxes)| !boxes.is_empty());
    if parts.is_empty() {
        return Err(Error::invalid(
            source,
            "no revolute or prismatic joint moves a link with geometry",
        ));
    }
    if looks_unread.is_some() {
        looks.clear();
    }
    Ok(Parts {
        carcass,
        carcass_color,
        moving: parts,
        looks,
        looks_unread,
        carcass_shapes,
    })
}

/// The face: the horizontal side of the carcass the moving parts stick out of most.
fn outward_face(carcass: &Aabb, parts: &MovingParts) -> Vector3<f64> {
    let faces = [Vector3::x(), -Vector3::x(), Vector3::y(), -Vector3::y()];
    faces
        .iter()
        .copied()
        .max_by(|a, b| {
            let score = |n: &Vector3<f64>| {
                parts
                    .iter()
                    .map(|(_, boxes)| {
                        boxes
                            .iter()
                            .map(|part| part.aabb.centre().dot(n))
                            .fold(f64::MIN, f64::max)
                    })
                    .sum::<f64>()
                    - carcass.centre().dot(n) * parts.len() as f64
            };
            score(a).total_cmp(&score(b))
        })
        .unwrap_or(Vector3::x())
}

/// The unit's frame and size in the object's root frame: x = outward, z = up, y = z x x (the
/// right hand of a viewer facing the unit).
struct UnitFrame {
    outward: Vector3<f64>,
    right: Vector3<f64>,
    /// Where the carcass starts along `right`.
    carcass_left: f64,
    width: f64,
    depth: f64,
    height: f64,
    /// The carcass's bottom (root-frame z).
    bottom_z: f64,
}

impl UnitFrame {
    fn new(carcass: &Aabb, outward: Vector3<f64>) -> UnitFrame {
        let right = Vector3::z().cross(&outward);
        let mut frame = UnitFrame {
            outward,
            right,
            carcass_left: 0.0,
            width: 0.0,
            depth: (carcass.hi - carcass.lo).dot(&outward).abs(),
            height: carcass.size().z,
            bottom_z: carcass.lo.z,
        };
        let (carcass_left, carcass_right) = frame.width_extent(carcass);
        frame.carcass_left = carcass_left;
        frame.width = carcass_right - carcass_left;
        frame
    }

    /// A box's extent along `right`: (from, to).
    fn width_extent(&self, b: &Aabb) -> (f64, f64) {
        let (a, c) = (b.lo.dot(&self.right), b.hi.dot(&self.right));
        (a.min(c), a.max(c))
    }
}

/// A front's panel and its slot on the unit's face. The panel is the box with the largest face
/// seen from the front among those named as a panel (`drawer_front-5`), else among all that
/// are not named a handle; of boxes within 80% of that area, the outermost (a drawer's back is
/// as large as its front).
struct PanelSlot {
    panel: Aabb,
    /// The panel's colour where the file gives one.
    color: Option<[f64; 3]>,
    /// How far the panel's outer face reaches along the outward normal.
    panel_outer: f64,
    thickness: f64,
    /// The panel's extent along the unit's `right`.
    panel_left: f64,
    panel_right: f64,
    left: f64,
    width: f64,
    bottom: f64,
    height: f64,
}

fn panel_slot(frame: &UnitFrame, boxes: &[LinkPart]) -> PanelSlot {
    let face_area = |b: &Aabb| {
        let s = b.size();
        (s.dot(&frame.right)).abs() * s.z
    };
    let named: Vec<LinkPart> = boxes
        .iter()
        .filter(|p| p.name == PartName::Panel)
        .copied()
        .collect();
    let candidates: Vec<LinkPart> = if named.is_empty() {
        let unnamed: Vec<LinkPart> = boxes
            .iter()
            .filter(|p| p.name != PartName::Handle)
            .copied()
            .collect();
        // Every box named a handle: judge them all by geometry.
        if unnamed.is_empty() {
            boxes.to_vec()
        } else {
            unnamed
        }
    } else {
        named
    };
    let largest = candidates
        .iter()
        .map(|p| face_area(&p.aabb))
        .fold(0.0, f64::max);
    let chosen = candidates
        .iter()
        .copied()
        .filter(|p| face_area(&p.aabb) >= 0.8 * largest)
        .max_by(|a, b| outer(&a.aabb, &frame.outward).total_cmp(&outer(&b.aabb, &frame.outward)))
        .unwrap_or(candidates[0]);
    let panel = chosen.aabb;
    let panel_outer = outer(&panel, &frame.outward);
    let thickness = (panel.size().dot(&frame.outward)).abs().max(0.005);
    let (p_left, p_right) = frame.width_extent(&panel);
    let slot_left = (p_left - frame.carcass_left).max(0.0);
    let slot_width = (p_right - p_left).min(frame.width - slot_left).max(0.02);
    let slot_bottom = (panel.lo.z - frame.bottom_z).max(0.0);
    let slot_height = panel.size().z.min(frame.height - slot_bottom).max(0.02);
    PanelSlot {
        panel,
        color: chosen.color,
        panel_outer,
        thickness,
        panel_left: p_left,
        panel_right: p_right,
        left: slot_left,
        width: slot_width,
        bottom: slot_bottom,
        height: slot_height,
    }
}

/// The handle: the shapes named a handle, else those standing proud of the panel's outer face,
/// merged; a knob when about as tall as wide, else a bar along its longer side. `None` when
/// nothing is named or stands proud.
fn front_handle(frame: &UnitFrame, slot: &PanelSlot, boxes: &[LinkPart]) -> Option<Handle> {
    let (right, outward) = (&frame.right, &frame.outward);
    let (panel, panel_outer) = (&slot.panel, slot.panel_outer);
    let (p_left, p_right) = (slot.panel_left, slot.panel_right);
    let named: Vec<&LinkPart> = boxes
        .iter()
        .filter(|p| p.name == PartName::Handle && p.aabb != *panel)
        .collect();
    let proud: Vec<&LinkPart> = if named.is_empty() {
        boxes
            .iter()
            .filter(|p| outer(&p.aabb, outward) > panel_outer + 0.005 && p.aabb != *panel)
            .collect()
    } else {
        named
    };
    let color = proud.iter().find_map(|p| p.color);
    let handle = proud.iter().map(|p| &p.aabb).fold(None::<Aabb>, |acc, b| {
        let mut merged = acc.unwrap_or_else(Aabb::empty);
        merged.merge(b);
        Some(merged)
    });
    handle.map(|h| {
        let across = (h.size().dot(right)).abs();
        let up = h.size().z;
        let proud_by = (outer(&h, outward) - panel_outer).max(0.005);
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
            u: ((centre.dot(right) - p_left) / (p_right - p_left).max(1e-6)).clamp(0.0, 1.0),
            v: ((centre.z - panel.lo.z) / panel.size().z.max(1e-6)).clamp(0.0, 1.0),
            material: Material {
                kind: MaterialKind::Metal,
                color: color.unwrap_or(DEFAULT_HANDLE_MATERIAL.color),
            },
        }
    })
}

/// Front `k` of unit `id`: the links moving joint `j` moves, as boxes, and what they look like.
fn import_front(
    object: &UrdfObject,
    frame: &UnitFrame,
    (id, k): (&str, usize),
    (j, boxes): (usize, &[LinkPart]),
    looks: &[visuals::VisualPart],
) -> Result<(Front, Vec<String>)> {
    let (tree, robot) = (&object.tree, &object.robot);
    let joint = &tree.joints()[j];
    let urdf_joint = robot.joints.iter().find(|u| u.name == joint.name);
    let slot = panel_slot(frame, boxes);
    let handle = front_handle(frame, &slot, boxes);
    let mut opens = opening(object, frame, joint, &slot.panel)?;
    // A front that cannot open is a broken file, not a front: urdf-rs reads a revolute or
    // prismatic joint without <limit> as [0, 0], which would import as a door that opens 0 rad.
    let (least, unit) = match opens.kind {
        FrontKind::Drawer => (MIN_DRAWER_TRAVEL_M, "m"),
        FrontKind::Door => (MIN_DOOR_OPENING_RAD, "rad"),
    };
    if opens.upper < least {
        let file_limits = joint.limits.map_or("none".to_string(), |l| {
            format!("[{}, {}]", l.lower, l.upper)
        });
        return Err(Error::invalid(
            &object.source,
            format!(
                "joint {:?} opens {:.3} {unit} outward, less than the {least} {unit} a front must \
                 (its limits {file_limits}; a joint without <limit> reads as [0, 0])",
                joint.name, opens.upper
            ),
        ));
    }
    let dynamics = urdf_joint.and_then(|u| u.dynamics.clone());
    let mut guessed = std::mem::take(&mut opens.guessed);
    if dynamics.is_none() {
        guessed.push(format!(
            "joint {:?} has no <dynamics>: damping {DEFAULT_DAMPING} and friction \
             {DEFAULT_FRICTION} taken",
            joint.name
        ));
    }
    let child = &tree.links()[joint.child].name;
    let mass = robot
        .links
        .iter()
        .find(|u| u.name == *child)
        .map(|u| u.inertial.mass.value)
        .filter(|m| *m > 0.0);
    if mass.is_none() {
        guessed.push(format!(
            "link {child:?} has no mass: {DEFAULT_FRONT_MASS_KG} kg taken"
        ));
    }
    let mass = mass.unwrap_or(DEFAULT_FRONT_MASS_KG);
    let material = Material {
        kind: MaterialKind::Paint,
        color: slot.color.unwrap_or([0.8, 0.78, 0.72]),
    };
    // Drawn where the scene puts the panel: the middle of its outer face.
    let owner = visuals::Owner {
        axes: [frame.outward, frame.right, Vector3::z()],
        origin: [
            slot.panel_outer,
            frame.carcass_left + slot.left + slot.width / 2.0,
            frame.bottom_z + slot.bottom + slot.height / 2.0,
        ],
    };
    let handle_material = handle.map_or(DEFAULT_HANDLE_MATERIAL, |h| h.material);
    let front_visuals = visuals::owned_meshes(
        looks,
        &owner,
        Some(slot.panel_outer),
        (material, handle_material),
    )?;
    let front = Front {
        id: format!("{id}/{}_{k}", joint.name),
        kind: opens.kind,
        hinge: opens.hinge,
        left: slot.left,
        bottom: slot.bottom,
        width: slot.width,
        height: slot.height,
        gap: 0.002,
        thickness: slot.thickness,
        material,
        handle,
        joint: FrontJoint {
            lower: 0.0,
            upper: opens.upper,
            initial: 0.0,
            damping: dynamics
                .as_ref()
                .map_or(DEFAULT_DAMPING, |d| d.damping.max(0.0)),
            friction: dynamics
                .as_ref()
                .map_or(DEFAULT_FRICTION, |d| d.friction.max(0.0)),
            recoil: None,
            mass,
        },
        drawer_depth: opens.drawer_depth,
        panel: None,
        visuals: front_visuals,
    };
    Ok((front, guessed))
}

/// A front's joint damping when the file gives no `<dynamics>` (N s/m or N m s/rad).
const DEFAULT_DAMPING: f64 = 2.0;
/// A front's joint friction when the file gives no `<dynamics>` (N or N m).
const DEFAULT_FRICTION: f64 = 0.5;
/// A handle's surface when the file gives no colour.
const DEFAULT_HANDLE_MATERIAL: Material = Material {
    kind: MaterialKind::Metal,
    color: [0.7, 0.7, 0.72],
};
/// A front's mass when its link has none (kg).
const DEFAULT_FRONT_MASS_KG: f64 = 2.0;

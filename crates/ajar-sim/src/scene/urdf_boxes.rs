//! A URDF link's geometry as axis-aligned bounding boxes in the object's root frame, for the
//! importer (`import.rs`): boxes, cylinders, capsules and spheres by their extents, meshes (OBJ
//! or STL, relative to the URDF's folder) by their vertices.
//!
//! What it is not: a mesh loader. Only vertex positions are read, and only their bounds kept.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::isometry_from_xyz_rpy;
use ajar_core::{Error, Result};

use super::mesh_file::MeshFiles;

/// An axis-aligned box (in the object's root frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Aabb {
    pub(super) lo: Vector3<f64>,
    pub(super) hi: Vector3<f64>,
}

impl Aabb {
    pub(super) fn empty() -> Self {
        Self {
            lo: Vector3::repeat(f64::INFINITY),
            hi: Vector3::repeat(f64::NEG_INFINITY),
        }
    }
    pub(super) fn add(&mut self, p: &Vector3<f64>) {
        self.lo = self.lo.inf(p);
        self.hi = self.hi.sup(p);
    }
    pub(super) fn merge(&mut self, other: &Aabb) {
        self.lo = self.lo.inf(&other.lo);
        self.hi = self.hi.sup(&other.hi);
    }
    pub(super) fn is_empty(&self) -> bool {
        self.lo.x > self.hi.x
    }
    pub(super) fn size(&self) -> Vector3<f64> {
        self.hi - self.lo
    }
    pub(super) fn centre(&self) -> Vector3<f64> {
        (self.lo + self.hi) / 2.0
    }
}

/// What a part's name says it is. PartNet-Mobility names each visual by its part (`handle-3`,
/// `drawer_front-5`, `drawer_box-4`); ROS files name links (`door_handle`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PartName {
    /// A handle or knob (by the element's name or its link's).
    Handle,
    /// A front's panel (by the element's own name: a link named `door` holds its handle too).
    Panel,
    /// Nothing said: the importer judges by geometry.
    Unnamed,
}

impl PartName {
    pub(super) fn of(element: Option<&str>, link: &str) -> PartName {
        let says = |name: &str, words: &[&str]| {
            let name = name.to_ascii_lowercase();
            words.iter().any(|w| name.contains(w))
        };
        const HANDLE: [&str; 3] = ["handle", "knob", "pull"];
        match element {
            Some(e) if says(e, &HANDLE) => PartName::Handle,
            Some(e) if says(e, &["front", "door", "panel", "lid"]) => PartName::Panel,
            _ if says(link, &HANDLE) => PartName::Handle,
            _ => PartName::Unnamed,
        }
    }
}

/// One geometry element of a link: its box in the object's root frame, what its name says, and
/// its colour where the file gives one (a visual's `<material>`, by value or by name).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LinkPart {
    pub(super) aabb: Aabb,
    pub(super) name: PartName,
    /// Linear RGB, 0 to 1.
    pub(super) color: Option<[f64; 3]>,
}

/// A visual's colour: its material's own, else the file's material of that name.
pub(super) fn visual_color(
    visual: &urdf_rs::Visual,
    materials: &[urdf_rs::Material],
) -> Option<[f64; 3]> {
    let material = visual.material.as_ref()?;
    let color = material.color.as_ref().or_else(|| {
        materials
            .iter()
            .find(|m| m.name == material.name)
            .and_then(|m| m.color.as_ref())
    })?;
    let [r, g, b, _] = *color.rgba;
    [r, g, b]
        .iter()
        .all(|c| c.is_finite())
        .then(|| [r, g, b].map(|c| c.clamp(0.0, 1.0)))
}

/// How far a box reaches along the axis direction `n`.
pub(super) fn outer(b: &Aabb, n: &Vector3<f64>) -> f64 {
    b.lo.dot(n).max(b.hi.dot(n))
}

/// Bounding box of a mesh file's vertices (OBJ, STL or DAE, [`super::mesh_file`]).
fn mesh_bounds(files: &mut MeshFiles, path: &Path, scale: Vector3<f64>) -> Result<Aabb> {
    let mesh = files.mesh(path, scale)?;
    let mut bounds = Aabb::empty();
    mesh.positions.iter().for_each(|p| bounds.add(p));
    Ok(bounds)
}

/// Bounding boxes (object root frame) of one link's geometry, one per element, each with what
/// its name says it is and its colour (`materials`: the file's named ones); mesh files through
/// `files`.
pub(super) fn link_boxes(
    link: &urdf_rs::Link,
    root_from_link: &Isometry3<f64>,
    (folder, source): (&Path, &str),
    materials: &[urdf_rs::Material],
    files: &mut MeshFiles,
) -> Result<Vec<LinkPart>> {
    let mut out = Vec::new();
    // Collision geometry when present (what a robot touches), else the visuals. Unnamed
    // collisions take the names of the visuals they pair with (PartNet-Mobility writes one of
    // each per part, in the same order).
    let paired = link.collision.len() == link.visual.len();
    // An unpaired collision takes the link's first coloured visual's colour.
    let link_color = link.visual.iter().find_map(|v| visual_color(v, materials));
    type Element<'a> = (
        &'a urdf_rs::Pose,
        &'a urdf_rs::Geometry,
        Option<&'a str>,
        Option<[f64; 3]>,
    );
    let elements: Vec<Element> = if !link.collision.is_empty() {
        link.collision
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let visual = paired.then(|| &link.visual[k]);
                let name = visual.and_then(|v| v.name.as_deref());
                let color = visual.and_then(|v| visual_color(v, materials));
                (
                    &c.origin,
                    &c.geometry,
                    c.name.as_deref().or(name),
                    color.or(link_color),
                )
            })
            .collect()
    } else {
        link.visual
            .iter()
            .map(|v| {
                (
                    &v.origin,
                    &v.geometry,
                    v.name.as_deref(),
                    visual_color(v, materials),
                )
            })
            .collect()
    };
    for (origin, geometry, name, color) in elements {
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
                let path: PathBuf =
                    super::urdf_files::resolve_mesh(filename, folder).map_err(|why| {
                        Error::invalid(format!("{source}: link {:?}", link.name), why)
                    })?;
                let scale = scale
                    .as_ref()
                    .map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0));
                mesh_bounds(files, &path, scale)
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
        out.push(LinkPart {
            aabb: world,
            name: PartName::of(name, &link.name),
            color,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn part_names_say_handle_or_panel_in_partnets_and_ros_conventions() {
        let of = PartName::of;
        assert_eq!(of(Some("handle-3"), "link_1"), PartName::Handle);
        assert_eq!(of(Some("drawer_front-5"), "link_1"), PartName::Panel);
        assert_eq!(of(Some("drawer_box-4"), "link_1"), PartName::Unnamed);
        assert_eq!(of(None, "door_handle"), PartName::Handle);
        assert_eq!(of(Some("Knob"), "door"), PartName::Handle);
        // A link named `door` holds the handle too: only an element's name says panel.
        assert_eq!(of(None, "door"), PartName::Unnamed);
    }

    #[test]
    fn a_mesh_that_is_a_device_or_too_long_is_refused_before_reading() {
        let mut files = MeshFiles::default();
        let err =
            mesh_bounds(&mut files, Path::new("/dev/zero"), Vector3::repeat(1.0)).unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{err}");
        let dir = std::env::temp_dir().join(format!("ajar-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.obj");
        std::fs::write(&big, vec![b' '; 2048]).unwrap();
        let err = ajar_core::read_bounded(&big, 1024).unwrap_err();
        assert!(err.to_string().contains("over the limit"), "{err}");
        assert_eq!(ajar_core::read_bounded(&big, 4096).unwrap().len(), 2048);
        let _ = std::fs::remove_dir_all(dir);
    }
}

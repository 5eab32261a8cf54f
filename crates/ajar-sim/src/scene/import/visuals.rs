//! What an imported object looks like: every link's `<visual>` elements as triangles, so that
//! the camera sees the file's own shapes (a round knob, a drawer with a lip, an open shelf)
//! rather than the boxes the importer measures joints and handles with.
//!
//! Each visual becomes one [`VisualMesh`] per material: a mesh file's triangles (OBJ or STL,
//! its MTL colours, see `mesh_file`) or a primitive's (box, cylinder, capsule drawn as a
//! cylinder, sphere). Vertices go from the link's frame to the object's root frame (at q = 0,
//! turned z-up and scaled as the import says), then to the frame the scene draws them in:
//!
//! ```text
//!   carcass links -> the unit frame:  x = outward from the carcass's outer face,
//!                                      y = right along the face from the carcass's middle,
//!                                      z = up from the carcass's bottom
//!   a front's links -> its panel frame at q = 0: the same axes from the middle of the panel's
//!                                      outer face (the joint then moves them with the panel)
//! ```
//!
//! A visual is the handle's (its pixels label the handle) when its name says so, or, where no
//! element of the front is named a handle, when it stands proud of the panel's outer face.
//! Colours: the MTL's `Kd`, else the visual's `<material>`, else the part's default; a material
//! with a `map_Kd` image carries it (shrunk to at most 512 px) and its corners' texture
//! coordinates, and the renderer paints the image in place of the colour.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::{isometry_from_xyz_rpy, Error, Result, Shape};

use super::super::format::{Material, MaterialKind, Texture, VisualMesh};
use super::super::mesh_file::{MeshFiles, MAX_MESH_TRIANGLES};
use super::super::tessellate::{tessellate, Triangle};
use super::super::urdf_boxes::{visual_color, PartName};

/// One visual element (one material of it) in the object's root frame, scaled.
pub(super) struct VisualPart {
    source: String,
    name: PartName,
    color: Option<[f64; 3]>,
    points: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
    /// Corner texture coordinates per triangle, where `texture` is some.
    uvs: Vec<[[f32; 2]; 3]>,
    texture: Option<Arc<Texture>>,
}

impl VisualPart {
    /// Its triangles' corners in `owner`'s frame.
    pub(super) fn triangles_in(&self, owner: &Owner) -> Vec<[Vector3<f64>; 3]> {
        let [outward, right, up] = owner.axes;
        let at = |i: u32| {
            let p = self.points[i as usize];
            Vector3::new(
                p.dot(&outward) - owner.origin[0],
                p.dot(&right) - owner.origin[1],
                p.dot(&up) - owner.origin[2],
            )
        };
        self.triangles.iter().map(|t| t.map(at)).collect()
    }

    /// How far it reaches along `n`.
    fn outer(&self, n: &Vector3<f64>) -> f64 {
        self.points
            .iter()
            .map(|p| p.dot(n))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The triangles of a link's visuals in the object's root frame (`root_from_link` at q = 0),
/// lengths times `scale`.
pub(super) fn link_visuals(
    link: &urdf_rs::Link,
    root_from_link: &Isometry3<f64>,
    scale: f64,
    (folder, source): (&Path, &str),
    materials: &[urdf_rs::Material],
    files: &mut MeshFiles,
) -> Result<Vec<VisualPart>> {
    let within = format!("{source}: link {:?}", link.name);
    link.visual
        .iter()
        .map(|visual| {
            let element = Element {
                origin: &visual.origin,
                geometry: &visual.geometry,
                name: PartName::of(visual.name.as_deref(), &link.name),
                color: visual_color(visual, materials),
                textured: true,
            };
            element_parts(&element, root_from_link, scale, (folder, &within), files)
        })
        .collect::<Result<Vec<_>>>()
        .map(|parts| parts.into_iter().flatten().collect())
}

/// The triangles of what a link touches, in the object's root frame: its `<collision>`
/// elements (each piece of a decomposition the file gives is one), else its visuals.
pub(super) fn link_collision_shapes(
    link: &urdf_rs::Link,
    root_from_link: &Isometry3<f64>,
    scale: f64,
    (folder, source): (&Path, &str),
    files: &mut MeshFiles,
) -> Result<Vec<VisualPart>> {
    let within = format!("{source}: link {:?} (collision)", link.name);
    let shape_only = |origin, geometry| Element {
        origin,
        geometry,
        name: PartName::Unnamed,
        color: None,
        textured: false,
    };
    let elements: Vec<Element> = if link.collision.is_empty() {
        link.visual
            .iter()
            .map(|v| shape_only(&v.origin, &v.geometry))
            .collect()
    } else {
        link.collision
            .iter()
            .map(|c| shape_only(&c.origin, &c.geometry))
            .collect()
    };
    elements
        .iter()
        .map(|element| element_parts(element, root_from_link, scale, (folder, &within), files))
        .collect::<Result<Vec<_>>>()
        .map(|parts| parts.into_iter().flatten().collect())
}

/// One `<visual>` or `<collision>` element of a link.
struct Element<'a> {
    origin: &'a urdf_rs::Pose,
    geometry: &'a urdf_rs::Geometry,
    name: PartName,
    color: Option<[f64; 3]>,
    /// Whether its MTL textures are read (a visual's), or only its shape (a collision's).
    textured: bool,
}

/// An element's triangles in the root frame: a mesh file's (one part per material) or a
/// primitive's.
fn element_parts(
    element: &Element,
    root_from_link: &Isometry3<f64>,
    scale: f64,
    (folder, within): (&Path, &str),
    files: &mut MeshFiles,
) -> Result<Vec<VisualPart>> {
    let root_from_element =
        root_from_link * isometry_from_xyz_rpy(element.origin.xyz.0, element.origin.rpy.0);
    let to_root = |p: Point3<f64>| (root_from_element * p).coords * scale;
    let (name, color) = (element.name, element.color);
    let primitive = match element.geometry {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            half_extents: Vector3::from(size.0) / 2.0,
        },
        urdf_rs::Geometry::Cylinder { radius, length }
        | urdf_rs::Geometry::Capsule { radius, length } => Shape::Cylinder {
            radius: *radius,
            half_height: length / 2.0,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let path = super::super::urdf_files::resolve_mesh(filename, folder)
                .map_err(|why| Error::invalid(within, why))?;
            let mesh_scale = scale
                .as_ref()
                .map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0));
            let mesh = files
                .mesh(&path, mesh_scale)
                .map_err(|e| e.within(within))?;
            let points: Vec<Vector3<f64>> = mesh
                .positions
                .iter()
                .map(|p| to_root(Point3::from(*p)))
                .collect();
            let mut out = Vec::new();
            for group in &mesh.groups {
                let texture = match &group.texture {
                    Some(image) if element.textured => {
                        Some(files.texture(image).map_err(|e| e.within(within))?)
                    }
                    _ => None,
                };
                out.push(VisualPart {
                    source: path.display().to_string(),
                    name,
                    color: group.color.or(color),
                    points: points.clone(),
                    triangles: group.triangles.clone(),
                    uvs: group.uvs.clone(),
                    texture,
                });
            }
            return Ok(out);
        }
    };
    let mut triangles: Vec<Triangle> = Vec::new();
    tessellate(&primitive, &Isometry3::identity(), &mut triangles);
    let points: Vec<Vector3<f64>> = triangles
        .iter()
        .flat_map(|t| t.vertices.map(to_root))
        .collect();
    let n = triangles.len() as u32;
    Ok(vec![VisualPart {
        source: format!("{within} {primitive:?}"),
        name,
        color,
        points,
        triangles: (0..n).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
        uvs: Vec::new(),
        texture: None,
    }])
}

/// Where a set of visuals is drawn: the owner's frame as seen from the root frame.
pub(super) struct Owner {
    /// Outward normal, right along the face, up (root frame).
    pub(super) axes: [Vector3<f64>; 3],
    /// The owner frame's origin in root coordinates along those axes.
    pub(super) origin: [f64; 3],
}

/// The visuals as meshes in `owner`'s frame; `panel_outer` (along the outward axis) is where a
/// front's panel face is, for telling a handle by where it stands (`None` for the carcass).
pub(super) fn owned_meshes(
    parts: &[VisualPart],
    owner: &Owner,
    panel_outer: Option<f64>,
    default_material: (Material, Material),
) -> Result<Vec<Arc<VisualMesh>>> {
    let (body, handle_material) = default_material;
    let any_named_handle = parts.iter().any(|p| p.name == PartName::Handle);
    let [outward, right, up] = owner.axes;
    let mut meshes = Vec::new();
    let mut total = 0usize;
    for part in parts {
        let handle = match panel_outer {
            None => false,
            Some(_) if any_named_handle => part.name == PartName::Handle,
            Some(face) => part.name != PartName::Panel && part.outer(&outward) > face + 0.005,
        };
        // Only the vertices this part's triangles use (a mesh file's groups share one list).
        let mut remap = vec![u32::MAX; part.points.len()];
        let mut vertices: Vec<[f32; 3]> = Vec::new();
        let mut triangles = Vec::with_capacity(part.triangles.len());
        for t in &part.triangles {
            triangles.push(t.map(|i| {
                let slot = &mut remap[i as usize];
                if *slot == u32::MAX {
                    let p = part.points[i as usize];
                    *slot = vertices.len() as u32;
                    vertices.push([
                        (p.dot(&outward) - owner.origin[0]) as f32,
                        (p.dot(&right) - owner.origin[1]) as f32,
                        (p.dot(&up) - owner.origin[2]) as f32,
                    ]);
                }
                *slot
            }));
        }
        total += triangles.len();
        if total > MAX_MESH_TRIANGLES {
            return Err(Error::invalid(
                &part.source,
                format!("the object's visuals pass {MAX_MESH_TRIANGLES} triangles"),
            ));
        }
        let base = if handle { handle_material } else { body };
        meshes.push(Arc::new(VisualMesh {
            source: part.source.clone(),
            handle,
            material: Material {
                // A painted image is the whole look: no procedural grain over it.
                kind: if part.texture.is_some() {
                    MaterialKind::Paint
                } else {
                    base.kind
                },
                color: part.color.unwrap_or(base.color),
            },
            vertices,
            triangles,
            uvs: part.uvs.clone(),
            texture: part.texture.clone(),
        }));
    }
    Ok(meshes)
}

//! A z-buffer rasteriser for the head camera: colour, depth and a solid id per pixel.
//!
//! The pipeline is deferred. (1) Every solid is moved into the camera optical frame (z forward,
//! x right, y down), culled against the view by its bounding sphere, cut into triangles, clipped at
//! a near plane and projected with the pinhole intrinsics. (2) Triangles are rasterised into a
//! depth buffer that keeps, per pixel, the nearest z and which solid it belongs to; the image is cut
//! into horizontal bands rasterised in parallel. (3) A shading pass turns each pixel's (solid,
//! depth) into a colour: the point's position in the solid's own frame gives the procedural texture
//! (or, on a mesh with an image, the texel its corners' coordinates point to) and an exact normal
//! (box face, cylinder side or cap, sphere), then Lambert and Blinn-Phong terms from the room's
//! point lights (the first one optionally shadowed, see `shadow.rs`), an
//! ambient term, exposure and the sRGB curve.
//!
//! Pixel (u, v) samples the ray through u = fx x / z + cx, v = fy y / z + cy at integer u, v (pixel
//! centres), the convention of [`ajar_core::CameraIntrinsics`].

use std::sync::Arc;

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rayon::prelude::*;

use ajar_core::{CameraIntrinsics, Shape};

use super::shadow::ShadowMap;
use super::texture::surface;
use crate::scene::{tessellate, Light, MaterialKind, Solid, Triangle, VisualMesh};

/// Marks a pixel that sees no solid.
pub const NO_SOLID: u32 = u32::MAX;

/// Renderer settings that are not part of the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    /// Light that reaches every surface (linear units).
    pub ambient: f32,
    /// Scales all light before the sRGB curve (auto-exposure varies it).
    pub exposure: f32,
    /// Nearest rendered distance (m).
    pub near: f64,
    /// Whether the first light casts shadows (a shadow map; off by default, dataset views only).
    pub shadows: bool,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self {
            ambient: 0.28,
            exposure: 1.0,
            near: 0.05,
            shadows: false,
        }
    }
}

/// One rendered view.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// Image width.
    pub width: usize,
    /// Image height.
    pub height: usize,
    /// Row-major RGB8.
    pub rgb: Vec<u8>,
    /// Row-major depth along the optical axis (m), 0 where nothing was hit.
    pub depth_m: Vec<f32>,
    /// Row-major index of the solid seen at each pixel, [`NO_SOLID`] where none.
    pub solid: Vec<u32>,
}

/// A triangle projected to the screen: pixel coordinates and 1/z per vertex.
#[derive(Clone, Copy)]
struct ScreenTriangle {
    u: [f32; 3],
    v: [f32; 3],
    inv_z: [f32; 3],
    solid: u32,
    /// Which of the solid's mesh triangles this is (0 for primitives, which need no index).
    triangle: u32,
    v_min: i32,
    v_max: i32,
}

/// What the shader needs to know about a solid, in f32 and in the camera frame.
struct ShadeSolid {
    /// shape_from_camera rotation and translation.
    rotation: Matrix3<f32>,
    translation: Vector3<f32>,
    /// camera_from_shape rotation, for normals.
    to_camera: Matrix3<f32>,
    shape: Shape,
    /// A mesh solid's face normals (shape frame), indexed by triangle.
    mesh_normals: Option<Vec<Vector3<f32>>>,
    /// A mesh with a texture and its coordinates: its image gives the colour.
    painted: Option<Arc<VisualMesh>>,
    color: [f32; 3],
    kind: MaterialKind,
    grain: [usize; 3],
    seed: i32,
}

fn grain_axes(shape: &Shape) -> [usize; 3] {
    match shape {
        Shape::Box { half_extents: h } => {
            let mut axes = [0usize, 1, 2];
            axes.sort_by(|&a, &b| h[b].total_cmp(&h[a]));
            axes
        }
        _ => [2, 0, 1],
    }
}

/// Renders `solids` seen from `room_from_camera` (the colour optical frame in the room).
pub fn render(
    solids: &[Solid],
    lights: &[Light],
    intrinsics: &CameraIntrinsics,
    room_from_camera: &Isometry3<f64>,
    settings: &RenderSettings,
) -> Rendered {
    let (width, height) = (intrinsics.width as usize, intrinsics.height as usize);
    let camera_from_room = room_from_camera.inverse();
    let (inv_depth, solid_ids, triangle_ids) =
        depth_buffer(solids, intrinsics, &camera_from_room, settings.near);
    // Shadows of the first light, only when asked (dataset views).
    let shadow = (settings.shadows && !lights.is_empty())
        .then(|| ShadowMap::build(solids, &lights[0], room_from_camera));

    let shade: Vec<ShadeSolid> = solids
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let camera_from_shape = camera_from_room * s.room_from_shape;
            let shape_from_camera = camera_from_shape.inverse();
            ShadeSolid {
                rotation: shape_from_camera
                    .rotation
                    .to_rotation_matrix()
                    .into_inner()
                    .cast(),
                translation: shape_from_camera.translation.vector.cast(),
                to_camera: camera_from_shape
                    .rotation
                    .to_rotation_matrix()
                    .into_inner()
                    .cast(),
                shape: s.shape,
                mesh_normals: s.mesh.as_ref().map(|m| face_normals(m)),
                painted: s
                    .mesh
                    .as_ref()
                    .filter(|m| m.texture.is_some() && m.uvs.len() == m.triangles.len())
                    .map(Arc::clone),
                color: s.material.color.map(|c| c as f32),
                kind: s.material.kind,
                grain: grain_axes(&s.shape),
                seed: i as i32,
            }
        })
        .collect();
    let lights_camera: Vec<(Vector3<f32>, f32, [f32; 3])> = lights
        .iter()
        .map(|l| {
            let p = camera_from_room * Point3::from(l.position);
            (
                p.coords.cast(),
                l.intensity as f32,
                l.color.map(|c| c as f32),
            )
        })
        .collect();
    let (fx, fy, cx, cy) = (
        intrinsics.fx as f32,
        intrinsics.fy as f32,
        intrinsics.cx as f32,
        intrinsics.cy as f32,
    );

    let table = srgb_table();
    let mut rgb = vec![0u8; width * height * 3];
    let mut depth_m = vec![0f32; width * height];
    rgb.par_chunks_mut(width * 3)
        .zip(depth_m.par_chunks_mut(width))
        .enumerate()
        .for_each(|(v, (rgb_row, depth_row))| {
            for u in 0..width {
                let i = v * width + u;
                let id = solid_ids[i];
                if id == NO_SOLID {
                    continue;
                }
                let z = 1.0 / inv_depth[i];
                depth_row[u] = z;
                let p = Vector3::new((u as f32 - cx) / fx * z, (v as f32 - cy) / fy * z, z);
                let shadowed = shadow.as_ref().is_some_and(|m| m.occluded(&p));
                let colour = shade_point(
                    &shade[id as usize],
                    (&p, triangle_ids[i]),
                    &lights_camera,
                    settings,
                    shadowed,
                );
                for c in 0..3 {
                    rgb_row[u * 3 + c] = to_srgb8(table, colour[c] * settings.exposure);
                }
            }
        });
    Rendered {
        width,
        height,
        rgb,
        depth_m,
        solid: solid_ids,
    }
}

/// Per pixel: the nearest solid's 1/z (0 where none), its index ([`NO_SOLID`] where none) and
/// which of its mesh triangles it is (0 for primitives), rasterised in parallel bands of rows.
pub(super) fn depth_buffer(
    solids: &[Solid],
    intrinsics: &CameraIntrinsics,
    camera_from_room: &Isometry3<f64>,
    near: f64,
) -> (Vec<f32>, Vec<u32>, Vec<u32>) {
    let (width, height) = (intrinsics.width as usize, intrinsics.height as usize);
    let triangles = project(solids, intrinsics, camera_from_room, near);
    let band_rows = 16usize;
    let mut inv_depth = vec![0f32; width * height];
    let mut solid_ids = vec![NO_SOLID; width * height];
    let mut triangle_ids = vec![0u32; width * height];
    inv_depth
        .par_chunks_mut(width * band_rows)
        .zip(solid_ids.par_chunks_mut(width * band_rows))
        .zip(triangle_ids.par_chunks_mut(width * band_rows))
        .enumerate()
        .for_each(|(band, ((depth_band, solid_band), triangle_band))| {
            let v0 = (band * band_rows) as i32;
            let v1 = v0 + (depth_band.len() / width) as i32;
            let buffers = (depth_band, solid_band, triangle_band);
            rasterise_band(&triangles, width, v0, v1, buffers);
        });
    (inv_depth, solid_ids, triangle_ids)
}

/// Moves, culls, tessellates, clips and projects every solid.
fn project(
    solids: &[Solid],
    k: &CameraIntrinsics,
    camera_from_room: &Isometry3<f64>,
    near: f64,
) -> Vec<ScreenTriangle> {
    let (w, h) = (k.width as f64, k.height as f64);
    // Half-angles of the view, for sphere culling.
    let tan_x = (k.cx.max(w - k.cx) + 1.0) / k.fx;
    let tan_y = (k.cy.max(h - k.cy) + 1.0) / k.fy;
    let (sec_x, sec_y) = ((1.0 + tan_x * tan_x).sqrt(), (1.0 + tan_y * tan_y).sqrt());
    let mut out = Vec::new();
    let mut tris: Vec<Triangle> = Vec::new();
    for (index, solid) in solids.iter().enumerate() {
        let camera_from_shape = camera_from_room * solid.room_from_shape;
        let c = camera_from_shape.translation.vector;
        let r = solid.shape.bounding_radius();
        if c.z < near - r
            || c.x.abs() > tan_x * c.z + r * sec_x
            || c.y.abs() > tan_y * c.z + r * sec_y
        {
            continue;
        }
        tris.clear();
        match &solid.mesh {
            Some(mesh) => mesh_triangles(mesh, &camera_from_shape, &mut tris),
            None => tessellate(&solid.shape, &camera_from_shape, &mut tris),
        }
        for (triangle, t) in tris.iter().enumerate() {
            let [a, b, c] = t.vertices;
            let normal = (b - a).cross(&(c - a));
            // Back faces look away from the camera at the origin. A mesh's triangles are
            // drawn from both sides: published meshes are often open or wound either way.
            if solid.mesh.is_none() && normal.dot(&a.coords) >= 0.0 {
                continue;
            }
            let ids = (index as u32, triangle as u32);
            clip_and_emit(&t.vertices, near, k, ids, &mut out);
        }
    }
    out
}

/// A mesh's triangles placed by `camera_from_shape` (normals unused: meshes shade by face).
fn mesh_triangles(mesh: &VisualMesh, camera_from_shape: &Isometry3<f64>, out: &mut Vec<Triangle>) {
    let place = |i: u32| {
        let [x, y, z] = mesh.vertices[i as usize];
        camera_from_shape * Point3::new(x as f64, y as f64, z as f64)
    };
    out.extend(mesh.triangles.iter().map(|t| Triangle {
        vertices: t.map(place),
        normals: [Vector3::zeros(); 3],
    }));
}

/// A mesh's face normals in its own frame (zero for a degenerate triangle).
fn face_normals(mesh: &VisualMesh) -> Vec<Vector3<f32>> {
    let vertex = |i: u32| Vector3::from(mesh.vertices[i as usize]);
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(vertex);
            (b - a)
                .cross(&(c - a))
                .try_normalize(1e-12)
                .unwrap_or_default()
        })
        .collect()
}

/// Clips a camera-frame triangle against z >= near and projects the pieces; `ids` are the
/// solid's index and the triangle's within its mesh.
fn clip_and_emit(
    vertices: &[Point3<f64>; 3],
    near: f64,
    k: &CameraIntrinsics,
    (solid, triangle): (u32, u32),
    out: &mut Vec<ScreenTriangle>,
) {
    let mut polygon: [Point3<f64>; 4] = [Point3::origin(); 4];
    let mut n = 0;
    for i in 0..3 {
        let (p, q) = (vertices[i], vertices[(i + 1) % 3]);
        let (p_in, q_in) = (p.z >= near, q.z >= near);
        if p_in {
            polygon[n] = p;
            n += 1;
        }
        if p_in != q_in {
            let t = (near - p.z) / (q.z - p.z);
            polygon[n] = p + (q - p) * t;
            n += 1;
        }
    }
    if n < 3 {
        return;
    }
    let screen = |p: &Point3<f64>| {
        (
            (k.fx * p.x / p.z + k.cx) as f32,
            (k.fy * p.y / p.z + k.cy) as f32,
            (1.0 / p.z) as f32,
        )
    };
    let s: Vec<(f32, f32, f32)> = polygon[..n].iter().map(screen).collect();
    for fan in 1..n - 1 {
        let corners = [s[0], s[fan], s[fan + 1]];
        let v_min = corners
            .iter()
            .map(|c| c.1)
            .fold(f32::INFINITY, f32::min)
            .ceil() as i32;
        let v_max = corners
            .iter()
            .map(|c| c.1)
            .fold(f32::NEG_INFINITY, f32::max)
            .floor() as i32;
        if v_max < 0 || v_min >= k.height as i32 {
            continue;
        }
        out.push(ScreenTriangle {
            u: corners.map(|c| c.0),
            v: corners.map(|c| c.1),
            inv_z: corners.map(|c| c.2),
            solid,
            triangle,
            v_min,
            v_max,
        });
    }
}

/// One band's depth, solid and triangle buffers.
type BandBuffers<'a> = (&'a mut [f32], &'a mut [u32], &'a mut [u32]);

/// Rasterises every triangle that touches the rows [v0, v1) into that band.
#[inline(never)]
fn rasterise_band(
    triangles: &[ScreenTriangle],
    width: usize,
    v0: i32,
    v1: i32,
    (depth, solid, triangle): BandBuffers,
) {
    for tri in triangles.iter().filter(|t| t.v_max >= v0 && t.v_min < v1) {
        rasterise(
            tri,
            width,
            v0,
            v1,
            (&mut *depth, &mut *solid, &mut *triangle),
        );
    }
}

/// Rasterises one triangle into the rows [v0, v1) of a band.
fn rasterise(t: &ScreenTriangle, width: usize, v0: i32, v1: i32, buffers: BandBuffers) {
    let (depth, solid, triangle) = buffers;
    let (u, v) = (t.u, t.v);
    let mut area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
    if area.abs() < 1e-9 {
        return;
    }
    // Order the vertices so that the edge functions are positive inside.
    let (i1, i2) = if area > 0.0 { (1, 2) } else { (2, 1) };
    area = area.abs();
    let (ua, va) = (u[0], v[0]);
    let (ub, vb) = (u[i1], v[i1]);
    let (uc, vc) = (u[i2], v[i2]);
    let (za, zb, zc) = (t.inv_z[0], t.inv_z[i1], t.inv_z[i2]);
    let u_min = (u[0].min(u[1]).min(u[2]).ceil() as i32).max(0);
    let u_max = (u[0].max(u[1]).max(u[2]).floor() as i32).min(width as i32 - 1);
    let row_min = t.v_min.max(v0);
    let row_max = t.v_max.min(v1 - 1);
    if u_min > u_max || row_min > row_max {
        return;
    }
    let inv_area = 1.0 / area;
    // Edge function of edge (p, q) at point (x, y): positive on the inner side.
    let edge = |pu: f32, pv: f32, qu: f32, qv: f32, x: f32, y: f32| {
        (qu - pu) * (y - pv) - (qv - pv) * (x - pu)
    };
    for py in row_min..=row_max {
        let y = py as f32;
        // Each edge function is linear in x along the row: w(x) = w(x0) + d (x - x0). Solving
        // w >= 0 for each edge bounds the span of inside pixels, so only those are visited.
        let x0 = u_min as f32;
        let edges = [
            (edge(ub, vb, uc, vc, x0, y), -(vc - vb)),
            (edge(uc, vc, ua, va, x0, y), -(va - vc)),
            (edge(ua, va, ub, vb, x0, y), -(vb - va)),
        ];
        let (mut lo, mut hi) = (u_min as f32, u_max as f32);
        for &(w0, d) in &edges {
            if d > 0.0 {
                lo = lo.max(x0 - w0 / d);
            } else if d < 0.0 {
                hi = hi.min(x0 - w0 / d);
            } else if w0 < 0.0 {
                hi = lo - 1.0;
            }
        }
        let (start, end) = (
            (lo.ceil() as i32).max(u_min),
            (hi.floor() as i32).min(u_max),
        );
        if start > end {
            continue;
        }
        let row = ((py - v0) as usize) * width;
        for px in start..=end {
            let dx = (px - u_min) as f32;
            // Round-off at the span's ends can make a weight a hair negative: clamp.
            let wa = (edges[0].0 + edges[0].1 * dx).max(0.0);
            let wb = (edges[1].0 + edges[1].1 * dx).max(0.0);
            let wc = (edges[2].0 + edges[2].1 * dx).max(0.0);
            let inv_z = (wa * za + wb * zb + wc * zc) * inv_area;
            let i = row + px as usize;
            if inv_z > depth[i] {
                depth[i] = inv_z;
                solid[i] = t.solid;
                triangle[i] = t.triangle;
            }
        }
    }
}

/// Exact outward normal of a shape at a point on (or next to) its surface, shape frame.
fn shape_normal(shape: &Shape, p: &Vector3<f32>) -> Vector3<f32> {
    match shape {
        Shape::Box { half_extents } => {
            let h: Vector3<f32> = half_extents.cast();
            let r = Vector3::new(p.x / h.x, p.y / h.y, p.z / h.z);
            let (ax, ay, az) = (r.x.abs(), r.y.abs(), r.z.abs());
            if ax >= ay && ax >= az {
                Vector3::new(r.x.signum(), 0.0, 0.0)
            } else if ay >= az {
                Vector3::new(0.0, r.y.signum(), 0.0)
            } else {
                Vector3::new(0.0, 0.0, r.z.signum())
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let radial = (p.x * p.x + p.y * p.y).sqrt() / *radius as f32;
            let axial = p.z.abs() / *half_height as f32;
            if axial > radial.max(0.999) {
                Vector3::new(0.0, 0.0, p.z.signum())
            } else {
                Vector3::new(p.x, p.y, 0.0).normalize()
            }
        }
        Shape::Sphere { .. } => p.normalize(),
    }
}

#[inline]
fn shade_point(
    s: &ShadeSolid,
    (p_camera, triangle): (&Vector3<f32>, u32),
    lights: &[(Vector3<f32>, f32, [f32; 3])],
    settings: &RenderSettings,
    shadowed: bool,
) -> [f32; 3] {
    let local = s.rotation * p_camera + s.translation;
    let normal = match &s.mesh_normals {
        // A mesh's face seen from behind is lit as its front (drawn from both sides).
        Some(normals) => {
            let n = s.to_camera * normals[triangle as usize];
            if n.dot(p_camera) > 0.0 {
                -n
            } else {
                n
            }
        }
        None => s.to_camera * shape_normal(&s.shape, &local),
    };
    let color = s
        .painted
        .as_ref()
        .and_then(|mesh| texel(mesh, triangle, &local))
        .unwrap_or(s.color);
    let surf = surface(s.kind, color, [local.x, local.y, local.z], s.grain, s.seed);
    let view = -p_camera.normalize();
    let mut diffuse = [settings.ambient; 3];
    let mut specular = [0f32; 3];
    for (k, (position, intensity, colour)) in lights.iter().enumerate() {
        if shadowed && k == 0 {
            continue;
        }
        let to_light = position - p_camera;
        let d2 = to_light.norm_squared().max(0.04);
        let l = to_light / d2.sqrt();
        let lambert = normal.dot(&l).max(0.0) * intensity / d2;
        let half = (l + view).normalize();
        let spec = if surf.specular > 0.0 && lambert > 0.0 {
            {
                let mut highlight = normal.dot(&half).max(0.0);
                for _ in 0..surf.shininess_log2 {
                    highlight *= highlight;
                }
                surf.specular * highlight * intensity / d2
            }
        } else {
            0.0
        };
        for c in 0..3 {
            diffuse[c] += lambert * colour[c];
            specular[c] += spec * colour[c];
        }
    }
    [0, 1, 2].map(|c| surf.albedo[c] * diffuse[c] + specular[c])
}

/// The linear colour of `mesh`'s texture at `p` (shape frame) on its triangle `triangle`: the
/// corners' texture coordinates weighted by `p`'s barycentric coordinates, the nearest texel,
/// repeating outside `[0, 1]` (v = 0 is the image's bottom row, as OBJ has it).
fn texel(mesh: &VisualMesh, triangle: u32, p: &Vector3<f32>) -> Option<[f32; 3]> {
    let texture = mesh.texture.as_ref()?;
    let uv = mesh.uvs.get(triangle as usize)?;
    let corners = mesh.triangles.get(triangle as usize)?;
    let [a, b, c] = corners.map(|i| Vector3::from(mesh.vertices[i as usize]));
    let (e0, e1, e2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (e0.dot(&e0), e0.dot(&e1), e1.dot(&e1));
    let (d20, d21) = (e2.dot(&e0), e2.dot(&e1));
    let den = d00 * d11 - d01 * d01;
    let (wb, wc) = if den.abs() > 1e-12 {
        ((d11 * d20 - d01 * d21) / den, (d00 * d21 - d01 * d20) / den)
    } else {
        (1.0 / 3.0, 1.0 / 3.0)
    };
    let wa = 1.0 - wb - wc;
    let at = |k: usize| wa * uv[0][k] + wb * uv[1][k] + wc * uv[2][k];
    let (w, h) = (texture.width as usize, texture.height as usize);
    let x = ((at(0).rem_euclid(1.0) * w as f32) as usize).min(w.saturating_sub(1));
    let y = (((1.0 - at(1).rem_euclid(1.0)) * h as f32) as usize).min(h.saturating_sub(1));
    let i = (y * w + x) * 3;
    let rgb = texture.rgb.get(i..i + 3)?;
    let linear = srgb_to_linear_table();
    Some([0, 1, 2].map(|c| linear[rgb[c] as usize]))
}

/// 8-bit sRGB to linear [0, 1].
fn srgb_to_linear_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|i| {
            let c = i as f32 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        })
    })
}

/// Entries of the linear-to-sRGB table over [0, 1].
const SRGB_STEPS: usize = 4096;

/// Linear [0, 1] to 8-bit sRGB, tabulated (the curve's `powf` per channel was a third of a frame).
fn srgb_table() -> &'static [u8; SRGB_STEPS + 1] {
    static TABLE: std::sync::OnceLock<[u8; SRGB_STEPS + 1]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut table = [0u8; SRGB_STEPS + 1];
        for (i, entry) in table.iter_mut().enumerate() {
            let x = i as f32 / SRGB_STEPS as f32;
            let s = if x <= 0.003_130_8 {
                12.92 * x
            } else {
                1.055 * x.powf(1.0 / 2.4) - 0.055
            };
            *entry = (s * 255.0 + 0.5) as u8;
        }
        table
    })
}

#[inline]
fn to_srgb8(table: &[u8; SRGB_STEPS + 1], linear: f32) -> u8 {
    table[(linear.clamp(0.0, 1.0) * SRGB_STEPS as f32 + 0.5) as usize]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Material, Part};

    fn wall_at(distance: f64) -> Solid {
        Solid {
            shape: Shape::Box {
                half_extents: Vector3::new(0.01, 2.0, 2.0),
            },
            // A wall facing the camera along the optical axis (camera = room frame here).
            room_from_shape: Isometry3::translation(0.0, 0.0, distance)
                * Isometry3::rotation(Vector3::new(0.0, -std::f64::consts::FRAC_PI_2, 0.0)),
            material: Material {
                kind: MaterialKind::Paint,
                color: [0.6, 0.6, 0.6],
            },
            part: Part::Wall,
            mesh: None,
        }
    }

    #[test]
    fn a_plane_facing_the_camera_has_its_depth_everywhere() {
        let k = CameraIntrinsics::pinhole(64, 48, 60.0, 60.0, 31.5, 23.5);
        let lights = [Light {
            position: [0.0, 0.0, 0.0],
            intensity: 2.0,
            color: [1.0; 3],
        }];
        let out = render(
            &[wall_at(1.5)],
            &lights,
            &k,
            &Isometry3::identity(),
            &RenderSettings::default(),
        );
        // The box's near face is 1 cm in front of its centre.
        for &d in &out.depth_m {
            assert!((d - 1.49).abs() < 1e-4, "{d}");
        }
        assert!(out.solid.iter().all(|&s| s == 0));
        assert!(out.rgb.iter().all(|&c| c > 30));
    }

    #[test]
    fn the_nearer_solid_wins_and_projection_matches_intrinsics() {
        let k = CameraIntrinsics::pinhole(80, 60, 70.0, 70.0, 40.0, 30.0);
        let small = Solid {
            shape: Shape::Box {
                half_extents: Vector3::new(0.1, 0.1, 0.1),
            },
            room_from_shape: Isometry3::translation(0.2, -0.1, 1.0),
            material: Material {
                kind: MaterialKind::Plastic,
                color: [0.9, 0.1, 0.1],
            },
            part: Part::Clutter,
            mesh: None,
        };
        let out = render(
            &[wall_at(2.0), small],
            &[],
            &k,
            &Isometry3::identity(),
            &RenderSettings::default(),
        );
        // The cube's front face (z = 0.9) spans x in [0.1, 0.3], y in [-0.2, 0]: pixels
        // u in [40 + 70 * 0.1 / 0.9, 40 + 70 * 0.3 / 0.9] = [47.8, 63.3]. Its left side (x = 0.1,
        // z up to 1.1) faces the camera too and reaches u = 40 + 70 * 0.1 / 1.1 = 46.4.
        let at = |u: usize, v: usize| (out.solid[v * 80 + u], out.depth_m[v * 80 + u]);
        let (id, depth) = at(55, 22);
        assert_eq!(id, 1);
        assert!((depth - 0.9).abs() < 1e-4);
        assert_eq!(at(46, 22).0, 0);
        let (side, side_depth) = at(47, 22);
        assert!(side == 1 && side_depth > 0.9 && side_depth < 1.1);
        assert_eq!(at(48, 22).0, 1);
        assert_eq!(at(63, 22).0, 1);
        assert_eq!(at(64, 22).0, 0);
        assert_eq!(at(10, 50).0, 0);
    }

    #[test]
    fn a_textured_mesh_shows_its_image_where_its_coordinates_say() {
        use crate::scene::Texture;
        // A square 1 m ahead facing the camera (camera frame: x right, y down), textured with a
        // 2 x 2 image: top row red | green, bottom row blue | white (v = 0 is the bottom row).
        let quad = VisualMesh {
            source: "test".into(),
            handle: false,
            material: Material {
                kind: MaterialKind::Paint,
                color: [0.5, 0.5, 0.5],
            },
            vertices: vec![
                [-0.5, 0.5, 0.0],
                [0.5, 0.5, 0.0],
                [0.5, -0.5, 0.0],
                [-0.5, -0.5, 0.0],
            ],
            triangles: vec![[0, 1, 2], [0, 2, 3]],
            uvs: vec![
                [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
                [[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            ],
            texture: Some(Arc::new(Texture {
                source: "test.png".into(),
                width: 2,
                height: 2,
                rgb: vec![255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255],
            })),
        };
        let k = CameraIntrinsics::pinhole(40, 40, 40.0, 40.0, 19.5, 19.5);
        let solid = Solid {
            shape: Shape::Box {
                half_extents: Vector3::new(0.5, 0.5, 0.01),
            },
            room_from_shape: Isometry3::translation(0.0, 0.0, 1.0),
            material: quad.material,
            part: Part::Clutter,
            mesh: Some(Arc::new(quad)),
        };
        let settings = RenderSettings {
            ambient: 1.0,
            ..RenderSettings::default()
        };
        let out = render(&[solid], &[], &k, &Isometry3::identity(), &settings);
        let rgb = |u: usize, v: usize| {
            let i = (v * 40 + u) * 3;
            [out.rgb[i], out.rgb[i + 1], out.rgb[i + 2]]
        };
        let dominant = |c: [u8; 3]| (0..3).max_by_key(|&k| c[k]).unwrap_or(0);
        // The corners at y = +0.5 (low in the picture, y down) have v = 0, the image's bottom
        // row: the image appears upright.
        assert_eq!(dominant(rgb(12, 12)), 0, "{:?}", rgb(12, 12));
        assert_eq!(dominant(rgb(28, 12)), 1, "{:?}", rgb(28, 12));
        assert_eq!(dominant(rgb(12, 28)), 2, "{:?}", rgb(12, 28));
        assert!(rgb(28, 28).iter().all(|&c| c > 100), "{:?}", rgb(28, 28));
    }
}

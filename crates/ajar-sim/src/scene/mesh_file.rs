//! Mesh files as other projects publish them: Wavefront OBJ (with its MTL colours and
//! textures), STL (ASCII or binary) and COLLADA (`.dae`, through the `mesh-loader` crate), read
//! into triangles.
//!
//! An OBJ file is a list of vertices (`v x y z`) and faces (`f a b c ...`, 1-based, negative
//! counting back from the last vertex, `a/t/n` forms allowed); polygons are cut into fans.
//! `usemtl NAME` switches the material the following faces take, and `mtllib FILE` names the
//! MTL file (beside the OBJ) whose `newmtl NAME` blocks give each material's diffuse colour
//! `Kd r g b` and diffuse texture `map_Kd FILE` (beside the MTL; options before the name are
//! skipped). Texture coordinates (`vt u v`, the `t` of `a/t/n`) are kept per triangle corner
//! where a group has a texture. Faces are grouped by material, so one file gives one
//! [`MeshGroup`] per material. STL has no materials: one group.
//!
//! Not read: normals (the renderer shades each triangle flat), other texture maps (specular,
//! bump), texture options (`-o`, `-s`: the image is mapped once over `[0, 1]`, repeating
//! outside it), smoothing groups, lines and points. Of COLLADA: each geometry's first
//! material, its diffuse colour and texture; not its `<up_axis>` (the import's `--up` says it).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;

use ajar_core::{Error, Result};

use super::format::Texture;
use super::validate::MAX_TEXTURE_SIDE;

/// The largest mesh file read (bytes): a detailed scanned cabinet is tens of MB.
pub(super) const MAX_MESH_BYTES: u64 = 256 << 20;
/// The most triangles one mesh file may give (about 50 MB of vertices in memory).
pub(super) const MAX_MESH_TRIANGLES: usize = 2_000_000;
/// The largest MTL file read (bytes).
const MAX_MTL_BYTES: u64 = 16 << 20;

/// A mesh file's triangles, vertices scaled by the URDF's `scale`, in the mesh's own frame.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MeshFile {
    /// Every vertex the file lists.
    pub(super) positions: Vec<Vector3<f64>>,
    /// Triangles by material, in file order of first use.
    pub(super) groups: Vec<MeshGroup>,
}

/// The triangles of one material.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct MeshGroup {
    /// The material's diffuse colour (linear RGB, 0 to 1) where the MTL file gives one.
    pub(super) color: Option<[f64; 3]>,
    /// Indices into [`MeshFile::positions`], counter-clockwise as the file lists them.
    pub(super) triangles: Vec<[u32; 3]>,
    /// The material's diffuse texture file (`map_Kd`), where it names one that exists.
    pub(super) texture: Option<PathBuf>,
    /// Texture coordinates of each triangle's corners (`[0, 0]` where a corner has none); empty
    /// where the group has no texture.
    pub(super) uvs: Vec<[[f32; 2]; 3]>,
}

/// What an MTL file says of one material.
#[derive(Debug, Clone, PartialEq)]
struct MtlMaterial {
    name: String,
    color: Option<[f64; 3]>,
    texture: Option<PathBuf>,
}

impl MeshFile {
    /// Whether the file gave no vertex.
    pub(super) fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

/// Mesh files and textures read once per import: a file several elements name (a PartNet
/// part's visual and its collision, one texture on every drawer front) is read and parsed once,
/// and its texture shared by every mesh that shows it. Failures are not kept.
#[derive(Debug, Default)]
pub(super) struct MeshFiles {
    /// By path and the scale's bits.
    meshes: HashMap<(PathBuf, [u64; 3]), Arc<MeshFile>>,
    textures: HashMap<PathBuf, Arc<Texture>>,
}

impl MeshFiles {
    /// [`read_mesh`], once per path and scale.
    pub(super) fn mesh(&mut self, path: &Path, scale: Vector3<f64>) -> Result<Arc<MeshFile>> {
        let key = (
            path.to_path_buf(),
            [scale.x, scale.y, scale.z].map(f64::to_bits),
        );
        if let Some(mesh) = self.meshes.get(&key) {
            return Ok(Arc::clone(mesh));
        }
        let mesh = Arc::new(read_mesh(path, scale)?);
        self.meshes.insert(key, Arc::clone(&mesh));
        Ok(mesh)
    }

    /// [`read_texture`], once per path.
    pub(super) fn texture(&mut self, path: &Path) -> Result<Arc<Texture>> {
        if let Some(texture) = self.textures.get(path) {
            return Ok(Arc::clone(texture));
        }
        let texture = Arc::new(read_texture(path)?);
        self.textures
            .insert(path.to_path_buf(), Arc::clone(&texture));
        Ok(texture)
    }
}

/// Reads an OBJ, STL or DAE file (by its extension), scaling each vertex by `scale`.
pub(super) fn read_mesh(path: &Path, scale: Vector3<f64>) -> Result<MeshFile> {
    let name = path.display().to_string();
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let bytes = ajar_core::read_bounded(path, MAX_MESH_BYTES)
        .map_err(|e| Error::invalid(&name, format!("cannot read the mesh: {e}")))?;
    let mut mesh = match extension.as_deref() {
        Some("obj") => parse_obj(&String::from_utf8_lossy(&bytes), path)?,
        Some("stl") => parse_stl(&bytes).map_err(|why| Error::invalid(&name, why))?,
        Some("dae") => parse_collada(&bytes, path)?,
        _ => {
            return Err(Error::invalid(
                name,
                format!("mesh type {extension:?} is not supported; use OBJ, STL or DAE"),
            ))
        }
    };
    if mesh.is_empty() {
        return Err(Error::invalid(name, "the mesh has no vertices"));
    }
    for p in &mut mesh.positions {
        *p = p.component_mul(&scale);
    }
    Ok(mesh)
}

/// Parses OBJ text; `path` names the file in errors and locates its MTL files.
fn parse_obj(text: &str, path: &Path) -> Result<MeshFile> {
    let name = path.display().to_string();
    let mut positions = Vec::new();
    let mut texture_coords: Vec<[f32; 2]> = Vec::new();
    let mut materials: Vec<MtlMaterial> = Vec::new();
    // Per group: its material name, triangles and their corners' texture coordinates.
    type Group = (Option<String>, Vec<[u32; 3]>, Vec<[[f32; 2]; 3]>);
    let mut groups: Vec<Group> = Vec::new();
    let mut current: Option<String> = None;
    let mut triangles = 0usize;
    // 1-based or negative OBJ index into a list of `n` items.
    let resolve = |word: &str, n: usize| {
        word.parse::<i64>().ok().and_then(|i| {
            let n = n as i64;
            let k = if i < 0 { n + i } else { i - 1 };
            (0..n).contains(&k).then_some(k as usize)
        })
    };
    for (number, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                let v: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
                    return Err(Error::invalid(
                        &name,
                        format!("line {}: a vertex needs three finite numbers", number + 1),
                    ));
                }
                positions.push(Vector3::new(v[0], v[1], v[2]));
            }
            Some("vt") => {
                let t: Vec<f32> = words.take(2).filter_map(|w| w.parse().ok()).collect();
                let uv = match t.as_slice() {
                    [u, v] if u.is_finite() && v.is_finite() => [*u, *v],
                    [u] if u.is_finite() => [*u, 0.0],
                    _ => {
                        return Err(Error::invalid(
                            &name,
                            format!(
                                "line {}: a texture coordinate needs finite numbers",
                                number + 1
                            ),
                        ))
                    }
                };
                texture_coords.push(uv);
            }
            Some("f") => {
                let mut corners = Vec::new();
                for word in words {
                    let mut parts = word.split('/');
                    let Some(k) = resolve(parts.next().unwrap_or(""), positions.len()) else {
                        return Err(Error::invalid(
                            &name,
                            format!(
                                "line {}: face corner {word:?} names no vertex listed before it \
                                 ({} so far)",
                                number + 1,
                                positions.len()
                            ),
                        ));
                    };
                    // A file without any `vt` that still writes `a/t/n` loses nothing.
                    let t = parts
                        .next()
                        .filter(|t| !t.is_empty() && !texture_coords.is_empty());
                    let uv = match t {
                        None => [0.0, 0.0],
                        Some(t) => match resolve(t, texture_coords.len()) {
                            Some(i) => texture_coords[i],
                            None => {
                                return Err(Error::invalid(
                                    &name,
                                    format!(
                                        "line {}: face corner {word:?} names no texture \
                                         coordinate listed before it ({} so far)",
                                        number + 1,
                                        texture_coords.len()
                                    ),
                                ))
                            }
                        },
                    };
                    corners.push((k as u32, uv));
                }
                if corners.len() < 3 {
                    return Err(Error::invalid(
                        &name,
                        format!("line {}: a face needs at least three corners", number + 1),
                    ));
                }
                triangles += corners.len() - 2;
                if triangles > MAX_MESH_TRIANGLES {
                    return Err(Error::invalid(
                        &name,
                        format!("more than {MAX_MESH_TRIANGLES} triangles"),
                    ));
                }
                let group = match groups.iter().position(|(m, _, _)| *m == current) {
                    Some(g) => g,
                    None => {
                        groups.push((current.clone(), Vec::new(), Vec::new()));
                        groups.len() - 1
                    }
                };
                let (_, fan, uvs) = &mut groups[group];
                for k in 1..corners.len() - 1 {
                    let [a, b, c] = [corners[0], corners[k], corners[k + 1]];
                    fan.push([a.0, b.0, c.0]);
                    uvs.push([a.1, b.1, c.1]);
                }
            }
            Some("usemtl") => current = words.next().map(str::to_string),
            Some("mtllib") => {
                for file in words {
                    let mtl = path.parent().unwrap_or(Path::new(".")).join(file);
                    materials.extend(read_mtl(&mtl)?);
                }
            }
            _ => {}
        }
    }
    let groups = groups
        .into_iter()
        .map(|(material, triangles, uvs)| {
            let described = material.and_then(|m| materials.iter().find(|d| d.name == m));
            let texture = described.and_then(|d| d.texture.clone());
            MeshGroup {
                color: described.and_then(|d| d.color),
                triangles,
                uvs: if texture.is_some() { uvs } else { Vec::new() },
                texture,
            }
        })
        .collect();
    Ok(MeshFile { positions, groups })
}

/// The `Kd` colour and `map_Kd` texture of each `newmtl` block of an MTL file. A file that is
/// missing gives nothing, and so does a texture file that is missing (exporters often name
/// files they did not write); an MTL file that cannot be read is an error.
fn read_mtl(path: &Path) -> Result<Vec<MtlMaterial>> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = ajar_core::read_text(path, MAX_MTL_BYTES)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    let mut out: Vec<MtlMaterial> = Vec::new();
    for line in text.lines() {
        let mut words = line.split_whitespace();
        match (words.next(), out.last_mut()) {
            (Some("newmtl"), _) => {
                if let Some(name) = words.next() {
                    out.push(MtlMaterial {
                        name: name.to_string(),
                        color: None,
                        texture: None,
                    });
                }
            }
            (Some("Kd"), Some(material)) => {
                let c: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
                if let [r, g, b] = c.as_slice() {
                    if [r, g, b].iter().all(|x| x.is_finite()) {
                        material.color = Some([*r, *g, *b].map(|x| x.clamp(0.0, 1.0)));
                    }
                }
            }
            (Some("map_Kd"), Some(material)) => {
                // Options (`-s 1 1 1`, `-bm 0.5`) come first; the file name is last.
                if let Some(file) = words.last() {
                    let image = folder.join(file.replace('\\', "/"));
                    material.texture = image.exists().then_some(image);
                }
            }
            _ => {}
        }
    }
    Ok(out)
}

/// Reads a texture image (PNG or JPEG), shrunk by whole factors (averaging blocks) until no side
/// passes [`MAX_TEXTURE_SIDE`].
fn read_texture(path: &Path) -> Result<Texture> {
    let (width, height, rgb) = ajar_image::read_image_rgb8(path)?;
    let side = MAX_TEXTURE_SIDE as usize;
    let factor = width.max(height).div_ceil(side).max(1);
    let (w, h) = (width.div_ceil(factor), height.div_ceil(factor));
    let mut shrunk = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0u32; 3];
            let mut count = 0u32;
            for yy in y * factor..((y + 1) * factor).min(height) {
                for xx in x * factor..((x + 1) * factor).min(width) {
                    let at = (yy * width + xx) * 3;
                    for c in 0..3 {
                        sum[c] += u32::from(rgb[at + c]);
                    }
                    count += 1;
                }
            }
            shrunk.extend(sum.map(|v| (v / count.max(1)) as u8));
        }
    }
    Ok(Texture {
        source: path.display().to_string(),
        width: w as u32,
        height: h as u32,
        rgb: shrunk,
    })
}

/// Parses COLLADA with `mesh-loader` (its `<unit>` and node transforms applied; not its
/// `<up_axis>`, which the import's `--up` stands for): one group per geometry, in its
/// material's diffuse colour and texture.
fn parse_collada(bytes: &[u8], path: &Path) -> Result<MeshFile> {
    let name = path.display().to_string();
    let scene = mesh_loader::Loader::default()
        .load_collada_from_slice(bytes, path)
        .map_err(|e| Error::invalid(&name, format!("COLLADA: {e}")))?;
    let mut positions = Vec::new();
    let mut groups = Vec::new();
    let mut triangles = 0usize;
    for (k, mesh) in scene.meshes.iter().enumerate() {
        let material = scene.materials.get(k);
        let offset = positions.len();
        triangles += mesh.faces.len();
        if triangles > MAX_MESH_TRIANGLES {
            return Err(Error::invalid(
                &name,
                format!("more than {MAX_MESH_TRIANGLES} triangles"),
            ));
        }
        for v in &mesh.vertices {
            let p = Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]));
            if !p.iter().all(|x| x.is_finite()) {
                return Err(Error::invalid(&name, "a vertex is not finite"));
            }
            positions.push(p);
        }
        let n = mesh.vertices.len();
        let mut group_triangles = Vec::with_capacity(mesh.faces.len());
        for face in &mesh.faces {
            if face.iter().any(|&i| i as usize >= n) {
                return Err(Error::invalid(
                    &name,
                    format!("geometry {:?} has a face past its {n} vertices", mesh.name),
                ));
            }
            group_triangles.push(face.map(|i| i + offset as u32));
        }
        let texture = material
            .and_then(|m| m.texture.diffuse.clone())
            .filter(|image| image.exists());
        let coords = &mesh.texcoords[0];
        let uvs = if texture.is_some() && coords.len() == n {
            mesh.faces
                .iter()
                .map(|f| f.map(|i| coords[i as usize]))
                .collect()
        } else {
            Vec::new()
        };
        groups.push(MeshGroup {
            color: material
                .and_then(|m| m.color.diffuse)
                .map(|c| [c[0], c[1], c[2]].map(|x| f64::from(x).clamp(0.0, 1.0))),
            triangles: group_triangles,
            texture: if uvs.is_empty() { None } else { texture },
            uvs,
        });
    }
    Ok(MeshFile { positions, groups })
}

/// Parses ASCII or binary STL; the error says what is wrong.
fn parse_stl(bytes: &[u8]) -> std::result::Result<MeshFile, String> {
    let mut positions = Vec::new();
    let ascii = bytes.starts_with(b"solid") && String::from_utf8_lossy(bytes).contains("vertex");
    if ascii {
        for line in String::from_utf8_lossy(bytes).lines() {
            let mut words = line.split_whitespace();
            if words.next() != Some("vertex") {
                continue;
            }
            let v: Vec<f64> = words.take(3).filter_map(|w| w.parse().ok()).collect();
            if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
                return Err(format!("vertex line {line:?}: needs three finite numbers"));
            }
            positions.push(Vector3::new(v[0], v[1], v[2]));
        }
        if positions.len() % 3 != 0 {
            return Err(format!(
                "{} vertices do not make whole triangles",
                positions.len()
            ));
        }
    } else {
        if bytes.len() < 84 {
            return Err("binary STL shorter than its header".into());
        }
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count > MAX_MESH_TRIANGLES {
            return Err(format!(
                "binary STL says {count} triangles, over {MAX_MESH_TRIANGLES}"
            ));
        }
        if bytes.len() < 84 + count * 50 {
            return Err(format!(
                "binary STL says {count} triangles but is truncated"
            ));
        }
        let f = |at: usize| {
            f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]) as f64
        };
        for t in 0..count {
            for k in 0..3 {
                let at = 84 + t * 50 + 12 + k * 12;
                let v = Vector3::new(f(at), f(at + 4), f(at + 8));
                if !v.iter().all(|x| x.is_finite()) {
                    return Err(format!("triangle {t} has a vertex that is not finite"));
                }
                positions.push(v);
            }
        }
    }
    let n = positions.len() as u32;
    let triangles = (0..n / 3).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    Ok(MeshFile {
        positions,
        groups: vec![MeshGroup {
            color: None,
            triangles,
            texture: None,
            uvs: Vec::new(),
        }],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(tag: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ajar-mesh-file-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn obj_faces_become_fans_grouped_by_their_mtl_colours() {
        let dir = folder("obj");
        std::fs::write(
            dir.join("door.mtl"),
            "newmtl oak\nKd 0.6 0.4 0.2\nmap_Kd oak.png\nnewmtl brass\nKd 0.8 0.7 0.3\n",
        )
        .unwrap();
        let obj = dir.join("door.obj");
        std::fs::write(
            &obj,
            "mtllib door.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl oak\nf 1/1/1 2/2/1 3 4\n\
             usemtl brass\nv 0 0 1\nf -1 1 2\nusemtl oak\nf 1 3 4\n",
        )
        .unwrap();
        let mesh = read_mesh(&obj, Vector3::new(2.0, 1.0, 1.0)).unwrap();
        assert_eq!(mesh.positions.len(), 5);
        assert_eq!(mesh.positions[1], Vector3::new(2.0, 0.0, 0.0));
        assert_eq!(mesh.groups.len(), 2);
        assert_eq!(mesh.groups[0].color, Some([0.6, 0.4, 0.2]));
        assert_eq!(
            mesh.groups[0].triangles,
            vec![[0, 1, 2], [0, 2, 3], [0, 2, 3]]
        );
        assert_eq!(mesh.groups[1].color, Some([0.8, 0.7, 0.3]));
        assert_eq!(mesh.groups[1].triangles, vec![[4, 0, 1]]);
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn textured_groups_keep_their_image_and_corner_coordinates() {
        let dir = folder("textured");
        std::fs::create_dir_all(dir.join("images")).unwrap();
        ajar_image::write_png_rgb8(
            &dir.join("images/grain.png"),
            2,
            1,
            &[200, 150, 100, 90, 60, 30],
        )
        .unwrap();
        std::fs::write(
            dir.join("front.mtl"),
            "newmtl oak\nKd 0.6 0.4 0.2\nmap_Kd -s 1 1 1 images/grain.png\n\
             newmtl lost\nmap_Kd images/missing.png\n",
        )
        .unwrap();
        let obj = dir.join("front.obj");
        std::fs::write(
            &obj,
            "mtllib front.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n\
             vt 0 1\nusemtl oak\nf 1/1 2/2 3/3 4/4\nusemtl lost\nf 1/1 2/2 3/3\n",
        )
        .unwrap();
        let mesh = read_mesh(&obj, Vector3::repeat(1.0)).unwrap();
        let oak = &mesh.groups[0];
        assert_eq!(
            oak.texture.as_deref(),
            Some(dir.join("images/grain.png").as_path())
        );
        assert_eq!(
            oak.uvs,
            vec![
                [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
                [[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
            ]
        );
        // A texture that is missing leaves the group untextured.
        assert_eq!(mesh.groups[1].texture, None);
        assert!(mesh.groups[1].uvs.is_empty());
        std::fs::write(&obj, "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nf 1/1 2/2 3/3\n").unwrap();
        let err = read_mesh(&obj, Vector3::repeat(1.0))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("front.obj") && err.contains("texture coordinate"),
            "{err}"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    /// A COLLADA file as ROS packages ship them: a square in centimetres in a painted material.
    const SQUARE_DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_effects>
    <effect id="sage-effect"><profile_COMMON><technique sid="common"><lambert>
      <diffuse><color sid="diffuse">0.3 0.4 0.3 1</color></diffuse>
    </lambert></technique></profile_COMMON></effect>
  </library_effects>
  <library_materials>
    <material id="sage-material" name="sage"><instance_effect url="#sage-effect"/></material>
  </library_materials>
  <library_geometries>
    <geometry id="square-mesh" name="square"><mesh>
      <source id="square-positions">
        <float_array id="square-positions-array" count="12">0 0 0 50 0 0 50 50 0 0 50 0</float_array>
        <technique_common><accessor source="#square-positions-array" count="4" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="square-vertices"><input semantic="POSITION" source="#square-positions"/></vertices>
      <triangles material="sage-material" count="2">
        <input semantic="VERTEX" source="#square-vertices" offset="0"/>
        <p>0 1 2 0 2 3</p>
      </triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="Scene" name="Scene">
      <node id="square" name="square" type="NODE">
        <instance_geometry url="#square-mesh" name="square">
          <bind_material><technique_common>
            <instance_material symbol="sage-material" target="#sage-material"/>
          </technique_common></bind_material>
        </instance_geometry>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
"##;

    #[test]
    fn collada_is_read_in_metres_in_its_material_colour() {
        let dir = folder("dae");
        let path = dir.join("square.dae");
        std::fs::write(&path, SQUARE_DAE).unwrap();
        let mesh = read_mesh(&path, Vector3::repeat(1.0)).unwrap();
        assert_eq!(mesh.groups.len(), 1);
        let group = &mesh.groups[0];
        assert_eq!(group.triangles.len(), 2);
        let far = mesh
            .positions
            .iter()
            .fold(0.0f64, |m, p| m.max(p.x).max(p.y));
        assert!((far - 0.5).abs() < 1e-6, "50 cm is 0.5 m: {far}");
        let color = group.color.unwrap();
        assert!((color[1] - 0.4).abs() < 1e-6, "{color:?}");
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn bad_meshes_are_refused_naming_the_file_and_the_fault() {
        let dir = folder("bad");
        let cases = [
            ("a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n", "names no vertex"),
            (
                "b.obj",
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
                "three corners",
            ),
            ("c.obj", "v 0 nan 0\n", "three finite numbers"),
            ("d.obj", "# nothing\n", "no vertices"),
            (
                "e.stl",
                "solid x\nvertex 0 0 0\nvertex 1 0 0\nendsolid\n",
                "whole triangles",
            ),
            ("f.dae", "<COLLADA", "COLLADA:"),
            ("g.ply", "ply", "not supported"),
        ];
        for (file, text, fault) in cases {
            let path = dir.join(file);
            std::fs::write(&path, text).unwrap();
            let err = read_mesh(&path, Vector3::repeat(1.0))
                .unwrap_err()
                .to_string();
            assert!(err.contains(file) && err.contains(fault), "{file}: {err}");
        }
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn binary_and_ascii_stl_give_the_same_triangle() {
        let dir = folder("stl");
        let mut binary = vec![0u8; 80];
        binary.extend(1u32.to_le_bytes());
        binary.extend([0u8; 12]);
        for v in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
            v.iter().for_each(|x| binary.extend(x.to_le_bytes()));
        }
        binary.extend([0u8; 2]);
        std::fs::write(dir.join("b.stl"), &binary).unwrap();
        std::fs::write(
            dir.join("a.stl"),
            "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
             vertex 0 1 0\nendloop\nendfacet\nendsolid t\n",
        )
        .unwrap();
        let a = read_mesh(&dir.join("a.stl"), Vector3::repeat(1.0)).unwrap();
        let b = read_mesh(&dir.join("b.stl"), Vector3::repeat(1.0)).unwrap();
        assert_eq!(a, b);
        assert_eq!(a.groups[0].triangles, vec![[0, 1, 2]]);
        binary.truncate(100);
        std::fs::write(dir.join("c.stl"), &binary).unwrap();
        let err = read_mesh(&dir.join("c.stl"), Vector3::repeat(1.0)).unwrap_err();
        assert!(err.to_string().contains("truncated"), "{err}");
        std::fs::remove_dir_all(dir).ok();
    }
}

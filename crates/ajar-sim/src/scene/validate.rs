//! Validation of a scene description: every value checked, and an error that names the field
//! (`units[2].fronts[0].width: must be positive`).
//!
//! What it is for: refusing impossible scenes when they are read or generated. What it is not: a
//! check of whether a scene is sensible for the robot (reachability, clutter in the way).

use std::collections::HashSet;
use std::sync::Arc;

use ajar_core::{Error, Result};

use super::format::{
    FramedPanel, Front, FrontKind, PanelStyle, Scene, Stile, Unit, VisualMesh, SCHEMA_VERSION,
};

/// The longest side of a mesh's texture (px): imported images are shrunk to it, which keeps a
/// scene's size in bounds and is finer than the camera resolves a front from 0.5 m.
pub const MAX_TEXTURE_SIDE: u32 = 512;

/// The most collision boxes a unit may have (an imported carcass's computed decomposition).
pub const MAX_COLLISION_BOXES: usize = 160;

/// The longest side a room may have (m): far beyond any room a Stretch works in, and small
/// enough that the renderer's and planner's grids stay bounded.
pub const MAX_ROOM_SIDE_M: f64 = 100.0;
/// The most point lights a scene may have: each costs a shadow map and a term per pixel.
pub const MAX_LIGHTS: usize = 64;
/// The most units, fronts (over all units) and clutter items a scene may have.
pub const MAX_UNITS: usize = 1_000;
/// See [`MAX_UNITS`].
pub const MAX_FRONTS: usize = 10_000;
/// See [`MAX_UNITS`].
pub const MAX_CLUTTER: usize = 10_000;
/// The most triangles a scene's meshes may have together (imported objects' visuals): about
/// 100 MB of vertices, several detailed scanned cabinets.
pub const MAX_VISUAL_TRIANGLES: usize = 4_000_000;

impl Scene {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<()> {
        if self.schema_version != SCHEMA_VERSION {
            return Err(Error::invalid(
                "schema_version",
                format!(
                    "is {}, this ajar reads version {SCHEMA_VERSION}",
                    self.schema_version
                ),
            ));
        }
        let room = &self.room;
        positive_all("room.size", &room.size)?;
        if let Some(side) = room.size.iter().find(|&&side| side > MAX_ROOM_SIDE_M) {
            return Err(Error::invalid(
                "room.size",
                format!("a side of {side} m is longer than the {MAX_ROOM_SIDE_M} m allowed"),
            ));
        }
        let fronts: usize = self.units.iter().map(|u| u.fronts.len()).sum();
        for (field, count, max) in [
            ("lights", self.lights.len(), MAX_LIGHTS),
            ("units", self.units.len(), MAX_UNITS),
            ("units[].fronts", fronts, MAX_FRONTS),
            ("clutter", self.clutter.len(), MAX_CLUTTER),
        ] {
            if count > max {
                return Err(Error::invalid(
                    field,
                    format!("{count} entries, more than the {max} a scene may have"),
                ));
            }
        }
        color("room.floor_material.color", &room.floor_material.color)?;
        color("room.wall_material.color", &room.wall_material.color)?;
        for (i, light) in self.lights.iter().enumerate() {
            finite_all(&format!("lights[{i}].position"), &light.position)?;
            non_negative(&format!("lights[{i}].intensity"), light.intensity)?;
            color(&format!("lights[{i}].color"), &light.color)?;
        }
        let mut ids: HashSet<&str> = HashSet::new();
        let mut triangles = 0usize;
        for (i, unit) in self.units.iter().enumerate() {
            let at = format!("units[{i}]");
            unique(&mut ids, &unit.id, &format!("{at}.id"))?;
            finite_all(
                &format!("{at}.pose"),
                &[unit.pose.x, unit.pose.y, unit.pose.yaw],
            )?;
            positive(&format!("{at}.width"), unit.width)?;
            positive(&format!("{at}.depth"), unit.depth)?;
            positive(&format!("{at}.height"), unit.height)?;
            non_negative(&format!("{at}.elevation"), unit.elevation)?;
            non_negative(&format!("{at}.plinth"), unit.plinth)?;
            if unit.plinth >= unit.height {
                return Err(Error::invalid(
                    format!("{at}.plinth"),
                    "must be lower than the unit",
                ));
            }
            color(
                &format!("{at}.carcass_material.color"),
                &unit.carcass_material.color,
            )?;
            if let Some(top) = &unit.countertop {
                positive(&format!("{at}.countertop.thickness"), top.thickness)?;
                non_negative(&format!("{at}.countertop.overhang"), top.overhang)?;
                color(
                    &format!("{at}.countertop.material.color"),
                    &top.material.color,
                )?;
            }
            visual_meshes(&format!("{at}.visuals"), &unit.visuals, &mut triangles)?;
            if unit.collision.len() > MAX_COLLISION_BOXES {
                return Err(Error::invalid(
                    format!("{at}.collision"),
                    format!(
                        "{} boxes: at most {MAX_COLLISION_BOXES}",
                        unit.collision.len()
                    ),
                ));
            }
            for (k, b) in unit.collision.iter().enumerate() {
                finite_all(&format!("{at}.collision[{k}].centre"), &b.centre)?;
                positive_all(&format!("{at}.collision[{k}].size"), &b.size)?;
            }
            for (k, stile) in unit.stiles.iter().enumerate() {
                validate_stile(unit, stile, &format!("{at}.stiles[{k}]"))?;
            }
            for (k, front) in unit.fronts.iter().enumerate() {
                let at = format!("{at}.fronts[{k}]");
                unique(&mut ids, &front.id, &format!("{at}.id"))?;
                validate_front(unit, front, &at)?;
                visual_meshes(&format!("{at}.visuals"), &front.visuals, &mut triangles)?;
            }
        }
        for (i, item) in self.clutter.iter().enumerate() {
            finite_all(&format!("clutter[{i}].position"), &item.position)?;
            finite_all(&format!("clutter[{i}].yaw"), &[item.yaw])?;
            positive_all(&format!("clutter[{i}].size"), &item.size)?;
            color(
                &format!("clutter[{i}].material.color"),
                &item.material.color,
            )?;
        }
        Ok(())
    }
}

fn validate_front(unit: &Unit, front: &Front, at: &str) -> Result<()> {
    for (name, value) in [
        ("left", front.left),
        ("bottom", front.bottom),
        ("gap", front.gap),
    ] {
        non_negative(&format!("{at}.{name}"), value)?;
    }
    for (name, value) in [
        ("width", front.width),
        ("height", front.height),
        ("thickness", front.thickness),
    ] {
        positive(&format!("{at}.{name}"), value)?;
    }
    if front.left + front.width > unit.width + 1e-9 {
        return Err(Error::invalid(
            format!("{at}.width"),
            format!(
                "left + width = {} runs past the unit's width {}",
                front.left + front.width,
                unit.width
            ),
        ));
    }
    if front.bottom + front.height > unit.height + 1e-9 {
        return Err(Error::invalid(
            format!("{at}.height"),
            format!(
                "bottom + height = {} runs past the unit's height {}",
                front.bottom + front.height,
                unit.height
            ),
        ));
    }
    if 2.0 * front.gap >= front.width.min(front.height) {
        return Err(Error::invalid(format!("{at}.gap"), "leaves no panel"));
    }
    color(&format!("{at}.material.color"), &front.material.color)?;
    match (front.kind, front.hinge, front.drawer_depth) {
        (FrontKind::Door, None, _) => {
            return Err(Error::invalid(
                format!("{at}.hinge"),
                "a door needs a hinge",
            ))
        }
        (FrontKind::Drawer, Some(_), _) => {
            return Err(Error::invalid(
                format!("{at}.hinge"),
                "a drawer has no hinge",
            ))
        }
        (FrontKind::Drawer, None, Some(depth)) => {
            positive(&format!("{at}.drawer_depth"), depth)?;
            if depth > unit.depth {
                return Err(Error::invalid(
                    format!("{at}.drawer_depth"),
                    format!("{depth} is deeper than the unit ({})", unit.depth),
                ));
            }
        }
        (FrontKind::Drawer, None, None) => {
            return Err(Error::invalid(
                format!("{at}.drawer_depth"),
                "a drawer needs a depth",
            ))
        }
        (FrontKind::Door, Some(_), Some(_)) => {
            return Err(Error::invalid(
                format!("{at}.drawer_depth"),
                "only drawers have a depth",
            ))
        }
        (FrontKind::Door, Some(_), None) => {}
    }
    let joint = &front.joint;
    let j = format!("{at}.joint");
    finite_all(&j, &[joint.lower, joint.upper, joint.initial])?;
    if joint.lower > joint.upper {
        return Err(Error::invalid(format!("{j}.upper"), "is below lower"));
    }
    if joint.initial < joint.lower || joint.initial > joint.upper {
        return Err(Error::invalid(
            format!("{j}.initial"),
            "lies outside [lower, upper]",
        ));
    }
    if front.kind == FrontKind::Door && joint.upper > std::f64::consts::PI {
        return Err(Error::invalid(
            format!("{j}.upper"),
            "a door cannot open more than pi rad",
        ));
    }
    if let Some(depth) = front.drawer_depth {
        if joint.upper > depth {
            return Err(Error::invalid(
                format!("{j}.upper"),
                "a drawer cannot slide out further than its depth",
            ));
        }
    }
    non_negative(&format!("{j}.damping"), joint.damping)?;
    non_negative(&format!("{j}.friction"), joint.friction)?;
    positive(&format!("{j}.mass"), joint.mass)?;
    if let Some(recoil) = joint.recoil {
        non_negative(&format!("{j}.recoil.stiffness"), recoil.stiffness)?;
        finite_all(&format!("{j}.recoil.rest"), &[recoil.rest])?;
    }
    if let Some(handle) = &front.handle {
        let h = format!("{at}.handle");
        for (name, value) in [
            ("length", handle.length),
            ("diameter", handle.diameter),
            ("standoff", handle.standoff),
        ] {
            positive(&format!("{h}.{name}"), value)?;
        }
        for (name, value) in [("u", handle.u), ("v", handle.v)] {
            if !(0.0..=1.0).contains(&value) {
                return Err(Error::invalid(
                    format!("{h}.{name}"),
                    format!("{value} must lie in [0, 1]"),
                ));
            }
        }
        color(&format!("{h}.material.color"), &handle.material.color)?;
    }
    if let Some(panel) = &front.panel {
        validate_panel(panel, &format!("{at}.panel"))?;
    }
    Ok(())
}

/// A stile lies within the unit's face.
fn validate_stile(unit: &Unit, stile: &Stile, at: &str) -> Result<()> {
    non_negative(&format!("{at}.left"), stile.left)?;
    non_negative(&format!("{at}.bottom"), stile.bottom)?;
    positive(&format!("{at}.width"), stile.width)?;
    positive(&format!("{at}.height"), stile.height)?;
    if stile.left + stile.width > unit.width + 1e-9
        || stile.bottom + stile.height > unit.height + 1e-9
    {
        return Err(Error::invalid(at, "runs past the unit's face"));
    }
    Ok(())
}

/// A frame's rails are at most a fifth of a metre wide and stand at most 5 cm proud.
fn validate_panel(panel: &FramedPanel, at: &str) -> Result<()> {
    positive(&format!("{at}.rail"), panel.rail)?;
    positive(&format!("{at}.proud"), panel.proud)?;
    if panel.rail > 0.2 {
        return Err(Error::invalid(
            format!("{at}.rail"),
            format!("{} m is wider than a rail (at most 0.2 m)", panel.rail),
        ));
    }
    if panel.proud > 0.05 {
        return Err(Error::invalid(
            format!("{at}.proud"),
            format!(
                "{} m stands out more than a frame (at most 0.05 m)",
                panel.proud
            ),
        ));
    }
    if let Some(glass) = &panel.glass {
        if panel.style != PanelStyle::Glass {
            return Err(Error::invalid(
                format!("{at}.glass"),
                format!("only a glass panel has glass (style is {:?})", panel.style),
            ));
        }
        color(&format!("{at}.glass.color"), &glass.color)?;
    }
    if let Some(bars) = &panel.glazing_bars {
        let field = format!("{at}.glazing_bars");
        if panel.style != PanelStyle::Glass {
            return Err(Error::invalid(
                field,
                format!(
                    "only a glass panel has glazing bars (style is {:?})",
                    panel.style
                ),
            ));
        }
        for (name, panes) in [("columns", bars.columns), ("rows", bars.rows)] {
            if !(1..=6).contains(&panes) {
                return Err(Error::invalid(
                    format!("{field}.{name}"),
                    format!("{panes} panes; a glazed door has 1 to 6"),
                ));
            }
        }
        positive(&format!("{field}.width"), bars.width)?;
        if bars.width > 0.05 {
            return Err(Error::invalid(
                format!("{field}.width"),
                format!(
                    "{} m is wider than a glazing bar (at most 0.05 m)",
                    bars.width
                ),
            ));
        }
    }
    Ok(())
}

/// Every triangle names a vertex the mesh has, every vertex is finite, and the scene's meshes
/// together stay under [`MAX_VISUAL_TRIANGLES`] (`total` counts across calls).
fn visual_meshes(field: &str, meshes: &[Arc<VisualMesh>], total: &mut usize) -> Result<()> {
    for (m, mesh) in meshes.iter().enumerate() {
        let at = format!("{field}[{m}]");
        color(&format!("{at}.material.color"), &mesh.material.color)?;
        if let Some(v) = mesh
            .vertices
            .iter()
            .position(|v| v.iter().any(|x| !x.is_finite()))
        {
            return Err(Error::invalid(
                format!("{at}.vertices[{v}]"),
                "is not finite",
            ));
        }
        let n = mesh.vertices.len();
        if let Some(t) = mesh
            .triangles
            .iter()
            .position(|t| t.iter().any(|&i| i as usize >= n))
        {
            return Err(Error::invalid(
                format!("{at}.triangles[{t}]"),
                format!("names a vertex past the {n} the mesh has"),
            ));
        }
        if !mesh.uvs.is_empty() && mesh.uvs.len() != mesh.triangles.len() {
            return Err(Error::invalid(
                format!("{at}.uvs"),
                format!(
                    "has {} triangles' coordinates for {} triangles",
                    mesh.uvs.len(),
                    mesh.triangles.len()
                ),
            ));
        }
        if mesh.uvs.iter().flatten().flatten().any(|x| !x.is_finite()) {
            return Err(Error::invalid(format!("{at}.uvs"), "is not finite"));
        }
        if let Some(texture) = &mesh.texture {
            let (w, h) = (texture.width as usize, texture.height as usize);
            if w == 0 || h == 0 || w.max(h) > MAX_TEXTURE_SIDE as usize {
                return Err(Error::invalid(
                    format!("{at}.texture"),
                    format!("{w} x {h} px: each side must be 1 to {MAX_TEXTURE_SIDE}"),
                ));
            }
            if texture.rgb.len() != w * h * 3 {
                return Err(Error::invalid(
                    format!("{at}.texture.rgb"),
                    format!("has {} bytes for {w} x {h} RGB pixels", texture.rgb.len()),
                ));
            }
        }
        *total += mesh.triangles.len();
        if *total > MAX_VISUAL_TRIANGLES {
            return Err(Error::invalid(
                at,
                format!("the scene's meshes pass {MAX_VISUAL_TRIANGLES} triangles"),
            ));
        }
    }
    Ok(())
}

fn finite_all(field: &str, values: &[f64]) -> Result<()> {
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(Error::invalid(field, format!("{v} is not a finite number")));
    }
    Ok(())
}

fn positive(field: &str, value: f64) -> Result<()> {
    finite_all(field, &[value])?;
    if value <= 0.0 {
        return Err(Error::invalid(
            field,
            format!("must be positive, got {value}"),
        ));
    }
    Ok(())
}

fn positive_all(field: &str, values: &[f64]) -> Result<()> {
    values.iter().try_for_each(|&v| positive(field, v))
}

fn non_negative(field: &str, value: f64) -> Result<()> {
    finite_all(field, &[value])?;
    if value < 0.0 {
        return Err(Error::invalid(
            field,
            format!("must not be negative, got {value}"),
        ));
    }
    Ok(())
}

fn color(field: &str, rgb: &[f64; 3]) -> Result<()> {
    finite_all(field, rgb)?;
    if rgb.iter().any(|c| !(0.0..=1.0).contains(c)) {
        return Err(Error::invalid(field, format!("{rgb:?} must lie in [0, 1]")));
    }
    Ok(())
}

fn unique<'a>(seen: &mut HashSet<&'a str>, id: &'a str, field: &str) -> Result<()> {
    if id.is_empty() {
        return Err(Error::invalid(field, "is empty"));
    }
    if !seen.insert(id) {
        return Err(Error::invalid(field, format!("{id:?} is used twice")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, GenerateParams, GlazingBars};

    fn sample() -> Scene {
        generate(5, &GenerateParams::default())
    }

    #[test]
    fn a_scene_past_the_size_caps_is_refused_in_linear_time() {
        let mut huge_room = sample();
        huge_room.room.size[0] = 1e9;
        let err = huge_room.validate().unwrap_err().to_string();
        assert!(
            err.contains("room.size") && err.contains("1000000000"),
            "{err}"
        );

        let mut lights = sample();
        lights.lights = vec![lights.lights[0]; MAX_LIGHTS + 1];
        let err = lights.validate().unwrap_err().to_string();
        assert!(
            err.contains("lights") && err.contains("65 entries"),
            "{err}"
        );

        // 10^6 fronts: the id check is a set, the cap refuses the count before any front is looked at.
        let mut fronts = sample();
        let front = fronts.units[0].fronts[0].clone();
        fronts.units[0].fronts = (0..1_000_000)
            .map(|i| Front {
                id: format!("f{i}"),
                ..front.clone()
            })
            .collect();
        let err = fronts.validate().unwrap_err().to_string();
        assert!(
            err.contains("units[].fronts") && err.contains("more than the 10000"),
            "{err}"
        );

        // Under the cap, ids are checked in one pass: a duplicate among many is found.
        let mut duplicate = sample();
        let n = MAX_FRONTS - 100;
        duplicate.units[0].fronts = (0..n)
            .map(|i| Front {
                id: format!("f{}", i.min(n - 2)),
                ..front.clone()
            })
            .collect();
        let err = duplicate.validate().unwrap_err().to_string();
        assert!(err.contains("is used twice"), "{err}");
    }

    #[test]
    fn unknown_fields_and_impossible_values_name_the_field() {
        let json = sample().to_json();
        let unknown = json.replacen("\"depth\":", "\"dept\": 1.0, \"depth\":", 1);
        let err = Scene::from_json_str(&unknown, "kitchen.json")
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("kitchen.json") && err.contains("dept"),
            "{err}"
        );

        let mut negative = sample();
        negative.units[1].fronts[0].width = -0.2;
        let err = negative.validate().unwrap_err().to_string();
        assert!(
            err.contains("units[1].fronts[0].width") && err.contains("positive"),
            "{err}"
        );

        let mut nan = sample();
        nan.room.size[1] = f64::NAN;
        assert!(nan
            .validate()
            .unwrap_err()
            .to_string()
            .contains("room.size"));

        let mut handle = sample();
        if let Some(h) = handle.units[0].fronts[0].handle.as_mut() {
            h.u = 1.5;
        }
        assert!(handle
            .validate()
            .unwrap_err()
            .to_string()
            .contains("units[0].fronts[0].handle.u"));

        let mut version = sample();
        version.schema_version = 7;
        assert!(version
            .validate()
            .unwrap_err()
            .to_string()
            .contains("schema_version"));

        let mut door = sample();
        let front = &mut door.units[0].fronts[0];
        front.kind = FrontKind::Door;
        front.hinge = None;
        front.drawer_depth = None;
        assert!(door.validate().unwrap_err().to_string().contains("hinge"));

        let mut duplicate = sample();
        let id = duplicate.units[0].id.clone();
        duplicate.units[1].id = id;
        assert!(duplicate
            .validate()
            .unwrap_err()
            .to_string()
            .contains("used twice"));

        let mut framed = sample();
        framed.units[0].fronts[0].panel = Some(FramedPanel {
            style: PanelStyle::Shaker,
            rail: 0.06,
            proud: 0.2,
            glass: None,
            glazing_bars: None,
        });
        let err = framed.validate().unwrap_err().to_string();
        assert!(err.contains("units[0].fronts[0].panel.proud"), "{err}");
        // Round trip through JSON keeps the frame; a good one passes.
        if let Some(panel) = framed.units[0].fronts[0].panel.as_mut() {
            panel.proud = 0.01;
        }
        let back = Scene::from_json_str(&framed.to_json(), "framed.json").unwrap();
        assert_eq!(back, framed);

        // Glazing bars: only on glass, 1-6 panes each way, a bar at most 5 cm wide.
        let bars = GlazingBars {
            columns: 2,
            rows: 3,
            width: 0.02,
        };
        let mut glazed = framed.clone();
        if let Some(panel) = glazed.units[0].fronts[0].panel.as_mut() {
            panel.glazing_bars = Some(bars);
        }
        let err = glazed.validate().unwrap_err().to_string();
        assert!(
            err.contains("panel.glazing_bars") && err.contains("only a glass panel"),
            "{err}"
        );
        for (bad, field) in [
            (GlazingBars { rows: 0, ..bars }, "glazing_bars.rows"),
            (GlazingBars { columns: 7, ..bars }, "glazing_bars.columns"),
            (
                GlazingBars {
                    width: 0.08,
                    ..bars
                },
                "glazing_bars.width",
            ),
            (
                GlazingBars {
                    width: f64::NAN,
                    ..bars
                },
                "glazing_bars.width",
            ),
        ] {
            if let Some(panel) = glazed.units[0].fronts[0].panel.as_mut() {
                panel.style = PanelStyle::Glass;
                panel.glazing_bars = Some(bad);
            }
            let err = glazed.validate().unwrap_err().to_string();
            assert!(err.contains(field), "{field}: {err}");
        }
        if let Some(panel) = glazed.units[0].fronts[0].panel.as_mut() {
            panel.glazing_bars = Some(bars);
        }
        glazed.validate().unwrap();
        let back = Scene::from_json_str(&glazed.to_json(), "glazed.json").unwrap();
        assert_eq!(back, glazed);

        let mut stile = sample();
        let width = stile.units[0].width;
        stile.units[0].stiles.push(Stile {
            left: width - 0.02,
            bottom: 0.1,
            width: 0.04,
            height: 0.5,
        });
        let err = stile.validate().unwrap_err().to_string();
        assert!(
            err.contains("units[0].stiles[0]") && err.contains("face"),
            "{err}"
        );
    }
}

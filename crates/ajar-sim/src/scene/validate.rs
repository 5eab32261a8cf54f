//! Validation of a scene description: every value checked, and an error that names the field
//! (`units[2].fronts[0].width: must be positive`).
//!
//! What it is for: refusing impossible scenes when they are read or generated. What it is not: a
//! check of whether a scene is sensible for the robot (reachability, clutter in the way).

use ajar_core::{Error, Result};

use super::format::{Front, FrontKind, Scene, Unit, SCHEMA_VERSION};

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
        color("room.floor_material.color", &room.floor_material.color)?;
        color("room.wall_material.color", &room.wall_material.color)?;
        for (i, light) in self.lights.iter().enumerate() {
            finite_all(&format!("lights[{i}].position"), &light.position)?;
            non_negative(&format!("lights[{i}].intensity"), light.intensity)?;
            color(&format!("lights[{i}].color"), &light.color)?;
        }
        let mut ids: Vec<&str> = Vec::new();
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
            for (k, front) in unit.fronts.iter().enumerate() {
                let at = format!("{at}.fronts[{k}]");
                unique(&mut ids, &front.id, &format!("{at}.id"))?;
                validate_front(unit, front, &at)?;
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

fn unique<'a>(seen: &mut Vec<&'a str>, id: &'a str, field: &str) -> Result<()> {
    if id.is_empty() {
        return Err(Error::invalid(field, "is empty"));
    }
    if seen.contains(&id) {
        return Err(Error::invalid(field, format!("{id:?} is used twice")));
    }
    seen.push(id);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{generate, GenerateParams};

    fn sample() -> Scene {
        generate(5, &GenerateParams::default())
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
    }
}

//! Reading a URDF into a [`KinematicTree`].
//!
//! Parsing is urdf-rs's; this module turns its structures into a validated tree and turns every
//! problem into an error that names the file and the offending element. Collision geometry keeps
//! boxes, cylinders and spheres; meshes (which need files we do not load) are dropped, and the
//! Stretch model substitutes its own primitives for those links.

use std::path::Path;

use nalgebra::{Unit, Vector3};

use ajar_core::{isometry_from_xyz_rpy, rpy_from_rotation};
use ajar_core::{Error, Result, Shape};

use crate::tree::{Joint, JointKind, KinematicTree, Link, LinkShape, PositionLimits};

/// Reads and validates a URDF file.
pub fn read_urdf_file(path: &Path) -> Result<KinematicTree> {
    let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
    parse_urdf(&text, &path.display().to_string())
}

/// Parses and validates URDF text; `source` names it in errors.
pub fn parse_urdf(text: &str, source: &str) -> Result<KinematicTree> {
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| Error::invalid(source, format!("not a valid URDF: {e}")))?;
    if robot.links.is_empty() {
        return Err(Error::invalid(source, "the URDF has no links"));
    }
    let links: Vec<Link> = robot
        .links
        .iter()
        .map(|link| convert_link(link, source))
        .collect::<Result<_>>()?;
    if robot.links.len() > crate::tree::MAX_LINKS || robot.joints.len() > crate::tree::MAX_LINKS {
        return Err(Error::invalid(
            source,
            format!(
                "{} links and {} joints, more than the {} a model may have",
                robot.links.len(),
                robot.joints.len(),
                crate::tree::MAX_LINKS
            ),
        ));
    }
    let by_name: std::collections::HashMap<&str, usize> = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    let link_index = |name: &str, joint: &str, role: &str| -> Result<usize> {
        by_name.get(name).copied().ok_or_else(|| {
            Error::invalid(
                source,
                format!("joint {joint:?} names {role} link {name:?}, which is not defined"),
            )
        })
    };
    let mut joints = Vec::with_capacity(robot.joints.len());
    for joint in &robot.joints {
        let kind = match joint.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(Error::invalid(
                    source,
                    format!(
                        "joint {:?} has type {other:?}, which ajar does not support",
                        joint.name
                    ),
                ))
            }
        };
        let xyz = joint.origin.xyz.0;
        let rpy = joint.origin.rpy.0;
        if !xyz.iter().chain(rpy.iter()).all(|v| v.is_finite()) {
            return Err(Error::invalid(
                source,
                format!(
                    "joint {:?} origin xyz {xyz:?} rpy {rpy:?} is not finite",
                    joint.name
                ),
            ));
        }
        let raw_axis = Vector3::from(joint.axis.xyz.0);
        let axis = if kind.is_moving() {
            let norm = raw_axis.norm();
            if !norm.is_finite() || norm < 1e-9 {
                return Err(Error::invalid(
                    source,
                    format!(
                        "joint {:?} has axis {:?}, which has no direction",
                        joint.name,
                        raw_axis.as_slice()
                    ),
                ));
            }
            Unit::new_normalize(raw_axis)
        } else {
            Vector3::z_axis()
        };
        let limits = match kind {
            JointKind::Revolute | JointKind::Prismatic => {
                let (lower, upper) = (joint.limit.lower, joint.limit.upper);
                if lower.is_nan() || upper.is_nan() {
                    return Err(Error::invalid(
                        source,
                        format!("joint {:?} has a NaN limit", joint.name),
                    ));
                }
                Some(PositionLimits { lower, upper })
            }
            _ => None,
        };
        if joint.mimic.is_some() {
            // A mimic joint is driven through its leader; the Stretch URDFs have none.
            return Err(Error::invalid(
                source,
                format!(
                    "joint {:?} is a mimic joint, which ajar does not support",
                    joint.name
                ),
            ));
        }
        joints.push(Joint {
            name: joint.name.clone(),
            kind,
            parent: link_index(&joint.parent.link, &joint.name, "parent")?,
            child: link_index(&joint.child.link, &joint.name, "child")?,
            origin: isometry_from_xyz_rpy(xyz, rpy),
            axis,
            limits,
        });
    }
    KinematicTree::new(&robot.name, links, joints, source)
}

fn convert_link(link: &urdf_rs::Link, source: &str) -> Result<Link> {
    let mut collision = Vec::new();
    for (k, c) in link.collision.iter().enumerate() {
        let shape = match &c.geometry {
            urdf_rs::Geometry::Box { size } => Shape::Box {
                half_extents: Vector3::from(size.0) * 0.5,
            },
            urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
                radius: *radius,
                half_height: length * 0.5,
            },
            urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: *radius },
            urdf_rs::Geometry::Capsule { radius, length } => Shape::Cylinder {
                // A capsule's bounding cylinder: conservative for collision checking.
                radius: *radius,
                half_height: length * 0.5 + radius,
            },
            urdf_rs::Geometry::Mesh { .. } => continue,
        };
        let what = format!("link {:?} collision {k}", link.name);
        shape.validate(&format!("{source}: {what}"))?;
        let (xyz, rpy) = (c.origin.xyz.0, c.origin.rpy.0);
        if !xyz.iter().chain(rpy.iter()).all(|v| v.is_finite()) {
            return Err(Error::invalid(
                source,
                format!("{what} origin is not finite"),
            ));
        }
        collision.push(LinkShape {
            shape,
            link_from_shape: isometry_from_xyz_rpy(xyz, rpy),
        });
    }
    Ok(Link {
        name: link.name.clone(),
        collision,
    })
}

/// Writes a tree as URDF text (joints, limits and primitive collision shapes; no inertia or
/// visuals). Reading it back with [`parse_urdf`] gives the same kinematics.
pub fn write_urdf(tree: &KinematicTree) -> String {
    use std::fmt::Write;
    let xyz_rpy = |pose: &nalgebra::Isometry3<f64>| {
        let t = pose.translation.vector;
        let [r, p, y] = rpy_from_rotation(&pose.rotation);
        format!(
            r#"<origin xyz="{:?} {:?} {:?}" rpy="{:?} {:?} {:?}"/>"#,
            t.x, t.y, t.z, r, p, y
        )
    };
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0"?>"#);
    let _ = writeln!(out, r#"<robot name="{}">"#, xml_escape(&tree.name));
    for link in tree.links() {
        if link.collision.is_empty() {
            let _ = writeln!(out, r#"  <link name="{}"/>"#, xml_escape(&link.name));
            continue;
        }
        let _ = writeln!(out, r#"  <link name="{}">"#, xml_escape(&link.name));
        for c in &link.collision {
            let geometry = match c.shape {
                Shape::Box { half_extents: h } => {
                    format!(
                        r#"<box size="{:?} {:?} {:?}"/>"#,
                        2.0 * h.x,
                        2.0 * h.y,
                        2.0 * h.z
                    )
                }
                Shape::Cylinder {
                    radius,
                    half_height,
                } => {
                    format!(
                        r#"<cylinder radius="{radius:?}" length="{:?}"/>"#,
                        2.0 * half_height
                    )
                }
                Shape::Sphere { radius } => format!(r#"<sphere radius="{radius:?}"/>"#),
            };
            let _ = writeln!(
                out,
                "    <collision>{}<geometry>{geometry}</geometry></collision>",
                xyz_rpy(&c.link_from_shape)
            );
        }
        let _ = writeln!(out, "  </link>");
    }
    for joint in tree.joints() {
        let kind = match joint.kind {
            JointKind::Fixed => "fixed",
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        };
        let a = joint.axis;
        let _ = writeln!(
            out,
            r#"  <joint name="{}" type="{kind}">"#,
            xml_escape(&joint.name)
        );
        let _ = writeln!(out, "    {}", xyz_rpy(&joint.origin));
        let _ = writeln!(
            out,
            r#"    <parent link="{}"/>"#,
            xml_escape(&tree.links()[joint.parent].name)
        );
        let _ = writeln!(
            out,
            r#"    <child link="{}"/>"#,
            xml_escape(&tree.links()[joint.child].name)
        );
        let _ = writeln!(out, r#"    <axis xyz="{:?} {:?} {:?}"/>"#, a.x, a.y, a.z);
        if let Some(l) = joint.limits {
            let _ = writeln!(
                out,
                r#"    <limit lower="{:?}" upper="{:?}" effort="100" velocity="1"/>"#,
                l.lower, l.upper
            );
        }
        let _ = writeln!(out, "  </joint>");
    }
    out.push_str("</robot>\n");
    out
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_urdf_reads_back_to_the_same_kinematics() {
        let model = crate::StretchModel::builtin();
        let text = write_urdf(model.tree());
        let back = parse_urdf(&text, "export.urdf").unwrap();
        assert_eq!(back.links().len(), model.tree().links().len());
        assert_eq!(back.dof_count(), model.tree().dof_count());
        let q: Vec<f64> = (0..back.dof_count()).map(|i| 0.05 * i as f64).collect();
        let (a, b) = (
            model.tree().link_poses(&q).unwrap(),
            back.link_poses(&q).unwrap(),
        );
        for ((pa, pb), link) in a.iter().zip(&b).zip(back.links()) {
            let (d, r) = (
                (pa.translation.vector - pb.translation.vector).norm(),
                pa.rotation.angle_to(&pb.rotation),
            );
            assert!(d < 1e-9 && r < 1e-9, "{}: {d} {r}", link.name);
        }
        let shapes = |t: &KinematicTree| t.links().iter().map(|l| l.collision.len()).sum::<usize>();
        assert_eq!(shapes(&back), shapes(model.tree()));
    }

    fn wrap(body: &str) -> String {
        format!(r#"<robot name="r">{body}</robot>"#)
    }

    const TWO_LINKS: &str = r#"<link name="a"/><link name="b"/>"#;

    #[test]
    fn parses_a_small_chain_and_its_shapes() {
        let text = wrap(
            r#"<link name="a"><collision><origin xyz="0 0 1" rpy="0 0 0"/><geometry><box size="1 2 4"/></geometry></collision></link>
               <link name="b"/>
               <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="0 0 2"/>
               <limit lower="0" upper="1" effort="1" velocity="1"/></joint>"#,
        );
        let tree = parse_urdf(&text, "t.urdf").unwrap();
        assert_eq!(tree.dof_count(), 1);
        assert_eq!(tree.root().name, "a");
        assert!((tree.joints()[0].axis.z - 1.0).abs() < 1e-12);
        let poses = tree.link_poses(&[0.5]).unwrap();
        assert!((poses[1].translation.z - 0.5).abs() < 1e-12);
        match tree.links()[0].collision[0].shape {
            Shape::Box { half_extents } => assert_eq!(half_extents, Vector3::new(0.5, 1.0, 2.0)),
            ref other => panic!("{other:?}"),
        }
    }

    #[test]
    fn malformed_files_name_the_file_and_fault() {
        let cases = [
            ("<robot", "not a valid URDF"),
            (
                &wrap(&format!(
                    r#"{TWO_LINKS}<joint name="j" type="fixed"><origin xyz="nan 0 0"/><parent link="a"/><child link="b"/></joint>"#
                )),
                "not finite",
            ),
            (
                &wrap(&format!(
                    r#"{TWO_LINKS}<joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint>"#
                )),
                "\"zz\"",
            ),
            (
                &wrap(&format!(
                    r#"{TWO_LINKS}<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
                       <joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint>"#
                )),
                "cycle",
            ),
            (
                &wrap(&format!(
                    r#"{TWO_LINKS}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
                       <limit lower="0" upper="1" effort="1" velocity="1"/></joint>"#
                )),
                "no direction",
            ),
            (
                &wrap(&format!(
                    r#"{TWO_LINKS}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
                       <limit lower="1" upper="0" effort="1" velocity="1"/></joint>"#
                )),
                "limits",
            ),
            (&wrap(TWO_LINKS), "separate trees"),
        ];
        for (text, fault) in cases {
            let err = parse_urdf(text, "bad.urdf").unwrap_err().to_string();
            assert!(err.starts_with("bad.urdf"), "{err}");
            assert!(err.contains(fault), "expected {fault:?} in {err:?}");
        }
    }

    #[test]
    fn missing_file_is_an_io_error_naming_it() {
        let err = read_urdf_file(Path::new("/nonexistent/stretch.urdf")).unwrap_err();
        assert!(err.to_string().contains("/nonexistent/stretch.urdf"));
    }
}

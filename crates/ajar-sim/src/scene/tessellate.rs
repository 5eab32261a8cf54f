//! Primitives to triangles: for the rasteriser, and for imported files' primitive visuals.
//!
//! Boxes give 12 triangles; cylinders a 16-sided prism with caps; spheres a 12 x 8 latitude-
//! longitude ball. Each triangle carries its outward face normal so the rasteriser can cull back
//! faces and the shader can light it (flat shading on boxes, smooth normals on curved sides).

use nalgebra::{Isometry3, Point3, Vector3};

use ajar_core::Shape;

/// A triangle in some frame, with per-vertex normals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Triangle {
    /// Vertices, counter-clockwise seen from outside.
    pub(crate) vertices: [Point3<f64>; 3],
    /// Unit normals at the vertices.
    pub(crate) normals: [Vector3<f64>; 3],
}

const CYLINDER_SIDES: usize = 16;
const SPHERE_RINGS: usize = 8;
const SPHERE_SEGMENTS: usize = 12;

/// Appends the triangles of `shape` placed by `frame_from_shape` to `out`.
pub(crate) fn tessellate(
    shape: &Shape,
    frame_from_shape: &Isometry3<f64>,
    out: &mut Vec<Triangle>,
) {
    let p = |x: f64, y: f64, z: f64| frame_from_shape * Point3::new(x, y, z);
    let n = |v: Vector3<f64>| frame_from_shape.rotation * v;
    fn quad(
        out: &mut Vec<Triangle>,
        a: Point3<f64>,
        b: Point3<f64>,
        c: Point3<f64>,
        d: Point3<f64>,
        na: [Vector3<f64>; 4],
    ) {
        out.push(Triangle {
            vertices: [a, b, c],
            normals: [na[0], na[1], na[2]],
        });
        out.push(Triangle {
            vertices: [a, c, d],
            normals: [na[0], na[2], na[3]],
        });
    }
    match *shape {
        Shape::Box { half_extents: h } => {
            let (x, y, z) = (h.x, h.y, h.z);
            // Each face: four corners counter-clockwise seen from outside.
            let faces: [(Vector3<f64>, [[f64; 3]; 4]); 6] = [
                (
                    Vector3::x(),
                    [[x, -y, -z], [x, y, -z], [x, y, z], [x, -y, z]],
                ),
                (
                    -Vector3::x(),
                    [[-x, y, -z], [-x, -y, -z], [-x, -y, z], [-x, y, z]],
                ),
                (
                    Vector3::y(),
                    [[x, y, -z], [-x, y, -z], [-x, y, z], [x, y, z]],
                ),
                (
                    -Vector3::y(),
                    [[-x, -y, -z], [x, -y, -z], [x, -y, z], [-x, -y, z]],
                ),
                (
                    Vector3::z(),
                    [[-x, -y, z], [x, -y, z], [x, y, z], [-x, y, z]],
                ),
                (
                    -Vector3::z(),
                    [[-x, y, -z], [x, y, -z], [x, -y, -z], [-x, -y, -z]],
                ),
            ];
            for (normal, corners) in faces {
                let c = corners.map(|[a, b, c]| p(a, b, c));
                let nn = n(normal);
                quad(out, c[0], c[1], c[2], c[3], [nn; 4]);
            }
        }
        Shape::Cylinder {
            radius,
            half_height,
        } => {
            let ring = |k: usize| {
                let a = std::f64::consts::TAU * k as f64 / CYLINDER_SIDES as f64;
                (a.cos(), a.sin())
            };
            for k in 0..CYLINDER_SIDES {
                let (c0, s0) = ring(k);
                let (c1, s1) = ring(k + 1);
                let (n0, n1) = (n(Vector3::new(c0, s0, 0.0)), n(Vector3::new(c1, s1, 0.0)));
                quad(
                    out,
                    p(radius * c0, radius * s0, -half_height),
                    p(radius * c1, radius * s1, -half_height),
                    p(radius * c1, radius * s1, half_height),
                    p(radius * c0, radius * s0, half_height),
                    [n0, n1, n1, n0],
                );
                let (up, down) = (n(Vector3::z()), n(-Vector3::z()));
                out.push(Triangle {
                    vertices: [
                        p(0.0, 0.0, half_height),
                        p(radius * c0, radius * s0, half_height),
                        p(radius * c1, radius * s1, half_height),
                    ],
                    normals: [up; 3],
                });
                out.push(Triangle {
                    vertices: [
                        p(0.0, 0.0, -half_height),
                        p(radius * c1, radius * s1, -half_height),
                        p(radius * c0, radius * s0, -half_height),
                    ],
                    normals: [down; 3],
                });
            }
        }
        Shape::Sphere { radius } => {
            let point = |ring: usize, seg: usize| {
                let theta = std::f64::consts::PI * ring as f64 / SPHERE_RINGS as f64;
                let phi = std::f64::consts::TAU * seg as f64 / SPHERE_SEGMENTS as f64;
                Vector3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                )
            };
            for ring in 0..SPHERE_RINGS {
                for seg in 0..SPHERE_SEGMENTS {
                    let v = [
                        point(ring, seg),
                        point(ring + 1, seg),
                        point(ring + 1, seg + 1),
                        point(ring, seg + 1),
                    ];
                    let at = v.map(|d| p(d.x * radius, d.y * radius, d.z * radius));
                    quad(out, at[0], at[1], at[2], at[3], v.map(n));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn faces_point_outward() {
        let shapes = [
            Shape::Box {
                half_extents: Vector3::new(0.1, 0.2, 0.3),
            },
            Shape::Cylinder {
                radius: 0.1,
                half_height: 0.2,
            },
            Shape::Sphere { radius: 0.2 },
        ];
        for shape in shapes {
            let mut tris = Vec::new();
            tessellate(&shape, &Isometry3::identity(), &mut tris);
            for t in &tris {
                let [a, b, c] = t.vertices;
                let geometric = (b - a).cross(&(c - a));
                if geometric.norm() < 1e-12 {
                    continue; // degenerate pole triangles of the sphere
                }
                let centre = (a.coords + b.coords + c.coords) / 3.0;
                assert!(geometric.dot(&centre) > 0.0, "{shape:?}: inward triangle");
                assert!(t.normals[0].dot(&geometric) > 0.0);
            }
        }
    }
}

//! Shadows of one point light: a shadow map.
//!
//! The scene is rasterised once more from the light, looking straight down through a wide pinhole
//! (up to 76 degrees off the vertical, which covers a room from a ceiling light), with the same
//! z-buffer as the camera's (`raster.rs`). A shaded point is in shadow when something lies
//! clearly nearer the light than the farthest surface in the 3 x 3 map pixels around its
//! projection: taking the farthest of the neighbours keeps grazing walls free of self-shadowing
//! at the cost of shadows one map pixel (~2.3 cm at 1.5 m) smaller. Points outside the map
//! (above the light, or nearly level with it) are lit.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

use ajar_core::CameraIntrinsics;

use super::raster::depth_buffer;
use crate::scene::{Light, Solid};

/// Map size (pixels per side).
const SIZE: usize = 512;
/// Tangent of the map's half-angle.
const TAN_HALF: f64 = 4.0;

/// A light's shadow map, ready to test points of one camera frame.
pub(super) struct ShadowMap {
    /// 1/z of the nearest surface per map pixel, 0 where none.
    inv_depth: Vec<f32>,
    /// Focal length and principal point of the map (pixels).
    f: f32,
    c: f32,
    /// light_from_camera.
    rotation: Matrix3<f32>,
    translation: Vector3<f32>,
}

impl ShadowMap {
    /// The map of `light` over `solids`, for points given in the frame `room_from_camera`.
    pub(super) fn build(
        solids: &[Solid],
        light: &Light,
        room_from_camera: &Isometry3<f64>,
    ) -> Self {
        let f = SIZE as f64 / 2.0 / TAN_HALF;
        let c = (SIZE as f64 - 1.0) / 2.0;
        let map = CameraIntrinsics::pinhole(SIZE as u32, SIZE as u32, f, f, c, c);
        // Optical frame looking down: x = room x, y = -room y, z = -room z.
        let room_from_light = Isometry3::from_parts(
            Translation3::from(Vector3::from(light.position)),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        let (inv_depth, _, _) = depth_buffer(solids, &map, &room_from_light.inverse(), 0.05);
        let light_from_camera = room_from_light.inverse() * room_from_camera;
        Self {
            inv_depth,
            f: f as f32,
            c: c as f32,
            rotation: light_from_camera
                .rotation
                .to_rotation_matrix()
                .into_inner()
                .cast(),
            translation: light_from_camera.translation.vector.cast(),
        }
    }

    /// Whether the point `p_camera` (camera frame, m) is hidden from the light.
    #[inline]
    pub(super) fn occluded(&self, p_camera: &Vector3<f32>) -> bool {
        let q = self.rotation * p_camera + self.translation;
        if q.z <= 0.1 {
            return false;
        }
        let u = (self.f * q.x / q.z + self.c).round() as i64;
        let v = (self.f * q.y / q.z + self.c).round() as i64;
        if u < 1 || v < 1 || u >= SIZE as i64 - 1 || v >= SIZE as i64 - 1 {
            return false;
        }
        let (u, v) = (u as usize, v as usize);
        // The farthest surface around the projection (smallest 1/z; 0 = nothing = lit).
        let mut min_inv = f32::INFINITY;
        for row in v - 1..=v + 1 {
            for &inv in &self.inv_depth[row * SIZE + u - 1..=row * SIZE + u + 1] {
                min_inv = min_inv.min(inv);
            }
        }
        min_inv > 0.0 && q.z > 1.01 / min_inv + 0.02
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Material, MaterialKind, Part};
    use ajar_core::Shape;

    fn slab(centre: [f64; 3], half: [f64; 3]) -> Solid {
        Solid {
            shape: Shape::Box {
                half_extents: Vector3::from(half),
            },
            room_from_shape: Isometry3::translation(centre[0], centre[1], centre[2]),
            material: Material {
                kind: MaterialKind::Paint,
                color: [0.5; 3],
            },
            part: Part::Clutter,
            mesh: None,
        }
    }

    #[test]
    fn a_box_shadows_the_floor_under_it_and_nothing_else() {
        let floor = slab([0.0, 0.0, -0.05], [3.0, 3.0, 0.05]);
        let cube = slab([0.0, 0.0, 0.8], [0.2, 0.2, 0.2]);
        let light = Light {
            position: [0.0, 0.0, 2.4],
            intensity: 3.0,
            color: [1.0; 3],
        };
        // Points given in the room frame.
        let map = ShadowMap::build(&[floor, cube], &light, &Isometry3::identity());
        let at = |x: f32, y: f32, z: f32| map.occluded(&Vector3::new(x, y, z));
        assert!(at(0.0, 0.0, 0.0), "under the cube");
        assert!(at(0.1, -0.1, 0.0), "under the cube");
        assert!(!at(1.0, 0.5, 0.0), "open floor");
        assert!(!at(0.0, 0.0, 1.0), "the cube's top");
        assert!(!at(0.0, 0.0, 3.0), "above the light");
    }
}

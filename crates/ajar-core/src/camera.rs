//! Camera intrinsics (the fields of ROS `sensor_msgs/CameraInfo`) and RGB-D frames.
//!
//! Pinhole model in the camera optical frame (z forward, x right, y down): a point (x, y, z) lands
//! on pixel u = fx x / z + cx, v = fy y / z + cy. Pixel (0, 0) is the centre of the top-left pixel.
//! Depth images are u16 millimetres aligned to the colour image, 0 = no reading.

use nalgebra::{Point2, Point3};
use serde::{Deserialize, Serialize};

use crate::error::{ensure_finite, Error, Result};

/// Lens distortion model names used by ROS CameraInfo.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DistortionModel {
    /// `plumb_bob` (k1, k2, t1, t2, k3), what the RealSense driver publishes.
    #[default]
    PlumbBob,
    /// `rational_polynomial` (8 coefficients).
    RationalPolynomial,
    /// `equidistant` (fisheye, 4 coefficients).
    Equidistant,
}

impl DistortionModel {
    fn is_plumb_bob(&self) -> bool {
        *self == DistortionModel::PlumbBob
    }
}

/// Pinhole intrinsics with ROS CameraInfo fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraIntrinsics {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Focal length along x, pixels.
    pub fx: f64,
    /// Focal length along y, pixels.
    pub fy: f64,
    /// Principal point x, pixels.
    pub cx: f64,
    /// Principal point y, pixels.
    pub cy: f64,
    /// Distortion coefficients (empty or all zero for an undistorted, aligned D435 stream).
    #[serde(default)]
    pub distortion: Vec<f64>,
    /// The distortion model the coefficients belong to (omitted from files when `plumb_bob`).
    #[serde(default, skip_serializing_if = "DistortionModel::is_plumb_bob")]
    pub distortion_model: DistortionModel,
}

impl CameraIntrinsics {
    /// Undistorted pinhole intrinsics.
    pub fn pinhole(width: u32, height: u32, fx: f64, fy: f64, cx: f64, cy: f64) -> Self {
        Self {
            width,
            height,
            fx,
            fy,
            cx,
            cy,
            distortion: Vec::new(),
            distortion_model: DistortionModel::PlumbBob,
        }
    }

    /// Checks sizes, finiteness and that the principal point lies in the image.
    pub fn validate(&self, input: &str) -> Result<()> {
        if self.width == 0 || self.height == 0 {
            return Err(Error::invalid(
                input,
                format!("image size {}x{} is empty", self.width, self.height),
            ));
        }
        ensure_finite(input, &[self.fx, self.fy, self.cx, self.cy])?;
        ensure_finite(&format!("{input}.distortion"), &self.distortion)?;
        if self.fx <= 0.0 || self.fy <= 0.0 {
            return Err(Error::invalid(
                input,
                format!(
                    "focal lengths must be positive, got fx = {}, fy = {}",
                    self.fx, self.fy
                ),
            ));
        }
        // A camera (or a crop of one) sees between 0.01 and 179 degrees across: focal lengths outside
        // that (fx = 1e300) are a broken file, not a lens.
        for (name, focal, side) in [("fx", self.fx, self.width), ("fy", self.fy, self.height)] {
            let fov_deg = 2.0 * (side as f64 / (2.0 * focal)).atan().to_degrees();
            if !(0.01..=179.0).contains(&fov_deg) {
                return Err(Error::invalid(
                    input,
                    format!(
                        "{name} = {focal} px gives a field of view of {fov_deg:.3e} degrees over \
                         {side} px; a camera's lies within 0.01-179"
                    ),
                ));
            }
        }
        if !(0.0..=self.width as f64).contains(&self.cx)
            || !(0.0..=self.height as f64).contains(&self.cy)
        {
            return Err(Error::invalid(
                input,
                format!(
                    "principal point ({}, {}) lies outside the {}x{} image",
                    self.cx, self.cy, self.width, self.height
                ),
            ));
        }
        Ok(())
    }

    /// Projects a point in the optical frame to pixel coordinates; `None` behind the camera.
    pub fn project(&self, p_camera: &Point3<f64>) -> Option<Point2<f64>> {
        if p_camera.z <= 0.0 {
            return None;
        }
        Some(Point2::new(
            self.fx * p_camera.x / p_camera.z + self.cx,
            self.fy * p_camera.y / p_camera.z + self.cy,
        ))
    }

    /// The point at depth `z` (m) along the ray through pixel (u, v).
    pub fn unproject(&self, u: f64, v: f64, z: f64) -> Point3<f64> {
        Point3::new((u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z)
    }
}

/// One aligned colour + depth frame from a camera.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbdFrame {
    /// Row-major RGB8, `3 * width * height` bytes.
    pub rgb: Vec<u8>,
    /// Row-major depth in millimetres aligned to colour, `width * height` values, 0 = invalid.
    pub depth_mm: Vec<u16>,
    /// Intrinsics of the colour image (which the depth is aligned to).
    pub intrinsics: CameraIntrinsics,
    /// Seconds since the source's epoch.
    pub stamp_s: f64,
}

impl RgbdFrame {
    /// Builds a frame after checking that the buffers fit the intrinsics.
    pub fn new(
        rgb: Vec<u8>,
        depth_mm: Vec<u16>,
        intrinsics: CameraIntrinsics,
        stamp_s: f64,
    ) -> Result<Self> {
        let frame = Self {
            rgb,
            depth_mm,
            intrinsics,
            stamp_s,
        };
        frame.validate("rgbd frame")?;
        Ok(frame)
    }

    /// Checks buffer sizes against the intrinsics.
    pub fn validate(&self, input: &str) -> Result<()> {
        self.intrinsics.validate(&format!("{input}.intrinsics"))?;
        let pixels = self.intrinsics.width as usize * self.intrinsics.height as usize;
        if self.rgb.len() != 3 * pixels {
            return Err(Error::invalid(
                input,
                format!(
                    "colour buffer has {} bytes, a {}x{} RGB8 image needs {}",
                    self.rgb.len(),
                    self.intrinsics.width,
                    self.intrinsics.height,
                    3 * pixels
                ),
            ));
        }
        if self.depth_mm.len() != pixels {
            return Err(Error::invalid(
                input,
                format!(
                    "depth buffer has {} values, a {}x{} image needs {}",
                    self.depth_mm.len(),
                    self.intrinsics.width,
                    self.intrinsics.height,
                    pixels
                ),
            ));
        }
        Ok(())
    }

    /// Depth in metres at integer pixel (u, v); `None` outside the image or where invalid.
    pub fn depth_m(&self, u: u32, v: u32) -> Option<f64> {
        if u >= self.intrinsics.width || v >= self.intrinsics.height {
            return None;
        }
        let d = self.depth_mm[(v * self.intrinsics.width + u) as usize];
        (d > 0).then_some(d as f64 * 1e-3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn d435() -> CameraIntrinsics {
        CameraIntrinsics::pinhole(640, 480, 615.0, 615.0, 320.0, 240.0)
    }

    #[test]
    fn validation_names_the_fault() {
        let mut k = d435();
        k.fx = -1.0;
        assert!(k
            .validate("intrinsics.json")
            .unwrap_err()
            .to_string()
            .contains("intrinsics.json"));
        for fx in [1e300, 1e-3] {
            let mut k = d435();
            k.fx = fx;
            let err = k.validate("intrinsics.json").unwrap_err().to_string();
            assert!(
                err.contains("intrinsics.json") && err.contains("field of view"),
                "{err}"
            );
        }
        let mut k = d435();
        k.cx = 900.0;
        assert!(k
            .validate("k")
            .unwrap_err()
            .to_string()
            .contains("principal point"));
        let err = RgbdFrame::new(vec![0; 10], vec![0; 640 * 480], d435(), 0.0).unwrap_err();
        assert!(err.to_string().contains("colour buffer"), "{err}");
    }

    #[test]
    fn depth_lookup() {
        let mut depth = vec![0u16; 640 * 480];
        depth[10 * 640 + 20] = 1500;
        let frame = RgbdFrame::new(vec![0; 3 * 640 * 480], depth, d435(), 0.0).unwrap();
        assert_eq!(frame.depth_m(20, 10), Some(1.5));
        assert_eq!(frame.depth_m(21, 10), None);
        assert_eq!(frame.depth_m(640, 0), None);
    }

    proptest! {
        #[test]
        fn project_inverts_unproject(u in 0.0..640.0f64, v in 0.0..480.0f64, z in 0.1..10.0f64) {
            let k = d435();
            let p = k.unproject(u, v, z);
            let px = k.project(&p).unwrap();
            prop_assert!((px.x - u).abs() < 1e-9 && (px.y - v).abs() < 1e-9);
        }
    }
}

//! Camera frames: colour, aligned depth and camera info to and from ajar's [`RgbdFrame`] and
//! [`CameraIntrinsics`], checked for encodings and sizes.

use ajar_core::{CameraIntrinsics, DistortionModel, Error, Result, RgbdFrame};

use super::{COLOR_IMAGE, COLOR_INFO, DEPTH_IMAGE};
use crate::msgs::{time_s, CameraInfoMsg, Doubles, Header, ImageMsg, RegionOfInterest};

/// Camera info as ajar's intrinsics, checked.
pub fn intrinsics_from_msg(msg: &CameraInfoMsg, input: &str) -> Result<CameraIntrinsics> {
    let k = &msg.k.0;
    let distortion_model = match msg.distortion_model.as_str() {
        "plumb_bob" | "" => DistortionModel::PlumbBob,
        "rational_polynomial" => DistortionModel::RationalPolynomial,
        "equidistant" => DistortionModel::Equidistant,
        other => {
            return Err(Error::invalid(
                input,
                format!("unknown distortion model {other:?}"),
            ))
        }
    };
    let intrinsics = CameraIntrinsics {
        width: msg.width,
        height: msg.height,
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
        distortion: msg.d.clone(),
        distortion_model,
    };
    intrinsics.validate(input)?;
    Ok(intrinsics)
}

/// Intrinsics as camera info (frame `camera_color_optical_frame`).
pub fn camera_info_msg(k: &CameraIntrinsics, stamp_s: f64) -> CameraInfoMsg {
    CameraInfoMsg {
        header: Header::at(stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        distortion_model: match k.distortion_model {
            DistortionModel::PlumbBob => "plumb_bob",
            DistortionModel::RationalPolynomial => "rational_polynomial",
            DistortionModel::Equidistant => "equidistant",
        }
        .into(),
        d: k.distortion.clone(),
        k: Doubles([k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]),
        r: Doubles([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]),
        p: Doubles([
            k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0,
        ]),
        binning_x: 0,
        binning_y: 0,
        roi: RegionOfInterest::default(),
    }
}

fn check_image(msg: &ImageMsg, input: &str, bytes_per_pixel: usize) -> Result<()> {
    let row = msg.width as usize * bytes_per_pixel;
    if (msg.step as usize) < row {
        return Err(Error::invalid(
            input,
            format!(
                "step {} is shorter than a row of {} pixels",
                msg.step, msg.width
            ),
        ));
    }
    if msg.data.len() != msg.step as usize * msg.height as usize {
        return Err(Error::invalid(
            input,
            format!(
                "{} bytes of data for {} rows of {} bytes",
                msg.data.len(),
                msg.height,
                msg.step
            ),
        ));
    }
    Ok(())
}

/// Colour, aligned depth and the colour camera's info as one frame, after checking that they
/// agree: encodings `rgb8` (or `bgr8`) and `16UC1`, and the images the size the info says.
pub fn frame_from_msgs(
    color: &ImageMsg,
    depth: &ImageMsg,
    info: &CameraInfoMsg,
) -> Result<RgbdFrame> {
    let intrinsics = intrinsics_from_msg(info, COLOR_INFO)?;
    for (msg, topic) in [(color, COLOR_IMAGE), (depth, DEPTH_IMAGE)] {
        if msg.width != intrinsics.width || msg.height != intrinsics.height {
            return Err(Error::invalid(
                topic,
                format!(
                    "a {}x{} image, but {COLOR_INFO} says {}x{}",
                    msg.width, msg.height, intrinsics.width, intrinsics.height
                ),
            ));
        }
    }
    let (w, h) = (color.width as usize, color.height as usize);
    let swap = match color.encoding.as_str() {
        "rgb8" => false,
        "bgr8" => true,
        other => {
            return Err(Error::invalid(
                COLOR_IMAGE,
                format!("encoding {other:?}; ajar reads rgb8 or bgr8"),
            ))
        }
    };
    check_image(color, COLOR_IMAGE, 3)?;
    let mut rgb = Vec::with_capacity(3 * w * h);
    for row in color.data.chunks_exact(color.step as usize) {
        for px in row[..3 * w].chunks_exact(3) {
            if swap {
                rgb.extend_from_slice(&[px[2], px[1], px[0]]);
            } else {
                rgb.extend_from_slice(px);
            }
        }
    }
    if depth.encoding != "16UC1" && depth.encoding != "mono16" {
        return Err(Error::invalid(
            DEPTH_IMAGE,
            format!(
                "encoding {:?}; ajar reads 16UC1 millimetres",
                depth.encoding
            ),
        ));
    }
    check_image(depth, DEPTH_IMAGE, 2)?;
    let mut depth_mm = Vec::with_capacity(w * h);
    for row in depth.data.chunks_exact(depth.step as usize) {
        for px in row[..2 * w].chunks_exact(2) {
            let v = [px[0], px[1]];
            depth_mm.push(if depth.is_bigendian != 0 {
                u16::from_be_bytes(v)
            } else {
                u16::from_le_bytes(v)
            });
        }
    }
    RgbdFrame::new(rgb, depth_mm, intrinsics, time_s(&color.header.stamp))
}

/// A frame as colour and depth images.
pub fn image_msgs(frame: &RgbdFrame) -> (ImageMsg, ImageMsg) {
    let k = &frame.intrinsics;
    let color = ImageMsg {
        header: Header::at(frame.stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        encoding: "rgb8".into(),
        is_bigendian: 0,
        step: 3 * k.width,
        data: frame.rgb.clone(),
    };
    let depth = ImageMsg {
        header: Header::at(frame.stamp_s, "camera_color_optical_frame"),
        height: k.height,
        width: k.width,
        encoding: "16UC1".into(),
        is_bigendian: 0,
        step: 2 * k.width,
        data: frame
            .depth_mm
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect(),
    };
    (color, depth)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_survive_the_images_and_wrong_sizes_are_named() {
        let k = CameraIntrinsics::pinhole(4, 3, 600.0, 600.0, 2.0, 1.5);
        let frame = RgbdFrame::new(
            (0..36).map(|v| v as u8).collect(),
            (0..12).map(|v| 1000 + v).collect(),
            k.clone(),
            3.25,
        )
        .unwrap();
        let (color, depth) = image_msgs(&frame);
        let info = camera_info_msg(&k, 3.25);
        assert_eq!(frame_from_msgs(&color, &depth, &info).unwrap(), frame);
        let mut small = color.clone();
        small.width = 2;
        small.step = 6;
        small.data.truncate(18);
        let e = frame_from_msgs(&small, &depth, &info)
            .unwrap_err()
            .to_string();
        assert!(e.contains(COLOR_IMAGE) && e.contains("2x3"), "{e}");
        let mut bgr = color.clone();
        bgr.encoding = "bgr8".into();
        let swapped = frame_from_msgs(&bgr, &depth, &info).unwrap();
        assert_eq!(&swapped.rgb[..3], &[2, 1, 0]);
        let mut yuv = color;
        yuv.encoding = "yuv422".into();
        assert!(frame_from_msgs(&yuv, &depth, &info).is_err());
    }
}

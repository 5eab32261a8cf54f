//! Colour photographs of either common format: [`read_image_rgb8`] tells PNG from JPEG by the
//! file's magic bytes (not its name), reads the size from the header and refuses an image over
//! [`MAX_SIDE`] pixels on a side before decoding anything, then decodes to row-major RGB8.
//!
//! PNG: any colour type and bit depth (palette, grey, grey + alpha, RGB, RGBA; 16-bit stripped to
//! 8, alpha dropped). JPEG: baseline and progressive, via the pure-Rust `zune-jpeg`; grey, YCbCr,
//! CMYK and YCCK all come out as RGB.
//!
//! Not for: depth (16-bit grey PNG, see [`crate::read_png_gray16`]), writing, or EXIF orientation
//! (pixels come out as stored: a photo whose EXIF says "rotate" is not rotated, as annotation
//! tools that label the stored pixels expect).

use std::path::Path;

use ajar_core::{Error, Result};
use zune_jpeg::zune_core::bytestream::ZCursor;
use zune_jpeg::zune_core::colorspace::ColorSpace;
use zune_jpeg::zune_core::options::DecoderOptions;
use zune_jpeg::JpegDecoder;

/// The largest width or height [`read_image_rgb8`] decodes (px).
pub const MAX_SIDE: usize = ajar_core::MAX_IMAGE_SIDE;

const PNG_MAGIC: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
const JPEG_MAGIC: [u8; 3] = [0xff, 0xd8, 0xff];

fn check_size(path: &Path, width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(Error::invalid(
            path.display().to_string(),
            format!("the image is {width}x{height}: it has no pixels"),
        ));
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(Error::invalid(
            path.display().to_string(),
            format!(
                "the image is {width}x{height}, over the limit of {MAX_SIDE} px on a side; \
                 downscale it first"
            ),
        ));
    }
    Ok(())
}

/// Reads a PNG or JPEG colour image as (width, height, row-major RGB8); errors name the file.
pub fn read_image_rgb8(path: &Path) -> Result<(usize, usize, Vec<u8>)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.starts_with(&PNG_MAGIC) {
        read_png(path, &bytes)
    } else if bytes.starts_with(&JPEG_MAGIC) {
        read_jpeg(path, &bytes)
    } else {
        Err(Error::invalid(
            path.display().to_string(),
            "neither a PNG nor a JPEG (by its first bytes)",
        ))
    }
}

/// The width and height of a PNG or JPEG, from its header alone.
pub fn image_size(path: &Path) -> Result<(usize, usize)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    if bytes.starts_with(&PNG_MAGIC) {
        png_size(path, &bytes)
    } else if bytes.starts_with(&JPEG_MAGIC) {
        let mut decoder = jpeg_decoder(&bytes);
        decoder.decode_headers().map_err(|e| jpeg_error(path, e))?;
        decoder
            .dimensions()
            .ok_or_else(|| Error::invalid(path.display().to_string(), "JPEG without a size"))
    } else {
        Err(Error::invalid(
            path.display().to_string(),
            "neither a PNG nor a JPEG (by its first bytes)",
        ))
    }
}

/// The IHDR chunk follows the signature directly: length, "IHDR", width, height (big-endian).
fn png_size(path: &Path, bytes: &[u8]) -> Result<(usize, usize)> {
    let word = |at: usize| {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_be_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    match (bytes.get(12..16), word(16), word(20)) {
        (Some(b"IHDR"), Some(w), Some(h)) => Ok((w, h)),
        _ => Err(Error::invalid(
            path.display().to_string(),
            "not a readable PNG: no IHDR header",
        )),
    }
}

/// Decodes a PNG held in `bytes` with `transformations`, refusing one over [`MAX_SIDE`] on a
/// side from its header before allocating anything: every PNG this crate reads comes here.
pub(crate) fn decode_png(
    path: &Path,
    bytes: &[u8],
    transformations: png::Transformations,
) -> Result<(png::OutputInfo, Vec<u8>)> {
    let name = path.display().to_string();
    let (w, h) = png_size(path, bytes)?;
    check_size(path, w, h)?;
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(transformations);
    // Room for the largest image allowed, as 16-bit RGBA.
    decoder.set_limits(png::Limits {
        bytes: 8 * MAX_SIDE * MAX_SIDE,
    });
    let mut reader = decoder
        .read_info()
        .map_err(|e| Error::invalid(&name, format!("not a readable PNG: {e}")))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| Error::invalid(&name, "PNG too large"))?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| Error::invalid(&name, format!("truncated or corrupt PNG: {e}")))?;
    buf.truncate(info.buffer_size());
    Ok((info, buf))
}

fn read_png(path: &Path, bytes: &[u8]) -> Result<(usize, usize, Vec<u8>)> {
    let name = path.display().to_string();
    let (info, buf) = decode_png(
        path,
        bytes,
        png::Transformations::EXPAND | png::Transformations::STRIP_16,
    )?;
    let (w, h) = (info.width as usize, info.height as usize);
    let rgb = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g]).collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(2)
            .flat_map(|p| [p[0], p[0], p[0]])
            .collect(),
        png::ColorType::Indexed => {
            return Err(Error::invalid(&name, "PNG palette was not expanded"))
        }
    };
    if rgb.len() != 3 * w * h {
        return Err(Error::invalid(
            &name,
            format!("decoded {} bytes, expected {}", rgb.len(), 3 * w * h),
        ));
    }
    Ok((w, h, rgb))
}

fn jpeg_decoder(bytes: &[u8]) -> JpegDecoder<ZCursor<&[u8]>> {
    // The decoder's own limit is set above ours so that ours, with its message, applies.
    let options = DecoderOptions::default()
        .set_max_width(usize::from(u16::MAX))
        .set_max_height(usize::from(u16::MAX))
        .jpeg_set_out_colorspace(ColorSpace::RGB);
    JpegDecoder::new_with_options(ZCursor::new(bytes), options)
}

fn jpeg_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::invalid(
        path.display().to_string(),
        format!("not a readable JPEG: {e}"),
    )
}

fn read_jpeg(path: &Path, bytes: &[u8]) -> Result<(usize, usize, Vec<u8>)> {
    let mut decoder = jpeg_decoder(bytes);
    decoder.decode_headers().map_err(|e| jpeg_error(path, e))?;
    let (w, h) = decoder
        .dimensions()
        .ok_or_else(|| Error::invalid(path.display().to_string(), "JPEG without a size"))?;
    check_size(path, w, h)?;
    let rgb = decoder.decode().map_err(|e| jpeg_error(path, e))?;
    if rgb.len() != 3 * w * h {
        return Err(Error::invalid(
            path.display().to_string(),
            format!(
                "decoded {} bytes, expected {} (RGB {w}x{h})",
                rgb.len(),
                3 * w * h
            ),
        ));
    }
    Ok((w, h, rgb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn data(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(name)
    }

    fn assert_solid(path: &Path, rgb: [u8; 3], tolerance: i32) {
        let (w, h, pixels) = read_image_rgb8(path).unwrap();
        assert_eq!((w, h), (16, 8), "{}", path.display());
        assert_eq!(pixels.len(), 3 * 16 * 8);
        for p in pixels.chunks_exact(3) {
            for c in 0..3 {
                assert!(
                    (p[c] as i32 - rgb[c] as i32).abs() <= tolerance,
                    "{}: pixel {p:?}, expected about {rgb:?}",
                    path.display()
                );
            }
        }
    }

    #[test]
    fn jpegs_of_every_colour_model_decode_to_rgb() {
        // Solid (200, 40, 40) and grey 128, written by ImageMagick at quality 95.
        assert_solid(&data("rgb.jpg"), [200, 40, 40], 6);
        assert_solid(&data("progressive.jpg"), [200, 40, 40], 6);
        assert_solid(&data("gray.jpg"), [128, 128, 128], 3);
        // CMYK (Adobe, inverted) converts back to about the same red.
        assert_solid(&data("cmyk.jpg"), [200, 40, 40], 12);
        assert_eq!(image_size(&data("rgb.jpg")).unwrap(), (16, 8));
    }

    #[test]
    fn pngs_read_by_magic_bytes_whatever_the_name() {
        let dir = std::env::temp_dir().join(format!("ajar-image-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rgb: Vec<u8> = (0..3 * 5 * 4).map(|i| (i * 7) as u8).collect();
        // A PNG named .jpg is still a PNG.
        crate::write_png_rgb8(&dir.join("c.jpg"), 5, 4, &rgb).unwrap();
        assert_eq!(read_image_rgb8(&dir.join("c.jpg")).unwrap(), (5, 4, rgb));
        // A JPEG named .png is still a JPEG.
        std::fs::copy(data("rgb.jpg"), dir.join("j.png")).unwrap();
        assert_eq!(read_image_rgb8(&dir.join("j.png")).unwrap().0, 16);
        std::fs::write(dir.join("x.png"), b"GIF89a").unwrap();
        let err = read_image_rgb8(&dir.join("x.png")).unwrap_err().to_string();
        assert!(
            err.contains("x.png") && err.contains("neither a PNG nor a JPEG"),
            "{err}"
        );
        let bytes = std::fs::read(data("rgb.jpg")).unwrap();
        std::fs::write(dir.join("t.jpg"), &bytes[..bytes.len() / 2]).unwrap();
        let err = read_image_rgb8(&dir.join("t.jpg"));
        // A truncated JPEG is either an error naming the file or decodes grey-padded, never a panic.
        if let Err(e) = err {
            assert!(e.to_string().contains("t.jpg"), "{e}");
        }
        let err = read_image_rgb8(&dir.join("missing.jpg"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("missing.jpg"), "{err}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn oversized_images_are_refused_before_decoding() {
        // 9000 x 4 JPEG and 4 x 9000 PNG (a few hundred bytes each).
        for (name, size) in [("wide.jpg", "9000x4"), ("tall.png", "4x9000")] {
            let err = read_image_rgb8(&data(name)).unwrap_err().to_string();
            assert!(
                err.contains(name) && err.contains(size) && err.contains("8192"),
                "{err}"
            );
        }
        assert_eq!(image_size(&data("tall.png")).unwrap(), (4, 9000));
    }
}

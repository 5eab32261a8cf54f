//! PNG files: 8-bit RGB colour and 16-bit grey depth (millimetres), with errors naming the file.

use std::path::Path;

use ajar_core::{Error, Result};

fn encoder<'a>(
    path: &Path,
    file: &'a mut Vec<u8>,
    width: usize,
    height: usize,
) -> Result<png::Encoder<'a, &'a mut Vec<u8>>> {
    let (w, h) = (u32::try_from(width), u32::try_from(height));
    let (Ok(w), Ok(h)) = (w, h) else {
        return Err(Error::invalid(
            path.display().to_string(),
            "image too large for PNG",
        ));
    };
    let mut encoder = png::Encoder::new(file, w, h);
    encoder.set_compression(png::Compression::Fast);
    Ok(encoder)
}

fn write(
    path: &Path,
    width: usize,
    height: usize,
    color: png::ColorType,
    depth: png::BitDepth,
    bytes: &[u8],
) -> Result<()> {
    let name = path.display().to_string();
    // Encoded in memory, then written atomically: a failure leaves an earlier picture as it was.
    let mut encoded = Vec::new();
    let mut encoder = encoder(path, &mut encoded, width, height)?;
    encoder.set_color(color);
    encoder.set_depth(depth);
    let mut png_writer = encoder
        .write_header()
        .map_err(|e| Error::invalid(&name, e.to_string()))?;
    png_writer
        .write_image_data(bytes)
        .map_err(|e| Error::invalid(&name, e.to_string()))?;
    png_writer
        .finish()
        .map_err(|e| Error::invalid(&name, e.to_string()))?;
    ajar_core::write_atomic(path, encoded)
}

/// Writes row-major RGB8.
pub fn write_png_rgb8(path: &Path, width: usize, height: usize, rgb: &[u8]) -> Result<()> {
    if rgb.len() != 3 * width * height {
        return Err(Error::invalid(
            path.display().to_string(),
            "buffer does not match the image size",
        ));
    }
    write(
        path,
        width,
        height,
        png::ColorType::Rgb,
        png::BitDepth::Eight,
        rgb,
    )
}

/// Writes row-major 16-bit grey (e.g. depth in mm; PNG stores big-endian).
pub fn write_png_gray16(path: &Path, width: usize, height: usize, values: &[u16]) -> Result<()> {
    if values.len() != width * height {
        return Err(Error::invalid(
            path.display().to_string(),
            "buffer does not match the image size",
        ));
    }
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_be_bytes()).collect();
    write(
        path,
        width,
        height,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &bytes,
    )
}

/// The PNG at `path`, decoded as stored (sizes over `MAX_SIDE` refused before decoding).
fn read(path: &Path) -> Result<(png::OutputInfo, Vec<u8>)> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    crate::read::decode_png(path, &bytes, png::Transformations::IDENTITY)
}

/// Reads an 8-bit RGB (or RGBA, alpha dropped) PNG as (width, height, row-major RGB8).
pub fn read_png_rgb8(path: &Path) -> Result<(usize, usize, Vec<u8>)> {
    let (info, buf) = read(path)?;
    let (w, h) = (info.width as usize, info.height as usize);
    if info.bit_depth != png::BitDepth::Eight {
        return Err(Error::invalid(
            path.display().to_string(),
            format!("expected 8-bit colour, found {:?}", info.bit_depth),
        ));
    }
    let rgb = match info.color_type {
        png::ColorType::Rgb => buf,
        png::ColorType::Rgba => buf
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g]).collect(),
        other => {
            return Err(Error::invalid(
                path.display().to_string(),
                format!("expected an RGB image, found {other:?}"),
            ))
        }
    };
    Ok((w, h, rgb))
}

/// Reads a 16-bit grey PNG as (width, height, row-major values).
pub fn read_png_gray16(path: &Path) -> Result<(usize, usize, Vec<u16>)> {
    let (info, buf) = read(path)?;
    if info.color_type != png::ColorType::Grayscale || info.bit_depth != png::BitDepth::Sixteen {
        return Err(Error::invalid(
            path.display().to_string(),
            format!(
                "expected a 16-bit grey depth image, found {:?} {:?}",
                info.color_type, info.bit_depth
            ),
        ));
    }
    let values = buf
        .chunks_exact(2)
        .map(|b| u16::from_be_bytes([b[0], b[1]]))
        .collect();
    Ok((info.width as usize, info.height as usize, values))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_and_errors() {
        let dir = std::env::temp_dir().join(format!("ajar-image-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rgb: Vec<u8> = (0..3 * 5 * 4).map(|i| (i * 7) as u8).collect();
        write_png_rgb8(&dir.join("c.png"), 5, 4, &rgb).unwrap();
        assert_eq!(read_png_rgb8(&dir.join("c.png")).unwrap(), (5, 4, rgb));
        let depth: Vec<u16> = (0..20).map(|i| i * 3000).collect();
        write_png_gray16(&dir.join("d.png"), 5, 4, &depth).unwrap();
        assert_eq!(read_png_gray16(&dir.join("d.png")).unwrap(), (5, 4, depth));
        // Wrong kinds and broken files are named errors.
        assert!(read_png_gray16(&dir.join("c.png"))
            .unwrap_err()
            .to_string()
            .contains("16-bit"));
        let bytes = std::fs::read(dir.join("c.png")).unwrap();
        std::fs::write(dir.join("t.png"), &bytes[..bytes.len() / 2]).unwrap();
        let err = read_png_rgb8(&dir.join("t.png")).unwrap_err().to_string();
        assert!(err.contains("t.png"), "{err}");
        std::fs::write(dir.join("x.png"), b"not a png").unwrap();
        assert!(read_png_rgb8(&dir.join("x.png"))
            .unwrap_err()
            .to_string()
            .contains("not a readable PNG"));
        let _ = std::fs::remove_dir_all(dir);
    }
}

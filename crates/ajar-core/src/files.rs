//! Reading files whose size the caller bounds: a path from a user (a URDF's mesh, a `--urdf`
//! flag) may name a device such as `/dev/zero`, a pipe, or a file too large to hold.

use std::path::Path;

use crate::{Error, Result};

/// The most bytes a text input may have: a scene, a URDF, labels or detections, intrinsics, an
/// articulation, settings. The largest real ones are a few MB (a scene at its 10,000-front cap
/// is about 10 MB).
pub const MAX_TEXT_BYTES: u64 = 64 << 20;
/// The most bytes a dataset's annotation file may have (about 70,000 simulated views, or a
/// COCO export of that order); parsed, it takes a few times this in memory.
pub const MAX_ANNOTATION_BYTES: u64 = 512 << 20;

/// Writes `bytes` to `path` through a temporary sibling (`NAME.partial`) and a rename: a reader
/// never sees half a file, and a failure leaves an earlier file at `path` exactly as it was (and
/// no sibling behind).
pub fn write_atomic(path: &Path, bytes: impl AsRef<[u8]>) -> Result<()> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    let written = std::fs::write(&tmp, bytes)
        .map_err(|e| Error::io(&tmp, e))
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e)));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// A regular file's text, at most `limit` bytes ([`read_bounded`]); the error names the path
/// and the fault (too long, not a file, not UTF-8).
pub fn read_text(path: &Path, limit: u64) -> Result<String> {
    let bytes = read_bounded(path, limit).map_err(|e| Error::io(path, e))?;
    String::from_utf8(bytes).map_err(|e| {
        Error::invalid(
            path.display().to_string(),
            format!(
                "is not UTF-8 text (at byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// A regular file's bytes, refusing anything else (a device, a pipe) and anything longer than
/// `limit` before reading it.
pub fn read_bounded(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    if meta.len() > limit {
        return Err(std::io::Error::other(format!(
            "{} bytes, over the limit of {limit}",
            meta.len()
        )));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // Bounded again while reading: a file may grow under us.
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::other(format!(
            "over the limit of {limit} bytes"
        )));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_or_a_file_past_the_limit_is_refused_before_reading() {
        let err = read_bounded(Path::new("/dev/zero"), 1024).unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{err}");
        let dir = std::env::temp_dir().join(format!("ajar-bounded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let big = dir.join("big.obj");
        std::fs::write(&big, vec![b' '; 2048]).unwrap();
        let err = read_bounded(&big, 1024).unwrap_err();
        assert!(err.to_string().contains("over the limit"), "{err}");
        assert_eq!(read_bounded(&big, 4096).unwrap().len(), 2048);
        let err = read_text(&big, 1024).unwrap_err().to_string();
        // An atomic write onto a folder fails and leaves the folder and no sibling.
        let folder = big.with_file_name("a-folder");
        std::fs::create_dir_all(&folder).unwrap();
        assert!(write_atomic(&folder, b"x").is_err());
        assert!(folder.is_dir() && !folder.with_file_name("a-folder.partial").exists());
        write_atomic(&big.with_file_name("atomic.txt"), b"new").unwrap();
        assert_eq!(
            std::fs::read(big.with_file_name("atomic.txt")).unwrap(),
            b"new"
        );
        assert!(
            err.contains(&big.display().to_string()) && err.contains("limit"),
            "{err}"
        );
        let _ = std::fs::remove_dir_all(dir);
    }
}

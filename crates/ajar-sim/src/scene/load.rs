//! Reading a scene file of any kind: the JSON and TOML forms of the scene format, or a URDF
//! object imported into a plain room.
//!
//! This is the one place that knows both the format and the importer, so the format does not
//! depend on the importer that builds on it.

use std::path::Path;

use ajar_core::{Error, Result};

use super::format::Scene;
use super::import::scene_with_urdf_object;

impl Scene {
    /// Reads a scene from a `.json` or `.toml` file and validates it; a `.urdf` file is imported
    /// as one articulated object in a plain room (see [`scene_with_urdf_object`]).
    pub fn load(path: &Path) -> Result<Scene> {
        let text = ajar_core::read_text(path, ajar_core::MAX_TEXT_BYTES)?;
        let source = path.display().to_string();
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => Scene::from_json_str(&text, &source),
            Some("toml") => Scene::from_toml_str(&text, &source),
            Some("urdf") => scene_with_urdf_object(path),
            other => Err(Error::invalid(
                source,
                format!("unknown scene file type {other:?}; expected .json, .toml or .urdf"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loading_names_the_file() {
        let dir = std::env::temp_dir().join(format!("ajar-scene-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, "schema_version = 1\nname = \"x\"\n").unwrap();
        let err = Scene::load(&bad).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("room"), "{err}");
        let err = Scene::load(&dir.join("scene.yaml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("scene.yaml"), "{err}");
        let _ = std::fs::remove_dir_all(dir);
    }
}

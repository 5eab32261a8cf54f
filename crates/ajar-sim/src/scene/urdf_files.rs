//! URDF files as other projects publish them: `<limit>` without `velocity`, and meshes named by
//! `package://` in a ROS package layout.
//!
//! * urdf-rs requires `velocity` on every `<limit>`; PartNet-Mobility files leave it out (a
//!   cabinet's joint has no motor). [`fill_missing_limit_velocity`] adds `velocity="0"` to each
//!   `<limit>` tag that lacks one before the file is parsed, and says how many it filled.
//! * `package://PKG/path` names a file in ROS package `PKG`. [`resolve_mesh`] finds the package
//!   as ROS would without an installed workspace: the nearest folder at or above the URDF's own
//!   whose `package.xml` names `PKG`, or a folder `PKG` holding a `package.xml` beside one of
//!   those folders (`urdf/` and `meshes/` side by side under the package is the usual layout).
//!   `file://` is an absolute path; anything else is relative to the URDF's folder.
//!
//! Not for: `$(find pkg)` xacro expressions (run xacro first), or packages found only through
//! an installed ROS workspace.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// How many folders above the URDF's a package is looked for in.
const MAX_PACKAGE_DEPTH: usize = 8;

/// The text with `velocity="0"` added to every `<limit ...>` tag that has no `velocity`
/// attribute, and how many tags were filled.
pub(super) fn fill_missing_limit_velocity(text: &str) -> (Cow<'_, str>, usize) {
    let mut out = String::new();
    let mut filled = 0;
    let mut copied = 0;
    let mut search = 0;
    while let Some(found) = text[search..].find("<limit") {
        let start = search + found;
        let after = start + "<limit".len();
        // `<limits>` or `<limitx` are other tags.
        if !text[after..].starts_with(|c: char| c.is_whitespace() || c == '/' || c == '>') {
            search = after;
            continue;
        }
        let Some(end) = tag_end(text, after) else {
            break;
        };
        let body = &text[after..end];
        if !has_attribute(body, "velocity") {
            // Before `/>` or `>`.
            let insert_at = if text[..end].ends_with('/') {
                end - 1
            } else {
                end
            };
            out.push_str(&text[copied..insert_at]);
            out.push_str(r#" velocity="0""#);
            copied = insert_at;
            filled += 1;
        }
        search = end;
    }
    if filled == 0 {
        return (Cow::Borrowed(text), 0);
    }
    out.push_str(&text[copied..]);
    (Cow::Owned(out), filled)
}

/// The index of the `>` that closes a tag whose attributes start at `from` (quotes respected).
fn tag_end(text: &str, from: usize) -> Option<usize> {
    let mut quote: Option<char> = None;
    for (i, c) in text[from..].char_indices() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '>') => return Some(from + i),
            _ => {}
        }
    }
    None
}

/// Whether a tag's attribute text names `name` (as an attribute, not inside a value).
fn has_attribute(body: &str, name: &str) -> bool {
    let mut quote: Option<char> = None;
    let mut word = String::new();
    for c in body.chars() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), _) => {}
            (None, '"' | '\'') => quote = Some(c),
            (None, '=') => {
                if word.trim() == name {
                    return true;
                }
                word.clear();
            }
            (None, c) if c.is_whitespace() => word.clear(),
            (None, c) => word.push(c),
        }
    }
    false
}

/// The file a URDF's mesh `filename` names, the URDF lying in `urdf_folder`.
pub(super) fn resolve_mesh(filename: &str, urdf_folder: &Path) -> Result<PathBuf, String> {
    if let Some(path) = filename.strip_prefix("file://") {
        return Ok(PathBuf::from(path));
    }
    let Some(rest) = filename.strip_prefix("package://") else {
        return Ok(urdf_folder.join(filename));
    };
    let (package, relative) = rest.split_once('/').unwrap_or((rest, ""));
    for folder in urdf_folder.ancestors().take(MAX_PACKAGE_DEPTH + 1) {
        if package_name(&folder.join("package.xml")).as_deref() == Some(package) {
            return Ok(folder.join(relative));
        }
        let beside = folder.join(package);
        if package_name(&beside.join("package.xml")).is_some() {
            return Ok(beside.join(relative));
        }
    }
    // Files that use package:// for a path relative to themselves (some exporters do).
    for candidate in [urdf_folder.join(rest), urdf_folder.join(relative)] {
        if candidate.is_file() {
            return Ok(candidate);
        }
    }
    Err(format!(
        "{filename}: no package.xml naming package {package:?} in {} or the {MAX_PACKAGE_DEPTH} \
         folders above it (nor a folder {package}/ with one beside them)",
        urdf_folder.display()
    ))
}

/// The `<name>` a `package.xml` declares, if the file exists and declares one.
fn package_name(path: &Path) -> Option<String> {
    if !path.is_file() {
        return None;
    }
    let text = ajar_core::read_text(path, 1 << 20).ok()?;
    let start = text.find("<name>")? + "<name>".len();
    let end = start + text[start..].find("</name>")?;
    Some(text[start..end].trim().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_without_velocity_get_one_and_others_are_left_alone() {
        let text = r#"<joint><limit lower="0" upper="1"/></joint>
<joint><limit effort="1" velocity="2" lower="0"/></joint>
<joint><limit lower='0' upper="1" note="velocity=3"></limit></joint><limits/>"#;
        let (filled, n) = fill_missing_limit_velocity(text);
        assert_eq!(n, 2);
        assert_eq!(
            filled,
            r#"<joint><limit lower="0" upper="1" velocity="0"/></joint>
<joint><limit effort="1" velocity="2" lower="0"/></joint>
<joint><limit lower='0' upper="1" note="velocity=3" velocity="0"></limit></joint><limits/>"#
        );
        let (same, n) = fill_missing_limit_velocity(r#"<limit velocity="1"/>"#);
        assert!(matches!(same, Cow::Borrowed(_)) && n == 0);
    }

    #[test]
    fn package_uris_resolve_through_package_xml_in_a_ros_layout() {
        let root = std::env::temp_dir().join(format!("ajar-pkg-{}", std::process::id()));
        let package = root.join("src/my_cabinet");
        std::fs::create_dir_all(package.join("urdf")).unwrap();
        std::fs::create_dir_all(package.join("meshes")).unwrap();
        std::fs::write(
            package.join("package.xml"),
            "<package format=\"3\">\n  <name> my_cabinet </name>\n</package>",
        )
        .unwrap();
        let urdf = package.join("urdf");
        assert_eq!(
            resolve_mesh("package://my_cabinet/meshes/door.obj", &urdf).unwrap(),
            package.join("meshes/door.obj")
        );
        // From a URDF outside the package, beside it.
        assert_eq!(
            resolve_mesh("package://my_cabinet/meshes/door.obj", &root.join("src")).unwrap(),
            package.join("meshes/door.obj")
        );
        assert_eq!(
            resolve_mesh("meshes/door.obj", &urdf).unwrap(),
            urdf.join("meshes/door.obj")
        );
        let err = resolve_mesh("package://other_pkg/x.obj", &urdf).unwrap_err();
        assert!(
            err.contains("other_pkg") && err.contains("package.xml"),
            "{err}"
        );
        std::fs::remove_dir_all(&root).ok();
    }
}

//! What the CLI tests share: running the real binary.

use std::process::Command;

/// Runs `ajar` with `args`: (success, stdout, stderr).
pub fn ajar(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args(args)
        .output()
        .expect("ajar runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

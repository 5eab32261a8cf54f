//! What the CLI tests share: running the real binary.

use std::process::Command;

/// Runs `ajar` with `args`: (success, stdout, stderr).
pub(crate) fn ajar(args: &[&str]) -> (bool, String, String) {
    ajar_with_env(args, &[])
}

/// Runs `ajar` with `args` and environment variables `env`: (success, stdout, stderr).
#[allow(dead_code)] // Each test binary compiles this module; not all of them set variables.
pub(crate) fn ajar_with_env(args: &[&str], env: &[(&str, &str)]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("ajar runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `ajar` with `args`: (exit code, stdout, stderr).
#[allow(dead_code)] // Each test binary compiles this module; not all of them need the code.
pub(crate) fn ajar_code(args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_ajar"))
        .args(args)
        .output()
        .expect("ajar runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

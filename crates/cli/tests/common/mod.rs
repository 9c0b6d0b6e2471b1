//! Running the `spacearm` binary from integration tests.
#![allow(dead_code)]

use std::process::Command;

/// Run `spacearm ARGS`: exit code, stdout, stderr.
pub fn spacearm(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .args(args)
        .output()
        .expect("run spacearm");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

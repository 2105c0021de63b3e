//! What the integration tests share: running the binary, and the reference tools of `tools/`
//! with the Python that `tools/setup.sh` made.
#![allow(dead_code)] // not every helper is used by every module

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Run the `gauntlet` binary with `stdin`: (exit status, stdout, stderr).
pub fn gauntlet(args: &[&str], stdin: &str) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    child
        .stdin
        .take()
        .expect("piped")
        .write_all(stdin.as_bytes())
        .expect("stdin");
    let out = child.wait_with_output().expect("finishes");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The reference Python (`GAUNTLET_REFERENCE_PYTHON`, relative to the workspace root as
/// `.ci/run` sets it), or `None` with a note that the check `what` is skipped.
pub fn python(what: &str) -> Option<PathBuf> {
    let Some(python) = std::env::var_os("GAUNTLET_REFERENCE_PYTHON") else {
        eprintln!("GAUNTLET_REFERENCE_PYTHON not set: {what} skipped");
        return None;
    };
    Some(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(python),
    )
}

/// Run `tools/<script> <file>` and read the JSON it prints.
pub fn tool(python: &Path, script: &str, file: &Path) -> serde_json::Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tools")
        .join(script);
    let out = Command::new(python)
        .arg(script)
        .arg(file)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// The recording at `path` with its scenario file edited (`from` replaced by `to`, which must
/// occur): what a replay of the same readings through another scenario gives.
pub fn with_scenario_edited(
    path: &Path,
    from: &str,
    to: &str,
) -> gauntlet_runtime::replay::Recording {
    let mut rec = gauntlet_runtime::replay::Recording::open(path).expect("opens");
    let meta = rec.contents.metadata.get_mut("gauntlet").expect("metadata");
    let toml = meta["scenario_toml"].replace(from, to);
    assert_ne!(
        &toml, &meta["scenario_toml"],
        "`{from}` is not in the scenario"
    );
    meta.insert("scenario_toml".into(), toml);
    rec
}

//! What the integration tests share: running the reference tools of `tools/` with the Python
//! that `tools/setup.sh` made.

use std::path::{Path, PathBuf};
use std::process::Command;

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

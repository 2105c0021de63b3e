//! The 20-second soak: dual-arm in real time at 1 kHz, recorded, with the live view on — no
//! record dropped, memory flat after the first quarter, nothing invalid sent, every file whole.

use std::process::Command;

#[test]
fn a_twenty_second_soak_drops_nothing_and_does_not_grow() {
    let dir = std::env::temp_dir().join(format!("gauntlet-soak-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(["soak", "--seconds", "20", "--json", "--dir"])
        .arg(&dir)
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stdout}{stderr}");
    let r: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(r["dropped"], 0, "{r}");
    assert_eq!(r["invalid_configurations_sent"], 0, "{r}");
    // At most 20 s at 1 kHz; a debug build on a loaded machine falls behind real time (its
    // deadline misses are counted, not asserted: the machine is shared).
    let steps = r["steps"].as_u64().expect("steps");
    assert!((5_000..=20_100).contains(&steps), "{r}");
    assert!(r["messages"].as_u64() > Some(50_000), "{r}");
    let (warm, end) = (
        r["rss_warm_mb"].as_f64().expect("rss"),
        r["rss_end_mb"].as_f64().expect("rss"),
    );
    assert!(end - warm <= 8.0, "memory grew from {warm} to {end} MB");
    assert!(r["rss_peak_mb"].as_f64() >= Some(end), "{r}");
    assert!(r["control_step_us"]["p99_99"].as_f64().is_some(), "{r}");
    // Each run's file was read back whole, then removed.
    assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0), 0);
    std::fs::remove_dir_all(&dir).ok();
}

//! `gauntlet experiment tracking` through the binary.

mod common;

use common::gauntlet;

#[test]
fn tracking_prints_both_tables_and_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("gauntlet-tracking-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    let (code, stdout, stderr) = gauntlet(
        &[
            "experiment",
            "tracking",
            "--trials",
            "3",
            "--tuning-rounds",
            "1",
            "--out",
            &out,
        ],
        "",
    );
    assert_eq!(code, 0, "{stderr}");
    for row in [
        "steady-state error (°)",
        "overshoot (%)",
        "rise time 10–90 % (ms)",
        "settling time ±2 % (ms)",
        "IAE (°·s)",
        "SSE change with +50 g (%)",
        // The seed's own figures beside ours.
        "2.80 ± 0.50",
        "135.00 ± 8.00",
        "+210",
        "latency budget",
        "τ_CAN",
    ] {
        assert!(stdout.contains(row), "{row} missing:\n{stdout}");
    }
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("tracking.json")).expect("json written"),
    )
    .expect("json parses");
    assert_eq!(json["tracking"]["trials"], 3);
    assert_eq!(json["tracking"]["rows"].as_array().map(Vec::len), Some(6));
    // Every term of the latency budget measured, the bus from the frames' bits.
    let l = &json["latency"];
    assert!(
        l["can_bits_max"]
            .as_u64()
            .is_some_and(|b| b > 3 * 111 && b < 3 * 140),
        "{l}"
    );
    assert!(
        l["total_s"]
            .as_f64()
            .is_some_and(|t| t > 0.5e-3 && t < 3e-3),
        "{l}"
    );
    let csv = std::fs::read_to_string(dir.join("tracking.csv")).expect("csv written");
    // A header and 3 trials × 2 controllers × 2 loads.
    assert_eq!(csv.lines().count(), 1 + 12, "{csv}");
    let html = std::fs::read_to_string(dir.join("tracking.html")).expect("html written");
    assert!(html.contains("<svg") && html.contains("PID +50 g"));
    // Same seed, same table.
    let (_, again, _) = gauntlet(
        &[
            "experiment",
            "tracking",
            "--trials",
            "3",
            "--tuning-rounds",
            "1",
            "--out",
            &out,
        ],
        "",
    );
    // (The table part: the budget's timings are this machine's and vary.)
    let table = |s: &str| s.split("latency budget").next().unwrap_or("").to_owned();
    assert_eq!(table(&stdout), table(&again));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_experiment_inputs_are_refused_by_name() {
    let (code, _, err) = gauntlet(&["experiment", "tracking", "--trials", "1"], "");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("--trials 1"), "{err}");
    let dir = std::env::temp_dir().join(format!("gauntlet-drive-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let drive = dir.join("drive.toml");
    std::fs::write(&drive, "[motor]\ntorque_constant = 1\n").expect("write");
    let (code, _, err) = gauntlet(
        &[
            "experiment",
            "tracking",
            "--drive",
            &drive.to_string_lossy(),
        ],
        "",
    );
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("drive.toml") && err.contains("torque_constant"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

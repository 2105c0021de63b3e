//! Seed 003 through the binary: `gauntlet experiment tracking` and `gauntlet mine`.

use crate::common;

use common::gauntlet;

/// A short tracking experiment writing into `out`.
fn tracking(out: &str) -> (i32, String, String) {
    gauntlet(
        &[
            "experiment",
            "tracking",
            "--trials",
            "3",
            "--tuning-rounds",
            "1",
            "--out",
            out,
        ],
        "",
    )
}

#[test]
fn tracking_prints_both_tables_and_writes_its_files() {
    let dir = std::env::temp_dir().join(format!("gauntlet-tracking-{}", std::process::id()));
    let out = dir.to_string_lossy().into_owned();
    let (code, stdout, stderr) = tracking(&out);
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
    let (_, again, _) = tracking(&out);
    // (The table part: the budget's timings are this machine's and vary.)
    let table = |s: &str| s.split("latency budget").next().unwrap_or("").to_owned();
    assert_eq!(table(&stdout), table(&again));
    // The scans it wrote tune the rule base; the tuned file loads.
    let scans = dir.join("fuzzy_scans.csv");
    let tuned = dir.join("tuned.fll");
    let (code, stdout, stderr) = gauntlet(
        &[
            "mine",
            "tune",
            "--scans",
            &scans.to_string_lossy(),
            "--trials",
            "2",
            "--cells",
            "2",
            "--out",
            &tuned.to_string_lossy(),
        ],
        "",
    );
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("BEFORE (original rules)") && stdout.contains("AFTER (tuned rules"),
        "{stdout}"
    );
    assert!(
        stdout.contains("kept") && stdout.contains("dropped"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&tuned).expect("tuned rules written");
    gauntlet_fuzzy::Engine::from_fll(&text, "tuned.fll").expect("tuned rules load");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mine_finds_grasp_types_in_a_recording_and_in_csv() {
    let fixture = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/recorded-before-the-runtime.mcap"
    );
    let (code, stdout, stderr) = gauntlet(&["mine", "grasps", fixture, "-k", "3"], "");
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("explained variance: PC1") && stdout.contains("grasp type 3"),
        "{stdout}"
    );
    // Three postures, ten copies each, in a CSV: three types of ten.
    let dir = std::env::temp_dir().join(format!("gauntlet-mine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let csv = dir.join("postures.csv");
    let mut text = String::from("a,b,c\n");
    for k in 0..30 {
        let base = [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 1.0]][k % 3];
        let jitter = 0.01 * (k / 3) as f64;
        text += &format!("{},{},{}\n", base[0] + jitter, base[1], base[2] - jitter);
    }
    std::fs::write(&csv, text).expect("write");
    let out = dir.join("types.csv");
    let (code, stdout, stderr) = gauntlet(
        &[
            "mine",
            "grasps",
            &csv.to_string_lossy(),
            "--components",
            "2",
            "--out",
            &out.to_string_lossy(),
        ],
        "",
    );
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout.matches(": 10 postures").count(), 3, "{stdout}");
    assert_eq!(
        std::fs::read_to_string(&out)
            .expect("written")
            .lines()
            .count(),
        31
    );
    // A NaN is refused by line and column name.
    std::fs::write(&csv, "a,b\n1,2\n3,NaN\n").expect("write");
    let (code, _, err) = gauntlet(&["mine", "grasps", &csv.to_string_lossy()], "");
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("postures.csv:3") && err.contains("`b`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mine_rules_from_a_table_of_trials() {
    let dir = std::env::temp_dir().join(format!("gauntlet-rules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let csv = dir.join("trials.csv");
    let mut text = String::from("weight,grasp,force\n");
    for k in 0..20 {
        text += if k % 4 == 0 {
            "light,precision,low\n"
        } else {
            "heavy,power,high\n"
        };
    }
    std::fs::write(&csv, text).expect("write");
    let (code, stdout, stderr) = gauntlet(&["mine", "rules", &csv.to_string_lossy()], "");
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("{weight=heavy} ⇒ {grasp=power}")
            || stdout.contains("{weight=heavy} ⇒ {force=high, grasp=power}"),
        "{stdout}"
    );
    assert!(stdout.contains("confidence 1.000"), "{stdout}");
    std::fs::write(&csv, "a,b\nx,y\nx\n").expect("write");
    let (code, _, err) = gauntlet(&["mine", "rules", &csv.to_string_lossy()], "");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("row 2"), "{err}");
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

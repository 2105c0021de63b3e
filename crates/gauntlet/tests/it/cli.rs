//! The `gauntlet` binary as a user meets it.

use crate::common;

use common::gauntlet;

#[test]
fn help_lists_the_subcommands() {
    let (code, out, _) = gauntlet(&["--help"], "");
    assert_eq!(code, 0);
    for word in [
        "run",
        "soak",
        "replay",
        "inspect",
        "report",
        "experiment",
        "fuzzy",
        "signal",
    ] {
        assert!(out.contains(word), "{out}");
    }
    let (code, out, _) = gauntlet(&["run", "--help"], "");
    assert_eq!(code, 0);
    for flag in [
        "--config",
        "--show-default-config",
        "--controller",
        "--seed",
        "--realtime",
        "--json",
        "--fault",
    ] {
        assert!(out.contains(flag), "{flag} missing from:\n{out}");
    }
}

#[test]
fn show_default_config_prints_a_loadable_scenario() {
    let (code, out, _) = gauntlet(&["run", "--show-default-config"], "");
    assert_eq!(code, 0);
    gauntlet_scenarios::config::GloveScenario::parse(&out, "printed").expect("parses");
}

#[test]
fn a_bad_config_is_refused_with_the_key() {
    let dir = std::env::temp_dir().join(format!("gauntlet-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("bad.toml");
    let text =
        gauntlet_scenarios::config::DEFAULT_SCENARIO.replace("cutoff_hz = 5.0", "cutoff_hz = 50.0");
    std::fs::write(&path, text).expect("write");
    let (code, _, err) = gauntlet(&["run", "--config", path.to_str().expect("utf-8")], "");
    assert_ne!(code, 0);
    assert!(err.contains("filter") && err.contains("50"), "{err}");
    let (code, _, err) = gauntlet(&["run", "no-such-scenario"], "");
    assert_ne!(code, 0);
    assert!(err.contains("no-such-scenario"), "{err}");
}

#[test]
fn a_robot_with_a_mesh_link_is_refused_naming_the_link_and_the_files() {
    // Vendor URDFs give links as meshes; the collision guard does not model them, so such a
    // robot must be refused, not run with the link unchecked.
    let dir = std::env::temp_dir().join(format!("gauntlet-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let urdf = gauntlet_scenarios::config::DEFAULT_URDF;
    let start = urdf.find("<link name=\"wrist_1_link\">").expect("link");
    let end = start + urdf[start..].find("</link>").expect("end");
    let meshed = format!(
        "{}<link name=\"wrist_1_link\"><collision><geometry><mesh filename=\"meshes/wrist1.stl\"/></geometry></collision>{}",
        &urdf[..start],
        &urdf[end..]
    );
    std::fs::write(dir.join("meshed.urdf"), meshed).expect("write urdf");
    let text = gauntlet_scenarios::config::DEFAULT_SCENARIO
        .replace("# urdf = \"my_robot.urdf\"", "urdf = \"meshed.urdf\"");
    assert_ne!(text, gauntlet_scenarios::config::DEFAULT_SCENARIO);
    let path = dir.join("meshed.toml");
    std::fs::write(&path, text).expect("write");
    let (code, out, err) = gauntlet(
        &[
            "run",
            "--config",
            path.to_str().expect("utf-8"),
            "--no-record",
        ],
        "",
    );
    assert_ne!(code, 0, "{out}");
    assert!(
        err.contains("`wrist_1_link`")
            && err.contains("meshes/wrist1.stl")
            && err.contains("meshed.urdf"),
        "{err}"
    );
    assert!(!out.contains("task success"), "{out}");
}

#[test]
fn json_summary_and_fuzzy_eval_through_the_binary() {
    let (code, out, _) = gauntlet(
        &[
            "run",
            "--controller",
            "piecewise",
            "--seed",
            "2",
            "--json",
            "--no-record",
        ],
        "",
    );
    assert_eq!(code, 0, "{out}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["task_success"], true);
    assert_eq!(v["controller"], "piecewise");
    let fll = format!(
        "{}/../../assets/fuzzy/seed003_e_de.fll",
        env!("CARGO_MANIFEST_DIR")
    );
    let (code, out, err) = gauntlet(&["fuzzy", "eval", &fll], "e,de\n0.2,-0.1\n");
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("e,de,du\n0.2,-0.1,"), "{out}");
}

#[test]
fn fuzzy_surface_and_compile_write_what_they_say() {
    let dir = std::env::temp_dir().join(format!("gauntlet-surface-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let fll = format!(
        "{}/../../assets/fuzzy/seed000_joint_velocity.fll",
        env!("CARGO_MANIFEST_DIR")
    );
    let svg = dir.join("s.svg");
    let (code, out, err) = gauntlet(
        &[
            "fuzzy",
            "surface",
            &fll,
            "--points",
            "11",
            "--svg",
            svg.to_str().expect("utf-8"),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "left_ring,right_x,vel");
    assert_eq!(lines.len(), 11 * 11 + 1);
    let svg_text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(
        svg_text.starts_with("<svg") && svg_text.contains("VS") && svg_text.contains("<rect"),
        "svg lacks terms or surface"
    );
    let (code, out, err) = gauntlet(&["fuzzy", "compile", &fll, "--points", "9,5"], "");
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 9 * 5 + 1);
    assert!(err.contains("largest error"), "{err}");
    let (code, _, err) = gauntlet(&["fuzzy", "surface", &fll, "--x", "nope"], "");
    assert_ne!(code, 0);
    assert!(err.contains("nope") && err.contains("left_ring"), "{err}");
}

#[test]
fn fuzzy_convert_between_fll_and_fis() {
    let dir = std::env::temp_dir().join(format!("gauntlet-convert-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let fis = format!("{}/tests/fixtures/tipper.fis", env!("CARGO_MANIFEST_DIR"));
    let fll = dir.join("tipper.fll");
    let back = dir.join("tipper.fis");
    let (code, _, err) = gauntlet(
        &["fuzzy", "convert", &fis, fll.to_str().expect("utf-8")],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = gauntlet(
        &[
            "fuzzy",
            "convert",
            fll.to_str().expect("utf-8"),
            back.to_str().expect("utf-8"),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let row = "service,food\n1,2\n";
    let (_, a, _) = gauntlet(&["fuzzy", "eval", &fis], row);
    let (_, b, _) = gauntlet(&["fuzzy", "eval", fll.to_str().expect("utf-8")], row);
    let (_, c, _) = gauntlet(&["fuzzy", "eval", back.to_str().expect("utf-8")], row);
    assert!(a.starts_with("service,food,tip\n1.0,2.0,"), "{a}");
    assert_eq!(a, b);
    assert_eq!(a, c);
    let seed = format!(
        "{}/../../assets/fuzzy/seed000_joint_velocity.fll",
        env!("CARGO_MANIFEST_DIR")
    );
    let (code, _, err) = gauntlet(
        &[
            "fuzzy",
            "convert",
            &seed,
            dir.join("s.fis").to_str().expect("utf-8"),
        ],
        "",
    );
    assert_ne!(code, 0);
    assert!(err.contains("infinite"), "{err}");
}

#[test]
fn kin_fk_and_ik_round_trip_through_the_binary() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/ur3e_gripper.urdf"
    );
    let joints = "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint\n\
                  0,-1.57,1.4,-1.4,-1.57,0\n0.5,-1.2,1.0,-1.0,-1.2,0.3\n";
    let (code, poses, err) = gauntlet(&["kin", "fk", "--urdf", urdf], joints);
    assert_eq!(code, 0, "{err}");
    assert!(poses.starts_with("x,y,z,qx,qy,qz,qw\n"), "{poses}");
    // Chain order without names gives the same poses.
    let unnamed = joints.replacen(
        "shoulder_pan_joint,shoulder_lift_joint,elbow_joint,wrist_1_joint,wrist_2_joint,wrist_3_joint",
        "a,b,c,d,e,f",
        1,
    );
    assert_eq!(gauntlet(&["kin", "fk", "--urdf", urdf], &unnamed).1, poses);
    let (code, solved, err) = gauntlet(&["kin", "ik", "--urdf", urdf], &poses);
    assert_eq!(code, 0, "{err}");
    let mut lines = solved.lines();
    assert!(
        lines
            .next()
            .expect("header")
            .ends_with("converged,residual_m,residual_rad")
    );
    let back: String = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells[6], "1", "{l}");
            assert!(cells[7].parse::<f64>().expect("residual") < 1e-5);
            cells[..6].join(",")
        })
        .collect::<Vec<_>>()
        .join("\n");
    // The solutions' poses are the inputs' (to the tolerance).
    let (_, again, _) = gauntlet(
        &["kin", "fk", "--urdf", urdf],
        &format!("a,b,c,d,e,f\n{back}\n"),
    );
    for (a, b) in again.lines().skip(1).zip(poses.lines().skip(1)) {
        let a: Vec<f64> = a.split(',').map(|v| v.parse().expect("number")).collect();
        let b: Vec<f64> = b.split(',').map(|v| v.parse().expect("number")).collect();
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 2e-5, "{a:?} vs {b:?}");
        }
    }
    let (code, _, err) = gauntlet(&["kin", "ik", "--urdf", urdf], "x,y,z\n1,2,3\n");
    assert_eq!(code, 4, "bad input");
    assert!(err.contains("`qx`"), "{err}");
    let (code, _, err) = gauntlet(&["kin", "fk", "--urdf", urdf, "--tip", "nope"], "a\n1\n");
    assert_eq!(code, 4, "bad input");
    assert!(err.contains("nope"), "{err}");
    // Non-finite and out-of-range values are refused, naming the line and the column.
    let (code, _, err) = gauntlet(
        &["kin", "ik", "--urdf", urdf],
        "x,y,z,qx,qy,qz,qw\n0.2,0.1,0.3,0,1,0,0\nnan,0.1,0.3,0,1,0,0\n",
    );
    assert_eq!(code, 4, "bad input: {err}");
    assert!(
        err.contains("line 3") && err.contains("`x` is NaN"),
        "{err}"
    );
    let names = joints.lines().next().expect("header");
    let (code, _, err) = gauntlet(
        &["kin", "fk", "--urdf", urdf],
        &format!("{names}\n0,0,100,0,0,0\n"),
    );
    assert_eq!(code, 4, "bad input: {err}");
    assert!(
        err.contains("`elbow_joint` = 100") && err.contains("limits"),
        "{err}"
    );
    let (code, _, err) = gauntlet(
        &["kin", "fk", "--urdf", urdf],
        &format!("{names}\n0,nan,0,0,0,0\n"),
    );
    assert_eq!(code, 4, "bad input: {err}");
    assert!(err.contains("`shoulder_lift_joint` is NaN"), "{err}");
}

#[test]
fn the_dual_arm_scenario_reports_holds_and_resyncs_as_json() {
    let (code, out, err) = gauntlet(&["run", "dual-arm", "--json", "--no-record"], "");
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(j["invalid_configurations_sent"], 0);
    assert_eq!(j["task_success"], true);
    assert!(j["arm_a"]["holds"]["environment_collision"].as_u64() >= Some(1));
    assert!(j["arm_a"]["manual_resyncs"].as_u64() == Some(1));
    assert!(j["control_step_us"]["p99"].as_f64().is_some());
}

#[test]
fn kin_ik_takes_a_start_per_row_and_refuses_unknown_columns() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/robots/ur3e_gripper.urdf"
    );
    let q = "0.5,-1.2,1.0,-1.0,-1.2,0.3";
    let (_, poses, _) = gauntlet(
        &["kin", "fk", "--urdf", urdf],
        &format!("a,b,c,d,e,f\n{q}\n"),
    );
    let pose = poses.lines().nth(1).expect("a pose");
    let joints = [
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ];
    let starts: Vec<String> = joints.iter().map(|j| format!("start_{j}")).collect();
    // Started next to the true configuration, the solution is that configuration (not another
    // of the arm's eight branches).
    let near = "0.45,-1.15,1.05,-0.95,-1.25,0.35";
    let (code, out, err) = gauntlet(
        &["kin", "ik", "--urdf", urdf, "--time"],
        &format!("x,y,z,qx,qy,qz,qw,{}\n{pose},{near}\n", starts.join(",")),
    );
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert!(
        lines
            .next()
            .expect("header")
            .ends_with("residual_rad,solve_us")
    );
    let cells: Vec<f64> = lines
        .next()
        .expect("row")
        .split(',')
        .map(|v| v.parse().expect("number"))
        .collect();
    let truth: Vec<f64> = q.split(',').map(|v| v.parse().expect("number")).collect();
    for k in 0..6 {
        assert!((cells[k] - truth[k]).abs() < 1e-3, "{cells:?}");
    }
    assert_eq!(cells[6], 1.0, "converged");
    // A typo in a column name is an error naming it, not a silently ignored start.
    let (code, _, err) = gauntlet(
        &["kin", "ik", "--urdf", urdf],
        &format!("x,y,z,qx,qy,qz,qw,strat_elbow_joint\n{pose},1.0\n"),
    );
    assert_eq!(code, 4, "bad input");
    assert!(err.contains("strat_elbow_joint"), "{err}");
    // Starts for some joints but not all are refused too.
    let (code, _, err) = gauntlet(
        &["kin", "ik", "--urdf", urdf],
        &format!("x,y,z,qx,qy,qz,qw,start_elbow_joint\n{pose},1.0\n"),
    );
    assert_eq!(code, 4, "bad input");
    assert!(err.contains("1 of the 6"), "{err}");
}

#[test]
fn kin_retarget_maps_human_rows_to_robot_fingertips_and_names_bad_input() {
    // The default human hand: 13 degrees of freedom, here unnamed, in order.
    let head = "a,b,c,d,e,f,g,h,i,j,k,l,m";
    let straight = vec!["0"; 13].join(",");
    let bent = "0.8,0.1,0.3,0.3,0.05,0.6,0.6,0,0.6,0.6,-0.05,0.6,0.6";
    let input = format!("{head}\n{straight}\n{bent}\n{bent}\n");
    let (code, out, err) = gauntlet(&["kin", "retarget", "hit-dlr", "--time"], &input);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header[0], "thumb_base");
    for f in ["thumb", "index", "middle", "ring"] {
        for c in ["x", "y", "z", "error_m"] {
            assert!(
                header.contains(&format!("{f}_{c}").as_str()),
                "{f}_{c}: {header:?}"
            );
        }
    }
    assert_eq!(header.last(), Some(&"step_us"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    // The bent hand's tips are reached (the second row from a warm start, the third closer).
    for f in ["thumb", "index", "middle", "ring"] {
        let e = rows[2][col(&format!("{f}_error_m"))];
        assert!(e < 1e-3, "{f}: {e} m");
    }
    // The thumb's base rotation comes through joint to joint (the thumb is redundant for its
    // tip); the HIT/DLR's thumb base is its first degree of freedom.
    assert!((rows[2][0] - 0.8).abs() < 1e-9, "{}", rows[2][0]);
    assert!(rows[2][col("index_proximal")] > 0.3, "{:?}", rows[2]);
    // A column the human hand does not have is refused by name; so is a NaN, by line.
    let (code, _, err) = gauntlet(
        &["kin", "retarget", "hit-dlr"],
        &format!("{},pinky_tip\n{straight},0\n", header[..13].join(",")),
    );
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("pinky_tip"), "{err}");
    let (code, _, err) = gauntlet(
        &["kin", "retarget", "hit-dlr"],
        &format!("{head}\n{straight}\nNaN{}\n", &straight[1..]),
    );
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("line 3"), "{err}");
    let (code, _, err) = gauntlet(&["kin", "retarget", "no-such-hand"], "");
    assert_ne!(code, 0);
    assert!(err.contains("no-such-hand"), "{err}");
}

#[test]
fn run_lists_the_scenarios_and_refuses_what_a_scenario_cannot_use() {
    let (code, out, err) = gauntlet(&["run", "--list"], "");
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 8, "{out}");
    for (line, name) in lines.iter().zip([
        "glove-fuzzy-ur3e ",
        "dual-arm ",
        "dual-hand ",
        "arm-hand ",
        "arm-hand-tower ",
        "arm-hand-drawer ",
        "arm-hand-pinch ",
        "arm-hand-sphere ",
    ]) {
        assert!(line.starts_with(name), "{out}");
    }
    let (code, _, err) = gauntlet(
        &["run", "dual-arm", "--controller", "fuzzy", "--no-record"],
        "",
    );
    assert_eq!(code, 4, "bad input");
    assert!(
        err.contains("--controller") && err.contains("dual-arm"),
        "{err}"
    );
    let (code, _, err) = gauntlet(&["run", "tripple-arm"], "");
    assert_eq!(code, 4, "bad input");
    assert!(
        err.contains("tripple-arm") && err.contains("--list"),
        "{err}"
    );
    let (code, out, _) = gauntlet(&["run", "dual-arm", "--show-default-config"], "");
    assert_eq!(code, 0);
    assert!(out.contains("name = \"dual-arm\""), "{out:.200}");
}

#[test]
fn exit_statuses_are_the_documented_ones() {
    let dir = std::env::temp_dir().join(format!("gauntlet-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let rec = dir.join("r.mcap");
    let rec = rec.to_str().expect("utf-8");
    // 0: it did what it was asked.
    assert_eq!(gauntlet(&["run", "--list"], "").0, 0);
    // 1: the task failed (the arm's connection is lost at 1 s).
    let (code, out, err) = gauntlet(&["run", "--fault", "arm:disconnect@1", "--record", rec], "");
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.contains("FAILED: t = 1.000 s: arm: disconnected"),
        "{out}"
    );
    // 0 again: that recording is whole and replays.
    assert_eq!(gauntlet(&["replay", rec], "").0, 0);
    // 2: the command line is wrong (clap).
    assert_eq!(gauntlet(&["run", "--no-such-option"], "").0, 2);
    assert_eq!(gauntlet(&["soak", "--rate"], "").0, 2);
    // 4: bad input, naming it.
    let (code, _, err) = gauntlet(&["run", "--fault", "arm:melt@1"], "");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("unknown fault `melt`"), "{err}");
    let (code, _, err) = gauntlet(&["run", "--fault", "knee:nan@1"], "");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("no device `knee`"), "{err}");
    let fll = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/fuzzy/seed000_joint_velocity.fll"
    );
    let (code, _, err) = gauntlet(&["fuzzy", "surface", fll, "--points", "100000"], "");
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("--points 100000") && err.contains("1001"),
        "{err}"
    );
    let (code, _, err) = gauntlet(&["soak", "--seconds", "0"], "");
    assert_eq!(code, 4, "{err}");
    // 5: an output that cannot be written is Gauntlet's or the machine's failure, not the input's.
    let (code, _, err) = gauntlet(&["report", rec, "--out", "/nonexistent-dir/r.html"], "");
    assert_eq!(code, 5, "{err}");
    assert!(err.contains("/nonexistent-dir/r.html"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_sweep_gives_the_same_row_for_a_seed_whatever_the_threads_and_fails_below_its_rate() {
    let dir = std::env::temp_dir().join(format!("gauntlet-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    // Seed 000's scenario cut to 20 s: too short to finish, so every seed fails the same way.
    let path = dir.join("short.toml");
    let text = gauntlet_scenarios::config::with_values(
        gauntlet_scenarios::config::DEFAULT_SCENARIO,
        "embedded",
        &[("time_limit_s", 20.0)],
    )
    .expect("a time limit");
    std::fs::write(&path, text).expect("write");
    let config = path.to_str().expect("utf-8");
    let sweep = |jobs: &str| {
        let (code, out, err) = gauntlet(
            &[
                "sweep",
                "glove-fuzzy-ur3e",
                "--config",
                config,
                "--seeds",
                "3..5",
                "--jobs",
                jobs,
                "--json",
            ],
            "",
        );
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).expect("JSON")
    };
    let (one, two) = (sweep("1"), sweep("2"));
    assert_eq!(one["rows"], two["rows"]);
    assert_eq!(one["runs"], 3);
    let seeds: Vec<u64> = one["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| r["seed"].as_u64().expect("seed"))
        .collect();
    assert_eq!(seeds, [3, 4, 5]);
    assert_eq!(one["successes"], 0);
    assert_eq!(
        one["causes"].as_array().expect("causes").len(),
        1,
        "{}",
        one["causes"]
    );
    let (code, out, _) = gauntlet(
        &[
            "sweep",
            "glove-fuzzy-ur3e",
            "--config",
            config,
            "--seeds",
            "3",
            "--min-rate",
            "0.5",
        ],
        "",
    );
    assert_eq!(code, 1, "below the rate: {out}");
    assert!(out.contains("succeeded           0 of 1"), "{out}");
    let (code, _, err) = gauntlet(&["sweep", "glove-fuzzy-ur3e", "--seeds", "9..2"], "");
    assert_eq!(code, 4);
    assert!(err.contains("9..2"), "{err}");
}

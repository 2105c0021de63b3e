//! Seed 002's glove → hand tables entry by entry, seed 001's preshapes, and bad input.

use gauntlet_hands::{HandModel, JointMap, Preshapes, SEED001_PRESHAPES, kin};

/// Seed 002 Table 1 as printed: (sensor label, SAH joint number, SAH joint), with the sensor
/// index Gauntlet reads each label as (the file's header explains the reading).
const TABLE1: [(&str, usize, &str, usize); 12] = [
    ("c", 0, "thumb_base", 0),
    ("c", 1, "thumb_abduction", 0),
    ("e", 2, "thumb_proximal", 1),
    ("f", 3, "thumb_medial", 2),
    ("j", 4, "index_abduction", 10),
    ("g", 5, "index_proximal", 4),
    ("h", 6, "index_medial", 5),
    ("k", 8, "middle_proximal", 7),
    ("l", 9, "middle_medial", 8),
    ("n", 10, "ring_abduction", 14),
    ("o", 11, "ring_proximal", 11),
    ("p", 12, "ring_medial", 12),
];

/// Seed 002 Table 2: (label, SDH joint number, SDH joint, sensor).
const TABLE2: [(&str, usize, &str, usize); 6] = [
    ("g", 1, "finger_12", 4),
    ("h", 2, "finger_13", 5),
    ("g", 3, "finger_22", 4),
    ("h", 4, "finger_23", 5),
    ("g", 5, "thumb_2", 4),
    ("h", 6, "thumb_3", 5),
];

/// A glove reading with a distinct small angle on every sensor (rad).
fn glove() -> Vec<f64> {
    (0..22).map(|i| 0.01 * (i as f64 + 1.0)).collect()
}

#[test]
fn table1_maps_each_printed_entry_and_reads_eleven_sensors() {
    let (map, sah) = JointMap::embedded("seed002-sah").unwrap();
    assert_eq!(map.rows.len(), TABLE1.len());
    for (label, _, joint, sensor) in TABLE1 {
        let row = map
            .rows
            .iter()
            .find(|r| sah.dof_names[r.dof] == joint)
            .unwrap_or_else(|| panic!("no row for {joint}"));
        assert_eq!((row.label.as_str(), row.sensor), (label, sensor), "{joint}");
    }
    // Seed 002: "only 11 out of the 22 available sensors"; joint 7 fixed at 0.
    assert_eq!(map.sensors_used().len(), 11);
    let g = glove();
    let mut dofs = vec![0.3; sah.dofs()];
    map.apply(&g, &mut dofs).unwrap();
    assert_eq!(dofs[sah.dof("middle_abduction").unwrap()], 0.0);
    for (_, _, joint, sensor) in TABLE1 {
        let d = sah.dof(joint).unwrap();
        let row = map.rows.iter().find(|r| r.dof == d).unwrap();
        let (lo, hi) = sah.dof_limits[d];
        assert_eq!(dofs[d], (row.gain * g[sensor]).clamp(lo, hi), "{joint}");
    }
    // The ring's spread is measured toward the middle finger: the sign is reversed.
    assert!(dofs[sah.dof("ring_abduction").unwrap()] < 0.0);
}

#[test]
fn table2_drives_all_three_sdh_fingers_from_the_index_and_holds_the_knuckle() {
    let (mut map, sdh) = JointMap::embedded("seed002-sdh").unwrap();
    assert_eq!(map.rows.len(), TABLE2.len());
    let g = glove();
    let mut dofs = vec![0.0; sdh.dofs()];
    map.apply(&g, &mut dofs).unwrap();
    for (label, _, joint, sensor) in TABLE2 {
        let d = sdh.dof(joint).unwrap();
        let row = map.rows.iter().find(|r| r.dof == d).unwrap();
        assert_eq!((row.label.as_str(), row.sensor), (label, sensor));
        assert_eq!(dofs[d], g[sensor], "{joint}");
    }
    assert_eq!(map.sensors_used(), vec![4, 5]);
    // Joint 0, the knuckle, is set by the chosen grasp, not by the glove.
    let knuckle = sdh.dof("knuckle").unwrap();
    assert_eq!(dofs[knuckle], 0.0);
    map.set_fixed(knuckle, 1.0);
    map.apply(&g, &mut dofs).unwrap();
    assert_eq!(dofs[knuckle], 1.0);
}

#[test]
fn a_bad_glove_reading_is_refused_and_the_hand_holds() {
    let (map, sah) = JointMap::embedded("seed002-sah").unwrap();
    let mut dofs = vec![0.2; sah.dofs()];
    let before = dofs.clone();
    let mut g = glove();
    g[5] = f64::NAN;
    let e = map.apply(&g, &mut dofs).unwrap_err().to_string();
    assert!(e.contains("glove sensor[5]"), "{e}");
    assert_eq!(dofs, before);
    let e = map.apply(&g[..18], &mut dofs).unwrap_err().to_string();
    assert!(e.contains("18") && e.contains("22"), "{e}");
    // An unread sensor may be anything.
    let mut g = glove();
    g[21] = f64::NAN;
    map.apply(&g, &mut dofs).unwrap();
    // Out-of-range readings are clamped into the joint's limits.
    let g = vec![10.0; 22];
    map.apply(&g, &mut dofs).unwrap();
    for (d, (lo, hi)) in sah.dof_limits.iter().enumerate() {
        assert!(dofs[d] >= *lo && dofs[d] <= *hi);
    }
}

#[test]
fn tables_that_name_a_missing_joint_or_sensor_are_refused() {
    let sah = HandModel::embedded("sah").unwrap();
    let text = include_str!("../../../assets/mappings/seed002_table1_sah.toml");
    let bad = text.replacen("joint = \"index_medial\"", "joint = \"index_nothing\"", 1);
    assert!(
        JointMap::from_toml(&bad, "t.toml", &sah)
            .unwrap_err()
            .to_string()
            .contains("index_nothing")
    );
    let bad = text.replacen("sensor = 14", "sensor = 40", 1);
    assert!(
        JointMap::from_toml(&bad, "t.toml", &sah)
            .unwrap_err()
            .to_string()
            .contains("sensor 40")
    );
    let bad = text.replacen("label = \"c\"", "lable = \"c\"", 1);
    assert!(
        JointMap::from_toml(&bad, "t.toml", &sah)
            .unwrap_err()
            .to_string()
            .contains("lable")
    );
    let bad = format!("{text}\n[[rows]]\nsensor = 3\njoint = \"index_medial\"\n");
    assert!(
        JointMap::from_toml(&bad, "t.toml", &sah)
            .unwrap_err()
            .to_string()
            .contains("two rows")
    );
}

#[test]
fn the_six_preshapes_are_shipped_within_limits_and_close_toward_their_centre() {
    let hand = HandModel::embedded("hit-dlr").unwrap();
    let shapes = Preshapes::embedded(&hand, "hit-dlr").unwrap();
    let names: Vec<&str> = shapes.shapes.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, SEED001_PRESHAPES);
    for s in &shapes.shapes {
        for (d, (lo, hi)) in hand.dof_limits.iter().enumerate() {
            assert!(
                s.open[d] >= *lo && s.open[d] <= *hi && s.close[d] >= *lo && s.close[d] <= *hi,
                "{} {}",
                s.name,
                hand.dof_names[d]
            );
        }
        // Closing brings every closing fingertip nearer the grasp centre.
        let open = kin::fingertips(&hand, &s.open);
        let close = kin::fingertips(&hand, &s.close);
        for &f in &s.fingers {
            let (a, b) = ((open[f] - s.centre).norm(), (close[f] - s.centre).norm());
            assert!(
                b < a,
                "{}: {} from {a} to {b}",
                s.name,
                hand.fingers[f].name
            );
        }
    }
}

#[test]
fn preshapes_outside_the_limits_or_with_unknown_names_are_refused() {
    let hand = HandModel::embedded("hit-dlr").unwrap();
    let text = include_str!("../../../assets/hands/hit_dlr_preshapes.toml");
    let bad = text.replacen("thumb_base = 75", "thumb_base = 175", 1);
    let e = Preshapes::from_toml(&bad, "p.toml", &hand)
        .unwrap_err()
        .to_string();
    assert!(e.contains("thumb_base") && e.contains("175"), "{e}");
    let bad = text.replacen(
        "fingers = [\"thumb\", \"index\"]",
        "fingers = [\"thumb\", \"pinky\"]",
        1,
    );
    assert!(
        Preshapes::from_toml(&bad, "p.toml", &hand)
            .unwrap_err()
            .to_string()
            .contains("pinky")
    );
}

#[test]
fn the_sphere_precise_grasp_lets_go_by_straightening_its_index_and_ring() {
    let hand = HandModel::embedded("hit-dlr").unwrap();
    let shapes = Preshapes::embedded(&hand, "hit-dlr").unwrap();
    for s in &shapes.shapes {
        let Some(release) = &s.release else { continue };
        assert_eq!(s.name, "sphere-precision", "only the sphere has a release");
        for d in 0..hand.dofs() {
            let name = &hand.dof_names[d];
            let straightened = (name.starts_with("index_") || name.starts_with("ring_"))
                && s.closing_sign(d) != 0.0;
            let want = if straightened { 0.0 } else { s.open[d] };
            assert_eq!(release[d], want, "{name}");
        }
    }
    assert!(shapes.get("sphere-precision").unwrap().release.is_some());
    // Only a finger the preshape closes can be straightened to let go.
    let text = include_str!("../../../assets/hands/hit_dlr_preshapes.toml");
    for (finger, why) in [("palm", "not one of its closing"), ("thumb", "")] {
        let bad = text.replacen(
            "release = [\"index\", \"ring\"]",
            &format!("release = [\"index\", \"{finger}\"]"),
            1,
        );
        assert_ne!(bad, text);
        let got = Preshapes::from_toml(&bad, "p.toml", &hand);
        if why.is_empty() {
            assert!(got.is_ok(), "{finger}: {:?}", got.err());
        } else {
            let e = got.unwrap_err().to_string();
            assert!(e.contains(finger) && e.contains(why), "{e}");
        }
    }
    let bad = text.replacen(
        "fingers = [\"thumb\", \"index\"]",
        "fingers = [\"thumb\", \"index\"]\nrelease = [\"ring\"]",
        1,
    );
    let e = Preshapes::from_toml(&bad, "p.toml", &hand)
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"ring\"") && e.contains("thumb, index"), "{e}");
}

#[test]
fn seed001_joint_map_drives_every_hit_dlr_dof_and_its_inverse_reproduces_postures() {
    let (map, hand) = JointMap::embedded("seed001-hit-dlr").unwrap();
    // 12 rows and the middle abduction fixed: all 13 degrees of freedom are set.
    assert_eq!(map.rows.len(), 12);
    assert_eq!(map.sensors_used().len(), 12);
    let mut set: Vec<usize> = map.rows.iter().map(|r| r.dof).collect();
    set.extend(map.fixed.iter().map(|f| f.0));
    set.sort_unstable();
    assert_eq!(set, (0..hand.dofs()).collect::<Vec<_>>());
    // A posture inside every limit maps back to itself through the glove readings that the
    // inverse gives.
    let shapes = Preshapes::embedded(&hand, "hit-dlr").unwrap();
    for p in &shapes.shapes {
        let mut sensors = vec![0.0; 22];
        map.sensors_for(&p.open, &mut sensors).unwrap();
        let mut dofs = vec![f64::NAN; hand.dofs()];
        map.apply(&sensors, &mut dofs).unwrap();
        for d in 0..hand.dofs() {
            if map.fixed.iter().any(|f| f.0 == d) {
                continue;
            }
            assert!(
                (dofs[d] - p.open[d]).abs() < 1e-12,
                "{} {}",
                p.name,
                hand.dof_names[d]
            );
        }
    }
    // Sensors 15–18 (the little finger) are not read: the hand has none.
    let mut sensors = vec![0.1; 22];
    let mut a = vec![0.0; hand.dofs()];
    map.apply(&sensors, &mut a).unwrap();
    sensors[15..19].iter_mut().for_each(|s| *s = f64::NAN);
    let mut b = vec![0.0; hand.dofs()];
    map.apply(&sensors, &mut b).unwrap();
    assert_eq!(a, b);
    assert!(map.sensors_for(&a, &mut [0.0; 5]).is_err());
}

//! The scene the guard's property tests share: a UR3e on a table, with boxes.

use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use nalgebra::Isometry3;
use std::f64::consts::{FRAC_PI_2, PI};

pub const URDF: &str = include_str!("../../../../assets/robots/ur3e_gripper.urdf");

/// The dual-arm scenario's home: [180, -90, 80, -80, -90, 0] degrees.
pub const HOME: [f64; 6] = [PI, -FRAC_PI_2, 1.3963, -1.3963, -FRAC_PI_2, 0.0];

/// A UR3e at the origin on a 2 × 2 m table, with `boxes` (centre, size) as obstacles.
pub fn world(boxes: &[([f64; 3], [f64; 3])]) -> CollisionChecker {
    let mut c = CollisionChecker::new(0.005);
    c.add_robot("a", URDF, "base_link", "tcp", Isometry3::identity())
        .expect("robot");
    c.add_box(SceneBox {
        name: "table",
        center: [0.0, 0.0, -0.02],
        size: [2.0, 2.0, 0.04],
    })
    .expect("table");
    for (center, size) in boxes {
        c.add_box(SceneBox {
            name: "obstacle",
            center: *center,
            size: *size,
        })
        .expect("box");
    }
    c
}

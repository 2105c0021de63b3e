//! The checker on the UR3e: the table is solid, arms meet, a folded arm hits itself.

use super::*;

const URDF: &str = include_str!("../../../../assets/robots/ur3e_gripper.urdf");
const HOME: [f64; 6] = [0.0, -1.57, 1.4, -1.4, -1.57, 0.0];

fn world() -> CollisionChecker {
    let mut c = CollisionChecker::new(0.005);
    c.add_robot("a", URDF, "base_link", "tcp", Isometry3::identity())
        .expect("robot a");
    c.add_robot(
        "b",
        URDF,
        "base_link",
        "tcp",
        Isometry3::translation(0.8, 0.0, 0.0),
    )
    .expect("robot b");
    c.add_box(SceneBox {
        name: "table",
        center: [0.4, 0.0, -0.02],
        size: [2.0, 1.5, 0.04],
    })
    .expect("table");
    c
}

#[test]
fn home_is_free_and_the_table_is_solid() {
    let mut c = world();
    assert!(c.pair_count() > 20, "{}", c.pair_count());
    assert_eq!(c.check(&[&HOME, &HOME]), None);
    // Shoulder lift down past horizontal drives the arm into the table.
    let down = [0.0, 0.6, 0.0, 0.0, 0.0, 0.0];
    let hit = c.check(&[&down, &HOME]).expect("in the table");
    assert_eq!(hit.kind, ContactKind::Environment);
    assert!(
        c.body_name(hit.a).starts_with("a/") && c.body_name(hit.b) == "table",
        "{hit:?}"
    );
    assert!(hit.distance < 0.005, "{hit:?}");
    // At home the nearest thing to arm a is some 10 cm or more away, and the clearance
    // grows as the arm rises from the table.
    let near = c.clearance(&[&HOME, &HOME], 0).expect("pairs");
    assert!(near.distance > 0.005, "{near:?}");
    assert_eq!(
        c.clearance(&[&down, &HOME], 0).expect("pairs").distance,
        0.0
    );
}

#[test]
fn two_arms_reaching_for_each_other_collide() {
    let mut c = world();
    // Both arms stretched horizontally toward each other along x (bases 0.8 m apart, each
    // reaching about 0.5 m).
    let toward_b = [0.0, -std::f64::consts::PI, 0.0, 0.0, 0.0, 0.0];
    let toward_a = [
        std::f64::consts::PI,
        -std::f64::consts::PI,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let hit = c.check(&[&toward_b, &toward_a]).expect("arms meet");
    assert_eq!(hit.kind, ContactKind::RobotRobot, "{hit:?}");
}

#[test]
fn folding_the_arm_onto_itself_is_a_self_collision() {
    let mut c = CollisionChecker::new(0.005);
    c.add_robot("a", URDF, "base_link", "tcp", Isometry3::identity())
        .expect("robot");
    // The elbow folded fully back brings the forearm and wrist onto the upper arm.
    let folded = [0.0, -1.57, 3.1, 0.0, 0.0, 0.0];
    let hit = c.check(&[&folded]).expect("folded");
    assert_eq!(hit.kind, ContactKind::SelfCollision, "{hit:?}");
    assert_eq!(c.check(&[&HOME]), None);
}

#[test]
fn a_moved_body_is_checked_where_it_was_moved_to() {
    let mut c = world();
    // A box 10 cm on a side, first far from both arms.
    let b = c
        .add_body(
            "tray",
            &[SceneBox {
                name: "tray",
                center: [0.0, 0.0, 0.0],
                size: [0.1, 0.1, 0.1],
            }],
        )
        .expect("body");
    assert!(c.move_body(b, Isometry3::translation(0.4, 1.0, 0.5)));
    assert_eq!(c.check(&[&HOME, &HOME]), None);
    // Moved onto arm a's TCP at home: a contact with it, named.
    let tcp = c.robots()[0].tcp_in_world(&HOME).translation.vector;
    assert!(c.move_body(b, Isometry3::translation(tcp.x, tcp.y, tcp.z)));
    let hit = c.check(&[&HOME, &HOME]).expect("the tray is at the TCP");
    assert_eq!(hit.kind, ContactKind::Environment);
    assert!(
        c.body_name(hit.a).starts_with("a/") && c.body_name(hit.b) == "tray",
        "{hit:?}"
    );
    // Moved away again: free. A robot's link cannot be moved.
    assert!(c.move_body(b, Isometry3::translation(0.4, 1.0, 0.5)));
    assert_eq!(c.check(&[&HOME, &HOME]), None);
    assert!(!c.move_body(0, Isometry3::identity()));
    assert!(!c.move_body(10_000, Isometry3::identity()));
    assert!(c.add_body("nothing", &[]).is_err());
}

/// The UR3e with `link`'s geometry made a mesh (as vendor URDFs give it).
fn with_mesh(link: &str, element: &str) -> String {
    let start = URDF.find(&format!("<link name=\"{link}\">")).expect("link");
    let end = start + URDF[start..].find("</link>").expect("end of link");
    let mesh = format!(
        "<{element}><geometry><mesh filename=\"package://ur_description/meshes/{link}.stl\"/></geometry></{element}>"
    );
    format!(
        "{}<link name=\"{link}\">{mesh}{}",
        &URDF[..start],
        &URDF[end..]
    )
}

#[test]
fn a_link_whose_geometry_is_a_mesh_is_refused_naming_it() {
    for element in ["collision", "visual"] {
        let urdf = with_mesh("forearm_link", element);
        let mut c = CollisionChecker::new(0.005);
        let err = c
            .add_robot("a", &urdf, "base_link", "tcp", Isometry3::identity())
            .expect_err("a mesh link is not skipped");
        assert_eq!(
            err,
            CollisionError::Unmodelled {
                link: "forearm_link".into(),
                role: element,
                file: "package://ur_description/meshes/forearm_link.stl".into(),
            }
        );
        let text = err.to_string();
        assert!(
            text.contains("`forearm_link`") && text.contains("forearm_link.stl"),
            "{text}"
        );
        // Nothing of the refused robot is left in the checker.
        assert!(c.robots().is_empty() && c.body_names().next().is_none());
    }
}

//! Robot descriptions on arbitrary text: the kinematic chain, the collision model and the live
//! view's scene built from a URDF are a model or an error — never a panic, a hang or an
//! allocation sized by a number in the file.
#![no_main]

use gauntlet_kinematics::Chain;
use gauntlet_safety::collision::CollisionChecker;
use libfuzzer_sys::fuzz_target;
use nalgebra::Isometry3;

/// The middle of each joint's range (0 for a continuous joint).
fn middle(chain: &Chain) -> Vec<f64> {
    let mid = |l: &gauntlet_kinematics::JointLimit| {
        let m = 0.5 * (l.lower + l.upper);
        if m.is_finite() { m } else { 0.0 }
    };
    chain.limits().iter().map(mid).collect()
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(chain) = Chain::from_urdf(text, "base_link", "tcp") {
        let q = middle(&chain);
        let _ = chain.forward(&q);
        let _ = chain.walk(&q, |_, _| {});
    }
    let mut checker = CollisionChecker::new(0.005);
    if checker
        .add_robot("r", text, "base_link", "tcp", Isometry3::identity())
        .is_ok()
    {
        let q = middle(checker.robots()[0].chain());
        let _ = checker.check(&[&q]);
    }
    let _ = gauntlet::live::robot_entities(text, "r/");
});

//! Contact physics for Gauntlet's hands (rapier3d-f64, deterministic): a hand from a
//! `gauntlet-hands` model as a multibody whose palm is welded to the arm's flange, torque-driven
//! joints with limits, armature and damping, coupled joints as DoF coupling constraints,
//! the joint torques that contacts cause (a joint torque sensor) and each finger's contact
//! force; a table and the seeds' objects; drops and slips counted. Nothing sleeps: a hand under
//! control is never at rest in the solver's sense (rapier would freeze a resting body and ignore
//! its motors until something woke it).
//!
//! Fingers do not collide with each other or with the palm (the multibody's self-contacts are
//! off): the seeds' grasps do not rely on finger–finger contact, and overlapping capsules at
//! the knuckles would otherwise fight the joints.
//!
//! ```
//! use gauntlet_hands::HandModel;
//! use gauntlet_physics::{ObjectSpec, Scene, Shape};
//! use nalgebra::{Isometry3, Vector3};
//!
//! let hand = HandModel::embedded("hit-dlr").unwrap();
//! let palm = Isometry3::translation(0.0, 0.0, 0.3);
//! let ball = ObjectSpec { name: "ball".into(), shape: Shape::Ball { radius: 0.03 }, mass: 0.1, at: [0.3, 0.0], base_z: 0.0, friction: 0.8, fixed: false, rolling_damping: 0.0 };
//! let mut scene = Scene::new(&hand, &palm, &vec![0.0; hand.dofs()], &[ball], 1e-3).unwrap();
//! for _ in 0..100 {
//!     scene.step(&palm, &vec![0.0; hand.dofs()]);
//! }
//! // The ball rests on the table.
//! assert!((scene.object_pose(0).unwrap().translation.z - 0.03).abs() < 2e-3);
//! ```

mod convert;
mod drawer;
mod hand;
mod objects;
mod scene;
mod station;
mod trial;

pub use drawer::{DrawerSpec, HandleSpec};
pub use gauntlet_hands::TaskState;
pub use hand::SimHand;
pub use objects::{GraspMonitor, ObjectEvents, ObjectSpec, SLIP_M, Shape, tilt_deg};
pub use scene::{GRAVITY, LENGTH_UNIT_M, PhysicsError, SOLVER_SUBSTEPS, Scene};
pub use station::HandStation;
pub use trial::{
    HandMode, Sample, TREMOR_HZ, TrialResult, TrialSpec, from_above, from_the_side, grasp_pose,
    pinch_from_above, run_trial,
};

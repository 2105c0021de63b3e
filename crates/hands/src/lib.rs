//! Dexterous hands for Gauntlet: hand models as data (seed 001's HIT/DLR hand and seed 002's
//! SAH, authored from published dimensions; the Schunk SDH from its public URDF), fingertip
//! kinematics with coupled joints, seed 001's fingertip force F = J_F⁻ᵀ τ and a simulated
//! CyberGrasp, seed 002's glove → hand tables, seed 001's six preshapes and its parallel
//! torque/position autograsp. No physics here: `gauntlet-physics` simulates the hands these
//! describe.
//!
//! ```
//! use gauntlet_hands::{HandModel, JointMap};
//!
//! let (table, sah) = JointMap::embedded("seed002-sah").unwrap();
//! let mut dofs = vec![0.0; sah.dofs()];
//! let mut glove = vec![0.0; 22];
//! glove[4] = 0.6; // index MCP flexion, rad (sensor g)
//! table.apply(&glove, &mut dofs).unwrap();
//! assert_eq!(dofs[sah.dof("index_proximal").unwrap()], 0.6);
//! assert_eq!(table.sensors_used().len(), 11); // seed 002: 11 of the 22 sensors
//! ```

mod autograsp;
mod control;
mod error;
mod feedback;
mod glove;
mod impedance;
pub mod kin;
mod mapping;
mod model;
mod preshape;
mod retarget;
mod urdf;

pub use autograsp::{GraspParams, JointMode, ParallelControl, Pd, SEED001_TAU_TH, min_jerk};
pub use control::{GRASP_SLACK_S, HandControl, Mode, PRESHAPE_S, REACHED_RAD, SETTLE_S, TaskState};
pub use error::HandError;
pub use feedback::{
    CYBERGRASP_FINGERS, CYBERGRASP_MAX_N, CyberGraspDouble, Haptics, OPERATOR_FINGERS,
    cybergrasp_forces, finger_routing,
};
pub use glove::{FingertipGlove, GloveToHand};
pub use impedance::{Impedance, ImpedanceParams};
pub use mapping::{JointMap, Row};
pub use model::{Drive, Finger, HandModel, Joint, Palm, joint_angle};
pub use preshape::{Preshape, Preshapes, SEED001_PRESHAPES};
pub use retarget::FingertipRetarget;

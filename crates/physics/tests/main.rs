//! gauntlet-physics's integration tests in one binary: one link of the crate and its dependencies
//! instead of one per file (each file below is a module, named as it was).

mod hand;
mod trial;

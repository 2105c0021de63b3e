//! The gauntlet binary's integration tests, one module per area, in one test binary: each
//! binary links the whole stack (Zenoh included), so fifteen of them cost CI minutes of linking
//! (`no_alloc` stays apart: it installs a counting global allocator).

mod common;

mod arm_hand;
mod calibrate;
mod cli;
mod devices;
mod docs;
mod dual_record;
mod faults;
mod live;
mod module_cycles;
mod record;
mod registry;
mod report;
mod robot;
mod scenario;
mod seed003;
mod soak;
mod tools;
mod ur_rtde;
mod zenoh_link;

//! Any bytes given to the recording reader: a list of what was readable and, at worst, a named
//! damage offset — never a panic; and every message it delivers decodes or fails cleanly as
//! each of Gauntlet's message types; `inspect` summarises it or names what is missing.
#![no_main]

use gauntlet_record::{
    ButtonsMsg, DecisionMsg, EventMsg, JointStateMsg, PoseMsg, VerdictMsg, walk,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = walk(data, |m| {
        let _ = JointStateMsg::decode(m.data);
        let _ = DecisionMsg::decode(m.data);
        let _ = PoseMsg::decode(m.data);
        let _ = ButtonsMsg::decode(m.data);
        let _ = EventMsg::decode(m.data);
        let _ = VerdictMsg::decode(m.data);
    });
    // What `gauntlet inspect` makes of it: a summary or an error, never a panic.
    if let Ok(rec) = gauntlet::replay::Recording::from_bytes(data.to_vec(), "fuzz.mcap".into()) {
        let _ = gauntlet::inspect::inspect(&rec);
    }
});

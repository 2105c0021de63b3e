//! Any bytes as an RTDE stream, read by both sides: packages split, decoded as requests and as
//! replies, and what decodes re-encodes to itself; data payloads unpacked against a recipe of
//! every type. Nothing may panic.
#![no_main]

use gauntlet_drivers::ur::rtde::{Recipe, Reply, Request, split};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let types: Vec<String> = [
        "DOUBLE", "UINT32", "INT32", "UINT64", "UINT8", "BOOL", "VECTOR6D", "VECTOR3D",
        "VECTOR6INT32", "VECTOR6UINT32",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let names: Vec<String> = (0..types.len()).map(|i| format!("f{i}")).collect();
    let Ok(recipe) = Recipe::from_reply(1, &names, &types) else { return };
    let mut rest = data;
    let mut out = Vec::new();
    let mut values = Vec::new();
    while let Ok(Some((kind, body, used))) = split(rest) {
        if let Ok(r) = Request::decode(kind, body) {
            // Compared as bytes: a NaN frequency decodes and re-encodes, but is not equal to itself.
            r.encode(&mut out);
            if let Ok(Some((k, b, _))) = split(&out) {
                let again = Request::decode(k, b).expect("a request re-encodes to one");
                let mut out2 = Vec::new();
                again.encode(&mut out2);
                assert_eq!(out2, out);
            }
        }
        if let Ok(r) = Reply::decode(kind, body) {
            r.encode(&mut out);
            if let Reply::Data { payload, .. } = &r {
                let _ = recipe.unpack(payload, &mut values);
            }
        }
        rest = &rest[used..];
    }
});

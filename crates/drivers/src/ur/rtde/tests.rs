//! The RTDE codec: round trips, malformed input, the text fields.

use super::*;

fn round_request(r: Request) {
    let mut b = Vec::new();
    r.encode(&mut b);
    let (k, p, n) = split(&b).expect("valid").expect("whole");
    assert_eq!(n, b.len());
    assert_eq!(Request::decode(k, p), Ok(r));
}

fn round_reply(r: Reply) {
    let mut b = Vec::new();
    r.encode(&mut b);
    let (k, p, _) = split(&b).expect("valid").expect("whole");
    assert_eq!(Reply::decode(k, p), Ok(r));
}

#[test]
fn every_package_round_trips() {
    round_request(Request::ProtocolVersion(2));
    round_request(Request::ControllerVersion);
    round_request(Request::SetupOutputs {
        frequency: 500.0,
        names: vec!["timestamp".into(), "actual_q".into()],
    });
    round_request(Request::SetupInputs(vec!["input_int_register_0".into()]));
    // A trailing comma (ur_rtde sends one) ends the list.
    assert_eq!(
        Request::decode(b'I', b"a,b,"),
        Ok(Request::SetupInputs(vec!["a".into(), "b".into()]))
    );
    round_request(Request::Start);
    round_request(Request::Pause);
    round_request(Request::Data {
        recipe: 1,
        payload: vec![0, 0, 0, 7],
    });
    round_reply(Reply::ProtocolVersion(true));
    round_reply(Reply::ControllerVersion([5, 11, 1, 108318]));
    round_reply(Reply::SetupOutputs {
        recipe: 1,
        types: vec!["DOUBLE".into(), "VECTOR6D".into()],
    });
    round_reply(Reply::SetupInputs {
        recipe: 0,
        types: vec!["IN_USE".into()],
    });
    round_reply(Reply::Start(true));
    round_reply(Reply::Pause(false));
    round_reply(Reply::Text {
        level: 1,
        text: "hello".into(),
        source: "gauntlet".into(),
    });
}

#[test]
fn the_wire_is_big_endian_with_the_size_first() {
    let mut b = Vec::new();
    Request::ProtocolVersion(2).encode(&mut b);
    assert_eq!(b, [0, 5, b'V', 0, 2]);
    Request::Start.encode(&mut b);
    assert_eq!(b, [0, 3, b'S']);
}

#[test]
fn malformed_packages_are_refused_with_a_reason() {
    assert_eq!(
        split(&[0, 2, b'V']),
        Err(RtdeError::Size { size: 2, len: 3 })
    );
    assert_eq!(split(&[0, 9, b'V', 0]), Ok(None));
    assert!(Request::decode(b'V', &[2]).is_err());
    assert!(Request::decode(b'S', &[1]).is_err());
    assert!(Request::decode(b'O', &[0; 4]).is_err());
    assert!(Request::decode(b'O', &[0; 8]).is_err());
    assert_eq!(Request::decode(b'Z', &[]), Err(RtdeError::Type(b'Z')));
    assert!(Reply::decode(b'v', &[0; 15]).is_err());
    assert!(Reply::decode(b'U', &[]).is_err());
    assert!(Request::decode(b'I', &[0xFF, 0xFE]).is_err());
}

#[test]
fn recipes_pack_and_unpack_every_type() {
    let names: Vec<String> = (0..10).map(|i| format!("f{i}")).collect();
    let types: Vec<String> = [
        "DOUBLE",
        "UINT32",
        "INT32",
        "UINT64",
        "UINT8",
        "BOOL",
        "VECTOR6D",
        "VECTOR3D",
        "VECTOR6INT32",
        "VECTOR6UINT32",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let r = Recipe::from_reply(3, &names, &types).expect("known types");
    let values = vec![
        Value::Double(-1.5),
        Value::Uint32(u32::MAX),
        Value::Int32(-7),
        Value::Uint64(1 << 40),
        Value::Uint8(200),
        Value::Bool(true),
        Value::Vector6d([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
        Value::Vector3d([-1.0, 0.0, 1.0]),
        Value::Vector6Int32([-1, -2, 3, 4, 5, 6]),
        Value::Vector6Uint32([1, 2, 3, 4, 5, u32::MAX]),
    ];
    let mut b = Vec::new();
    r.pack(&values, &mut b).expect("packs");
    assert_eq!(b.len(), r.payload_len());
    let mut back = Vec::new();
    r.unpack(&b, &mut back).expect("unpacks");
    assert_eq!(back, values);
    assert!(r.unpack(&b[1..], &mut back).is_err());
    assert!(r.pack(&values[1..], &mut b).is_err());
    assert!(Recipe::from_reply(0, &names[..1], &["NOT_FOUND".into()]).is_err());
}

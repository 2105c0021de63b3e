//! Gauntlet's CAN frames against Python's `canopen` and `cantools` (fixtures from
//! `tools/gen_can_fixtures.py`): NMT, SYNC, SDO requests and the responses of canopen's own
//! SDO server, PDO payloads, the CiA 402 tables, and seed 003's broadcast frames from the DBC.

use gauntlet_control::DriveParams;
use gauntlet_drivers::can::canopen::{NmtCommand, Sdo, rpdo1, sync, tpdo1};
use gauntlet_drivers::can::cia402::{Cia402Drive, State, controlword_toward_enabled};
use gauntlet_drivers::can::{CanFrame, CanId, CanNode, broadcast};

#[derive(serde::Deserialize)]
struct Frame {
    id: u32,
    extended: bool,
    data: Vec<u8>,
}

#[derive(serde::Deserialize)]
struct Case {
    what: String,
    frames: Vec<Frame>,
}

#[derive(serde::Deserialize)]
struct Pdo {
    map: String,
    cob_id: u32,
    values: Vec<i64>,
    data: Vec<u8>,
}

#[derive(serde::Deserialize)]
struct Transition {
    from: String,
    to: String,
    controlword: u16,
}

#[derive(serde::Deserialize)]
struct StateMask {
    state: String,
    mask: u16,
    value: u16,
}

#[derive(serde::Deserialize)]
struct Broadcast {
    frame: usize,
    id: u32,
    extended: bool,
    volts: Vec<f64>,
    data: Vec<u8>,
}

#[derive(serde::Deserialize)]
struct Fixture {
    node: u8,
    cases: Vec<Case>,
    pdos: Vec<Pdo>,
    transitions: Vec<Transition>,
    states: Vec<StateMask>,
    broadcast: Vec<Broadcast>,
}

fn fixture() -> Fixture {
    serde_json::from_str(include_str!("fixtures/can.json")).expect("fixture parses")
}

fn ours(f: &CanFrame) -> (u32, bool, Vec<u8>) {
    (
        f.id().raw(),
        matches!(f.id(), CanId::Extended(_)),
        f.data().to_vec(),
    )
}

fn theirs(f: &Frame) -> (u32, bool, Vec<u8>) {
    (f.id, f.extended, f.data.clone())
}

fn state(name: &str) -> Option<State> {
    Some(match name {
        "NOT READY TO SWITCH ON" => State::NotReady,
        "SWITCH ON DISABLED" => State::SwitchOnDisabled,
        "READY TO SWITCH ON" => State::ReadyToSwitchOn,
        "SWITCHED ON" => State::SwitchedOn,
        "OPERATION ENABLED" => State::OperationEnabled,
        "QUICK STOP ACTIVE" => State::QuickStopActive,
        "FAULT REACTION ACTIVE" => State::FaultReactionActive,
        "FAULT" => State::Fault,
        _ => return None,
    })
}

#[test]
fn nmt_sync_and_sdo_requests_are_canopens_and_our_drive_answers_as_its_server_does() {
    let fx = fixture();
    let node = fx.node;
    let mut checked = 0;
    for case in &fx.cases {
        let expected: Vec<_> = case.frames.iter().map(theirs).collect();
        let nmt = |c: NmtCommand| vec![ours(&c.frame(node))];
        let got = match case.what.as_str() {
            "nmt OPERATIONAL" => nmt(NmtCommand::Start),
            "nmt PRE-OPERATIONAL" => nmt(NmtCommand::PreOperational),
            "nmt STOPPED" => nmt(NmtCommand::Stop),
            "nmt RESET" => nmt(NmtCommand::ResetNode),
            "nmt RESET COMMUNICATION" => nmt(NmtCommand::ResetCommunication),
            "sync" => vec![ours(&sync())],
            w if w.starts_with("sdo") => {
                // Our request must be canopen's; our drive's answer canopen's LocalNode's.
                let request = CanFrame::new(CanId::Standard(expected[0].0 as u16), &expected[0].2)
                    .expect("valid");
                let parsed = Sdo::parse(&request, false).expect("canopen's request parses");
                let mut drive =
                    Cia402Drive::new(node, DriveParams::embedded(), 1e-3).expect("valid drive");
                drive.receive(
                    &gauntlet_drivers::can::canopen::NmtCommand::PreOperational.frame(node),
                    &mut Vec::new(),
                );
                if w.contains("6041") {
                    // The fixture's server held 0x0237 (Operation Enabled): bring ours there.
                    for cw in [0x06u16, 0x07, 0x0F] {
                        let set = Sdo::Download {
                            index: 0x6040,
                            sub: 0,
                            value: [cw as u8, 0, 0, 0],
                            len: 2,
                        };
                        drive.receive(&set.frame(node, false), &mut Vec::new());
                    }
                }
                let mut replies = Vec::new();
                drive.receive(&request, &mut replies);
                let mut all = vec![ours(&parsed.frame(node, false))];
                all.extend(replies.iter().map(ours));
                all
            }
            other => panic!("unknown fixture case {other}"),
        };
        assert_eq!(got, expected, "{}", case.what);
        checked += 1;
    }
    assert_eq!(checked, fx.cases.len());
    assert!(checked >= 13, "{checked}");
}

#[test]
fn pdo_payloads_are_canopens() {
    let fx = fixture();
    for p in &fx.pdos {
        let (a, b) = (p.values[0] as u16, p.values[1] as i32);
        let f = match p.map.as_str() {
            "rpdo1" => rpdo1(fx.node, a, b),
            "tpdo1" => tpdo1(fx.node, a, b),
            other => panic!("unknown map {other}"),
        };
        assert_eq!(f.id().raw(), p.cob_id, "{}", p.map);
        assert_eq!(f.data(), &p.data[..], "{} {:?}", p.map, p.values);
    }
}

#[test]
fn cia402_controlwords_and_statusword_masks_are_canopens() {
    let fx = fixture();
    for s in &fx.states {
        let ours = state(&s.state).unwrap_or_else(|| panic!("state {}", s.state));
        assert_eq!(ours.statusword() & s.mask, s.value, "{}", s.state);
        assert_eq!(State::from_statusword(ours.statusword()), Some(ours));
    }
    let mut path = 0;
    for t in &fx.transitions {
        let (Some(from), Some(to)) = (state(&t.from), state(&t.to)) else {
            continue;
        };
        // Our state machine takes canopen's controlword for each transition it lists…
        let previous = if from == State::Fault { 0 } else { 0x0F };
        // (From Not Ready and Fault Reaction Active the transitions are automatic: the drive
        // makes them itself, `a_fault_brakes_reports_and_resets` covers them.)
        if !matches!(from, State::NotReady | State::FaultReactionActive) {
            assert_eq!(
                from.next(t.controlword, previous),
                to,
                "{} → {} by 0x{:04x}",
                t.from,
                t.to,
                t.controlword
            );
        }
        // … and our master sends canopen's controlword on the way to Operation Enabled.
        let toward = matches!(
            (from, to),
            (State::SwitchOnDisabled, State::ReadyToSwitchOn)
                | (State::ReadyToSwitchOn, State::SwitchedOn)
                | (State::SwitchedOn, State::OperationEnabled)
                | (State::Fault, State::SwitchOnDisabled)
        );
        if toward {
            assert_eq!(
                controlword_toward_enabled(from, 0),
                t.controlword,
                "{} → {}",
                t.from,
                t.to
            );
            path += 1;
        }
    }
    assert_eq!(path, 4);
}

#[test]
fn broadcast_frames_are_what_cantools_encodes_from_the_dbc() {
    let fx = fixture();
    assert_eq!(fx.broadcast.len(), 9);
    let mut scans: Vec<Vec<f64>> = Vec::new();
    for b in &fx.broadcast {
        if b.frame == 0 {
            scans.push(Vec::new());
        }
        scans.last_mut().expect("a scan").extend(&b.volts);
    }
    for (k, scan) in scans.iter().enumerate() {
        let frames = broadcast::encode(scan).expect("in range");
        for (f, want) in frames.iter().zip(&fx.broadcast[3 * k..3 * k + 3]) {
            assert_eq!((f.id().raw(), false), (want.id, want.extended));
            assert_eq!(f.data(), &want.data[..], "scan {k} frame {}", want.frame);
            for j in 0..4 {
                let got = broadcast::decode(f, 4 * want.frame + j)
                    .expect("ok")
                    .expect("addressed");
                assert!(
                    (got - want.volts[j]).abs() < 5e-4,
                    "{got} vs {}",
                    want.volts[j]
                );
            }
        }
    }
}

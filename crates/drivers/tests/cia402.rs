//! CiA 402 drives on the in-memory bus: a master brings twelve simulated finger drives to
//! Operation Enabled, they follow cyclic synchronous targets, a following error faults one and
//! the master resets it; malformed frames and refused requests are named; the state machine
//! holds its rules for any controlword sequence.

use gauntlet_control::DriveParams;
use gauntlet_drivers::can::cia402::{
    Cia402Drive, Cia402Master, FOLLOWING_ERROR, MODE_CSP, MODE_CSV, State,
};
use gauntlet_drivers::can::{CanBus, CanError, CanFrame, MemoryBus};
use proptest::prelude::*;

const NODES: [u8; 12] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12];

fn hand() -> Cia402Master<MemoryBus> {
    let mut bus = MemoryBus::new(1_000_000);
    for n in NODES {
        bus.attach(Box::new(
            Cia402Drive::new(n, DriveParams::embedded(), 1e-3).expect("valid drive"),
        ));
    }
    Cia402Master::new(bus, &NODES)
}

fn counts(rad: f64) -> i32 {
    (rad / DriveParams::embedded().count_rad()).round() as i32
}

#[test]
fn twelve_drives_reach_operation_enabled_and_follow_their_targets() {
    let mut m = hand();
    m.start(MODE_CSP).expect("started");
    m.enable(20).expect("enabled");
    for f in m.feedback() {
        assert_eq!(
            State::from_statusword(f.statusword),
            Some(State::OperationEnabled)
        );
    }
    // Close every joint to 0.8 rad along a ramp, 1 ms cycles.
    let cw = [0x000F; 12];
    for k in 0..1000 {
        let target = counts(0.8 * (k as f64 / 300.0).min(1.0));
        m.cycle(&cw, &[target; 12]).expect("cycle");
    }
    for f in m.feedback() {
        assert!(f.fresh);
        assert!((f.position - counts(0.8)).abs() < counts(0.01), "{f:?}");
    }
    // One scan's frames: 12 RPDOs + SYNC + 12 TPDOs.
    m.bus.reset_counters();
    m.cycle(&cw, &[counts(0.8); 12]).expect("cycle");
    assert_eq!(m.bus.frames_sent(), 25);
    // 25 frames of 47–125 bits at 1 Mbit/s: 2.5 ms measured — a per-drive PDO scheme cannot
    // serve 12 drives every 1 ms on classic CAN, which is why seed 003 broadcasts.
    assert!(
        m.bus.busy_s() > 1.5e-3 && m.bus.busy_s() < 3.2e-3,
        "{}",
        m.bus.busy_s()
    );
}

#[test]
fn a_fault_brakes_reports_and_resets() {
    let mut m = hand();
    m.start(MODE_CSP).expect("started");
    m.enable(20).expect("enabled");
    // A target 1 rad away on joint 3 only: following error, fault reaction, fault.
    let cw = [0x000F; 12];
    let mut targets = [0; 12];
    targets[2] = counts(1.0);
    let mut faulted = false;
    for _ in 0..200 {
        m.cycle(&cw, &targets).expect("cycle");
        if State::from_statusword(m.feedback()[2].statusword) == Some(State::Fault) {
            faulted = true;
            break;
        }
    }
    assert!(faulted, "{:?}", m.feedback()[2]);
    assert_eq!(m.feedback()[2].emcy, Some(FOLLOWING_ERROR));
    // The other joints are unaffected.
    assert_eq!(
        State::from_statusword(m.feedback()[0].statusword),
        Some(State::OperationEnabled)
    );
    // Fault reset (rising edge of bit 7) and back to Operation Enabled, holding position.
    m.enable(20).expect("re-enabled");
    let held = m.feedback()[2].position;
    m.cycle(&cw, &[held; 12].map(|_| held)).expect("cycle");
    assert_eq!(
        State::from_statusword(m.feedback()[2].statusword),
        Some(State::OperationEnabled)
    );
}

#[test]
fn velocity_mode_and_refused_requests() {
    let mut m = hand();
    m.start(MODE_CSV).expect("started");
    assert_eq!(
        m.sdo_read(4, 0x6061, 0).expect("read"),
        vec![MODE_CSV as u8]
    );
    // Unknown object, read-only object, wrong size, bad mode: aborted, named.
    let e = m.sdo_read(4, 0x2000, 0).expect_err("no such object");
    assert!(
        matches!(
            e,
            CanError::SdoAbort {
                node: 4,
                index: 0x2000,
                code: 0x0602_0000,
                ..
            }
        ),
        "{e}"
    );
    let e = m.sdo_write(4, 0x6041, 0, &[0, 0]).expect_err("read-only");
    assert!(e.to_string().contains("read-only"), "{e}");
    let e = m.sdo_write(4, 0x6060, 0, &[8, 0]).expect_err("wrong size");
    assert!(e.to_string().contains("length"), "{e}");
    let e = m.sdo_write(4, 0x6060, 0, &[3]).expect_err("no such mode");
    assert!(e.to_string().contains("out of range"), "{e}");
    // A node that is not there: a timeout naming it.
    let e = m.sdo_read(99, 0x6041, 0).expect_err("absent");
    assert!(e.to_string().contains("node 99"), "{e}");
}

#[test]
fn malformed_frames_get_an_emergency_and_move_nothing() {
    let mut m = hand();
    m.start(MODE_CSP).expect("started");
    m.enable(20).expect("enabled");
    let before = m.feedback()[0];
    // A 4-byte RPDO1 for node 1: EMCY 0x8210 (PDO length), nothing latched.
    m.bus
        .send(&CanFrame::standard(0x201, &[0x0F, 0, 0xFF, 0x7F]).expect("valid"))
        .expect("sent");
    m.bus
        .send(&CanFrame::standard(0x000, &[0x07]).expect("valid"))
        .expect("sent");
    m.cycle(&[0x000F; 12], &[before.position; 12])
        .expect("cycle");
    assert_eq!(m.feedback()[0].emcy, Some(0x8210));
    assert_eq!(
        State::from_statusword(m.feedback()[0].statusword),
        Some(State::OperationEnabled)
    );
    assert!((m.feedback()[0].position - before.position).abs() < counts(0.01));
}

fn allowed(from: State, to: State) -> bool {
    use State::*;
    from == to
        || matches!(
            (from, to),
            (SwitchOnDisabled, ReadyToSwitchOn)
                | (ReadyToSwitchOn, SwitchedOn)
                | (ReadyToSwitchOn, OperationEnabled)
                | (SwitchedOn, OperationEnabled)
                | (OperationEnabled, SwitchedOn)
                | (OperationEnabled, QuickStopActive)
                | (QuickStopActive, OperationEnabled)
                | (Fault, SwitchOnDisabled)
                | (_, SwitchOnDisabled)
                | (SwitchedOn | OperationEnabled, ReadyToSwitchOn)
        ) && !(from == Fault && to != SwitchOnDisabled && to != Fault)
}

proptest! {
    /// For any controlword sequence: only CiA 402's transitions happen, a fault is left only
    /// by a fault reset, and Operation Enabled is reached only through Switched On (or
    /// straight from Ready with enable operation) or back from Quick Stop.
    #[test]
    fn the_state_machine_makes_only_its_transitions(cws in proptest::collection::vec(any::<u16>(), 1..64), start in 0usize..8) {
        let states = [State::SwitchOnDisabled, State::ReadyToSwitchOn, State::SwitchedOn, State::OperationEnabled, State::QuickStopActive, State::Fault, State::SwitchOnDisabled, State::Fault];
        let mut s = states[start];
        let mut prev = 0u16;
        for cw in cws {
            let next = s.next(cw, prev);
            prop_assert!(allowed(s, next), "{s:?} → {next:?} by 0x{cw:04x}");
            if s == State::Fault && next != State::Fault {
                prop_assert!(cw & 0x80 != 0 && prev & 0x80 == 0, "left Fault without a rising edge");
            }
            prev = cw;
            s = next;
        }
    }
}

//! The payloads, as CDR (little-endian plain CDR, what rmw_zenoh puts on the wire), with the
//! ROS 2 types they are: `sensor_msgs/msg/JointState` for the robot's state, and Gauntlet's own
//! `gauntlet_msgs` types (in `ros2/gauntlet_msgs`) where ROS 2 has none.

use gauntlet_record::cdr::{DecodeError, Reader, Writer};

/// Nanoseconds of the wall clock (UNIX time): what both ends stamp with, so that on one
/// machine (or machines kept in step by PTP/NTP) latencies can be measured across processes.
pub fn wall_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

/// The robot's joint state (`sensor_msgs/msg/JointState`).
#[derive(Debug, Clone, PartialEq)]
pub struct JointStateMsg {
    /// Stamp, ns of the wall clock.
    pub stamp_ns: u64,
    /// Joint names.
    pub names: Vec<String>,
    /// Positions, rad.
    pub position: Vec<f64>,
    /// Velocities, rad/s.
    pub velocity: Vec<f64>,
}

impl JointStateMsg {
    /// Encode into `w`.
    pub fn encode<'w>(&self, w: &'w mut Writer) -> &'w [u8] {
        w.start()
            .stamp(self.stamp_ns)
            .string("base_link")
            .strings(&self.names)
            .f64s(&self.position)
            .f64s(&self.velocity)
            .f64s(&[]);
        w.bytes()
    }

    /// Decode.
    pub fn decode(b: &[u8]) -> Result<Self, DecodeError> {
        let m = gauntlet_record::JointStateMsg::decode(b)?;
        Ok(Self {
            stamp_ns: m.stamp,
            names: m.name,
            position: m.position,
            velocity: m.velocity,
        })
    }
}

/// A joint-velocity command (`gauntlet_msgs/msg/JointVelocityCommand`).
#[derive(Debug, Clone, PartialEq)]
pub struct CommandMsg {
    /// When the operator sent it, wall ns.
    pub sent_ns: u64,
    /// When the oldest operator sample it was computed from was taken, wall ns.
    pub input_ns: u64,
    /// Sequence number (one per command; the robot drops any not newer than the last).
    pub seq: u32,
    /// The robot's epoch the operator last saw: after a halt the robot takes commands only
    /// once the operator has seen the new epoch (re-synchronisation).
    pub epoch: u32,
    /// Joint velocities, rad/s.
    pub velocity: Vec<f64>,
}

impl CommandMsg {
    /// Encode into `w`.
    pub fn encode<'w>(&self, w: &'w mut Writer) -> &'w [u8] {
        w.start()
            .stamp(self.sent_ns)
            .stamp(self.input_ns)
            .u32(self.seq)
            .u32(self.epoch)
            .f64s(&self.velocity);
        w.bytes()
    }

    /// Decode.
    pub fn decode(b: &[u8]) -> Result<Self, DecodeError> {
        let mut r = Reader::new(b)?;
        Ok(Self {
            sent_ns: r.stamp()?,
            input_ns: r.stamp()?,
            seq: r.u32()?,
            epoch: r.u32()?,
            velocity: r.f64s()?,
        })
    }
}

/// The robot's status (`gauntlet_msgs/msg/RobotStatus`).
#[derive(Debug, Clone, PartialEq)]
pub struct StatusMsg {
    /// Stamp, wall ns.
    pub stamp_ns: u64,
    /// The epoch commands must carry.
    pub epoch: u32,
    /// Halted: no fresh command within the watchdog; waiting for re-synchronisation.
    pub halted: bool,
    /// Commands taken.
    pub accepted: u32,
    /// Commands dropped: not newer than the last, or of an old epoch.
    pub dropped: u32,
    /// Why it is halted, if it is.
    pub reason: String,
}

impl StatusMsg {
    /// Encode into `w`.
    pub fn encode<'w>(&self, w: &'w mut Writer) -> &'w [u8] {
        w.start()
            .stamp(self.stamp_ns)
            .u32(self.epoch)
            .u8(u8::from(self.halted))
            .u32(self.accepted)
            .u32(self.dropped)
            .string(&self.reason);
        w.bytes()
    }

    /// Decode.
    pub fn decode(b: &[u8]) -> Result<Self, DecodeError> {
        let mut r = Reader::new(b)?;
        Ok(Self {
            stamp_ns: r.stamp()?,
            epoch: r.u32()?,
            halted: r.u8()? != 0,
            accepted: r.u32()?,
            dropped: r.u32()?,
            reason: r.string()?,
        })
    }
}

/// A collision-check request (`gauntlet_msgs/srv/CheckConfiguration` request): joint
/// positions, rad.
pub fn encode_check_request<'w>(q: &[f64], w: &'w mut Writer) -> &'w [u8] {
    w.start().f64s(q);
    w.bytes()
}

/// Decode a collision-check request.
pub fn decode_check_request(b: &[u8]) -> Result<Vec<f64>, DecodeError> {
    Reader::new(b)?.f64s()
}

/// A collision-check answer: valid, and why not.
pub fn encode_check_reply<'w>(valid: bool, reason: &str, w: &'w mut Writer) -> &'w [u8] {
    w.start().u8(u8::from(valid)).string(reason);
    w.bytes()
}

/// Decode a collision-check answer.
pub fn decode_check_reply(b: &[u8]) -> Result<(bool, String), DecodeError> {
    let mut r = Reader::new(b)?;
    Ok((r.u8()? != 0, r.string()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_message_round_trips() {
        let mut w = Writer::default();
        let s = JointStateMsg {
            stamp_ns: 1_700_000_000_123_456_789,
            names: (1..=6).map(|j| format!("joint_{j}")).collect(),
            position: vec![0.1, -0.2, 0.3, -0.4, 0.5, -0.6],
            velocity: vec![0.0; 6],
        };
        assert_eq!(JointStateMsg::decode(s.encode(&mut w)), Ok(s));
        let c = CommandMsg {
            sent_ns: 5,
            input_ns: 3,
            seq: 7,
            epoch: 2,
            velocity: vec![0.5; 6],
        };
        assert_eq!(CommandMsg::decode(c.encode(&mut w)), Ok(c));
        let st = StatusMsg {
            stamp_ns: 9,
            epoch: 3,
            halted: true,
            accepted: 10,
            dropped: 1,
            reason: "stale".into(),
        };
        assert_eq!(StatusMsg::decode(st.encode(&mut w)), Ok(st));
        assert_eq!(
            decode_check_request(encode_check_request(&[1.0, 2.0], &mut w)),
            Ok(vec![1.0, 2.0])
        );
        assert_eq!(
            decode_check_reply(encode_check_reply(false, "self-collision", &mut w)),
            Ok((false, "self-collision".into()))
        );
        assert!(CommandMsg::decode(&[0, 1, 0, 0, 1]).is_err());
    }
}

//! The arm a joint-velocity scenario drives: the simulated UR3e, or a real (or fake) UR over
//! RTDE (`gauntlet run --robot ur://HOST`).

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use gauntlet_drivers::ur::UrRtdeArm;
use gauntlet_net::ZenohArm;
use gauntlet_sim::SimArm;

/// Simulated or over RTDE.
// The simulated arm, the common case, stays inline (it is stepped every tick); the UR is boxed.
#[allow(clippy::large_enum_variant)]
pub enum Arm {
    /// The simulated UR3e joint loops, advanced by the scenario's physics step.
    Sim(SimArm),
    /// A UR controller: its own joint loops run in real time.
    Ur(Box<UrRtdeArm>),
    /// A robot in another process, perhaps on another machine (`gauntlet robot`), over Zenoh.
    Net(Box<ZenohArm>),
}

/// Which robot a scenario drives, when not the simulated arm.
#[derive(Debug, Clone)]
pub enum RobotTarget {
    /// A UR over RTDE: `ur://HOST[:PORT]`.
    Ur(String),
    /// `gauntlet robot` over Zenoh: `zenoh://HOST:PORT`, as the identity in `credentials`.
    Zenoh {
        /// The robot's address as given.
        url: String,
        /// A `user:password` file (`gauntlet keys`).
        credentials: std::path::PathBuf,
    },
}

impl RobotTarget {
    /// From `--robot URL` and `--credentials FILE`.
    pub fn parse(url: &str, credentials: Option<&std::path::Path>) -> Result<Self, String> {
        if url.starts_with("ur://") {
            if credentials.is_some() {
                return Err("--credentials is for zenoh:// robots; a UR takes none".into());
            }
            return Ok(Self::Ur(url.to_owned()));
        }
        if let Some(rest) = url.strip_prefix("zenoh://") {
            if rest
                .rsplit_once(':')
                .is_none_or(|(h, p)| h.is_empty() || p.parse::<u16>().is_err())
            {
                return Err(format!("`{url}`: a Zenoh robot is named zenoh://HOST:PORT"));
            }
            let Some(c) = credentials else {
                return Err(format!(
                    "`{url}`: --credentials FILE is needed (make one with `gauntlet keys`)"
                ));
            };
            return Ok(Self::Zenoh {
                url: url.to_owned(),
                credentials: c.to_owned(),
            });
        }
        Err(format!(
            "`{url}`: a robot is named ur://HOST[:RTDE_PORT] or zenoh://HOST:PORT"
        ))
    }

    /// The Zenoh endpoint of a `zenoh://HOST:PORT` address.
    pub fn endpoint(url: &str) -> String {
        format!("tcp/{}", url.trim_start_matches("zenoh://"))
    }
}

impl Arm {
    /// The physics step: the simulated arm advances; a real one moves by itself.
    pub fn advance(&mut self, dt: f64) {
        if let Self::Sim(a) = self {
            a.advance(dt);
        }
    }
}

impl ArmDriver<6> for Arm {
    fn state(&self) -> JointState<6> {
        match self {
            Self::Sim(a) => a.state(),
            Self::Ur(a) => a.state(),
            Self::Net(a) => a.state(),
        }
    }

    fn command(&mut self, command: &JointVelocityCommand<6>) -> Result<(), DriverError> {
        match self {
            Self::Sim(a) => a.command(command),
            Self::Ur(a) => a.command(command),
            Self::Net(a) => a.command(command),
        }
    }
}

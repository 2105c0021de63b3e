//! Real robots from the command line — `--robot ur://HOST` (a UR over RTDE) and
//! `--robot zenoh://HOST:PORT` (`gauntlet robot` on another machine), parsed here into the
//! drivers a scenario is handed ([`RobotTarget::drivers`]) — and `gauntlet fake-ur`, a fake UR
//! controller on the simulated UR3e for tests and demos.

use std::io::Write;
use std::net::IpAddr;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use gauntlet_drivers::ur::{FakeUr, FakeUrConfig};

use gauntlet_core::ArmDriver;
use gauntlet_drivers::ur::{UrOptions, UrRtdeArm};
use gauntlet_net::{Credentials, ZenohArm};

use gauntlet_scenarios::arm::ArmDrivers;
use gauntlet_scenarios::config::Loaded;

/// Which robot a scenario drives, when not the simulated arm (`--robot URL`).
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
    pub fn parse(
        url: &str,
        credentials: Option<&std::path::Path>,
    ) -> std::result::Result<Self, String> {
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

    /// The URL as given.
    pub fn url(&self) -> &str {
        match self {
            Self::Ur(url) | Self::Zenoh { url, .. } => url,
        }
    }

    /// The Zenoh endpoint of a `zenoh://HOST:PORT` address.
    pub fn endpoint(url: &str) -> String {
        format!("tcp/{}", url.trim_start_matches("zenoh://"))
    }

    /// Connect to the robot.
    pub fn connect(&self) -> Result<Box<dyn ArmDriver<6>>> {
        Ok(match self {
            Self::Ur(url) => {
                let options = UrOptions::from_url(url).map_err(anyhow::Error::msg)?;
                Box::new(UrRtdeArm::connect(options).with_context(|| format!("--robot {url}"))?)
            }
            Self::Zenoh { url, credentials } => {
                let who = Credentials::from_file(credentials).context("--credentials")?;
                Box::new(
                    ZenohArm::connect(&Self::endpoint(url), &who, Duration::from_secs(5))
                        .with_context(|| format!("--robot {url}"))?,
                )
            }
        })
    }

    /// The drivers of a one-arm scenario driving this robot: it is connected when the scenario
    /// is assembled.
    pub fn drivers(&self) -> ArmDrivers {
        let target = self.clone();
        ArmDrivers::new(format!("--robot {}", self.url()), move |_| target.connect())
    }
}

/// Where the fake controller listens and how long it runs.
pub struct FakeUrOptions {
    /// Address to listen on.
    pub host: IpAddr,
    /// Dashboard port.
    pub dashboard_port: u16,
    /// Script port.
    pub script_port: u16,
    /// RTDE port.
    pub rtde_port: u16,
    /// Stop after this long, s (`None`: until stopped).
    pub duration_s: Option<f64>,
    /// Print a status line this often, s (0: never).
    pub status_every_s: f64,
}

/// Serve until `stop` is set or the duration has passed; print where it listens, what it logs
/// and, every so often, the joints.
pub fn fake_ur(
    o: &FakeUrOptions,
    stop: &gauntlet_runtime::Stop,
    out: &mut dyn Write,
) -> Result<()> {
    let home = Loaded::embedded()?
        .scenario
        .task
        .home_deg
        .map(f64::to_radians);
    let config = FakeUrConfig {
        ip: o.host,
        dashboard_port: o.dashboard_port,
        script_port: o.script_port,
        rtde_port: o.rtde_port,
        q0: home,
        ..FakeUrConfig::default()
    };
    let fake = FakeUr::start(&config).with_context(|| {
        format!(
            "starting the fake UR on {} (ports {}, {}, {}: is another controller or fake-ur \
             already listening?)",
            o.host, o.dashboard_port, o.script_port, o.rtde_port
        )
    })?;
    writeln!(
        out,
        "fake UR3e (software {}) at the default scenario's home pose\n  dashboard {}\n  script    {}\n  rtde      {}\n\
         drive it with: gauntlet run --robot ur://{}{}",
        config.version.map(|v| v.to_string()).join("."),
        fake.dashboard_addr(),
        fake.script_addr(),
        fake.rtde_addr(),
        o.host,
        if o.rtde_port == 30_004 {
            String::new()
        } else {
            format!(":{}", fake.rtde_addr().port())
        }
    )?;
    out.flush()?;
    let start = Instant::now();
    let mut logged = 0;
    let mut next_status = o.status_every_s;
    while !stop.is_requested()
        && o.duration_s
            .is_none_or(|d| start.elapsed().as_secs_f64() < d)
    {
        std::thread::sleep(Duration::from_millis(20));
        let log = fake.log();
        for line in &log[logged..] {
            writeln!(out, "[{:8.3} s] {line}", fake.time())?;
        }
        logged = log.len();
        if o.status_every_s > 0.0 && start.elapsed().as_secs_f64() >= next_status {
            next_status += o.status_every_s;
            let (q, qd) = fake.joints();
            writeln!(
                out,
                "[{:8.3} s] q = [{}] deg, |qd| max {:.3} rad/s, program {}",
                fake.time(),
                q.map(|v| format!("{:7.2}", v.to_degrees())).join(" "),
                qd.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                if fake.playing() { "running" } else { "stopped" }
            )?;
        }
        out.flush()?;
    }
    writeln!(
        out,
        "fake UR stopped after {:.1} s ({} watchdog stops)",
        start.elapsed().as_secs_f64(),
        fake.watchdog_stops()
    )?;
    Ok(())
}

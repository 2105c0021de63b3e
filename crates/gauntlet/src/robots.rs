//! `gauntlet fake-ur`: a fake UR controller on the simulated UR3e, for tests and demos.

use std::io::Write;
use std::net::IpAddr;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use gauntlet_drivers::ur::{FakeUr, FakeUrConfig};

use crate::config::Loaded;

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

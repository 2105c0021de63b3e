//! `gauntlet devices`: what is plugged in, and one device's readings live, to check a device
//! before a run.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use gauntlet_core::{DriverError, GloveSample, Hand, channel_name};
use gauntlet_devices::cyberglove::{CyberGlove, Options};
use gauntlet_devices::spacemouse::{HidLayout, HidRaw, SPACENAVD_SOCKET, Spacenav};
use gauntlet_devices::udp::{UdpGlove, UdpTracker};
use gauntlet_runtime::Device;

/// The device kinds `--stream` takes, for help and errors.
pub const KINDS: &str = "cyberglove:PORT[:left|right], udp-glove:ADDR[:left|right] (e.g. \
    udp-glove:0.0.0.0:9870), udp-tracker:ADDR, spacenav[:SOCKET], hidraw:PATH[:six-axis]";

/// What this machine has: serial ports, spacenavd's socket, hidraw devices (3Dconnexion's
/// vendor id marked).
pub fn list(out: &mut dyn Write) -> Result<()> {
    writeln!(out, "serial ports (a CyberGlove: cyberglove:PORT)")?;
    match serialport::available_ports() {
        Ok(ports) if ports.is_empty() => writeln!(out, "  none")?,
        Ok(ports) => {
            for p in ports {
                writeln!(out, "  {}  {:?}", p.port_name, p.port_type)?;
            }
        }
        Err(e) => writeln!(out, "  cannot list: {e}")?,
    }
    writeln!(out, "spacenavd (spacenav)")?;
    let sock = Path::new(SPACENAVD_SOCKET);
    writeln!(
        out,
        "  {SPACENAVD_SOCKET}: {}",
        if sock.exists() {
            "present"
        } else {
            "absent (spacenavd not running)"
        }
    )?;
    writeln!(out, "hidraw devices (a SpaceMouse: hidraw:PATH)")?;
    let mut any = false;
    if let Ok(dir) = std::fs::read_dir("/sys/class/hidraw") {
        let mut names: Vec<_> = dir.flatten().map(|e| e.file_name()).collect();
        names.sort();
        for n in names {
            any = true;
            let uevent = Path::new("/sys/class/hidraw")
                .join(&n)
                .join("device/uevent");
            let info = std::fs::read_to_string(uevent).unwrap_or_default();
            let id = info
                .lines()
                .find_map(|l| l.strip_prefix("HID_ID="))
                .unwrap_or("?");
            let name = info
                .lines()
                .find_map(|l| l.strip_prefix("HID_NAME="))
                .unwrap_or("?");
            let mark = if id.to_ascii_uppercase().contains("0000046D") {
                "  (vendor 0x046D: 3Dconnexion/Logitech)"
            } else {
                ""
            };
            writeln!(out, "  /dev/{}  {name}  {id}{mark}", n.to_string_lossy())?;
        }
    }
    if !any {
        writeln!(out, "  none")?;
    }
    writeln!(
        out,
        "network streams are not listed: `--stream udp-glove:ADDR` waits for one"
    )?;
    Ok(())
}

/// The hand a spec names (right unless it says left).
fn hand(s: Option<&str>, spec: &str) -> Result<Hand> {
    Ok(match s {
        None | Some("right") => Hand::Right,
        Some("left") => Hand::Left,
        Some(other) => bail!("`{spec}`: hand `{other}` is not left or right"),
    })
}

/// Split `ADDR[:hand]` where ADDR itself holds a colon (host:port).
fn addr_and_hand<'a>(rest: &'a str, spec: &str) -> Result<(&'a str, Hand)> {
    match rest.rsplit_once(':') {
        Some((a, h @ ("left" | "right"))) => Ok((a, hand(Some(h), spec)?)),
        _ => Ok((rest, Hand::Right)),
    }
}

/// Open the device `spec` names and print its readings, one line each, until `count` readings
/// or `seconds` have passed.
pub fn stream(spec: &str, count: Option<u64>, seconds: f64, out: &mut dyn Write) -> Result<u64> {
    let (kind, rest) = spec.split_once(':').unwrap_or((spec, ""));
    let epoch = Instant::now();
    let now = move || epoch.elapsed().as_secs_f64();
    let mut n = 0;
    let deadline = epoch + Duration::from_secs_f64(seconds);
    let more = |n: u64| count.is_none_or(|c| n < c) && Instant::now() < deadline;
    macro_rules! pump {
        ($dev:expr, $fmt:expr) => {{
            let mut d = $dev;
            writeln!(out, "reading {} (Ctrl-C stops)", d.name())?;
            while more(n) {
                match d.read(&now).map_err(stream_error)? {
                    Some(s) => {
                        writeln!(out, "{}", $fmt(&s))?;
                        out.flush()?;
                        n += 1;
                    }
                    None => {}
                }
            }
        }};
    }
    match kind {
        "cyberglove" | "udp-glove" => pump!(open_glove(spec)?, glove_line),
        "udp-tracker" => pump!(
            UdpTracker::bind(rest, 2.0).map_err(stream_error)?,
            |s: &gauntlet_core::TrackerSample| {
                let p = s.pose_values();
                format!(
                    "{:9.3} s  xyz {:8.4} {:8.4} {:8.4}  q {:7.4} {:7.4} {:7.4} {:7.4}  clutch {}",
                    s.t, p[0], p[1], p[2], p[3], p[4], p[5], p[6], s.clutch
                )
            }
        ),
        "spacenav" => {
            let path = if rest.is_empty() {
                PathBuf::from(SPACENAVD_SOCKET)
            } else {
                PathBuf::from(rest)
            };
            pump!(Spacenav::connect(&path).map_err(stream_error)?, mouse_line)
        }
        "hidraw" => {
            let (path, six) = match rest.strip_suffix(":six-axis") {
                Some(p) => (p, true),
                None => (rest, false),
            };
            let layout = HidLayout {
                six_axis_report1: six,
                ..HidLayout::default()
            };
            pump!(
                HidRaw::open(Path::new(path), layout).map_err(stream_error)?,
                mouse_line
            )
        }
        other => bail!("unknown device kind `{other}` in `{spec}` (kinds: {KINDS})"),
    }
    Ok(n)
}

/// A glove named as `--stream` names one (`cyberglove:…` or `udp-glove:…`), opened.
pub fn open_glove(spec: &str) -> Result<Box<dyn Device<Sample = GloveSample>>> {
    let (kind, rest) = spec.split_once(':').unwrap_or((spec, ""));
    match kind {
        "cyberglove" => {
            let (port, h) = match rest.rsplit_once(':') {
                Some((p, h @ ("left" | "right"))) => (p, hand(Some(h), spec)?),
                _ => (rest, Hand::Right),
            };
            if port.is_empty() {
                bail!("`{spec}`: name the serial port, e.g. cyberglove:/dev/ttyUSB0");
            }
            Ok(Box::new(
                CyberGlove::open(port, Options::new(h)).map_err(stream_error)?,
            ))
        }
        "udp-glove" => {
            let (addr, h) = addr_and_hand(rest, spec)?;
            Ok(Box::new(
                UdpGlove::bind(addr, h, 2.0).map_err(stream_error)?,
            ))
        }
        other => bail!(
            "`{spec}`: `{other}` is not a glove (cyberglove:PORT[:left|right] or udp-glove:ADDR[:left|right])"
        ),
    }
}

fn stream_error(e: DriverError) -> anyhow::Error {
    anyhow::Error::new(e).context("the device")
}

fn glove_line(s: &gauntlet_core::GloveSample) -> String {
    let vals: Vec<String> = s
        .raw
        .iter()
        .enumerate()
        .map(|(i, v)| format!("{}={v:.0}", channel_name(i)))
        .collect();
    format!("{:9.3} s  {}  {}", s.t, s.hand, vals.join(" "))
}

fn mouse_line(s: &gauntlet_core::SpaceMouseSample) -> String {
    format!(
        "{:9.3} s  x {:5.0} y {:5.0} z {:5.0}  rx {:5.0} ry {:5.0} rz {:5.0}  buttons {:#06b}",
        s.t, s.axes[0], s.axes[1], s.axes[2], s.axes[3], s.axes[4], s.axes[5], s.buttons
    )
}

/// `--stream` with a context naming the device.
pub fn stream_named(
    spec: &str,
    count: Option<u64>,
    seconds: f64,
    out: &mut dyn Write,
) -> Result<u64> {
    stream(spec, count, seconds, out).with_context(|| format!("--stream {spec}"))
}

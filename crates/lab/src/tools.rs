//! The offline tools: `fuzzy eval` (fuzzylite's batch mode) and `signal lowpass`.

use std::io::{Read, Write};

use anyhow::{Context, Result, bail};
use gauntlet_fuzzy::{Engine, MAX_RESOLUTION, format_number, parse_number};
use gauntlet_signal::{Butterworth, LowPass};

fn parse_cell(cell: &str, line: u64, column: &str) -> Result<f64> {
    parse_number(cell.trim())
        .with_context(|| format!("stdin line {line}, column `{column}`: `{cell}` is not a number"))
}

/// Longest CSV line the tools read, bytes: a line is held in memory whole, so an endless one
/// (a binary file piped in by mistake) is refused instead of filling memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A reader that fails once a line grows past [`MAX_LINE_BYTES`].
struct LineCap<R> {
    inner: R,
    since_newline: usize,
}

impl<R: Read> Read for LineCap<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            self.since_newline = if b == b'\n' {
                0
            } else {
                self.since_newline + 1
            };
            if self.since_newline > MAX_LINE_BYTES {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!("a line longer than {MAX_LINE_BYTES} bytes"),
                ));
            }
        }
        Ok(n)
    }
}

/// Read CSV with a header: column names and rows of numbers. Errors name line and column.
fn read_table(input: impl Read) -> Result<(Vec<String>, csv::Reader<impl Read>)> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(LineCap {
            inner: input,
            since_newline: 0,
        });
    let header: Vec<String> = reader
        .headers()
        .context("stdin: reading the CSV header")?
        .iter()
        .map(str::to_owned)
        .collect();
    if header.is_empty() || header.iter().all(String::is_empty) {
        bail!("stdin: empty CSV header (expected column names)");
    }
    Ok((header, reader))
}

fn rows<R: Read>(
    reader: &mut csv::Reader<R>,
    header: &[String],
    mut each: impl FnMut(&[f64]) -> Result<()>,
) -> Result<()> {
    let mut values = vec![0.0; header.len()];
    for record in reader.records() {
        let record = record.context("stdin: malformed CSV")?;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != header.len() {
            bail!(
                "stdin line {line}: {} cells, the header has {} ({})",
                record.len(),
                header.len(),
                header.join(",")
            );
        }
        for (k, (cell, name)) in record.iter().zip(header).enumerate() {
            values[k] = parse_cell(cell, line, name)?;
        }
        each(&values)?;
    }
    Ok(())
}

/// Read an engine: MATLAB FIS for `.fis` files, FLL otherwise.
pub fn load_engine(path: &std::path::Path) -> Result<Engine> {
    let name = path.display().to_string();
    let text = gauntlet_runtime::files::read_text(path)?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fis"))
    {
        Ok(Engine::from_fis(&text, &name)?)
    } else {
        Ok(Engine::from_fll(&text, &name)?)
    }
}

/// `gauntlet fuzzy convert`: FLL ↔ FIS by the output's extension.
pub fn convert(from: &std::path::Path, to: &std::path::Path) -> Result<()> {
    let engine = load_engine(from)?;
    let text = if to
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fis"))
    {
        engine.to_fis()?
    } else {
        engine.to_fll()
    };
    Ok(gauntlet_runtime::files::write_file(to, text)?)
}

/// `gauntlet fuzzy eval`: inputs CSV → inputs and outputs CSV.
pub fn fuzzy_eval(
    path: &std::path::Path,
    resolution: Option<usize>,
    exact: bool,
    input: impl Read,
    output: impl Write,
) -> Result<u64> {
    let engine = load_engine(path)?;
    fuzzy_eval_engine(
        engine,
        &path.display().to_string(),
        resolution,
        exact,
        input,
        output,
    )
}

/// [`fuzzy_eval`] of an engine already loaded from `fll_path`.
pub fn fuzzy_eval_engine(
    mut engine: Engine,
    fll_path: &str,
    resolution: Option<usize>,
    exact: bool,
    input: impl Read,
    output: impl Write,
) -> Result<u64> {
    if let Some(r) = resolution {
        if !(1..=MAX_RESOLUTION).contains(&r) {
            bail!("--resolution {r}: must be from 1 to {MAX_RESOLUTION}");
        }
        engine.set_resolution(r);
    }
    if exact {
        engine.set_exact()?;
    }
    let (header, mut reader) = read_table(input)?;
    let names: Vec<String> = engine.input_names().map(str::to_owned).collect();
    let missing: Vec<&String> = names.iter().filter(|n| !header.contains(n)).collect();
    if !missing.is_empty() {
        bail!(
            "stdin: CSV header `{}` lacks input column(s) `{}` of {fll_path}",
            header.join(","),
            missing
                .iter()
                .map(|m| m.as_str())
                .collect::<Vec<_>>()
                .join("`, `")
        );
    }
    if let Some(extra) = header.iter().find(|h| !names.contains(h)) {
        bail!(
            "stdin: column `{extra}` is not an input of {fll_path} (inputs: {})",
            names.join(", ")
        );
    }
    let order: Vec<usize> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n).unwrap_or(0))
        .collect();
    let mut out = csv::Writer::from_writer(output);
    let outs: Vec<String> = engine.output_names().map(str::to_owned).collect();
    out.write_record(names.iter().chain(&outs))?;
    let mut x = vec![0.0; names.len()];
    let mut y = vec![0.0; outs.len()];
    let mut n = 0;
    rows(&mut reader, &header, |row| {
        for (xi, &k) in x.iter_mut().zip(&order) {
            *xi = row[k];
        }
        engine.process(&x, &mut y)?;
        out.write_record(x.iter().chain(&y).map(|v| format_number(*v)))?;
        n += 1;
        Ok(())
    })?;
    out.flush()?;
    Ok(n)
}

/// `gauntlet signal lowpass`: filter every column of a CSV.
pub fn lowpass(
    order: usize,
    cutoff_hz: f64,
    rate_hz: f64,
    prime: bool,
    input: impl Read,
    output: impl Write,
) -> Result<u64> {
    let design =
        Butterworth::lowpass(order, cutoff_hz, rate_hz).context("--order/--cutoff/--rate")?;
    let (header, mut reader) = read_table(input)?;
    let mut filter = LowPass::new(&design, header.len());
    let mut out = csv::Writer::from_writer(output);
    out.write_record(&header)?;
    let mut y = vec![0.0; header.len()];
    let mut n = 0u64;
    rows(&mut reader, &header, |row| {
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            bail!(
                "stdin row {}: column `{}` is {}; the filter needs finite samples",
                n + 1,
                header[k],
                row[k]
            );
        }
        if prime && n == 0 {
            filter.prime(row);
        }
        filter.step(row, &mut y);
        out.write_record(y.iter().map(|v| format_number(*v)))?;
        n += 1;
        Ok(())
    })?;
    out.flush()?;
    Ok(n)
}

/// Read a chain for the `kin` tools.
pub fn load_chain(
    urdf: &std::path::Path,
    base: &str,
    tip: &str,
) -> Result<gauntlet_kinematics::Chain> {
    let name = urdf.display().to_string();
    let text = gauntlet_runtime::files::read_text(urdf)?;
    gauntlet_kinematics::Chain::from_urdf(&text, base, tip)
        .with_context(|| format!("{name}: chain {base} → {tip}"))
}

/// The column of each joint: by name when the header names every joint, else in chain order
/// when there are exactly as many columns as joints.
fn joint_columns(chain: &gauntlet_kinematics::Chain, header: &[String]) -> Result<Vec<usize>> {
    let names = chain.joint_names();
    let by_name: Option<Vec<usize>> = names
        .iter()
        .map(|n| header.iter().position(|h| h == n))
        .collect();
    match by_name {
        Some(cols) => Ok(cols),
        None if header.len() == names.len() => Ok((0..names.len()).collect()),
        None => bail!(
            "stdin: the header ({}) neither names every joint ({}) nor has one column per joint",
            header.join(","),
            names.join(",")
        ),
    }
}

const POSE_COLUMNS: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];

fn pose_row(p: &nalgebra::Isometry3<f64>) -> Vec<String> {
    let (t, q) = (p.translation.vector, p.rotation.coords);
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
        .iter()
        .map(|v| format_number(*v))
        .collect()
}

/// `gauntlet kin fk`: joint values in (CSV), TCP poses `x,y,z,qx,qy,qz,qw` out.
pub fn kin_fk(
    chain: &gauntlet_kinematics::Chain,
    input: impl Read,
    output: impl Write,
) -> Result<()> {
    let (header, mut reader) = read_table(input)?;
    let cols = joint_columns(chain, &header)?;
    let mut out = csv::Writer::from_writer(output);
    out.write_record(POSE_COLUMNS)?;
    let mut q = vec![0.0; cols.len()];
    let names = chain.joint_names();
    let limits = chain.limits();
    let mut line = 1u64;
    rows(&mut reader, &header, |v| {
        line += 1;
        for (k, c) in cols.iter().enumerate() {
            q[k] = v[*c];
            let l = &limits[k];
            if !q[k].is_finite() {
                bail!("stdin line {line}: `{}` is {}", names[k], q[k]);
            }
            if !(q[k] >= l.lower && q[k] <= l.upper) {
                bail!(
                    "stdin line {line}: `{}` = {} is outside its limits [{}, {}]",
                    names[k],
                    q[k],
                    format_number(l.lower),
                    format_number(l.upper)
                );
            }
        }
        out.write_record(pose_row(&chain.forward(&q)))?;
        Ok(())
    })?;
    out.flush()?;
    Ok(())
}

/// How `kin ik` solves each row.
#[derive(Debug, Clone, Copy)]
pub struct IkOptions {
    /// The solver.
    pub ik: gauntlet_kinematics::DlsIk,
    /// Random restarts after the given and fallback starts.
    pub restarts: usize,
    /// Add a `solve_us` column: the wall-clock time of the row's solve, µs.
    pub time: bool,
}

fn kin_ik_n<const N: usize>(
    chain: &gauntlet_kinematics::Chain,
    o: &IkOptions,
    input: impl Read,
    output: impl Write,
) -> Result<()> {
    let (header, mut reader) = read_table(input)?;
    let cols: Vec<usize> = POSE_COLUMNS
        .iter()
        .map(|c| {
            header.iter().position(|h| h == c).with_context(|| {
                format!(
                    "stdin: no `{c}` column (the header must name x,y,z,qx,qy,qz,qw; it is {})",
                    header.join(",")
                )
            })
        })
        .collect::<Result<_>>()?;
    let names = chain.joint_names();
    let start_cols: Vec<Option<usize>> = names
        .iter()
        .map(|n| header.iter().position(|h| *h == format!("start_{n}")))
        .collect();
    let given = start_cols.iter().filter(|c| c.is_some()).count();
    if given != 0 && given != N {
        bail!(
            "stdin: start columns for {given} of the {N} joints; give `start_<joint>` for all of {} or none",
            names.join(", ")
        );
    }
    for h in &header {
        let known =
            POSE_COLUMNS.contains(&h.as_str()) || names.iter().any(|n| *h == format!("start_{n}"));
        if !known {
            bail!(
                "stdin: unknown column `{h}` (kin ik reads x,y,z,qx,qy,qz,qw and optionally start_<joint> for each of {})",
                names.join(", ")
            );
        }
    }
    let mut out = csv::Writer::from_writer(output);
    let mut head: Vec<String> = names.to_vec();
    head.extend(["converged", "residual_m", "residual_rad"].map(String::from));
    if o.time {
        head.push("solve_us".into());
    }
    out.write_record(&head)?;
    let mut warm: Option<nalgebra::SVector<f64, N>> = None;
    let mut line = 1u64;
    rows(&mut reader, &header, |v| {
        line += 1;
        let p = |i: usize| v[cols[i]];
        if let Some(i) = (0..7).find(|i| !p(*i).is_finite()) {
            bail!("stdin line {line}: `{}` is {}", POSE_COLUMNS[i], p(i));
        }
        let quat = nalgebra::Quaternion::new(p(6), p(3), p(4), p(5));
        if !(quat.norm() > 1e-9) {
            bail!(
                "stdin line {line}: the quaternion ({}, {}, {}, {}) has no direction",
                p(3),
                p(4),
                p(5),
                p(6)
            );
        }
        let target = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(p(0), p(1), p(2)),
            nalgebra::UnitQuaternion::from_quaternion(quat),
        );
        // The row's own start if it has one, else the previous row's solution.
        let start = if given == N {
            let q =
                nalgebra::SVector::<f64, N>::from_fn(|k, _| start_cols[k].map_or(0.0, |c| v[c]));
            if let Some(k) = q.iter().position(|x| !x.is_finite()) {
                bail!("stdin line {line}: `start_{}` is {}", names[k], q[k]);
            }
            Some(q)
        } else {
            warm
        };
        let started = std::time::Instant::now();
        let s =
            o.ik.solve_multi(chain, &target, start.as_slice(), o.restarts, line);
        let us = started.elapsed().as_secs_f64() * 1e6;
        if s.converged {
            warm = Some(s.q);
        }
        let mut row: Vec<String> = s.q.iter().map(|x| format_number(*x)).collect();
        row.push(u8::from(s.converged).to_string());
        row.push(format_number(s.residual_m));
        row.push(format_number(s.residual_rad));
        if o.time {
            row.push(format!("{us:.2}"));
        }
        out.write_record(&row)?;
        Ok(())
    })?;
    out.flush()?;
    Ok(())
}

/// `gauntlet kin ik`: poses in (`x,y,z,qx,qy,qz,qw`, optionally `start_<joint>` for every
/// joint), joint values, `converged` (1/0) and the residuals out. Each row starts from its own
/// start if given, else from the previous row's solution; then from fallback shapes and random
/// restarts until one converges.
pub fn kin_ik(
    chain: &gauntlet_kinematics::Chain,
    o: &IkOptions,
    input: impl Read,
    output: impl Write,
) -> Result<()> {
    match chain.dof() {
        1 => kin_ik_n::<1>(chain, o, input, output),
        2 => kin_ik_n::<2>(chain, o, input, output),
        3 => kin_ik_n::<3>(chain, o, input, output),
        4 => kin_ik_n::<4>(chain, o, input, output),
        5 => kin_ik_n::<5>(chain, o, input, output),
        6 => kin_ik_n::<6>(chain, o, input, output),
        7 => kin_ik_n::<7>(chain, o, input, output),
        8 => kin_ik_n::<8>(chain, o, input, output),
        n => bail!("kin ik handles chains of 1 to 8 joints; this one has {n}"),
    }
}

/// `gauntlet kin retarget`: a human hand's degrees of freedom in (CSV, a column per degree of
/// freedom, named or in order, rad), the robot hand's out through the Cartesian fingertip
/// mapping, with each paired fingertip's target (`<finger>_x,_y,_z`, palm frame, m) and the
/// distance left to it (`<finger>_error_m`); with `time`, each row's step time (`step_us`).
/// Rows are consecutive steps: each warm-starts from the one before, the first from the robot
/// hand's straight posture (clamped into its limits).
pub fn kin_retarget(
    human: &gauntlet_hands::HandModel,
    robot: &gauntlet_hands::HandModel,
    cutoff_hz: f64,
    dt_s: f64,
    time: bool,
    input: impl Read,
    output: impl Write,
) -> Result<()> {
    let (header, mut reader) = read_table(input)?;
    let names = &human.dof_names;
    let cols: Vec<usize> = match names
        .iter()
        .map(|n| header.iter().position(|h| h == n))
        .collect::<Option<Vec<usize>>>()
    {
        Some(cols) if cols.len() == header.len() => cols,
        _ if header.len() == names.len() && !header.iter().any(|h| names.contains(h)) => {
            (0..names.len()).collect()
        }
        _ => bail!(
            "stdin: the header ({}) must name each of the human hand's {} degrees of freedom ({}) and nothing else, or have one unnamed column per degree of freedom",
            header.join(","),
            names.len(),
            names.join(",")
        ),
    };
    let mut start = vec![0.0; robot.dofs()];
    robot.clamp(&mut start);
    let mut m = gauntlet_hands::FingertipRetarget::new(human, robot, &start, cutoff_hz, dt_s)
        .context("--cutoff-hz / --dt-s")?;
    let q0 = vec![0.0; human.dofs()];
    let paired: Vec<usize> = m.targets(&q0).iter().map(|(r, _)| *r).collect();
    let mut out = csv::Writer::from_writer(output);
    let mut head: Vec<String> = robot.dof_names.clone();
    for r in &paired {
        let f = &robot.fingers[*r].name;
        head.extend(["x", "y", "z", "error_m"].map(|c| format!("{f}_{c}")));
    }
    if time {
        head.push("step_us".into());
    }
    out.write_record(&head)?;
    let mut q = vec![0.0; names.len()];
    let mut line = 1u64;
    rows(&mut reader, &header, |v| {
        line += 1;
        for (d, c) in cols.iter().enumerate() {
            q[d] = v[*c];
            if !q[d].is_finite() {
                bail!("stdin line {line}: `{}` is {}", names[d], q[d]);
            }
        }
        let started = std::time::Instant::now();
        m.step(&q)
            .with_context(|| format!("stdin line {line}: retargeting"))?;
        let us = started.elapsed().as_secs_f64() * 1e6;
        let mut row: Vec<String> = m.output().iter().map(|x| format_number(*x)).collect();
        for (r, t) in m.targets(&q) {
            row.extend(t.iter().map(|x| format_number(*x)));
            row.push(format_number(m.tip_errors()[r]));
        }
        if time {
            row.push(format!("{us:.2}"));
        }
        out.write_record(&row)?;
        Ok(())
    })?;
    out.flush()?;
    Ok(())
}

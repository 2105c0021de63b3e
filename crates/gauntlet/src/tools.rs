//! The offline tools: `fuzzy eval` (fuzzylite's batch mode) and `signal lowpass`.

use std::io::{Read, Write};

use anyhow::{Context, Result, bail};
use gauntlet_fuzzy::{Engine, MAX_RESOLUTION, format_number, parse_number};
use gauntlet_signal::{Butterworth, LowPass};

fn parse_cell(cell: &str, line: u64, column: &str) -> Result<f64> {
    parse_number(cell.trim())
        .with_context(|| format!("stdin line {line}, column `{column}`: `{cell}` is not a number"))
}

/// Read CSV with a header: column names and rows of numbers. Errors name line and column.
fn read_table(input: impl Read) -> Result<(Vec<String>, csv::Reader<impl Read>)> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(input);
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
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {name}"))?;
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
    std::fs::write(to, text).with_context(|| format!("writing {}", to.display()))
}

/// `gauntlet fuzzy eval`: inputs CSV → inputs and outputs CSV.
pub fn fuzzy_eval(
    path: &std::path::Path,
    resolution: Option<usize>,
    exact: bool,
    input: impl Read,
    output: impl Write,
) -> Result<u64> {
    let mut engine = load_engine(path)?;
    let fll_path = path.display();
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
            "stdin: CSV header `{}` lacks input column(s) {missing:?} of {fll_path}",
            header.join(",")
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

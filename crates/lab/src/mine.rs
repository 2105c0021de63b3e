//! `gauntlet mine`: seed 003's data mining — grasp types in glove postures (PCA + k-means),
//! association rules from object features to grasp and set-points, and tuning of the (e, Δe)
//! rule base from a recorded tracking experiment.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use gauntlet_control::{DriveParams, Experiment, ExperimentConfig};
use gauntlet_fuzzy::Engine;
use gauntlet_mining::{
    Change, KMeans, Pca, Transactions, apply, apriori, association_rules, kmeans_n, propose,
};

use gauntlet_runtime::files::{read_text, write_file};

/// A CSV file's header and its other non-empty lines' cells (trimmed), each with its line
/// number.
type Cells = (Vec<String>, Vec<(usize, Vec<String>)>);

fn csv_cells(path: &Path) -> Result<Cells> {
    let text = read_text(path)?;
    let cells = |l: &str| {
        l.split(',')
            .map(|s| s.trim().to_owned())
            .collect::<Vec<_>>()
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let header = lines
        .next()
        .map(|(_, l)| cells(l))
        .with_context(|| format!("{}: empty (a header line is needed)", path.display()))?;
    Ok((header, lines.map(|(n, l)| (n + 1, cells(l))).collect()))
}

/// Glove postures from recordings or CSV files: row-major values, width, and where each
/// row came from.
#[derive(Debug, Clone, Default)]
pub struct Postures {
    /// Values, row-major.
    pub values: Vec<f64>,
    /// Columns.
    pub width: usize,
    /// Column names.
    pub names: Vec<String>,
    /// Per row: (file index, topic or "csv").
    pub origin: Vec<(usize, String)>,
}

impl Postures {
    fn push(
        &mut self,
        names: &[String],
        row: &[f64],
        origin: (usize, String),
        place: &str,
    ) -> Result<()> {
        if self.width == 0 {
            self.width = row.len();
            self.names = names.to_vec();
        }
        if row.len() != self.width {
            bail!(
                "{place}: {} values, but the first rows had {}",
                row.len(),
                self.width
            );
        }
        if let Some(k) = row.iter().position(|v| !v.is_finite()) {
            bail!(
                "{place}: `{}` is {} (not a finite number)",
                names.get(k).map_or("?", String::as_str),
                row[k]
            );
        }
        self.values.extend_from_slice(row);
        self.origin.push(origin);
        Ok(())
    }

    /// Rows.
    pub fn rows(&self) -> usize {
        self.origin.len()
    }
}

/// Read glove postures: `.mcap` recordings (every `sensor_msgs/JointState` on a topic that
/// starts with `/glove/` and ends with `topic_suffix`) or `.csv` files (a header, numeric
/// columns).
pub fn read_postures(files: &[PathBuf], topic_suffix: &str) -> Result<Postures> {
    let mut p = Postures::default();
    for (k, path) in files.iter().enumerate() {
        let origin = path.display().to_string();
        if path.extension().is_some_and(|e| e == "csv") {
            let (names, rows) = csv_cells(path)?;
            for (line, cells) in rows {
                let place = format!("{origin}:{line}");
                let row: Vec<f64> = cells
                    .iter()
                    .map(|s| {
                        s.parse::<f64>()
                            .map_err(|_| anyhow::anyhow!("{place}: `{s}` is not a number"))
                    })
                    .collect::<Result<_>>()?;
                p.push(&names, &row, (k, "csv".into()), &place)?;
            }
            continue;
        }
        let bytes = std::fs::read(path).with_context(|| format!("reading {origin}"))?;
        let mut bad: Option<anyhow::Error> = None;
        let contents = gauntlet_record::walk(&bytes, |m| {
            if bad.is_some()
                || !(m.channel.topic.starts_with("/glove/")
                    && m.channel.topic.ends_with(topic_suffix))
            {
                return;
            }
            match gauntlet_record::JointStateMsg::decode(m.data) {
                Ok(js) => {
                    let place = format!("{origin}: {} at {} ns", m.channel.topic, m.log_time);
                    if let Err(e) =
                        p.push(&js.name, &js.position, (k, m.channel.topic.clone()), &place)
                    {
                        bad = Some(e);
                    }
                }
                Err(e) => bad = Some(anyhow::anyhow!("{origin}: {}: {e}", m.channel.topic)),
            }
        })
        .with_context(|| origin.clone())?;
        if let Some(e) = bad {
            return Err(e);
        }
        if let Some(d) = contents.damage {
            eprintln!("{origin}: damaged {d}; the postures before it are used");
        }
    }
    if p.rows() == 0 {
        bail!(
            "no glove postures found (topics /glove/…{topic_suffix} in the recordings, or CSV rows)"
        );
    }
    Ok(p)
}

/// What `mine grasps` found.
#[derive(Debug, Clone)]
pub struct Grasps {
    /// The postures.
    pub postures: Postures,
    /// The PCA.
    pub pca: Pca,
    /// The clustering in PCA space.
    pub clusters: KMeans,
}

/// PCA to `components`, then k-means into `k` grasp types.
pub fn grasps(postures: Postures, components: usize, k: usize, seed: u64) -> Result<Grasps> {
    let pca = Pca::fit(&postures.values, postures.width, components)?;
    let y = pca.transform(&postures.values)?;
    let clusters = kmeans_n(&y, components, k, seed, 300, 10)?;
    Ok(Grasps {
        postures,
        pca,
        clusters,
    })
}

/// The grasp types as text: variance explained, then each cluster's size and centre.
pub fn grasps_text(g: &Grasps) -> Result<String> {
    let mut t = format!(
        "{} postures × {} sensors → {} principal components, {} grasp types\n\nexplained variance:",
        g.postures.rows(),
        g.postures.width,
        g.pca.len(),
        g.clusters.centers.len() / g.pca.len()
    );
    let mut cumulative = 0.0;
    for (c, r) in g.pca.explained_variance_ratio.iter().enumerate() {
        cumulative += r;
        let _ = write!(t, " PC{} {:.1} %", c + 1, 100.0 * r);
        if c + 1 == g.pca.len() {
            let _ = writeln!(t, " (together {:.1} %)", 100.0 * cumulative);
        }
    }
    let centres = g.pca.inverse(&g.clusters.centers)?;
    for (c, centre) in centres.chunks_exact(g.postures.width).enumerate() {
        let n = g.clusters.labels.iter().filter(|l| **l == c).count();
        let _ = writeln!(
            t,
            "\ngrasp type {}: {n} postures ({:.1} %), centre (the glove's units):",
            c + 1,
            100.0 * n as f64 / g.postures.rows() as f64,
        );
        let cells: Vec<String> = g
            .postures
            .names
            .iter()
            .zip(centre)
            .map(|(name, v)| format!("{name} {v:.3}"))
            .collect();
        let _ = writeln!(t, "  {}", cells.join(", "));
    }
    let _ = writeln!(t, "\ninertia {:.6} (PCA space)", g.clusters.inertia);
    Ok(t)
}

/// Every row's cluster and coordinates as CSV.
pub fn grasps_csv(g: &Grasps) -> Result<String> {
    let k = g.pca.len();
    let y = g.pca.transform(&g.postures.values)?;
    let mut out = String::from("row,file,topic,grasp_type");
    for c in 0..k {
        let _ = write!(out, ",pc{}", c + 1);
    }
    out.push('\n');
    for (i, (file, topic)) in g.postures.origin.iter().enumerate() {
        let _ = write!(out, "{i},{file},{topic},{}", g.clusters.labels[i] + 1);
        for v in &y[i * k..(i + 1) * k] {
            let _ = write!(out, ",{v}");
        }
        out.push('\n');
    }
    Ok(out)
}

/// Association rules from a CSV of categorical columns, sorted by lift then confidence.
pub fn rules(
    path: &Path,
    min_support: f64,
    min_confidence: f64,
) -> Result<(Transactions, Vec<gauntlet_mining::Rule>)> {
    let origin = path.display().to_string();
    let (columns, rows) = csv_cells(path)?;
    let rows: Vec<Vec<String>> = rows.into_iter().map(|(_, cells)| cells).collect();
    let t = Transactions::from_table(&columns, &rows).with_context(|| origin.clone())?;
    let sets = apriori(&t, min_support, 0)?;
    let mut r = association_rules(&sets, min_confidence);
    r.sort_by(|a, b| {
        b.lift
            .total_cmp(&a.lift)
            .then(b.confidence.total_cmp(&a.confidence))
    });
    Ok((t, r))
}

/// Rules as text, the first `top`.
pub fn rules_text(t: &Transactions, rules: &[gauntlet_mining::Rule], top: usize) -> String {
    let names = |items: &[usize]| {
        items
            .iter()
            .map(|i| t.items[*i].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut out = format!(
        "{} transactions, {} items, {} rules\n\n",
        t.rows.len(),
        t.items.len(),
        rules.len()
    );
    for r in rules.iter().take(top) {
        let _ = writeln!(
            out,
            "{{{}}} ⇒ {{{}}}  support {:.3}  confidence {:.3}  lift {:.3}",
            names(&r.antecedent),
            names(&r.consequent),
            r.support,
            r.confidence,
            r.lift
        );
    }
    out
}

/// One scan as tuning reads it: (e_norm, de_norm, e_rad).
pub type ScanRow = (f64, f64, f64);

/// A proposed change and the tracking cost with it.
pub type Tried = (Change, f64);

/// Read the scans `experiment tracking` wrote (`fuzzy_scans.csv`), and their period.
pub fn read_scans(path: &Path) -> Result<(Vec<ScanRow>, f64)> {
    let text = read_text(path)?;
    let origin = path.display().to_string();
    let mut lines = text.lines();
    let header = lines.next().unwrap_or("");
    if header.trim() != "t,joint,e_norm,de_norm,e_rad" {
        bail!(
            "{origin}: header `{header}`, expected `t,joint,e_norm,de_norm,e_rad` (experiment tracking's fuzzy_scans.csv)"
        );
    }
    let mut out = Vec::new();
    let mut times = Vec::new();
    for (n, line) in lines.enumerate() {
        let v: Vec<f64> = line
            .split(',')
            .map(|s| {
                s.trim().parse::<f64>().map_err(|_| {
                    anyhow::anyhow!("{origin}:{}: `{}` is not a number", n + 2, s.trim())
                })
            })
            .collect::<Result<_>>()?;
        let &[t, _, e, de, err] = v.as_slice() else {
            bail!("{origin}:{}: {} values, 5 expected", n + 2, v.len());
        };
        times.push(t);
        out.push((e, de, err));
    }
    times.dedup();
    let dt = if times.len() >= 2 {
        (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64
    } else {
        1e-3
    };
    Ok((out, dt))
}

/// What `mine tune` did.
#[derive(Debug)]
pub struct Tuned {
    /// The tuned rule base.
    pub engine: Engine,
    /// The changes kept, with the cost after each.
    pub kept: Vec<Tried>,
    /// The changes tried and dropped (the cost did not fall), with their cost.
    pub dropped: Vec<Tried>,
    /// The tracking cost with the original rules.
    pub cost_before: f64,
    /// The tracking table with the original rules.
    pub before: String,
    /// With the tuned rules.
    pub after: String,
}

/// Tune the rule base from the scans: the changes `propose` suggests for the `cells` worst
/// cells, each kept only if it lowers the tracking cost (ITAE on the nominal plant, the same
/// controller scaling throughout); then run the tracking experiment with both rule bases.
pub fn tune(
    scans: &Path,
    rules: Option<&Path>,
    cells: usize,
    trials: usize,
    seed: u64,
) -> Result<Tuned> {
    let (text, origin) = match rules {
        Some(p) => (read_text(p)?, p.display().to_string()),
        None => (
            gauntlet_control::SEED003_FLL.to_owned(),
            "seed003_e_de.fll".to_owned(),
        ),
    };
    let mut original = Engine::from_fll(&text, &origin)?;
    let (data, dt) = read_scans(scans)?;
    let config = ExperimentConfig {
        trials,
        seed,
        ..Default::default()
    };
    let drive = DriveParams::embedded();
    let before = Experiment::with_engine(drive, config.clone(), &mut original)?;
    let controllers = before.tune(4);
    let cost_before = before.fuzzy_cost(controllers.fuzzy);
    let mut current = original.clone();
    let mut cost = cost_before;
    let (mut kept, mut dropped): (Vec<Tried>, Vec<Tried>) = (Vec::new(), Vec::new());
    for change in propose(&original, &data, dt, cells)? {
        if kept.iter().any(|(k, _)| k.rule == change.rule) {
            continue;
        }
        let mut candidate = current.clone();
        apply(&mut candidate, &change);
        let c = Experiment::with_engine(drive, config.clone(), &mut candidate)?
            .fuzzy_cost(controllers.fuzzy);
        if c < cost {
            current = candidate;
            cost = c;
            kept.push((change, c));
        } else {
            dropped.push((change, c));
        }
    }
    let table = |e: &Experiment| -> Result<String> {
        Ok(crate::experiment::table(&e.evaluate(controllers, |_| {})?))
    };
    let after = Experiment::with_engine(drive, config, &mut current)?;
    Ok(Tuned {
        before: table(&before)?,
        after: table(&after)?,
        engine: current,
        kept,
        dropped,
        cost_before,
    })
}

/// What was kept and dropped, as text.
pub fn tune_text(t: &Tuned) -> String {
    let mut text = format!(
        "tracking cost (ITAE, nominal plant) with the original rules: {:.6e}\n{} change(s) kept:\n",
        t.cost_before,
        t.kept.len()
    );
    let list = |text: &mut String, changes: &[Tried]| {
        for (c, cost) in changes {
            let _ = writeln!(
                text,
                "  rule {} ({}): {} → {}   cost {cost:.6e}",
                c.rule, c.why, c.before, c.after
            );
        }
    };
    list(&mut text, &t.kept);
    let _ = writeln!(
        text,
        "{} tried and dropped (no lower cost):",
        t.dropped.len()
    );
    list(&mut text, &t.dropped);
    let _ = write!(
        text,
        "\nBEFORE (original rules)\n{}\nAFTER (tuned rules, same controller scaling)\n{}",
        t.before, t.after
    );
    text
}

/// Write the tuned rule base.
pub fn write_tuned(t: &Tuned, out: &Path) -> Result<()> {
    let mut text = String::from(
        "# Tuned by `gauntlet mine tune` from a tracking experiment's scans; changed rules:\n",
    );
    for (c, _) in &t.kept {
        let _ = writeln!(
            text,
            "#   rule {} ({}, IAE share {:.4} rad·s): {} → {}",
            c.rule, c.why, c.iae, c.before, c.after
        );
    }
    text.push_str(&t.engine.to_fll());
    Ok(write_file(out, text)?)
}

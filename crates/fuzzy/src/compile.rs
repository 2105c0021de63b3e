//! Compiled engines: the engine sampled on a grid over its input ranges and read back by
//! multilinear interpolation — seed 003's PLC lookup tables, for 1 kHz loops and small
//! controllers. The worst-case error is measured, not assumed: the table is compared with
//! the engine at every cell centre and on a seeded random set of points.

use crate::{Engine, FuzzyError};

/// A lookup table compiled from an engine.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    /// Input names, in `process` order.
    pub inputs: Vec<String>,
    /// Output names, in `process` order.
    pub outputs: Vec<String>,
    /// Per input: the grid's (min, max, points).
    pub axes: Vec<(f64, f64, usize)>,
    /// Grid values, row-major over the inputs (the last input varies fastest), outputs
    /// interleaved: `values[cell * outputs + k]`.
    pub values: Vec<f64>,
    /// Largest |table − engine| seen on the probe points, per output.
    pub max_error: Vec<f64>,
    /// How many points were probed.
    pub probes: usize,
}

/// Most grid points a table may have (all inputs together).
pub const MAX_TABLE_POINTS: usize = 1 << 24;

impl Engine {
    /// Sample the engine on a grid of `points[i]` values across each input's range (at least
    /// 2 each) and measure the table's error. Engines with state (`lock-previous`) cannot be
    /// tabulated. Outputs that are NaN somewhere in the grid stay NaN there.
    pub fn compile(&mut self, points: &[usize]) -> Result<Compiled, FuzzyError> {
        let bad = |message: String| FuzzyError::Invalid {
            engine: self.name.clone(),
            message,
        };
        if points.len() != self.inputs.len() {
            return Err(bad(format!(
                "{} grid sizes for {} inputs",
                points.len(),
                self.inputs.len()
            )));
        }
        if let Some(p) = points.iter().find(|p| **p < 2) {
            return Err(bad(format!(
                "a grid needs at least 2 points per input, got {p}"
            )));
        }
        let total = points
            .iter()
            .try_fold(1usize, |acc, p| acc.checked_mul(*p))
            .filter(|t| *t <= MAX_TABLE_POINTS)
            .ok_or_else(|| {
                bad(format!(
                    "grid {points:?} has more than {MAX_TABLE_POINTS} points"
                ))
            })?;
        if let Some(o) = self.outputs.iter().find(|o| o.lock_previous) {
            return Err(bad(format!(
                "output `{}` has lock-previous: its value depends on history, not only on the inputs",
                o.name
            )));
        }
        // A Function term that reads an output not yet defuzzified reads its previous value.
        fn reads_history(terms: &[crate::Term], before: usize) -> Option<&crate::Term> {
            terms.iter().find(|t| match &t.shape {
                crate::Shape::Function { formula } => formula.reads_output_from(before),
                _ => false,
            })
        }
        let in_terms = self.inputs.iter().map(|v| (&v.name, &v.terms, 0));
        let out_terms = self
            .outputs
            .iter()
            .enumerate()
            .map(|(k, v)| (&v.name, &v.terms, k));
        for (name, terms, before) in in_terms.chain(out_terms) {
            if let Some(t) = reads_history(terms, before) {
                return Err(bad(format!(
                    "`{name}`: Function term `{}` reads an output's previous value: it depends on history, not only on the inputs",
                    t.name
                )));
            }
        }
        let axes: Vec<(f64, f64, usize)> = self
            .inputs
            .iter()
            .zip(points)
            .map(|(v, p)| (v.range.0, v.range.1, *p))
            .collect();
        let no = self.outputs.len();
        let mut values = vec![0.0; total * no];
        let mut x = vec![0.0; axes.len()];
        let mut y = vec![0.0; no];
        for cell in 0..total {
            grid_point(&axes, cell, 0, &mut x);
            self.process(&x, &mut y)?;
            values[cell * no..(cell + 1) * no].copy_from_slice(&y);
        }
        let mut table = Compiled {
            inputs: self.inputs.iter().map(|v| v.name.clone()).collect(),
            outputs: self.outputs.iter().map(|v| v.name.clone()).collect(),
            axes,
            values,
            max_error: vec![0.0; no],
            probes: 0,
        };
        table.measure(self)?;
        Ok(table)
    }
}

impl Compiled {
    /// Interpolate the table at `x` (clamped to the grid), writing one value per output.
    /// Allocates nothing.
    pub fn process(&self, x: &[f64], y: &mut [f64]) -> Result<(), FuzzyError> {
        let (ni, no) = (self.axes.len(), self.outputs.len());
        if x.len() != ni {
            return Err(FuzzyError::Arity {
                what: "inputs",
                expected: ni,
                got: x.len(),
            });
        }
        if y.len() != no {
            return Err(FuzzyError::Arity {
                what: "outputs",
                expected: no,
                got: y.len(),
            });
        }
        y.fill(0.0);
        if x.iter().any(|v| v.is_nan()) {
            y.fill(f64::NAN);
            return Ok(());
        }
        // Cell and fraction along each axis (at most 8 inputs take the stack path).
        const MAX_DIM: usize = 8;
        if ni > MAX_DIM {
            return Err(FuzzyError::Invalid {
                engine: "compiled table".into(),
                message: format!("{ni} inputs; interpolation supports up to {MAX_DIM}"),
            });
        }
        let mut base = [0usize; MAX_DIM];
        let mut frac = [0.0f64; MAX_DIM];
        let mut stride = [0usize; MAX_DIM];
        let mut s = 1;
        for d in (0..ni).rev() {
            let (lo, hi, n) = self.axes[d];
            let u = ((x[d] - lo) / (hi - lo) * (n - 1) as f64).clamp(0.0, (n - 1) as f64);
            let i = (u.floor() as usize).min(n - 2);
            base[d] = i;
            frac[d] = u - i as f64;
            stride[d] = s;
            s *= n;
        }
        for corner in 0..(1usize << ni) {
            let mut w = 1.0;
            let mut cell = 0;
            for d in 0..ni {
                let up = (corner >> d) & 1;
                w *= if up == 1 { frac[d] } else { 1.0 - frac[d] };
                cell += (base[d] + up) * stride[d];
            }
            if w == 0.0 {
                continue;
            }
            for (k, yk) in y.iter_mut().enumerate() {
                *yk += w * self.values[cell * no + k];
            }
        }
        Ok(())
    }

    /// Compare with the engine at every cell centre and at 1000 seeded random points (a
    /// measured bound: the table may do worse between probes where the surface has features
    /// narrower than a cell).
    fn measure(&mut self, engine: &mut Engine) -> Result<(), FuzzyError> {
        let ni = self.axes.len();
        let no = self.outputs.len();
        let cells: usize = self.axes.iter().map(|a| a.2 - 1).product();
        let mut x = vec![0.0; ni];
        let (mut want, mut got) = (vec![0.0; no], vec![0.0; no]);
        let mut uniform = uniform_sequence(0x9e37_79b9_7f4a_7c15);
        let random = 1000usize;
        let centres = cells.min(200_000);
        for p in 0..centres + random {
            if p < centres {
                grid_point(&self.axes, p * cells / centres.max(1), 1, &mut x);
            } else {
                for (d, xd) in x.iter_mut().enumerate() {
                    let (lo, hi, _) = self.axes[d];
                    *xd = lo + (hi - lo) * uniform();
                }
            }
            engine.process(&x, &mut want)?;
            self.process(&x, &mut got)?;
            for k in 0..no {
                let e = (want[k] - got[k]).abs();
                if e.is_nan() {
                    if want[k].is_nan() != got[k].is_nan() {
                        self.max_error[k] = f64::INFINITY;
                    }
                } else if e > self.max_error[k] {
                    self.max_error[k] = e;
                }
            }
            self.probes += 1;
        }
        Ok(())
    }

    /// The table as CSV: a header of inputs then outputs, one row per grid point.
    pub fn to_csv(&self) -> String {
        let mut s = self
            .inputs
            .iter()
            .chain(&self.outputs)
            .cloned()
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        let no = self.outputs.len();
        let total: usize = self.axes.iter().map(|a| a.2).product();
        let mut x = vec![0.0; self.axes.len()];
        for cell in 0..total {
            grid_point(&self.axes, cell, 0, &mut x);
            let row: Vec<String> = x
                .iter()
                .chain(&self.values[cell * no..(cell + 1) * no])
                .map(|v| crate::number::format_number(*v))
                .collect();
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    }
}

/// The abscissae of grid point `index` (row-major, last axis fastest): with `centre == 0` a
/// grid node, with `centre == 1` the centre of cell `index` (cells are one fewer per axis).
fn grid_point(axes: &[(f64, f64, usize)], index: usize, centre: usize, x: &mut [f64]) {
    let mut rest = index;
    for d in (0..axes.len()).rev() {
        let (lo, hi, n) = axes[d];
        let count = n - centre;
        let i = rest % count;
        rest /= count;
        x[d] = lo + (hi - lo) * (i as f64 + 0.5 * centre as f64) / (n - 1) as f64;
    }
}

/// A seeded sequence of uniform numbers in [0, 1) (xorshift64): reproducible probes without
/// pulling in a random-number crate.
pub(crate) fn uniform_sequence(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use crate::Engine;

    const FLL: &str = include_str!("../../../assets/fuzzy/seed003_e_de.fll");

    #[test]
    fn table_reproduces_grid_points_and_reports_its_error() {
        let mut e = Engine::from_fll(FLL, "seed003").expect("loads");
        let t = e.compile(&[33, 33]).expect("compiles");
        assert_eq!(t.values.len(), 33 * 33);
        // At grid points the table is the engine.
        let (mut a, mut b) = ([0.0], [0.0]);
        for x in [[-1.0, -1.0], [0.0, 0.0], [0.5, -0.25], [1.0, 1.0]] {
            e.process(&x, &mut a).expect("arity");
            t.process(&x, &mut b).expect("arity");
            assert!((a[0] - b[0]).abs() < 1e-12, "{x:?}: {} vs {}", a[0], b[0]);
        }
        // The measured bound holds on fresh points, and a finer grid measures smaller.
        let fine = e.compile(&[129, 129]).expect("compiles");
        assert!(
            fine.max_error[0] < t.max_error[0],
            "{} vs {}",
            fine.max_error[0],
            t.max_error[0]
        );
        assert!(
            t.max_error[0] > 0.0 && t.max_error[0] < 0.1,
            "{}",
            t.max_error[0]
        );
        assert!(t.probes > 1000);
        // Inputs beyond the range clamp to the edge.
        t.process(&[5.0, -5.0], &mut b).expect("arity");
        e.process(&[1.0, -1.0], &mut a).expect("arity");
        assert!((a[0] - b[0]).abs() < 1e-12);
        let csv = t.to_csv();
        assert!(csv.starts_with("e,de,du\n-1.0,-1.0,"), "{}", &csv[..40]);
        assert_eq!(csv.lines().count(), 33 * 33 + 1);
    }

    #[test]
    fn refuses_what_cannot_be_tabulated() {
        let mut e = Engine::from_fll(FLL, "seed003").expect("loads");
        assert!(e.compile(&[1, 33]).is_err());
        assert!(e.compile(&[33]).is_err());
        assert!(e.compile(&[1 << 13, 1 << 13]).is_err());
        e.outputs[0].lock_previous = true;
        assert!(e.compile(&[9, 9]).is_err());
    }
}

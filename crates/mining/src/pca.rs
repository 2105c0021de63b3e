//! Principal component analysis as scikit-learn's `PCA` computes it for many rows and few
//! columns (its `covariance_eigh` solver): the covariance of the centred data (divisor n − 1),
//! its eigenvectors by descending eigenvalue (nalgebra's symmetric eigen-decomposition), each
//! component's sign fixed so its largest-magnitude entry is positive (`svd_flip` with
//! `u_based_decision=False`).

use nalgebra::{DMatrix, SymmetricEigen};

use crate::MiningError;
use crate::error::rows;
use crate::par::map_blocks;

/// A fitted PCA.
#[derive(Debug, Clone, PartialEq)]
pub struct Pca {
    /// Columns of the input.
    pub width: usize,
    /// Column means.
    pub mean: Vec<f64>,
    /// Components, row-major: `components[k * width + j]`.
    pub components: Vec<f64>,
    /// Variance along each component.
    pub explained_variance: Vec<f64>,
    /// Its share of the total variance.
    pub explained_variance_ratio: Vec<f64>,
}

impl Pca {
    /// Fit `components` components to row-major `data` of `width` columns.
    pub fn fit(data: &[f64], width: usize, components: usize) -> Result<Self, MiningError> {
        let n = rows(data, width)?;
        if n < 2 {
            return Err(MiningError::TooFew {
                rows: n,
                why: "a covariance needs at least 2".into(),
            });
        }
        if components == 0 || components > width {
            return Err(MiningError::Parameter {
                what: "components",
                value: components as f64,
                why: "must be between 1 and the number of columns",
            });
        }
        // Two passes, as centring first keeps the covariance accurate.
        let sums = map_blocks(data, width, |_, block| {
            let mut m = vec![0.0; width];
            for row in block.chunks_exact(width) {
                for (m, v) in m.iter_mut().zip(row) {
                    *m += v;
                }
            }
            m
        });
        let mut mean = vec![0.0; width];
        for s in &sums {
            for (m, v) in mean.iter_mut().zip(s) {
                *m += v;
            }
        }
        mean.iter_mut().for_each(|m| *m /= n as f64);
        // Σ (x − μ)(x − μ)ᵀ block by block, as Xcᵀ·Xc (nalgebra's matrix product).
        let mu = nalgebra::DVector::from_column_slice(&mean);
        let parts = map_blocks(data, width, |_, block| {
            // Row-major rows are the columns of a column-major width × rows matrix.
            let mut x = DMatrix::from_column_slice(width, block.len() / width, block);
            for mut col in x.column_iter_mut() {
                col -= &mu;
            }
            &x * x.transpose()
        });
        let mut cov = DMatrix::<f64>::zeros(width, width);
        for p in &parts {
            cov += p;
        }
        // Symmetric by construction up to rounding; use the upper triangle, as one pass did.
        let c = DMatrix::from_fn(width, width, |a, b| {
            let (i, j) = if a <= b { (a, b) } else { (b, a) };
            cov[(i, j)] / (n - 1) as f64
        });
        let total: f64 = (0..width).map(|j| c[(j, j)]).sum();
        let eigen = SymmetricEigen::new(c);
        let mut order: Vec<usize> = (0..width).collect();
        order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
        let mut out = Vec::with_capacity(components * width);
        let mut variance = Vec::with_capacity(components);
        for &k in order.iter().take(components) {
            let v = eigen.eigenvectors.column(k);
            let big = (0..width)
                .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
                .unwrap_or(0);
            let sign = if v[big] < 0.0 { -1.0 } else { 1.0 };
            out.extend(v.iter().map(|x| sign * x));
            // Rounding can make a null direction's eigenvalue slightly negative.
            variance.push(eigen.eigenvalues[k].max(0.0));
        }
        let ratio = variance
            .iter()
            .map(|v| if total > 0.0 { v / total } else { 0.0 })
            .collect();
        Ok(Self {
            width,
            mean,
            components: out,
            explained_variance: variance,
            explained_variance_ratio: ratio,
        })
    }

    /// Components kept.
    pub fn len(&self) -> usize {
        self.explained_variance.len()
    }

    /// Whether none are (never, for a fitted PCA).
    pub fn is_empty(&self) -> bool {
        self.explained_variance.is_empty()
    }

    /// Project rows onto the components: `len()` values per row.
    pub fn transform(&self, data: &[f64]) -> Result<Vec<f64>, MiningError> {
        rows(data, self.width)?;
        let k = self.len();
        let w = self.width;
        let ct = DMatrix::from_row_slice(k, w, &self.components);
        let mu = nalgebra::DVector::from_column_slice(&self.mean);
        let parts = map_blocks(data, w, |_, block| {
            // Rows as the columns of a w × rows matrix; Cᵀ·(x − μ) is k × rows, column-major,
            // which is the row-major projection.
            let mut x = DMatrix::from_column_slice(w, block.len() / w, block);
            for mut col in x.column_iter_mut() {
                col -= &mu;
            }
            (&ct * x).as_slice().to_vec()
        });
        Ok(parts.concat())
    }

    /// Map projected rows back to the input space (`mean + Σ yₖ·componentₖ`).
    pub fn inverse(&self, projected: &[f64]) -> Result<Vec<f64>, MiningError> {
        let k = self.len();
        rows(projected, k)?;
        let mut out = Vec::with_capacity(projected.len() / k * self.width);
        for y in projected.chunks_exact(k) {
            for j in 0..self.width {
                let mut s = self.mean[j];
                for (c, yc) in self.components.chunks_exact(self.width).zip(y) {
                    s += yc * c[j];
                }
                out.push(s);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_in_the_plane_has_one_component() {
        // Points on y = 2x: all variance along (1, 2)/√5.
        let data: Vec<f64> = (0..10).flat_map(|i| [i as f64, 2.0 * i as f64]).collect();
        let p = Pca::fit(&data, 2, 2).expect("fits");
        let s = 5f64.sqrt();
        assert!(
            (p.components[0] - 1.0 / s).abs() < 1e-12 && (p.components[1] - 2.0 / s).abs() < 1e-12
        );
        assert!((p.explained_variance_ratio[0] - 1.0).abs() < 1e-12);
        assert!(p.explained_variance[1] < 1e-12);
        let back = p.inverse(&p.transform(&data).expect("ok")).expect("ok");
        for (a, b) in back.iter().zip(&data) {
            assert!((a - b).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_input_is_refused_by_place() {
        assert!(matches!(
            Pca::fit(&[1.0, 2.0, 3.0], 2, 1),
            Err(MiningError::Shape { .. })
        ));
        let e = Pca::fit(&[1.0, 2.0, f64::NAN, 4.0], 2, 1).expect_err("NaN");
        assert!(e.to_string().contains("row 1, column 0"), "{e}");
        assert!(Pca::fit(&[1.0, 2.0], 2, 1).is_err());
        assert!(Pca::fit(&[1.0, 2.0, 3.0, 4.0], 2, 3).is_err());
    }
}

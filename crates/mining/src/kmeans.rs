//! k-means as scikit-learn's `KMeans` does it by default: greedy k-means++ seeding (2 + ⌊ln k⌋
//! candidates per centre, the one that lowers the potential most), then Lloyd iterations until
//! the centres move less than a tolerance (1e-4 of the mean per-column variance) or
//! `max_iter`. Several seedings (`n_init`), the lowest inertia kept. Labels agree with
//! scikit-learn's up to a relabelling on data with a clear clustering (the fixture test).

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

use crate::MiningError;
use crate::error::rows;
use crate::par::map_blocks;

/// A clustering.
#[derive(Debug, Clone, PartialEq)]
pub struct KMeans {
    /// Columns.
    pub width: usize,
    /// Centres, row-major (`k × width`).
    pub centers: Vec<f64>,
    /// Each row's cluster.
    pub labels: Vec<usize>,
    /// Sum of squared distances to the assigned centres.
    pub inertia: f64,
    /// Lloyd iterations of the kept run.
    pub iterations: usize,
}

fn dist2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn seed_plus_plus(data: &[f64], width: usize, k: usize, rng: &mut SmallRng) -> Vec<f64> {
    let n = data.len() / width;
    let row = |i: usize| &data[i * width..(i + 1) * width];
    let mut centers = Vec::with_capacity(k * width);
    centers.extend_from_slice(row(rng.random_range(0..n)));
    let first = centers.clone();
    let mut closest: Vec<f64> = map_blocks(data, width, |_, b| {
        b.chunks_exact(width)
            .map(|r| dist2(r, &first))
            .collect::<Vec<f64>>()
    })
    .concat();
    let trials = 2 + (k as f64).ln().floor() as usize;
    for _ in 1..k {
        let potential: f64 = closest.iter().sum();
        let mut best: Option<(f64, usize, Vec<f64>)> = None;
        for _ in 0..trials {
            // Draw a row with probability ∝ its squared distance to the nearest centre.
            let mut target = rng.random::<f64>() * potential;
            let mut pick = n - 1;
            for (i, d) in closest.iter().enumerate() {
                if target < *d {
                    pick = i;
                    break;
                }
                target -= d;
            }
            let c = row(pick);
            let closest = &closest;
            let next: Vec<f64> = map_blocks(data, width, |start, b| {
                b.chunks_exact(width)
                    .enumerate()
                    .map(|(i, r)| closest[start + i].min(dist2(r, c)))
                    .collect::<Vec<f64>>()
            })
            .concat();
            let p: f64 = next.iter().sum();
            if best.as_ref().is_none_or(|b| p < b.0) {
                best = Some((p, pick, next));
            }
        }
        if let Some((_, pick, next)) = best {
            centers.extend_from_slice(row(pick));
            closest = next;
        }
    }
    centers
}

/// Each row's nearest centre and squared distance, the per-cluster sums and counts.
fn assign(data: &[f64], width: usize, centers: &[f64]) -> (Vec<usize>, Vec<f64>, Vec<usize>, f64) {
    let k = centers.len() / width;
    let parts = map_blocks(data, width, |_, block| {
        let mut labels = Vec::with_capacity(block.len() / width);
        let mut sums = vec![0.0; k * width];
        let mut counts = vec![0usize; k];
        let mut inertia = 0.0;
        for row in block.chunks_exact(width) {
            let mut best = (f64::INFINITY, 0);
            for (c, centre) in centers.chunks_exact(width).enumerate() {
                let d = dist2(row, centre);
                if d < best.0 {
                    best = (d, c);
                }
            }
            labels.push(best.1);
            counts[best.1] += 1;
            inertia += best.0;
            for (s, v) in sums[best.1 * width..(best.1 + 1) * width]
                .iter_mut()
                .zip(row)
            {
                *s += v;
            }
        }
        (labels, sums, counts, inertia)
    });
    let mut labels = Vec::with_capacity(data.len() / width);
    let mut sums = vec![0.0; k * width];
    let mut counts = vec![0usize; k];
    let mut inertia = 0.0;
    for (l, s, c, i) in parts {
        labels.extend(l);
        sums.iter_mut().zip(&s).for_each(|(a, b)| *a += b);
        counts.iter_mut().zip(&c).for_each(|(a, b)| *a += b);
        inertia += i;
    }
    (labels, sums, counts, inertia)
}

fn lloyd(data: &[f64], width: usize, mut centers: Vec<f64>, max_iter: usize, tol: f64) -> KMeans {
    let k = centers.len() / width;
    let mut iterations = 0;
    for it in 0..max_iter.max(1) {
        iterations = it + 1;
        let (_, sums, counts, _) = assign(data, width, &centers);
        let mut shift = 0.0;
        for c in 0..k {
            // An emptied cluster keeps its centre.
            if counts[c] == 0 {
                continue;
            }
            for j in 0..width {
                let new = sums[c * width + j] / counts[c] as f64;
                shift += (new - centers[c * width + j]).powi(2);
                centers[c * width + j] = new;
            }
        }
        if shift <= tol {
            break;
        }
    }
    // Labels and inertia for the final centres.
    let (labels, _, _, inertia) = assign(data, width, &centers);
    KMeans {
        width,
        centers,
        labels,
        inertia,
        iterations,
    }
}

/// Cluster row-major `data` of `width` columns into `k` clusters from one k-means++ seeding
/// (`seed` fixes it; scikit-learn's `n_init="auto"` also runs one).
pub fn kmeans(
    data: &[f64],
    width: usize,
    k: usize,
    seed: u64,
    max_iter: usize,
) -> Result<KMeans, MiningError> {
    kmeans_n(data, width, k, seed, max_iter, 1)
}

/// [`kmeans`] with `n_init` seedings, keeping the lowest inertia.
pub fn kmeans_n(
    data: &[f64],
    width: usize,
    k: usize,
    seed: u64,
    max_iter: usize,
    n_init: usize,
) -> Result<KMeans, MiningError> {
    let n = rows(data, width)?;
    if k == 0 || k > n {
        return Err(MiningError::Parameter {
            what: "k",
            value: k as f64,
            why: "must be between 1 and the number of rows",
        });
    }
    // scikit-learn's tolerance: 1e-4 × the mean of the columns' variances.
    let mut var = 0.0;
    for j in 0..width {
        let mean = data.iter().skip(j).step_by(width).sum::<f64>() / n as f64;
        var += data
            .iter()
            .skip(j)
            .step_by(width)
            .map(|v| (v - mean).powi(2))
            .sum::<f64>()
            / n as f64;
    }
    let tol = 1e-4 * var / width as f64;
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut best: Option<KMeans> = None;
    for _ in 0..n_init.max(1) {
        let centers = seed_plus_plus(data, width, k, &mut rng);
        let run = lloyd(data, width, centers, max_iter, tol);
        if best.as_ref().is_none_or(|b| run.inertia < b.inertia) {
            best = Some(run);
        }
    }
    best.ok_or(MiningError::TooFew {
        rows: n,
        why: "no run".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn separated_groups_are_found_and_the_same_seed_gives_the_same_clustering() {
        let mut data = Vec::new();
        for (cx, cy) in [(0.0, 0.0), (10.0, 0.0), (0.0, 10.0)] {
            for i in 0..30 {
                let a = i as f64 * 0.7;
                data.extend([cx + 0.3 * a.sin(), cy + 0.3 * a.cos()]);
            }
        }
        let k = kmeans_n(&data, 2, 3, 7, 300, 3).expect("clusters");
        for g in 0..3 {
            let l = k.labels[g * 30];
            assert!(k.labels[g * 30..(g + 1) * 30].iter().all(|x| *x == l));
        }
        let mut distinct = vec![k.labels[0], k.labels[30], k.labels[60]];
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 3);
        assert_eq!(kmeans_n(&data, 2, 3, 7, 300, 3).expect("again"), k);
        assert!(kmeans(&data, 2, 0, 1, 10).is_err());
        assert!(kmeans(&data, 2, 1000, 1, 10).is_err());
    }
}

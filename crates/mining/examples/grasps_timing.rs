//! Time PCA + k-means on a raw little-endian f64 file (what `tools/mine_vs_sklearn.py` runs
//! beside scikit-learn): `cargo run --release -p gauntlet-mining --example grasps_timing --
//! FILE WIDTH COMPONENTS K`. Prints one JSON line: seconds for the PCA fit, the projection and
//! k-means, and the results to compare.

use std::time::Instant;

use gauntlet_mining::{Pca, kmeans};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, file, width, components, k] = args.as_slice() else {
        eprintln!("usage: grasps_timing FILE WIDTH COMPONENTS K");
        std::process::exit(2);
    };
    let parse = |s: &str, what: &str| -> usize {
        s.parse().unwrap_or_else(|_| {
            eprintln!("{what}: `{s}` is not a whole number");
            std::process::exit(2)
        })
    };
    let (width, components, k) = (
        parse(width, "WIDTH"),
        parse(components, "COMPONENTS"),
        parse(k, "K"),
    );
    let bytes = std::fs::read(file).unwrap_or_else(|e| {
        eprintln!("{file}: {e}");
        std::process::exit(4)
    });
    let data: Vec<f64> = bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect();
    let t = Instant::now();
    let pca = Pca::fit(&data, width, components).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(4)
    });
    let fit_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let y = pca.transform(&data).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(4)
    });
    let transform_s = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let km = kmeans(&y, components, k, 0, 300).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(4)
    });
    let kmeans_s = t.elapsed().as_secs_f64();
    println!(
        "{{\"rows\": {}, \"pca_fit_s\": {fit_s}, \"transform_s\": {transform_s}, \"kmeans_s\": {kmeans_s}, \"iterations\": {}, \"inertia\": {}, \"explained_variance_ratio\": {:?}}}",
        data.len() / width,
        km.iterations,
        km.inertia,
        pca.explained_variance_ratio
    );
}

//! Work over rows split into a fixed number of blocks, run on the machine's cores and combined
//! in block order: the same answer on any number of cores.

/// Blocks the rows are cut into (whatever the core count, so results do not depend on it).
const BLOCKS: usize = 16;

/// Fewest rows worth a thread.
const MIN_ROWS: usize = 16_384;

/// Map each block of whole rows (of `width` values) with `f`, in parallel when it pays, and
/// return the results in block order.
pub(crate) fn map_blocks<T: Send>(
    data: &[f64],
    width: usize,
    f: impl Fn(usize, &[f64]) -> T + Sync,
) -> Vec<T> {
    let n = data.len() / width.max(1);
    let per = n.div_ceil(BLOCKS).max(1);
    let blocks: Vec<(usize, &[f64])> = data
        .chunks(per * width)
        .enumerate()
        .map(|(k, c)| (k * per, c))
        .collect();
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .min(blocks.len());
    if threads <= 1 || n < MIN_ROWS {
        return blocks.iter().map(|(first, c)| f(*first, c)).collect();
    }
    let mut out: Vec<Option<T>> = (0..blocks.len()).map(|_| None).collect();
    std::thread::scope(|s| {
        let f = &f;
        let blocks = &blocks;
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                std::thread::Builder::new()
                    .name(format!("mining-{t}"))
                    .spawn_scoped(s, move || {
                        (t..blocks.len())
                            .step_by(threads)
                            .map(|k| (k, f(blocks[k].0, blocks[k].1)))
                            .collect::<Vec<_>>()
                    })
            })
            .collect();
        for h in handles {
            // A thread that cannot start or that panicked leaves its blocks to this one.
            if let Ok(Ok(done)) = h.map(|h| h.join()) {
                for (k, v) in done {
                    out[k] = Some(v);
                }
            }
        }
    });
    out.into_iter()
        .zip(&blocks)
        .map(|(v, (first, c))| v.unwrap_or_else(|| f(*first, c)))
        .collect()
}

//! Numbers one thread writes and another reads without locking: a sequence lock.
//!
//! A driver's I/O thread stores the newest state; the control loop reads it in `state()`
//! without blocking or allocating, and never sees half of one state and half of another.

use std::sync::atomic::{AtomicU64, Ordering, fence};

/// `N` numbers behind a sequence lock (one writer at a time).
#[derive(Debug)]
pub struct SharedValues<const N: usize> {
    seq: AtomicU64,
    values: [AtomicU64; N],
}

impl<const N: usize> Default for SharedValues<N> {
    fn default() -> Self {
        Self {
            seq: AtomicU64::new(0),
            values: std::array::from_fn(|_| AtomicU64::new(0)),
        }
    }
}

impl<const N: usize> SharedValues<N> {
    /// Store `v` (from the one writing thread).
    pub fn write(&self, v: &[f64; N]) {
        self.seq.fetch_add(1, Ordering::AcqRel);
        for (d, s) in self.values.iter().zip(v) {
            d.store(s.to_bits(), Ordering::Relaxed);
        }
        self.seq.fetch_add(1, Ordering::Release);
    }

    /// The newest whole set of values.
    pub fn read(&self) -> [f64; N] {
        loop {
            let before = self.seq.load(Ordering::Acquire);
            let v: [f64; N] =
                std::array::from_fn(|i| f64::from_bits(self.values[i].load(Ordering::Relaxed)));
            fence(Ordering::Acquire);
            if before.is_multiple_of(2) && self.seq.load(Ordering::Relaxed) == before {
                return v;
            }
            std::hint::spin_loop();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reader_never_sees_a_torn_write() {
        let s = std::sync::Arc::new(SharedValues::<4>::default());
        let w = s.clone();
        let writer = std::thread::spawn(move || {
            for i in 0..20_000 {
                w.write(&[f64::from(i); 4]);
            }
        });
        for _ in 0..20_000 {
            let v = s.read();
            assert!(v.iter().all(|x| *x == v[0]), "{v:?}");
        }
        writer.join().expect("writer");
    }
}

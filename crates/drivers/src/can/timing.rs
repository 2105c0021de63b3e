//! How long a classic CAN frame occupies the bus: its bits from start-of-frame to the end of
//! intermission, with the stuff bits the transmitter inserts (ISO 11898-1: after five equal
//! bits from SOF to the end of the CRC sequence, one of the opposite level) — computed from the
//! frame's actual bits, CRC-15 included, not estimated. At 1 Mbit/s a bit is 1 µs.

use super::{CanFrame, CanId};

/// CAN's CRC-15 (polynomial 0x4599, initial 0) over a bit sequence.
pub fn crc15(bits: &[bool]) -> u16 {
    let mut crc: u16 = 0;
    for &b in bits {
        let next = b ^ ((crc >> 14) & 1 == 1);
        crc = (crc << 1) & 0x7FFF;
        if next {
            crc ^= 0x4599;
        }
    }
    crc
}

fn push(bits: &mut Vec<bool>, value: u32, n: u32) {
    for i in (0..n).rev() {
        bits.push((value >> i) & 1 == 1);
    }
}

/// The frame's bits from SOF to the end of the CRC sequence, before stuffing.
fn stuffed_region(f: &CanFrame) -> Vec<bool> {
    let mut bits = Vec::with_capacity(160);
    bits.push(false); // SOF
    match f.id() {
        CanId::Standard(id) => {
            push(&mut bits, u32::from(id), 11);
            bits.extend([false, false, false]); // RTR (data), IDE (standard), r0
        }
        CanId::Extended(id) => {
            push(&mut bits, id >> 18, 11);
            bits.extend([true, true]); // SRR, IDE (extended)
            push(&mut bits, id & 0x3FFFF, 18);
            bits.extend([false, false, false]); // RTR (data), r1, r0
        }
    }
    push(&mut bits, f.data().len() as u32, 4);
    for b in f.data() {
        push(&mut bits, u32::from(*b), 8);
    }
    let crc = crc15(&bits);
    push(&mut bits, u32::from(crc), 15);
    bits
}

fn stuff_count(bits: &[bool]) -> u32 {
    let (mut run, mut last, mut stuffed) = (0u32, None, 0u32);
    for &b in bits {
        if Some(b) == last {
            run += 1;
        } else {
            last = Some(b);
            run = 1;
        }
        if run == 5 {
            stuffed += 1;
            // The stuff bit is the opposite level and starts the next run.
            last = Some(!b);
            run = 1;
        }
    }
    stuffed
}

/// Bits on the bus without stuffing: 47 + 8n standard, 67 + 8n extended (SOF … EOF and the
/// 3-bit intermission).
pub fn unstuffed_bits(f: &CanFrame) -> u32 {
    let n = f.data().len() as u32;
    match f.id() {
        CanId::Standard(_) => 47 + 8 * n,
        CanId::Extended(_) => 67 + 8 * n,
    }
}

/// The most stuff bits a frame of this format and length can need: ⌊(34 + 8n − 1)/4⌋
/// standard, ⌊(54 + 8n − 1)/4⌋ extended.
pub fn stuff_bits_worst_case(f: &CanFrame) -> u32 {
    let n = f.data().len() as u32;
    let stuffable = match f.id() {
        CanId::Standard(_) => 34 + 8 * n,
        CanId::Extended(_) => 54 + 8 * n,
    };
    (stuffable - 1) / 4
}

/// The frame's bits on the bus, stuff bits and intermission included.
pub fn frame_bits(f: &CanFrame) -> u32 {
    unstuffed_bits(f) + stuff_count(&stuffed_region(f))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn crc15_of_known_sequences() {
        assert_eq!(crc15(&[]), 0);
        // One 1 bit: the polynomial itself.
        assert_eq!(crc15(&[true]), 0x4599);
        // Appending a sequence's own CRC leaves remainder 0.
        let mut bits = vec![true, false, true, true, false, false, true];
        let c = crc15(&bits);
        push(&mut bits, u32::from(c), 15);
        assert_eq!(crc15(&bits), 0);
    }

    #[test]
    fn stuffing_counts_runs_of_five() {
        assert_eq!(stuff_count(&[false; 5]), 1);
        assert_eq!(stuff_count(&[false; 4]), 0);
        // The stuff bit starts the next run: 00000(1)0000 → one; ten zeros → two.
        assert_eq!(stuff_count(&[false; 9]), 1);
        assert_eq!(stuff_count(&[false; 10]), 2);
        // A stuff bit can complete a run of its own level: 00000(1)1111 → two.
        let mut bits = vec![false; 5];
        bits.extend([true; 4]);
        assert_eq!(stuff_count(&bits), 2);
        let alternating: Vec<bool> = (0..40).map(|i| i % 2 == 0).collect();
        assert_eq!(stuff_count(&alternating), 0);
    }

    #[test]
    fn a_sync_frame_is_at_least_47_bits() {
        let f = CanFrame::standard(0x080, &[]).expect("valid");
        // SOF + 0001 0000 000 … has runs of five zeros: stuffed.
        assert!(frame_bits(&f) > 47);
        assert!(frame_bits(&f) <= 47 + stuff_bits_worst_case(&f));
    }

    proptest! {
        #[test]
        fn stuffing_stays_within_its_bound(id in 0u32..0x1FFF_FFFF, extended: bool, data in proptest::collection::vec(any::<u8>(), 0..=8)) {
            let id = if extended { CanId::Extended(id) } else { CanId::Standard((id & 0x7FF) as u16) };
            let f = CanFrame::new(id, &data).expect("valid");
            let bits = frame_bits(&f);
            prop_assert!(bits >= unstuffed_bits(&f));
            prop_assert!(bits <= unstuffed_bits(&f) + stuff_bits_worst_case(&f));
        }
    }
}

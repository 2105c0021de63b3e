//! The bus trait, and an in-memory bus whose other nodes are simulated devices.

use std::collections::VecDeque;

use super::{CanError, CanFrame, frame_bits};

/// A CAN interface as a master sees it.
pub trait CanBus {
    /// Put a frame on the bus.
    fn send(&mut self, frame: &CanFrame) -> Result<(), CanError>;
    /// The next frame received, if any (never blocks).
    fn recv(&mut self) -> Result<Option<CanFrame>, CanError>;
}

/// A simulated device on a [`MemoryBus`]: it sees every frame on the bus and may answer.
pub trait CanNode: Send {
    /// A frame went by; push any frames sent in reply.
    fn receive(&mut self, frame: &CanFrame, replies: &mut Vec<CanFrame>);
}

/// Frames a node may send in answer to one frame before the bus calls it babbling.
const MAX_REPLIES: usize = 64;

/// An in-memory bus: every frame sent reaches every node (and every node's replies reach the
/// other nodes and the master), in order, at once. It counts the bits that went over the
/// wire, stuff bits included, so a scan's bus time can be read off.
pub struct MemoryBus {
    bitrate: u32,
    nodes: Vec<Box<dyn CanNode>>,
    inbox: VecDeque<CanFrame>,
    bits: u64,
    frames: u64,
    replies: Vec<CanFrame>,
}

impl std::fmt::Debug for MemoryBus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MemoryBus")
            .field("bitrate", &self.bitrate)
            .field("nodes", &self.nodes.len())
            .field("frames", &self.frames)
            .finish()
    }
}

impl MemoryBus {
    /// A bus at `bitrate` bit/s with no nodes.
    pub fn new(bitrate: u32) -> Self {
        Self {
            bitrate: bitrate.max(1),
            nodes: Vec::new(),
            inbox: VecDeque::new(),
            bits: 0,
            frames: 0,
            replies: Vec::new(),
        }
    }

    /// Attach a simulated node.
    pub fn attach(&mut self, node: Box<dyn CanNode>) {
        self.nodes.push(node);
    }

    /// Frames that went over the bus (the master's and the nodes').
    pub fn frames_sent(&self) -> u64 {
        self.frames
    }

    /// Bits that went over the bus, stuffing included.
    pub fn bits_sent(&self) -> u64 {
        self.bits
    }

    /// Time those bits took at the bus's bit rate (s).
    pub fn busy_s(&self) -> f64 {
        self.bits as f64 / f64::from(self.bitrate)
    }

    /// Forget the counters.
    pub fn reset_counters(&mut self) {
        self.bits = 0;
        self.frames = 0;
    }

    /// The nodes, e.g. to read a simulated drive's state.
    pub fn nodes_mut(&mut self) -> &mut [Box<dyn CanNode>] {
        &mut self.nodes
    }

    fn deliver(&mut self, frame: CanFrame, from: Option<usize>) {
        self.bits += u64::from(frame_bits(&frame));
        self.frames += 1;
        let mut queue = VecDeque::from([(frame, from)]);
        while let Some((f, from)) = queue.pop_front() {
            if from.is_some() {
                self.inbox.push_back(f);
            }
            for (k, node) in self.nodes.iter_mut().enumerate() {
                if Some(k) == from {
                    continue;
                }
                self.replies.clear();
                node.receive(&f, &mut self.replies);
                for r in self.replies.drain(..).take(MAX_REPLIES) {
                    self.bits += u64::from(frame_bits(&r));
                    self.frames += 1;
                    queue.push_back((r, Some(k)));
                }
            }
        }
    }
}

impl CanBus for MemoryBus {
    fn send(&mut self, frame: &CanFrame) -> Result<(), CanError> {
        self.deliver(*frame, None);
        Ok(())
    }

    fn recv(&mut self) -> Result<Option<CanFrame>, CanError> {
        Ok(self.inbox.pop_front())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Answers every frame with id 0x100 by echoing it on 0x101.
    struct Echo;
    impl CanNode for Echo {
        fn receive(&mut self, f: &CanFrame, replies: &mut Vec<CanFrame>) {
            if f.id() == super::super::CanId::Standard(0x100) {
                replies.extend(CanFrame::standard(0x101, f.data()));
            }
        }
    }

    #[test]
    fn nodes_answer_and_the_bits_are_counted() {
        let mut bus = MemoryBus::new(1_000_000);
        bus.attach(Box::new(Echo));
        let f = CanFrame::standard(0x100, &[1, 2, 3]).expect("valid");
        bus.send(&f).expect("sent");
        let back = bus.recv().expect("ok").expect("an echo");
        assert_eq!(back.data(), &[1, 2, 3]);
        assert_eq!(bus.recv().expect("ok"), None);
        assert_eq!(bus.frames_sent(), 2);
        assert_eq!(
            bus.bits_sent(),
            u64::from(frame_bits(&f) + frame_bits(&back))
        );
        assert!((bus.busy_s() - bus.bits_sent() as f64 * 1e-6).abs() < 1e-12);
    }
}

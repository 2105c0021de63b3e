//! Real devices on their own threads, behind the same `poll` as simulated ones.
//!
//! A device thread blocks on its device (a serial port, a socket) and pushes each sample into a
//! lock-free single-producer ring (`rtrb`); the control loop's `poll` pops without blocking,
//! locking or allocating. Samples come out in the order they were read, so a filter sees every
//! one; a device that vanishes is reported once by the thread and from then on by every `poll`,
//! and the scenario's watchdog brings the robot to rest.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::Instant;

use gauntlet_core::clock::on_clock;
use gauntlet_core::{DriverError, GloveSample, GloveSource, Hand, TrackerSample, TrackerSource};

/// Samples buffered between the device thread and the loop: far more than a 500 Hz loop lets
/// pile up from a 90–144 Hz device.
const BUFFERED: usize = 256;

/// A device read on its own thread.
pub trait Device: Send + 'static {
    /// What it reads.
    type Sample: Send + 'static;
    /// Its name, for errors (the port, the address).
    fn name(&self) -> String;
    /// Block until the next sample and stamp it with `now()` (seconds on the scenario clock);
    /// `Ok(None)` if nothing came within the device's own time-out (the thread asks again). An
    /// error ends the thread: the device has vanished or sent garbage it cannot recover from.
    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<Self::Sample>, DriverError>;
}

/// A boxed device is a device: a command line can pick one at run time.
impl<D: Device + ?Sized> Device for Box<D> {
    type Sample = D::Sample;

    fn name(&self) -> String {
        (**self).name()
    }

    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<Self::Sample>, DriverError> {
        (**self).read(now)
    }
}

/// A running device thread and the loop's end of its hand-off.
pub struct DeviceThread<T> {
    name: String,
    samples: rtrb::Consumer<T>,
    errors: rtrb::Consumer<DriverError>,
    failed: Option<DriverError>,
    stop: Arc<AtomicBool>,
    overflows: Arc<AtomicU64>,
    thread: Option<JoinHandle<()>>,
}

impl<T: Send + 'static> DeviceThread<T> {
    /// Start reading `device` on a thread named after it; sample times count from `epoch` (the
    /// run's start on the wall clock), on the nanosecond grid.
    pub fn spawn<D: Device<Sample = T>>(mut device: D, epoch: Instant) -> std::io::Result<Self> {
        let name = device.name();
        let (mut tx, samples) = rtrb::RingBuffer::new(BUFFERED);
        let (mut etx, errors) = rtrb::RingBuffer::new(1);
        let stop = Arc::new(AtomicBool::new(false));
        let overflows = Arc::new(AtomicU64::new(0));
        let (stop_t, over_t) = (stop.clone(), overflows.clone());
        let thread = std::thread::Builder::new()
            .name(format!("gauntlet-device {name}"))
            .spawn(move || {
                let now = move || on_clock(epoch.elapsed().as_secs_f64());
                while !stop_t.load(Ordering::Relaxed) {
                    match device.read(&now) {
                        Ok(Some(s)) => {
                            if tx.push(s).is_err() {
                                over_t.fetch_add(1, Ordering::Relaxed);
                            }
                        }
                        Ok(None) => {}
                        Err(e) => {
                            // Room for exactly one: the first error is the one reported.
                            let _ = etx.push(e);
                            break;
                        }
                    }
                }
            })?;
        Ok(Self {
            name,
            samples,
            errors,
            failed: None,
            stop,
            overflows,
            thread: Some(thread),
        })
    }

    /// The next sample read and not yet returned, without blocking. Once the device has
    /// failed, every call returns its error (after the samples read before it).
    pub fn poll(&mut self) -> Result<Option<T>, DriverError> {
        if let Ok(s) = self.samples.pop() {
            return Ok(Some(s));
        }
        if self.failed.is_none() {
            if let Ok(e) = self.errors.pop() {
                self.failed = Some(e);
            } else if self.samples.is_abandoned() && self.samples.is_empty() {
                self.failed = Some(DriverError::Disconnected {
                    device: self.name.clone(),
                    reason: "its reading thread ended".into(),
                });
            }
        }
        match &self.failed {
            Some(e) => Err(e.clone()),
            None => Ok(None),
        }
    }

    /// Samples lost because the loop did not poll for a long time (the ring was full).
    pub fn overflows(&self) -> u64 {
        self.overflows.load(Ordering::Relaxed)
    }

    /// The device's name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

impl<T> Drop for DeviceThread<T> {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        // A thread blocked in `read` ends at the device's next time-out; not waited for here,
        // so dropping never blocks the loop.
        drop(self.thread.take());
    }
}

/// A glove read on its own thread, as a [`GloveSource`].
pub struct ThreadedGlove {
    hand: Hand,
    thread: DeviceThread<GloveSample>,
}

impl ThreadedGlove {
    /// Read `device`, worn on `hand`, on its own thread.
    pub fn spawn<D: Device<Sample = GloveSample>>(
        hand: Hand,
        device: D,
        epoch: Instant,
    ) -> std::io::Result<Self> {
        Ok(Self {
            hand,
            thread: DeviceThread::spawn(device, epoch)?,
        })
    }
}

impl GloveSource for ThreadedGlove {
    fn hand(&self) -> Hand {
        self.hand
    }

    fn poll(&mut self, _now: f64) -> Result<Option<GloveSample>, DriverError> {
        self.thread.poll()
    }
}

/// A wrist tracker read on its own thread, as a [`TrackerSource`].
pub struct ThreadedTracker {
    thread: DeviceThread<TrackerSample>,
}

impl ThreadedTracker {
    /// Read `device` on its own thread.
    pub fn spawn<D: Device<Sample = TrackerSample>>(
        device: D,
        epoch: Instant,
    ) -> std::io::Result<Self> {
        Ok(Self {
            thread: DeviceThread::spawn(device, epoch)?,
        })
    }
}

impl TrackerSource for ThreadedTracker {
    fn poll(&mut self, _now: f64) -> Result<Option<TrackerSample>, DriverError> {
        self.thread.poll()
    }
}

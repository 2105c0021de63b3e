//! Refusals made visible: zenoh reports a peer that failed authentication and a message its
//! access control denied only in its own trace logs; this layer picks those events out, counts
//! them and keeps a line each for the robot to log.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use tracing::field::{Field, Visit};
use tracing::{Event, Level, Subscriber};
use tracing_subscriber::Layer;
use tracing_subscriber::filter::Targets;
use tracing_subscriber::layer::{Context, SubscriberExt};

/// Counts of refusals seen, and the log lines not yet taken.
#[derive(Debug, Default)]
pub struct Denials {
    /// Messages the access control denied (a peer without the right to publish, subscribe, ask).
    pub unauthorized: AtomicU64,
    /// Peers that failed authentication (unknown user, wrong password, none offered).
    pub unauthenticated: AtomicU64,
    /// Lines to log (at most 1000 waiting). Zenoh reports refusals from inside its routing
    /// locks, so nothing is printed there: the robot's loop takes these and prints them.
    pending: std::sync::Mutex<Vec<String>>,
}

impl Denials {
    /// The refusals logged since the last call.
    pub fn take(&self) -> Vec<String> {
        std::mem::take(
            &mut *self
                .pending
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner),
        )
    }

    fn push(&self, line: String) {
        let mut p = self
            .pending
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if p.len() < 1000 {
            p.push(line);
        }
    }
}

struct Message(String);

impl Visit for Message {
    fn record_debug(&mut self, field: &Field, value: &dyn std::fmt::Debug) {
        if field.name() == "message" {
            self.0 = format!("{value:?}");
        }
    }
}

struct RefusalLayer {
    counts: Arc<Denials>,
}

thread_local! {
    /// The key expression whose permissions zenoh is computing in advance on this thread: it
    /// does so for every kind of message when a peer first uses a key expression, logging each
    /// denial as if it were one — those are not attempts, and are not counted.
    static CACHING: std::cell::RefCell<Option<String>> = const { std::cell::RefCell::new(None) };
}

/// Whether `text` is one of the precomputed decisions for the key being cached on this thread
/// (and keep track of which key that is).
fn precomputed(text: &str) -> bool {
    if let Some(key) = text
        .strip_prefix("ACL (ingress): caching permissions for `")
        .and_then(|r| r.split('`').next())
    {
        CACHING.set(Some(key.to_owned()));
        return true;
    }
    let same = CACHING.with_borrow(|c| {
        c.as_ref().is_some_and(|k| {
            !text.starts_with("Using cached result") && text.ends_with(&format!(" on {k}"))
        })
    });
    if !same {
        CACHING.set(None);
    }
    same
}

impl<S: Subscriber> Layer<S> for RefusalLayer {
    fn on_event(&self, event: &Event<'_>, _ctx: Context<'_, S>) {
        let mut m = Message(String::new());
        event.record(&mut m);
        let text = m.0;
        if precomputed(&text) {
            return;
        }
        // Egress denials are the robot not announcing what a peer may not use (routine, for
        // every peer); ingress ones are a peer trying something it may not.
        // Only what carries data or asks for it: a peer declaring interest in everything (as
        // clients do when they declare a publisher) is denied the rest quietly.
        let refused = ["Put", "Delete", "Query", "Declare Subscriber"]
            .iter()
            .any(|m| text.contains(&format!("is unauthorized to {m} (ingress)")));
        if refused {
            self.counts.unauthorized.fetch_add(1, Ordering::Relaxed);
            self.counts
                .push(format!("refused (access control): {text}"));
        } else if text.contains("UsrPwd extension")
            && (text.contains("Invalid") || text.contains("Expected"))
        {
            self.counts.unauthenticated.fetch_add(1, Ordering::Relaxed);
            self.counts
                .push(format!("refused (authentication): {text}"));
        }
    }
}

/// Install the layer as the process's tracing subscriber (once; later calls return the counts
/// of the first).
pub fn install() -> Arc<Denials> {
    static COUNTS: std::sync::OnceLock<Arc<Denials>> = std::sync::OnceLock::new();
    COUNTS
        .get_or_init(|| {
            let counts = Arc::new(Denials::default());
            let filter = Targets::new()
                .with_target("zenoh::net::routing::interceptor", Level::TRACE)
                .with_target("zenoh_transport", Level::DEBUG);
            let subscriber = tracing_subscriber::registry().with(
                RefusalLayer {
                    counts: counts.clone(),
                }
                .with_filter(filter),
            );
            // Another subscriber already installed (a test harness): refusals are then not
            // printed, and the counts stay at zero.
            let _ = tracing::subscriber::set_global_default(subscriber);
            counts
        })
        .clone()
}

#[cfg(test)]
mod tests {
    use super::precomputed;

    #[test]
    fn decisions_computed_in_advance_are_not_refusals() {
        let k = "0/gauntlet/hand/grasp/_action/feedback/T/TypeHashNotSupported";
        assert!(!precomputed("some other line"));
        assert!(precomputed(&format!(
            "ACL (ingress): caching permissions for `{k}` ..."
        )));
        assert!(precomputed(&format!(
            "ab on Username(operator) is unauthorized to Put (ingress) on {k}"
        )));
        // A real attempt answered from the cache is one.
        assert!(!precomputed(&format!(
            "Using cached result: ab is unauthorized to Put (ingress) on {k}"
        )));
        // So is anything on another key, and the caching ends there.
        assert!(!precomputed(
            "ab on Username(viewer) is unauthorized to Put (ingress) on 0/gauntlet/command/X"
        ));
        assert!(!precomputed(&format!(
            "ab on Username(operator) is unauthorized to Put (ingress) on {k}"
        )));
    }
}

//! Refusals made visible: zenoh reports a peer that failed authentication and a message its
//! access control denied only in its own trace logs; this layer picks those events out, prints
//! one line each and counts them.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use tracing::field::{Field, Visit};
use tracing::{Event, Level, Subscriber};
use tracing_subscriber::Layer;
use tracing_subscriber::filter::Targets;
use tracing_subscriber::layer::{Context, SubscriberExt};

/// Counts of refusals seen.
#[derive(Debug, Default)]
pub struct Denials {
    /// Messages the access control denied (a peer without the right to publish, subscribe, ask).
    pub unauthorized: AtomicU64,
    /// Peers that failed authentication (unknown user, wrong password, none offered).
    pub unauthenticated: AtomicU64,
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

impl<S: Subscriber> Layer<S> for RefusalLayer {
    fn on_event(&self, event: &Event<'_>, _ctx: Context<'_, S>) {
        let mut m = Message(String::new());
        event.record(&mut m);
        let text = m.0;
        if text.contains("is unauthorized to") {
            self.counts.unauthorized.fetch_add(1, Ordering::Relaxed);
            eprintln!("refused (access control): {text}");
        } else if text.contains("UsrPwd extension")
            && (text.contains("Invalid") || text.contains("Expected"))
        {
            self.counts.unauthenticated.fetch_add(1, Ordering::Relaxed);
            eprintln!("refused (authentication): {text}");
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

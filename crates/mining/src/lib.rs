#![doc = include_str!("../README.md")]
//!
//! ```
//! use gauntlet_mining::{Pca, kmeans};
//!
//! // Two tight groups of 2-D points.
//! let data = [0.0, 0.0, 0.1, 0.0, 0.0, 0.1, 5.0, 5.0, 5.1, 5.0, 5.0, 5.1];
//! let pca = Pca::fit(&data, 2, 1).expect("fits");
//! assert!(pca.explained_variance_ratio[0] > 0.99);
//! let projected = pca.transform(&data).expect("same width");
//! let k = kmeans(&projected, 1, 2, 0, 100).expect("clusters");
//! assert_eq!(k.labels[0], k.labels[2]);
//! assert_ne!(k.labels[0], k.labels[3]);
//! ```

mod apriori;
mod error;
mod kmeans;
mod par;
mod pca;
mod tune;

pub use apriori::{Itemset, Rule, Transactions, apriori, association_rules};
pub use error::MiningError;
pub use kmeans::{KMeans, kmeans, kmeans_n};
pub use pca::Pca;
pub use tune::{CellStats, Change, apply, cell_stats, propose};

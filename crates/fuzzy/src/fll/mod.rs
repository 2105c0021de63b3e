//! The FuzzyLite Language: reading ([`read`]: line and column in every error) and writing
//! ([`write`]).

mod read;
mod write;

//! One module per subcommand: its arguments and a `run` that returns the exit code.

pub mod completions;
pub mod export;
pub mod merge;
pub mod plan;
pub mod plot;
pub mod plot_history;
pub mod plot_peaks;
pub mod resonance;
pub mod run;
pub mod schema;
pub mod simulate;
pub mod summary;

//! The offline command line's subcommands: thin shells over the library.

pub mod bag;
pub mod diagnose;
pub mod diagnose_plot;
pub mod error_line;
pub mod evaluate;
pub mod evaluate_monitor;
mod evaluate_monitor_plot;
mod evaluate_plot;
pub mod faults;
pub mod plot;
pub mod replay;
pub mod simulate;
pub mod simulate_plot;
pub mod speed_estimate;
pub mod trend;
mod trend_plot;
pub mod trend_score;
pub mod trend_sources;

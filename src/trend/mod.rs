//! Trends of a bearing's condition over its life (core: pure, no I/O, no ROS, no
//! printing): what a condition-monitoring system does after "what is wrong now".
//!
//! - [`indicators`]: the condition indicators of one window or snapshot;
//! - [`baseline`]: each indicator's healthy level and scatter (median / MAD of logs);
//! - [`health`]: the health index from the indicators' robust z-scores;
//! - [`stages`]: the alarm stages `ok` / `alert` / `danger` with hysteresis;
//! - [`degradation`]: the exponential degradation model with Bayesian updating and the
//!   remaining useful life (RUL) with bounds;
//! - [`life`]: the population's life at the bearing's condition (the RUL before the
//!   bearing's own trend says anything, and the age from which failures are due);
//! - [`settings`]: what the engine is told;
//! - [`engine`]: all of it for one channel, point by point, its state storable.
//!
//! See docs/trends.md for the method and its measured figures.

pub mod baseline;
pub mod degradation;
pub mod engine;
pub mod health;
pub mod indicators;
pub mod life;
pub mod settings;
pub mod stages;

pub use degradation::RulEstimate;
pub use engine::{EngineState, TrendEngine, TrendPoint};
pub use indicators::{indicators, IndicatorBands, Indicators};
pub use settings::TrendSettings;
pub use stages::AlarmStage;

use thiserror::Error;

/// Why a trend step could not be taken.
#[derive(Debug, Error, PartialEq)]
pub enum TrendError {
    #[error("an indicator must be finite and > 0, got {0}")]
    BadIndicator(f64),
    #[error("a baseline needs at least {need} points, got {got}")]
    TooFewBaselinePoints { got: usize, need: usize },
    #[error("degradation model: {0}")]
    BadModel(String),
    #[error("trend settings: {0}")]
    BadSettings(String),
    #[error("time {t_s} s is not after the previous point's {previous_s} s")]
    TimeNotIncreasing { t_s: f64, previous_s: f64 },
    #[error(transparent)]
    Dsp(#[from] crate::dsp::DspError),
}

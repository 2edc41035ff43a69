//! The monitor's pure core: [`MonitorCore`] (every channel of one bearing: input checks,
//! rolling windows, the hop analysis, alarms, long blocks, trends) on plain values, with
//! its [`MonitorSettings`]. The ROS node (src/ros/monitor_node) reads the messages into
//! it and publishes what it returns. No DDS, no async, no file I/O (worker threads:
//! the expectation cache's and the long-block worker, both optional).

pub mod alarm;
pub mod channel;
pub mod checks;
pub mod core;
pub mod expectations;
pub mod failures;
pub mod hop_report;
pub mod inputs;
pub mod long_block;
pub mod long_diagnosis;
pub mod long_verdicts;
pub mod problems;
pub mod settings;
pub mod speed_track;
pub mod trend_feed;
pub mod window;
pub mod window_length;

pub use self::core::{MonitorCore, VibrationInput};
pub use alarm::{Hysteresis, Latch};
pub use channel::{ChannelStatus, StatusLevel};
pub use checks::{
    check_assembled_batch, check_vibration_batch, continuity_problem, AcceptedSpeed, BatchLimits,
    CheckedBatch, SpeedFilter, SpeedLimits,
};
pub use expectations::ExpectationCache;
pub use hop_report::{HopReport, HopResult, HopSpectrum, MarkedLine, ReportLine, SpectrumKind};
pub use inputs::{
    vibration_scale, AssembledBatch, Freshness, ImuAxis, ImuBatcher, InputError, OperatingBin,
    SpeedUnit,
};
pub use long_block::{LongBlock, LongBlockConfig, LongBlockJob};
pub use long_diagnosis::{LongDiagnoser, LongResult, LongSlot};
pub use long_verdicts::{LongVerdict, LongVerdicts};
pub use problems::{InputProblem, InputQuality, ProblemKind, ProblemLevel, ProblemRecord};
pub use settings::{MonitorSettings, SpeedInput};
pub use speed_track::{NoProfile, SpeedTrack};
pub use trend_feed::{TrendFeed, TrendResume, TrendUpdate};
pub use window::{hop_stagger, BatchRejected, Continuity, RollingWindow, WindowConfig};
pub use window_length::{analysis_window_s, WindowLimits};

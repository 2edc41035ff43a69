//! The monitor's pure core: per-channel windows and input checks. The ROS node
//! (src/ros) feeds it messages; it decides what gets analysed. No I/O, no async.

pub mod alarm;
pub mod checks;
pub mod inputs;
pub mod long_block;
pub mod long_diagnosis;
pub mod long_verdicts;
pub mod problems;
pub mod speed_track;
pub mod trend_feed;
pub mod window;
pub mod window_length;

pub use alarm::{Hysteresis, Latch};
pub use checks::{
    check_assembled_batch, check_vibration_batch, continuity_problem, AcceptedSpeed, BatchLimits,
    CheckedBatch, SpeedFilter, SpeedLimits,
};
pub use inputs::{
    vibration_scale, AssembledBatch, Freshness, ImuAxis, ImuBatcher, InputError, OperatingBin,
    SpeedUnit,
};
pub use long_block::{LongBlock, LongBlockConfig, LongBlockJob};
pub use long_diagnosis::{LongDiagnoser, LongResult, LongSlot};
pub use long_verdicts::{LongVerdict, LongVerdicts};
pub use problems::{InputProblem, InputQuality, ProblemKind, ProblemLevel, ProblemRecord};
pub use speed_track::{NoProfile, SpeedTrack};
pub use trend_feed::{TrendFeed, TrendResume, TrendUpdate};
pub use window::{hop_stagger, BatchRejected, Continuity, RollingWindow, WindowConfig};
pub use window_length::{analysis_window_s, WindowLimits};

//! The monitor's pure core: per-channel windows and input checks. The ROS node
//! (src/ros) feeds it messages; it decides what gets analysed. No I/O, no async.

pub mod inputs;
pub mod window;

pub use inputs::{
    vibration_scale, AssembledBatch, Freshness, ImuAxis, ImuBatcher, InputError, OperatingBin,
    SpeedUnit,
};
pub use window::{BatchRejected, Continuity, RollingWindow, WindowConfig};

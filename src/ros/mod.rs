//! The ROS 2 shell: everything that speaks DDS (through ros2-client, pure Rust) or reads
//! ROS conventions. Nothing in the functional core imports it.
//!
//! - [`messages`]: serde structs generated from `msg/` and the vendored standard messages,
//! - [`msg_definition`]: the `.msg` parser and Rust generator behind them (used by build.rs),
//! - [`args`]: `--ros-args` parsing (`-p`, `--params-file`, `-r`, `__ns`, `__node`),
//! - [`params_file`]: the standard parameter YAML,
//! - [`qos`]: the REP-2003 sensor-data and reliable profiles,
//! - [`diagnostics`]: DiagnosticStatus / DiagnosticArray builders for /diagnostics,
//! - [`node`]: node creation (domain id, name, parameters with a validator, isolation check),
//! - [`reports`]: FaultSeverity / DiagnosticSpectrum filled from core results,
//! - [`bag`]: rosbag2 MCAP bags (write, read), [`replay`]: the offline monitor on a bag,
//! - [`runtime`]: the tokio runtime every node shell runs on.

pub mod args;
pub mod bag;
pub mod diagnostics;
pub mod endpoints;
pub mod lifecycle;
pub mod loadgen;
pub mod messages;
pub mod monitor_node;
pub mod msg_definition;
pub mod node;
pub mod params_file;
pub mod player;
pub mod qos;
pub mod replay;
pub mod reports;
pub mod runtime;
pub mod sim_node;
pub mod watch;

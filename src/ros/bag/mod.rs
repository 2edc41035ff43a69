//! rosbag2 bags in MCAP, the Jazzy default storage: [`BagWriter`] writes a bag directory
//! (`<name>_0.mcap` plus `metadata.yaml`) that `ros2 bag` and the `rosbags` Python library
//! read, and [`Bag`] reads one back (ours, rosbags' or rosbag2's), with typed errors and no
//! panic on a malformed file.
//!
//! Layout as rosbag2 Jazzy writes it: MCAP profile `ros2`; one schema per type, named
//! `pkg/msg/Name`, encoding `ros2msg`, data the full definition text ([`full_definition`]);
//! one channel per topic, message encoding `cdr`, metadata `offered_qos_profiles` (YAML,
//! [`OfferedQos`]); messages as CDR with the 4-byte encapsulation header ([`cdr`]), with
//! log time and publish time in nanoseconds; the bag's metadata (version 9) both in
//! `metadata.yaml` and in the MCAP metadata record `rosbag2`.
//!
//! File I/O only: no DDS here (the graph player is `bearing_play`, src/ros/player.rs).

pub mod cdr;
mod definition;
mod metadata;
mod qos;
mod reader;
mod writer;

pub use definition::full_definition;
pub use metadata::{BagInfo, TopicSummary};
pub use qos::OfferedQos;
pub use reader::{Bag, BagMessage, BagTopic};
pub use writer::BagWriter;

use std::path::PathBuf;

/// Why a bag could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum BagError {
    /// A file or folder could not be created, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The MCAP container is malformed (truncated, bad magic, bad record, bad CRC).
    #[error("{path}: not a readable MCAP file: {source}")]
    Mcap {
        /// The .mcap file.
        path: PathBuf,
        /// The error.
        source: mcap::McapError,
    },
    /// The output folder exists and is not empty (rosbag2 refuses it too).
    #[error("{0}: the output folder exists and is not empty")]
    OutputExists(PathBuf),
    /// The folder holds no `.mcap` file.
    #[error("{0}: no .mcap file in the bag folder")]
    NoStorage(PathBuf),
    /// metadata.yaml is unreadable.
    #[error("{path}: bad metadata.yaml: {reason}")]
    Metadata {
        /// The metadata file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A message type has no `.msg` definition among ours (msg/, ros/vendor_msgs/).
    #[error("no .msg definition for {0}")]
    UnknownType(String),
    /// A topic was written before it was added, or added twice with different types.
    #[error("topic {topic}: {reason}")]
    Topic {
        /// The topic.
        topic: String,
        /// What is wrong.
        reason: String,
    },
    /// A message could not be (de)serialized as CDR.
    #[error("topic {topic}: CDR: {reason}")]
    Cdr {
        /// The topic (or type) of the message.
        topic: String,
        /// What is wrong.
        reason: String,
    },
}

//! `metadata.yaml` of a bag directory, version 9 as rosbag2 Jazzy writes it (and read
//! leniently: older versions and rosbags' output parse too).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_norway::Value;

use super::qos::OfferedQos;
use super::BagError;

/// The metadata version rosbag2 Jazzy writes.
pub const METADATA_VERSION: u32 = 9;

/// One topic of a bag with its message count.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicSummary {
    /// Topic name (`/vibration`).
    pub name: String,
    /// Type (`bearing_monitor_msgs/msg/VibrationBatch`).
    pub type_name: String,
    /// Messages on it.
    pub message_count: u64,
    /// The offered QoS (YAML text as stored).
    pub offered_qos_profiles: String,
}

/// What a bag holds: its storage files, time span and topics.
#[derive(Debug, Clone, PartialEq)]
pub struct BagInfo {
    /// The `.mcap` files, relative to the bag folder.
    pub files: Vec<String>,
    /// First message log time [ns since the epoch].
    pub start_ns: u64,
    /// Last minus first log time [ns].
    pub duration_ns: u64,
    /// Messages in all topics.
    pub message_count: u64,
    /// Topics in the order they were added.
    pub topics: Vec<TopicSummary>,
    /// `ros_distro` of the writer (`jazzy`, `rosbags`), empty if not stated.
    pub ros_distro: String,
    /// `custom_data`: free key-value pairs (ours: `bearing`, `source`).
    pub custom_data: BTreeMap<String, String>,
}

#[derive(Debug, Serialize, Deserialize)]
struct Document {
    rosbag2_bagfile_information: Information,
}

#[derive(Debug, Serialize, Deserialize)]
struct Nanoseconds {
    nanoseconds: u64,
}

#[derive(Debug, Serialize, Deserialize)]
struct SinceEpoch {
    nanoseconds_since_epoch: u64,
}

#[derive(Debug, Serialize, Deserialize)]
struct TopicMetadata {
    name: String,
    #[serde(rename = "type")]
    type_name: String,
    serialization_format: String,
    /// A list (version 9) or a YAML string (older versions).
    #[serde(default)]
    offered_qos_profiles: Value,
    #[serde(default)]
    type_description_hash: String,
}

#[derive(Debug, Serialize, Deserialize)]
struct TopicWithCount {
    topic_metadata: TopicMetadata,
    message_count: u64,
}

#[derive(Debug, Serialize, Deserialize)]
struct FileInformation {
    path: String,
    starting_time: SinceEpoch,
    duration: Nanoseconds,
    message_count: u64,
}

#[derive(Debug, Serialize, Deserialize)]
struct Information {
    version: u32,
    storage_identifier: String,
    duration: Nanoseconds,
    starting_time: SinceEpoch,
    message_count: u64,
    topics_with_message_count: Vec<TopicWithCount>,
    #[serde(default)]
    compression_format: String,
    #[serde(default)]
    compression_mode: String,
    relative_file_paths: Vec<String>,
    #[serde(default)]
    files: Vec<FileInformation>,
    #[serde(default)]
    custom_data: Option<BTreeMap<String, String>>,
    #[serde(default)]
    ros_distro: String,
}

impl BagInfo {
    /// The `rosbag2_bagfile_information` document (the body of metadata.yaml and of the
    /// MCAP metadata record), with `qos` for each topic.
    pub(super) fn to_yaml(&self, qos: &[OfferedQos]) -> String {
        let topics = self
            .topics
            .iter()
            .zip(qos)
            .map(|(t, q)| TopicWithCount {
                topic_metadata: TopicMetadata {
                    name: t.name.clone(),
                    type_name: t.type_name.clone(),
                    serialization_format: "cdr".into(),
                    offered_qos_profiles: q.to_metadata_value(),
                    type_description_hash: String::new(),
                },
                message_count: t.message_count,
            })
            .collect();
        let doc = Document {
            rosbag2_bagfile_information: Information {
                version: METADATA_VERSION,
                storage_identifier: "mcap".into(),
                duration: Nanoseconds {
                    nanoseconds: self.duration_ns,
                },
                starting_time: SinceEpoch {
                    nanoseconds_since_epoch: self.start_ns,
                },
                message_count: self.message_count,
                topics_with_message_count: topics,
                compression_format: String::new(),
                compression_mode: String::new(),
                relative_file_paths: self.files.clone(),
                files: self
                    .files
                    .iter()
                    .map(|f| FileInformation {
                        path: f.clone(),
                        starting_time: SinceEpoch {
                            nanoseconds_since_epoch: self.start_ns,
                        },
                        duration: Nanoseconds {
                            nanoseconds: self.duration_ns,
                        },
                        message_count: self.message_count,
                    })
                    .collect(),
                custom_data: (!self.custom_data.is_empty()).then(|| self.custom_data.clone()),
                ros_distro: self.ros_distro.clone(),
            },
        };
        serde_norway::to_string(&doc).unwrap_or_default()
    }

    /// Reads `metadata.yaml`.
    pub fn read(path: &Path) -> Result<BagInfo, BagError> {
        let text = std::fs::read_to_string(path).map_err(|source| BagError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        BagInfo::parse(&text).map_err(|reason| BagError::Metadata {
            path: path.to_path_buf(),
            reason,
        })
    }

    /// Parses a metadata.yaml text.
    pub fn parse(text: &str) -> Result<BagInfo, String> {
        let doc: Document = serde_norway::from_str(text).map_err(|e| e.to_string())?;
        let i = doc.rosbag2_bagfile_information;
        if i.storage_identifier != "mcap" {
            return Err(format!(
                "storage `{}` (only mcap bags are read)",
                i.storage_identifier
            ));
        }
        if !i.compression_mode.is_empty() {
            return Err(format!(
                "compression mode `{}` (file-compressed bags are not read)",
                i.compression_mode
            ));
        }
        let topics = i
            .topics_with_message_count
            .into_iter()
            .map(|t| TopicSummary {
                name: t.topic_metadata.name,
                type_name: t.topic_metadata.type_name,
                message_count: t.message_count,
                offered_qos_profiles: match t.topic_metadata.offered_qos_profiles {
                    Value::String(s) => s,
                    Value::Null => String::new(),
                    other => serde_norway::to_string(&other).unwrap_or_default(),
                },
            })
            .collect();
        Ok(BagInfo {
            files: i.relative_file_paths,
            start_ns: i.starting_time.nanoseconds_since_epoch,
            duration_ns: i.duration.nanoseconds,
            message_count: i.message_count,
            topics,
            ros_distro: i.ros_distro,
            custom_data: i.custom_data.unwrap_or_default(),
        })
    }
}

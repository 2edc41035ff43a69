//! Writing a rosbag2 MCAP bag directory.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::metadata::{BagInfo, TopicSummary};
use super::{cdr, full_definition, BagError, OfferedQos};
use crate::ros::messages::RosMessage;

/// The `library` string of the MCAP header.
const LIBRARY: &str = concat!(
    "bearing_monitor ",
    env!("CARGO_PKG_VERSION"),
    " (mcap crate)"
);

struct Topic {
    summary: TopicSummary,
    qos: OfferedQos,
    channel_id: u16,
}

/// A bag being written: add topics, write messages (any time order), then
/// [`finish`](BagWriter::finish), which writes the MCAP summary and `metadata.yaml`.
pub struct BagWriter {
    dir: PathBuf,
    file_name: String,
    mcap: mcap::Writer<BufWriter<File>>,
    topics: Vec<Topic>,
    schemas: BTreeMap<String, u16>,
    sequence: u32,
    span_ns: Option<(u64, u64)>,
    custom_data: BTreeMap<String, String>,
}

impl BagWriter {
    /// Starts a bag in the folder `dir` (created; an existing non-empty folder is refused,
    /// as `ros2 bag record` does). The storage file is `<folder name>_0.mcap`.
    pub fn create(dir: &Path) -> Result<BagWriter, BagError> {
        let io = |source| BagError::Io {
            path: dir.to_path_buf(),
            source,
        };
        if dir.exists() {
            if std::fs::read_dir(dir).map_err(io)?.next().is_some() {
                return Err(BagError::OutputExists(dir.to_path_buf()));
            }
        } else {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
        let stem = dir
            .file_name()
            .and_then(|s| s.to_str())
            .filter(|s| !s.is_empty())
            .unwrap_or("bag");
        let file_name = format!("{stem}_0.mcap");
        let path = dir.join(&file_name);
        let file = File::create(&path).map_err(|source| BagError::Io {
            path: path.clone(),
            source,
        })?;
        let mcap = mcap::WriteOptions::new()
            .profile("ros2")
            .library(LIBRARY)
            .compression(Some(mcap::Compression::Zstd))
            .create(BufWriter::new(file))
            .map_err(|source| BagError::Mcap { path, source })?;
        Ok(BagWriter {
            dir: dir.to_path_buf(),
            file_name,
            mcap,
            topics: Vec::new(),
            schemas: BTreeMap::new(),
            sequence: 0,
            span_ns: None,
            custom_data: BTreeMap::new(),
        })
    }

    fn mcap_error(&self, source: mcap::McapError) -> BagError {
        BagError::Mcap {
            path: self.dir.join(&self.file_name),
            source,
        }
    }

    /// Adds `topic` (absolute, `/vibration`) of the message type `M`, offered with `qos`.
    /// Adding the same topic and type again is a no-op.
    pub fn add_topic<M: RosMessage>(
        &mut self,
        topic: &str,
        qos: OfferedQos,
    ) -> Result<(), BagError> {
        self.add_topic_named(topic, &format!("{}/msg/{}", M::PACKAGE, M::NAME), qos)
    }

    /// Adds `topic` of the type named `type_name` (`pkg/msg/Name`, one of ours).
    pub fn add_topic_named(
        &mut self,
        topic: &str,
        type_name: &str,
        qos: OfferedQos,
    ) -> Result<(), BagError> {
        if let Some(t) = self.topics.iter().find(|t| t.summary.name == topic) {
            return if t.summary.type_name == type_name {
                Ok(())
            } else {
                Err(BagError::Topic {
                    topic: topic.into(),
                    reason: format!("already added as {}", t.summary.type_name),
                })
            };
        }
        let schema_id = match self.schemas.get(type_name) {
            Some(id) => *id,
            None => {
                let text = full_definition(type_name)?;
                let id = self
                    .mcap
                    .add_schema(type_name, "ros2msg", text.as_bytes())
                    .map_err(|e| self.mcap_error(e))?;
                self.schemas.insert(type_name.to_string(), id);
                id
            }
        };
        let yaml = qos.to_yaml();
        let metadata = BTreeMap::from([("offered_qos_profiles".to_string(), yaml.clone())]);
        let channel_id = self
            .mcap
            .add_channel(schema_id, topic, "cdr", &metadata)
            .map_err(|e| self.mcap_error(e))?;
        self.topics.push(Topic {
            summary: TopicSummary {
                name: topic.to_string(),
                type_name: type_name.to_string(),
                message_count: 0,
                offered_qos_profiles: yaml,
            },
            qos,
            channel_id,
        });
        Ok(())
    }

    /// Sets a `custom_data` entry of metadata.yaml.
    pub fn set_custom_data(&mut self, key: &str, value: &str) {
        self.custom_data.insert(key.to_string(), value.to_string());
    }

    /// Writes `msg` on `topic` (added before) with log and publish time `time_ns`
    /// [ns since the epoch; use the message's stamp].
    pub fn write<M: Serialize>(
        &mut self,
        topic: &str,
        time_ns: u64,
        msg: &M,
    ) -> Result<(), BagError> {
        let data = cdr::encode(msg).map_err(|reason| BagError::Cdr {
            topic: topic.into(),
            reason,
        })?;
        self.write_serialized(topic, time_ns, time_ns, &data)
    }

    /// Writes an already serialized message (CDR with its encapsulation header).
    pub fn write_serialized(
        &mut self,
        topic: &str,
        log_time_ns: u64,
        publish_time_ns: u64,
        data: &[u8],
    ) -> Result<(), BagError> {
        let Some(k) = self.topics.iter().position(|t| t.summary.name == topic) else {
            return Err(BagError::Topic {
                topic: topic.into(),
                reason: "not added to the bag".into(),
            });
        };
        let header = mcap::records::MessageHeader {
            channel_id: self.topics[k].channel_id,
            sequence: self.sequence,
            log_time: log_time_ns,
            publish_time: publish_time_ns,
        };
        self.mcap
            .write_to_known_channel(&header, data)
            .map_err(|e| self.mcap_error(e))?;
        self.sequence = self.sequence.wrapping_add(1);
        self.topics[k].summary.message_count += 1;
        self.span_ns = Some(match self.span_ns {
            None => (log_time_ns, log_time_ns),
            Some((a, b)) => (a.min(log_time_ns), b.max(log_time_ns)),
        });
        Ok(())
    }

    /// Closes the MCAP file (summary, indexes, the `rosbag2` metadata record) and writes
    /// `metadata.yaml`; returns what the bag holds.
    pub fn finish(mut self) -> Result<BagInfo, BagError> {
        let (start_ns, end_ns) = self.span_ns.unwrap_or((0, 0));
        let info = BagInfo {
            files: vec![self.file_name.clone()],
            start_ns,
            duration_ns: end_ns - start_ns,
            message_count: self.topics.iter().map(|t| t.summary.message_count).sum(),
            topics: self.topics.iter().map(|t| t.summary.clone()).collect(),
            ros_distro: "jazzy".into(),
            custom_data: std::mem::take(&mut self.custom_data),
        };
        let qos: Vec<OfferedQos> = self.topics.iter().map(|t| t.qos).collect();
        let document = info.to_yaml(&qos);
        let body = document
            .split_once('\n')
            .map(|(_, rest)| unindent(rest))
            .unwrap_or_default();
        let record = mcap::records::Metadata {
            name: "rosbag2".into(),
            metadata: BTreeMap::from([("serialized_metadata".to_string(), body)]),
        };
        self.mcap
            .write_metadata(&record)
            .map_err(|e| self.mcap_error(e))?;
        self.mcap.finish().map_err(|e| self.mcap_error(e))?;
        let path = self.dir.join("metadata.yaml");
        std::fs::write(&path, document).map_err(|source| BagError::Io { path, source })?;
        Ok(info)
    }
}

/// The body of `rosbag2_bagfile_information:` without its two-space indent.
fn unindent(text: &str) -> String {
    text.lines()
        .map(|l| l.strip_prefix("  ").unwrap_or(l))
        .collect::<Vec<_>>()
        .join("\n")
}

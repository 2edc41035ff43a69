//! Reading a rosbag2 MCAP bag (a bag folder or one `.mcap` file) into memory, messages in
//! log-time order.

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

use super::metadata::BagInfo;
use super::{cdr, BagError, OfferedQos};

/// Most a record may expand by compression, relative to the file size.
const RECORD_EXPANSION: usize = 64;
/// Record length limit for small files [bytes].
const MIN_RECORD_LIMIT: usize = 64 << 20;
/// Record length limit for any file [bytes]: no message of ours comes near it.
const MAX_RECORD_LIMIT: usize = 1 << 30;

/// A topic of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct BagTopic {
    /// Topic name (`/vibration`).
    pub name: String,
    /// Type (`bearing_monitor_msgs/msg/VibrationBatch`), the schema name.
    pub type_name: String,
    /// Schema encoding (`ros2msg`, `ros2idl`, empty when schemaless).
    pub definition_encoding: String,
    /// The full message definition stored with the schema.
    pub definition: String,
    /// Message encoding (`cdr`).
    pub message_encoding: String,
    /// The `offered_qos_profiles` YAML of the channel.
    pub offered_qos_yaml: String,
    /// Messages on the topic.
    pub message_count: u64,
}

impl BagTopic {
    /// The offered QoS profiles (the first is the one to replay with); unreadable YAML
    /// gives none.
    pub fn offered_qos(&self) -> Vec<OfferedQos> {
        OfferedQos::parse_yaml(&self.offered_qos_yaml).unwrap_or_default()
    }
}

/// One message of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct BagMessage {
    /// Index of its topic in [`Bag::topics`].
    pub topic: usize,
    /// Log time [ns since the epoch].
    pub log_time_ns: u64,
    /// Publish time [ns since the epoch].
    pub publish_time_ns: u64,
    /// The serialized message (encapsulation header + CDR).
    pub data: Vec<u8>,
}

/// A bag read into memory.
#[derive(Debug, Clone)]
pub struct Bag {
    /// metadata.yaml, when the bag folder has one.
    pub info: Option<BagInfo>,
    /// Topics in order of first appearance.
    pub topics: Vec<BagTopic>,
    /// Messages sorted by log time (stable: equal times keep file order).
    pub messages: Vec<BagMessage>,
}

impl Bag {
    /// Reads the bag at `path`: a bag folder (its `metadata.yaml` lists the storage
    /// files; without one, every `.mcap` file in it) or a single `.mcap` file.
    pub fn open(path: &Path) -> Result<Bag, BagError> {
        let io = |source| BagError::Io {
            path: path.to_path_buf(),
            source,
        };
        let (info, files) = if path.is_dir() {
            let meta = path.join("metadata.yaml");
            if meta.exists() {
                let info = BagInfo::read(&meta)?;
                let files: Vec<PathBuf> = info.files.iter().map(|f| path.join(f)).collect();
                (Some(info), files)
            } else {
                let mut files: Vec<PathBuf> = std::fs::read_dir(path)
                    .map_err(io)?
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "mcap"))
                    .collect();
                files.sort();
                (None, files)
            }
        } else {
            (None, vec![path.to_path_buf()])
        };
        if files.is_empty() {
            return Err(BagError::NoStorage(path.to_path_buf()));
        }
        let mut bag = Bag {
            info,
            topics: Vec::new(),
            messages: Vec::new(),
        };
        for file in &files {
            let bytes = std::fs::read(file).map_err(|source| BagError::Io {
                path: file.clone(),
                source,
            })?;
            bag.read_mcap(&bytes).map_err(|source| BagError::Mcap {
                path: file.clone(),
                source,
            })?;
        }
        bag.messages.sort_by_key(|m| m.log_time_ns);
        Ok(bag)
    }

    /// Reads the messages of one MCAP file held in memory.
    pub fn from_mcap_bytes(bytes: &[u8]) -> Result<Bag, mcap::McapError> {
        let mut bag = Bag {
            info: None,
            topics: Vec::new(),
            messages: Vec::new(),
        };
        bag.read_mcap(bytes)?;
        bag.messages.sort_by_key(|m| m.log_time_ns);
        Ok(bag)
    }

    /// Reads the data section of one MCAP file. mcap's `MessageStream` puts no bound on a
    /// record's length inside a chunk (a garbled length panics with "capacity overflow"),
    /// so the records are read here with the sans-io reader and a length limit.
    fn read_mcap(&mut self, bytes: &[u8]) -> Result<(), mcap::McapError> {
        use mcap::records::Record;
        use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
        let limit = bytes
            .len()
            .saturating_mul(RECORD_EXPANSION)
            .clamp(MIN_RECORD_LIMIT, MAX_RECORD_LIMIT);
        let mut reader = LinearReader::new_with_options(
            LinearReaderOptions::default()
                .with_record_length_limit(limit)
                .with_validate_chunk_crcs(true),
        );
        let mut channels = mcap::read::ChannelAccumulator::default();
        let mut rest = bytes;
        while let Some(event) = reader.next_event() {
            let (opcode, data) = match event? {
                LinearReadEvent::ReadRequest(need) => {
                    let n = need.min(rest.len());
                    reader.insert(n).copy_from_slice(&rest[..n]);
                    reader.notify_read(n);
                    rest = &rest[n..];
                    continue;
                }
                LinearReadEvent::Record { opcode, data } => (opcode, data),
            };
            match mcap::parse_record(opcode, data)? {
                Record::Schema { header, data } => {
                    channels.add_schema(header, std::borrow::Cow::Owned(data.into_owned()))?;
                }
                Record::Channel(c) => channels.add_channel(c)?,
                Record::Message { header, data } => {
                    let channel =
                        channels
                            .get(header.channel_id)
                            .ok_or(mcap::McapError::UnknownChannel(
                                header.sequence,
                                header.channel_id,
                            ))?;
                    let topic = self.topic_index(&channel);
                    if let Some(t) = self.topics.get_mut(topic) {
                        t.message_count += 1;
                    }
                    self.messages.push(BagMessage {
                        topic,
                        log_time_ns: header.log_time,
                        publish_time_ns: header.publish_time,
                        data: data.into_owned(),
                    });
                }
                // the summary after it repeats what the data section said
                Record::DataEnd(_) => break,
                _ => {}
            }
        }
        Ok(())
    }

    fn topic_index(&mut self, channel: &mcap::Channel) -> usize {
        let (type_name, encoding, definition) = match &channel.schema {
            Some(s) => (
                s.name.clone(),
                s.encoding.clone(),
                String::from_utf8_lossy(&s.data).into_owned(),
            ),
            None => Default::default(),
        };
        if let Some(k) = self
            .topics
            .iter()
            .position(|t| t.name == channel.topic && t.type_name == type_name)
        {
            return k;
        }
        self.topics.push(BagTopic {
            name: channel.topic.clone(),
            type_name,
            definition_encoding: encoding,
            definition,
            message_encoding: channel.message_encoding.clone(),
            offered_qos_yaml: channel
                .metadata
                .get("offered_qos_profiles")
                .cloned()
                .unwrap_or_default(),
            message_count: 0,
        });
        self.topics.len() - 1
    }

    /// The index of `topic` in [`Bag::topics`].
    pub fn topic(&self, name: &str) -> Option<usize> {
        self.topics.iter().position(|t| t.name == name)
    }

    /// The messages on `topic` in log-time order.
    pub fn messages_on<'a>(&'a self, topic: &str) -> impl Iterator<Item = &'a BagMessage> + 'a {
        let k = self.topic(topic);
        self.messages.iter().filter(move |m| Some(m.topic) == k)
    }

    /// `m` decoded as `M`; an error names the topic.
    pub fn decode<M: DeserializeOwned>(&self, m: &BagMessage) -> Result<M, BagError> {
        let topic = self
            .topics
            .get(m.topic)
            .map(|t| t.name.clone())
            .unwrap_or_default();
        if let Some(t) = self.topics.get(m.topic) {
            if t.message_encoding != "cdr" {
                return Err(BagError::Cdr {
                    topic,
                    reason: format!("message encoding `{}`, not cdr", t.message_encoding),
                });
            }
        }
        cdr::decode(&m.data).map_err(|reason| BagError::Cdr { topic, reason })
    }
}

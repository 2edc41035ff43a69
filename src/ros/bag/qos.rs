//! `offered_qos_profiles`: the QoS a topic was published with, as rosbag2 Jazzy writes it
//! (a YAML list with names: `history: keep_last`, `reliability: best_effort`, ...), and
//! read back in either the Jazzy form or the older numeric one (`history: 1`).

use ros2_client::qos::{Durability, History, Reliability};
use ros2_client::QosProfile;
use serde::{Deserialize, Serialize};

use crate::ros::qos;

/// rmw's "infinite" duration as rosbag2 writes it.
const INFINITE: QosTime = QosTime {
    sec: 9_223_372_036,
    nsec: 854_775_807,
};

/// The QoS a topic was offered with (the parts the monitor's topics use).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OfferedQos {
    /// Reliable (else best effort).
    pub reliable: bool,
    /// Transient local (else volatile).
    pub transient_local: bool,
    /// Keep-last depth (0: keep all).
    pub depth: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
struct QosTime {
    sec: i64,
    nsec: i64,
}

/// A name (`keep_last`) or a number (`1`), as different rosbag2 versions write.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum Policy {
    Name(String),
    Number(i64),
}

impl Policy {
    fn is(&self, name: &str, number: i64) -> bool {
        match self {
            Policy::Name(n) => n.eq_ignore_ascii_case(name),
            Policy::Number(k) => *k == number,
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
struct QosEntry {
    history: Policy,
    depth: usize,
    reliability: Policy,
    durability: Policy,
    deadline: QosTime,
    lifespan: QosTime,
    liveliness: Policy,
    liveliness_lease_duration: QosTime,
    avoid_ros_namespace_conventions: bool,
}

impl OfferedQos {
    /// REP-2003 sensor data (vibration, shaft speed).
    pub fn sensor_data() -> OfferedQos {
        OfferedQos::from_profile(&qos::sensor_data())
    }

    /// Reliable, keep last 10 (the monitor's outputs, /diagnostics).
    pub fn reliable() -> OfferedQos {
        OfferedQos::from_profile(&qos::reliable(qos::DEFAULT_DEPTH))
    }

    /// The offered part of a ros2-client profile.
    pub fn from_profile(p: &QosProfile) -> OfferedQos {
        OfferedQos {
            reliable: matches!(p.reliability, Reliability::Reliable { .. }),
            transient_local: !matches!(p.durability, Durability::Volatile),
            depth: match p.history {
                History::KeepLast { depth } => depth,
                History::KeepAll => 0,
            },
        }
    }

    /// The ros2-client profile to publish with (replay keeps the recorded QoS).
    pub fn profile(&self) -> QosProfile {
        let base = if self.reliable {
            qos::reliable(self.depth.max(1))
        } else {
            qos::sensor_data()
        };
        let history = if self.depth == 0 {
            History::KeepAll
        } else {
            History::KeepLast { depth: self.depth }
        };
        let durability = if self.transient_local {
            Durability::TransientLocal
        } else {
            Durability::Volatile
        };
        base.history(history).durability(durability)
    }

    /// The `offered_qos_profiles` YAML of a topic with this one profile.
    pub fn to_yaml(&self) -> String {
        serde_norway::to_string(&[self.entry()]).unwrap_or_default()
    }

    /// The profiles in an `offered_qos_profiles` YAML text (empty text: none).
    pub fn parse_yaml(text: &str) -> Result<Vec<OfferedQos>, String> {
        if text.trim().is_empty() {
            return Ok(Vec::new());
        }
        let entries: Vec<QosEntry> = serde_norway::from_str(text).map_err(|e| e.to_string())?;
        Ok(entries.iter().map(OfferedQos::from_entry).collect())
    }

    fn entry(&self) -> QosEntry {
        let name = |s: &str| Policy::Name(s.to_string());
        QosEntry {
            history: name(if self.depth == 0 {
                "keep_all"
            } else {
                "keep_last"
            }),
            depth: self.depth,
            reliability: name(if self.reliable {
                "reliable"
            } else {
                "best_effort"
            }),
            durability: name(if self.transient_local {
                "transient_local"
            } else {
                "volatile"
            }),
            deadline: INFINITE,
            lifespan: INFINITE,
            liveliness: name("automatic"),
            liveliness_lease_duration: INFINITE,
            avoid_ros_namespace_conventions: false,
        }
    }

    fn from_entry(e: &QosEntry) -> OfferedQos {
        OfferedQos {
            // rmw numbering: reliability 1 reliable, 2 best effort; durability 1
            // transient local, 2 volatile; history 1 keep last, 2 keep all
            reliable: e.reliability.is("reliable", 1),
            transient_local: e.durability.is("transient_local", 1),
            depth: if e.history.is("keep_all", 2) {
                0
            } else {
                e.depth
            },
        }
    }

    pub(super) fn to_metadata_value(self) -> serde_norway::Value {
        serde_norway::to_value([self.entry()]).unwrap_or(serde_norway::Value::Null)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jazzy_and_numeric_forms_read_back() {
        let s = OfferedQos::sensor_data();
        assert_eq!((s.reliable, s.transient_local, s.depth), (false, false, 5));
        let yaml = s.to_yaml();
        assert!(yaml.contains("reliability: best_effort"), "{yaml}");
        assert!(yaml.contains("history: keep_last"), "{yaml}");
        assert!(yaml.contains("sec: 9223372036"), "{yaml}");
        assert_eq!(OfferedQos::parse_yaml(&yaml).unwrap(), vec![s]);
        let humble = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false";
        let r = OfferedQos::parse_yaml(humble).unwrap();
        assert_eq!(
            (r[0].reliable, r[0].transient_local, r[0].depth),
            (true, false, 0)
        );
        assert!(OfferedQos::parse_yaml("- history: [").is_err());
        assert_eq!(OfferedQos::parse_yaml("").unwrap(), vec![]);
    }
}

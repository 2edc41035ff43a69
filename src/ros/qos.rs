//! Quality-of-service profiles of the bearing_monitor topics, as ros2-client
//! [`QosProfile`]s.
//!
//! rmw_fastrtps matches a writer and a reader only when the writer offers at least what
//! the reader requests: a best-effort writer delivers nothing to a reliable reader (rclpy's
//! default). So high-rate streams use [`sensor_data`] on both sides (rclpy:
//! `qos_profile_sensor_data`), and everything a default rclpy subscriber must receive
//! (diagnoses, /diagnostics, parameter events) uses [`reliable`].

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::QosProfile;

/// History depth of the REP-2003 sensor-data profile.
pub const SENSOR_DATA_DEPTH: usize = 5;

/// History depth of rclpy's default profile (`QoSProfile(depth=10)`).
pub const DEFAULT_DEPTH: usize = 10;

/// REP-2003 sensor data: best effort, keep last 5, volatile (rclpy's
/// `qos_profile_sensor_data`). For vibration batches and shaft speed.
pub fn sensor_data() -> QosProfile {
    best_effort(SENSOR_DATA_DEPTH)
}

/// Best effort, keep last `depth`, volatile: the sensor-data profile with a deeper
/// history. History depth is local to a reader (it does not take part in matching), and
/// a no-key topic is one instance: a reader of `n` channels on one topic that arrive
/// together needs `depth >= n`, or all but the last `depth` of each burst are lost.
pub fn best_effort(depth: usize) -> QosProfile {
    QosProfile::subscription_default()
        .reliability_best_effort()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// Reliable, keep last `depth`, volatile: rclpy's default profile for `depth` = 10.
/// A writer waits up to 100 ms for send-window space before `publish` fails.
pub fn reliable(depth: usize) -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth })
}

/// The profile of /diagnostics (diagnostic_updater publishes reliable, depth 10).
pub fn diagnostics() -> QosProfile {
    reliable(DEFAULT_DEPTH)
}

/// The profile of /clock (rclcpp's `ClockQoS`): best effort, keep last 1, volatile.
pub fn clock() -> QosProfile {
    QosProfile::subscription_default()
        .reliability_best_effort()
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 1 })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ros2_client::qos::Reliability;

    #[test]
    fn sensor_data_is_rep_2003() {
        let q = sensor_data();
        assert_eq!(q.reliability, Reliability::BestEffort);
        assert_eq!(q.durability, Durability::Volatile);
        assert_eq!(q.history, History::KeepLast { depth: 5 });
    }

    #[test]
    fn reliable_keeps_the_requested_depth() {
        let q = reliable(7);
        assert!(matches!(q.reliability, Reliability::Reliable { .. }));
        assert_eq!(q.durability, Durability::Volatile);
        assert_eq!(q.history, History::KeepLast { depth: 7 });
        assert_eq!(diagnostics().history, History::KeepLast { depth: 10 });
    }
}

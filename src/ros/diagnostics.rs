//! Building diagnostic_msgs messages for /diagnostics (what `diagnostic_updater` and the
//! `rqt_robot_monitor` / `diagnostic_aggregator` tools read).

use super::messages::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use super::messages::std_msgs::Header;

/// The topic diagnostic tools subscribe to.
pub const DIAGNOSTICS_TOPIC: &str = "/diagnostics";

impl DiagnosticStatus {
    /// A status of `level` (`DiagnosticStatus::OK`, `WARN`, `ERROR`, `STALE`) for the
    /// component `name` (by convention `<node>: <component>`).
    pub fn new(level: u8, name: &str, message: &str, hardware_id: &str) -> Self {
        Self {
            level,
            name: name.to_string(),
            message: message.to_string(),
            hardware_id: hardware_id.to_string(),
            values: Vec::new(),
        }
    }

    /// Adds the key-value pair `key` = `value` (shown in the diagnostic tools' detail view).
    #[must_use]
    pub fn with_value(mut self, key: &str, value: impl ToString) -> Self {
        self.values.push(KeyValue {
            key: key.to_string(),
            value: value.to_string(),
        });
        self
    }

    /// The value of `key`, if present.
    pub fn value(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|kv| kv.key == key)
            .map(|kv| kv.value.as_str())
    }
}

impl DiagnosticArray {
    /// An array of `status` under `header`.
    pub fn new(header: Header, status: Vec<DiagnosticStatus>) -> Self {
        Self { header, status }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn status_with_values() {
        let s = DiagnosticStatus::new(
            DiagnosticStatus::WARN,
            "monitor: de",
            "inner race",
            "SKF-6205",
        )
        .with_value("shaft_rpm", 1797.5)
        .with_value("fault", "inner_race");
        assert_eq!(s.level, 1);
        assert_eq!(s.value("shaft_rpm"), Some("1797.5"));
        assert_eq!(s.value("missing"), None);
        let a = DiagnosticArray::new(Header::default(), vec![s]);
        assert_eq!(a.status.len(), 1);
    }
}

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

/// Failed analyses in a row from which a channel's level is ERROR: the monitor cannot
/// analyse this input (a single failure among good hops is a WARN).
pub const FAILURES_IN_A_ROW_ERROR: u64 = 3;

/// The hop analyses of one channel that failed, for its /diagnostics status: a monitor
/// that cannot analyse is not OK.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AnalysisFailures {
    /// Hops whose analysis failed, in all (`failed_hops`).
    pub total: u64,
    /// Failures since the last hop that was analysed.
    pub in_a_row: u64,
    /// Time [s] and error of the latest failure.
    pub last: Option<(f64, String)>,
}

impl AnalysisFailures {
    /// A hop's analysis failed at `now_s` with `error`.
    pub fn record(&mut self, now_s: f64, error: String) {
        self.total += 1;
        self.in_a_row += 1;
        self.last = Some((now_s, error));
    }

    /// A hop was analysed.
    pub fn succeeded(&mut self) {
        self.in_a_row = 0;
    }

    /// The level floor and the message part at `now_s`: ERROR after
    /// [`FAILURES_IN_A_ROW_ERROR`] failures in a row, WARN while the latest failure is
    /// younger than `hold_s` [s] or the latest hop failed; `None` otherwise.
    pub fn status(&self, now_s: f64, hold_s: f64) -> Option<(u8, String)> {
        let (at_s, error) = self.last.as_ref()?;
        let age_s = (now_s - at_s).max(0.0);
        let level = if self.in_a_row >= FAILURES_IN_A_ROW_ERROR {
            DiagnosticStatus::ERROR
        } else if self.in_a_row > 0 || age_s < hold_s {
            DiagnosticStatus::WARN
        } else {
            return None;
        };
        let word = if self.total == 1 {
            "analysis"
        } else {
            "analyses"
        };
        Some((
            level,
            format!(
                "{} hop {word} failed ({} in a row; last {age_s:.1} s ago: {error})",
                self.total, self.in_a_row
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_analyses_raise_the_level_and_name_the_error() {
        let mut f = AnalysisFailures::default();
        assert_eq!(f.status(0.0, 10.0), None);
        f.record(1.0, "frequency band [1, 2] Hz is empty".into());
        let (level, message) = f.status(1.5, 10.0).unwrap();
        assert_eq!(level, DiagnosticStatus::WARN);
        assert!(message.contains("1 hop analysis failed"), "{message}");
        assert!(
            message.contains("frequency band [1, 2] Hz is empty"),
            "{message}"
        );
        f.succeeded();
        assert_eq!(f.status(5.0, 10.0).unwrap().0, DiagnosticStatus::WARN);
        assert_eq!(f.status(11.5, 10.0), None, "an old failure among good hops");
        for t in [20.0, 20.5, 21.0] {
            f.record(t, "sample rate too low".into());
        }
        let (level, message) = f.status(21.0, 10.0).unwrap();
        assert_eq!(level, DiagnosticStatus::ERROR);
        assert!(
            message.starts_with("4 hop analyses failed (3 in a row"),
            "{message}"
        );
        assert_eq!(f.total, 4);
    }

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

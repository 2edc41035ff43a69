//! The hop analyses of a channel that failed, for its /diagnostics status: a monitor
//! that cannot analyse is not OK.

use super::ProblemLevel;

/// Failed analyses in a row from which a channel's level is ERROR: the monitor cannot
/// analyse this input (a single failure among good hops is a WARN).
pub const FAILURES_IN_A_ROW_ERROR: u64 = 3;

/// The hop analyses of one channel that failed (counted, named and levelled in its
/// /diagnostics status).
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
    pub fn status(&self, now_s: f64, hold_s: f64) -> Option<(ProblemLevel, String)> {
        let (at_s, error) = self.last.as_ref()?;
        let age_s = (now_s - at_s).max(0.0);
        let level = if self.in_a_row >= FAILURES_IN_A_ROW_ERROR {
            ProblemLevel::Error
        } else if self.in_a_row > 0 || age_s < hold_s {
            ProblemLevel::Warn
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
        assert_eq!(level, ProblemLevel::Warn);
        assert!(message.contains("1 hop analysis failed"), "{message}");
        assert!(
            message.contains("frequency band [1, 2] Hz is empty"),
            "{message}"
        );
        f.succeeded();
        assert_eq!(f.status(5.0, 10.0).unwrap().0, ProblemLevel::Warn);
        assert_eq!(f.status(11.5, 10.0), None, "an old failure among good hops");
        for t in [20.0, 20.5, 21.0] {
            f.record(t, "sample rate too low".into());
        }
        let (level, message) = f.status(21.0, 10.0).unwrap();
        assert_eq!(level, ProblemLevel::Error);
        assert!(
            message.starts_with("4 hop analyses failed (3 in a row"),
            "{message}"
        );
        assert_eq!(f.total, 4);
    }
}

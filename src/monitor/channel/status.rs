//! The /diagnostics view of one channel: its [`ChannelStatus`] (level, message, the
//! latched and accumulated verdicts, evidence, speed and input-quality key values; the
//! node sends it as a DiagnosticStatus) and its hop-latency figures.

use super::Channel;
use crate::diagnosis::Level;
use crate::monitor::{InputQuality, ProblemLevel, TrendFeed};
use crate::trend::AlarmStage;

/// Problems younger than this show in a channel's /diagnostics message and level [s]
/// (older ones stay in the `input_*` counters).
pub const PROBLEM_HOLD_S: f64 = 10.0;

/// A status level, in the order of diagnostic_msgs/DiagnosticStatus (OK < WARN < ERROR
/// < STALE): a floor raises a level with `max`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum StatusLevel {
    Ok,
    Warn,
    Error,
    /// An input stopped.
    Stale,
}

impl From<Level> for StatusLevel {
    fn from(l: Level) -> StatusLevel {
        match l {
            Level::Ok => StatusLevel::Ok,
            Level::Warn => StatusLevel::Warn,
            Level::Error => StatusLevel::Error,
        }
    }
}

impl From<ProblemLevel> for StatusLevel {
    fn from(l: ProblemLevel) -> StatusLevel {
        match l {
            ProblemLevel::Warn => StatusLevel::Warn,
            ProblemLevel::Error => StatusLevel::Error,
        }
    }
}

/// One channel's /diagnostics status (a DiagnosticStatus's fields).
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelStatus {
    pub level: StatusLevel,
    /// The component's name (`<node>: <bearing>`; the node renames it per channel).
    pub name: String,
    pub message: String,
    /// The channel's frame_id.
    pub hardware_id: String,
    /// Key values, in order.
    pub values: Vec<(String, String)>,
}

impl ChannelStatus {
    /// A status of `level` for the component `name`.
    pub fn new(level: StatusLevel, name: &str, message: &str, hardware_id: &str) -> Self {
        ChannelStatus {
            level,
            name: name.to_string(),
            message: message.to_string(),
            hardware_id: hardware_id.to_string(),
            values: Vec::new(),
        }
    }

    /// Adds the key-value pair `key` = `value`.
    #[must_use]
    pub fn with_value(mut self, key: &str, value: impl ToString) -> Self {
        self.values.push((key.to_string(), value.to_string()));
        self
    }

    /// The value of `key`, if present.
    pub fn value(&self, key: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }
}

impl Channel {
    /// p50 / p99 / max hop latency [ms].
    pub fn latency_figures(&self) -> Option<(f64, f64, f64)> {
        let mut v = self.latencies_ms.clone();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
        Some((at(0.5), at(0.99), at(1.0)))
    }

    /// The /diagnostics status of this channel at `now_s`: STALE when an input stopped;
    /// input problems of the last [`PROBLEM_HOLD_S`] (this channel's and the node's
    /// `shared` ones) raise the level to WARN / ERROR and lead the message.
    pub fn status(
        &self,
        name: &str,
        stale: Option<&str>,
        shared: &InputQuality,
        now_s: f64,
    ) -> ChannelStatus {
        let mut quality = self.quality.clone();
        quality.merge(shared);
        let (level, message) = match (stale, &self.last) {
            (Some(why), _) => (StatusLevel::Stale, why.to_string()),
            (None, None) => (StatusLevel::Ok, "waiting for the first full window".into()),
            (None, Some(r)) => (StatusLevel::from(r.level), r.message.clone()),
        };
        let (level, message) = match quality.recent(now_s, PROBLEM_HOLD_S) {
            Some((worst, problems)) => {
                let floor = StatusLevel::from(worst);
                let level = if level == StatusLevel::Stale {
                    level
                } else {
                    level.max(floor)
                };
                (level, format!("input problems: {problems} | {message}"))
            }
            None => (level, message),
        };
        let (level, message) = match self.failures.status(now_s, PROBLEM_HOLD_S) {
            Some((floor, failed)) if level != StatusLevel::Stale => {
                (level.max(floor.into()), format!("{failed} | {message}"))
            }
            _ => (level, message),
        };
        let (level, message) = match self.trend.as_ref().map(|t| t.stage()) {
            Some(AlarmStage::Alert) if level != StatusLevel::Stale => (
                level.max(StatusLevel::Warn),
                format!("trend: alert (a significant change from the baseline) | {message}"),
            ),
            Some(AlarmStage::Danger) if level != StatusLevel::Stale => (
                level.max(StatusLevel::Error),
                format!("trend: danger (failure is near) | {message}"),
            ),
            _ => (level, message),
        };
        let r = self.last.as_ref();
        let mut s = ChannelStatus::new(level, name, &message, &self.frame_id)
            .with_value("fault", r.map_or("none", |r| r.fault))
            .with_value("evidence_fault", r.map_or("none", |r| r.evidence_fault))
            .with_value(
                "confidence",
                format!("{:.3}", r.map_or(0.0, |r| r.confidence)),
            )
            .with_value("severity", format!("{:.3}", r.map_or(0.0, |r| r.severity)))
            .with_value("shaft_rpm", format!("{:.1}", r.map_or(0.0, |r| r.rpm)))
            .with_value(
                "expected_bpfi_hz",
                format!("{:.3}", r.map_or(0.0, |r| r.bpfi_hz)),
            )
            .with_value("model_prediction", r.is_some_and(|r| r.model_used))
            .with_value("window_s", format!("{:.2}", self.window_s))
            .with_value(
                "evidence_averages",
                format!("{:.1}", r.map_or(0.0, |r| r.averages)),
            )
            .with_value(
                "evidence_age_s",
                format!("{:.1}", r.map_or(0.0, |r| r.evidence_age_s)),
            )
            .with_value("long_block_fault", r.map_or("none", |r| r.long_block_fault))
            .with_value(
                "long_block_s",
                format!("{:.1}", r.map_or(0.0, |r| r.long_block_s)),
            )
            .with_value("evidence_restarts", self.evidence_restarts)
            .with_value("hops", self.hops)
            .with_value("failed_hops", self.failures.total);
        if let Some(why) = &self.last_restart {
            s = s.with_value("evidence_last_restart", why);
        }
        if let Some((p50, p99, max)) = self.latency_figures() {
            s = s
                .with_value("hop_latency_p50_ms", format!("{p50:.2}"))
                .with_value("hop_latency_p99_ms", format!("{p99:.2}"))
                .with_value("hop_latency_max_ms", format!("{max:.2}"));
        }
        if let Some(e) = &self.last_error {
            s = s.with_value("last_error", e);
        }
        if let Some(t) = &self.trend {
            s = trend_values(s, t);
        }
        for (key, value) in self.speed.key_values() {
            s = s.with_value(key, value);
        }
        for (key, value) in quality.key_values() {
            s = s.with_value(&key, value);
        }
        s
    }
}

/// The trend's key values: `trend_stage` (ok / alert / danger, latched), the newest
/// point's `trend_health_index`, `trend_rul_s` with `trend_rul_low_s` / `trend_rul_high_s`
/// (s; "nan" where not known), `trend_baseline` (learning n/N points, learned, frozen),
/// `trend_points` made since the start, `trend_resumed`, `trend_interval_s`, and when
/// they happened `trend_clock_restarts` and `trend_last_error`.
fn trend_values(s: ChannelStatus, t: &TrendFeed) -> ChannelStatus {
    let p = t.last.as_ref();
    let f = |v: Option<f64>| v.map_or("nan".to_string(), |v| format!("{v:.0}"));
    let st = t.engine().state();
    let (need, most) = (
        t.engine().settings().baseline_min_points,
        t.engine().settings().baseline_max_points,
    );
    let n = st.learning.len();
    let baseline = if st.baseline_frozen {
        "frozen".to_string()
    } else if st.baseline.is_none() {
        format!("learning {n}/{need} points")
    } else if st.stage == AlarmStage::Ok {
        format!("learned from {n} points, frozen at {most}")
    } else {
        format!("learned from {n} points, paused while alarmed")
    };
    let mut s = s
        .with_value("trend_stage", t.stage().name())
        .with_value(
            "trend_health_index",
            p.and_then(|p| p.health_index)
                .map_or("nan".to_string(), |h| format!("{h:.2}")),
        )
        .with_value("trend_rul_s", f(p.and_then(|p| p.rul.rul_s)))
        .with_value("trend_rul_low_s", f(p.and_then(|p| p.rul.low_s)))
        .with_value("trend_rul_high_s", f(p.and_then(|p| p.rul.high_s)))
        .with_value("trend_baseline", baseline)
        .with_value("trend_points", t.points)
        .with_value("trend_resumed", t.resumed)
        .with_value("trend_interval_s", format!("{:.1}", t.interval_s()));
    if t.clock_restarts > 0 {
        s = s.with_value("trend_clock_restarts", t.clock_restarts);
    }
    if let Some(e) = &t.last_error {
        s = s.with_value("trend_last_error", e);
    }
    s
}

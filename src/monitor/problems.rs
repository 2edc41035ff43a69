//! What can be wrong with the monitor's inputs, and the tally /diagnostics reports.
//!
//! Each batch or speed sample the checks in [`super::checks`] refuse (dropped) or accept
//! with a warning (flagged) becomes an [`InputProblem`]. [`InputQuality`] counts them per
//! [`ProblemKind`] with the time and text of the last one, so that the node can say
//! "3 batches dropped: NaN or infinite samples (last 2.1 s ago)".

use std::collections::BTreeMap;

use thiserror::Error;

/// One problem found in what arrived on an input.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputProblem {
    /// The batch holds NaN or infinite samples: dropped whole.
    #[error("{count} NaN or infinite samples")]
    NonFinite {
        /// How many samples were not finite.
        count: usize,
    },
    /// A batch without samples.
    #[error("empty batch")]
    EmptyBatch,
    /// A sample rate that is not finite, not positive or outside the usable range.
    #[error("sample rate {rate_hz} Hz outside {min_hz}..={max_hz} Hz")]
    BadRate {
        /// The rate in the message [Hz].
        rate_hz: f64,
        /// Lowest usable rate [Hz].
        min_hz: f64,
        /// Highest usable rate [Hz].
        max_hz: f64,
    },
    /// The rate changed between two batches of a channel: the window restarted.
    #[error("sample rate changed from {from_hz} Hz to {to_hz} Hz, window restarted")]
    RateChanged {
        /// Previous rate [Hz].
        from_hz: f64,
        /// New rate [Hz].
        to_hz: f64,
    },
    /// More samples than `max_batch_samples`.
    #[error("batch of {len} samples exceeds max_batch_samples = {limit}")]
    BatchTooLarge {
        /// Samples in the batch.
        len: usize,
        /// The configured limit.
        limit: usize,
    },
    /// A stamp that is not a finite time.
    #[error("stamp {0} s is not a finite time")]
    BadStamp(f64),
    /// The batch repeats the previous batch's stamp.
    #[error("duplicate stamp {stamp_s:.6} s")]
    DuplicateStamp {
        /// Stamp of the batch [s].
        stamp_s: f64,
    },
    /// The batch starts before the previous one ended.
    #[error("out-of-order stamp {stamp_s:.6} s, expected {expected_s:.6} s")]
    OutOfOrderStamp {
        /// Stamp of the batch [s].
        stamp_s: f64,
        /// Where the previous batch ended [s].
        expected_s: f64,
    },
    /// Samples are missing between two batches: the window restarted.
    #[error("gap of {gap_s:.3} s, window restarted")]
    Gap {
        /// Length of the gap [s].
        gap_s: f64,
    },
    /// The vibration unit is neither `m/s^2` nor `g`.
    #[error("unit {0:?} is neither m/s^2 nor g")]
    UnknownUnit(String),
    /// Runs of samples sit at the batch's largest magnitude: the sensor or ADC saturates.
    #[error("{samples} samples clipped at |x| = {level_m_s2:.4} m/s^2")]
    Clipped {
        /// Samples in flat runs at the peak.
        samples: usize,
        /// The clipping level [m/s^2].
        level_m_s2: f64,
    },
    /// Every sample has the same value: the sensor is dead or disconnected.
    #[error("flat signal: all {samples} samples equal {value_m_s2} m/s^2")]
    Flatline {
        /// Samples in the batch.
        samples: usize,
        /// The value [m/s^2].
        value_m_s2: f64,
    },
    /// A shaft speed that is NaN or infinite.
    #[error("shaft speed {0} is not finite")]
    SpeedNotFinite(f64),
    /// A negative shaft speed.
    #[error("shaft speed {0} r/min is negative")]
    SpeedNegative(f64),
    /// A shaft speed above what any machine does.
    #[error("shaft speed {rpm} r/min above {max_rpm} r/min")]
    SpeedTooHigh {
        /// The speed [r/min].
        rpm: f64,
        /// The limit [r/min].
        max_rpm: f64,
    },
    /// The shaft is stopped: no analysis until it turns.
    #[error("shaft stopped (0 r/min), analysis paused")]
    SpeedZero,
    /// The speed jumped by more than the limit; held until the next sample confirms it.
    #[error("shaft speed jumped from {from_rpm:.1} to {to_rpm:.1} r/min, held until confirmed")]
    SpeedJump {
        /// Last accepted speed [r/min].
        from_rpm: f64,
        /// The jumped value [r/min].
        to_rpm: f64,
    },
    /// A hop was due but no fresh shaft speed was there: not analysed.
    #[error("no fresh shaft speed, hop not analysed")]
    SpeedMissing,
    /// A speed message without the speed the monitor reads (e.g. a JointState without
    /// the joint `speed_joint` or without its velocity).
    #[error("speed message unusable: {0}")]
    SpeedUnreadable(String),
    /// A new channel (frame_id) beyond `max_channels`.
    #[error("channel {frame_id:?} refused: already {limit} channels")]
    TooManyChannels {
        /// The refused frame.
        frame_id: String,
        /// The configured limit.
        limit: usize,
    },
}

/// The kind of an [`InputProblem`], without its details (the key of the tally).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[allow(missing_docs)]
pub enum ProblemKind {
    NonFinite,
    EmptyBatch,
    BadRate,
    RateChanged,
    BatchTooLarge,
    BadStamp,
    DuplicateStamp,
    OutOfOrderStamp,
    Gap,
    UnknownUnit,
    Clipped,
    Flatline,
    SpeedNotFinite,
    SpeedNegative,
    SpeedTooHigh,
    SpeedZero,
    SpeedJump,
    SpeedMissing,
    SpeedUnreadable,
    TooManyChannels,
}

/// How bad a problem is for /diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum ProblemLevel {
    /// The monitor works around it (data dropped or window restarted).
    Warn,
    /// The sensor or its configuration is broken: results are missing or not trustworthy.
    Error,
}

impl ProblemKind {
    /// Short name for /diagnostics keys, e.g. `nan_or_infinite`.
    pub fn key(self) -> &'static str {
        use ProblemKind::*;
        match self {
            NonFinite => "nan_or_infinite",
            EmptyBatch => "empty_batch",
            BadRate => "bad_sample_rate",
            RateChanged => "sample_rate_changed",
            BatchTooLarge => "batch_too_large",
            BadStamp => "bad_stamp",
            DuplicateStamp => "duplicate_stamp",
            OutOfOrderStamp => "out_of_order_stamp",
            Gap => "gap",
            UnknownUnit => "unknown_unit",
            Clipped => "clipped",
            Flatline => "flat_signal",
            SpeedNotFinite => "speed_not_finite",
            SpeedNegative => "speed_negative",
            SpeedTooHigh => "speed_too_high",
            SpeedZero => "speed_zero",
            SpeedJump => "speed_jump",
            SpeedMissing => "speed_missing",
            SpeedUnreadable => "speed_unreadable",
            TooManyChannels => "too_many_channels",
        }
    }

    /// What the problem is, in words, e.g. `NaN or infinite samples`.
    pub fn label(self) -> &'static str {
        use ProblemKind::*;
        match self {
            NonFinite => "NaN or infinite samples",
            EmptyBatch => "empty batch",
            BadRate => "bad sample rate",
            RateChanged => "sample rate changed",
            BatchTooLarge => "batch larger than max_batch_samples",
            BadStamp => "bad stamp",
            DuplicateStamp => "duplicate stamp",
            OutOfOrderStamp => "out-of-order stamp",
            Gap => "gap in the stream",
            UnknownUnit => "unknown unit",
            Clipped => "clipped (saturated) signal",
            Flatline => "flat signal",
            SpeedNotFinite => "NaN or infinite shaft speed",
            SpeedNegative => "negative shaft speed",
            SpeedTooHigh => "shaft speed too high",
            SpeedZero => "shaft stopped",
            SpeedJump => "shaft speed jump",
            SpeedMissing => "shaft speed missing",
            SpeedUnreadable => "unusable speed message",
            TooManyChannels => "too many channels",
        }
    }

    /// True when the input was thrown away; false when it was used with a warning.
    pub fn dropped(self) -> bool {
        use ProblemKind::*;
        !matches!(self, RateChanged | Gap | Clipped | Flatline | SpeedZero)
    }

    /// What was counted: `batches`, `speed samples` or `hops`.
    pub fn counted(self) -> &'static str {
        use ProblemKind::*;
        match self {
            SpeedNotFinite | SpeedNegative | SpeedTooHigh | SpeedZero | SpeedJump
            | SpeedUnreadable => "speed samples",
            SpeedMissing => "hops",
            _ => "batches",
        }
    }

    /// WARN or ERROR in /diagnostics.
    pub fn level(self) -> ProblemLevel {
        use ProblemKind::*;
        match self {
            NonFinite | BadRate | UnknownUnit | Clipped | Flatline | SpeedNotFinite
            | SpeedNegative | SpeedTooHigh | SpeedUnreadable => ProblemLevel::Error,
            _ => ProblemLevel::Warn,
        }
    }
}

impl InputProblem {
    /// The kind of this problem.
    pub fn kind(&self) -> ProblemKind {
        use InputProblem as P;
        use ProblemKind as K;
        match self {
            P::NonFinite { .. } => K::NonFinite,
            P::EmptyBatch => K::EmptyBatch,
            P::BadRate { .. } => K::BadRate,
            P::RateChanged { .. } => K::RateChanged,
            P::BatchTooLarge { .. } => K::BatchTooLarge,
            P::BadStamp(_) => K::BadStamp,
            P::DuplicateStamp { .. } => K::DuplicateStamp,
            P::OutOfOrderStamp { .. } => K::OutOfOrderStamp,
            P::Gap { .. } => K::Gap,
            P::UnknownUnit(_) => K::UnknownUnit,
            P::Clipped { .. } => K::Clipped,
            P::Flatline { .. } => K::Flatline,
            P::SpeedNotFinite(_) => K::SpeedNotFinite,
            P::SpeedNegative(_) => K::SpeedNegative,
            P::SpeedTooHigh { .. } => K::SpeedTooHigh,
            P::SpeedZero => K::SpeedZero,
            P::SpeedJump { .. } => K::SpeedJump,
            P::SpeedMissing => K::SpeedMissing,
            P::SpeedUnreadable(_) => K::SpeedUnreadable,
            P::TooManyChannels { .. } => K::TooManyChannels,
        }
    }
}

/// Count, time and text of the last problem of one kind.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemRecord {
    /// How many times it happened.
    pub count: u64,
    /// When it last happened (the caller's monotonic clock) [s].
    pub last_s: f64,
    /// The last occurrence.
    pub last: InputProblem,
}

/// The tally of input problems of one input or channel. Its size is bounded by the
/// number of kinds, whatever arrives.
#[derive(Debug, Clone, Default)]
pub struct InputQuality {
    records: BTreeMap<ProblemKind, ProblemRecord>,
}

impl InputQuality {
    /// Counts `problem`, seen at `now_s`.
    pub fn record(&mut self, problem: InputProblem, now_s: f64) {
        let r = self
            .records
            .entry(problem.kind())
            .or_insert_with(|| ProblemRecord {
                count: 0,
                last_s: now_s,
                last: problem.clone(),
            });
        r.count += 1;
        r.last_s = now_s;
        r.last = problem;
    }

    /// The record of `kind`, if it happened.
    pub fn get(&self, kind: ProblemKind) -> Option<&ProblemRecord> {
        self.records.get(&kind)
    }

    /// Every kind seen, with its record.
    pub fn iter(&self) -> impl Iterator<Item = (ProblemKind, &ProblemRecord)> {
        self.records.iter().map(|(k, r)| (*k, r))
    }

    /// Merges `other`'s counts into this tally (keeping the newest last occurrence).
    pub fn merge(&mut self, other: &InputQuality) {
        for (kind, r) in other.iter() {
            match self.records.get_mut(&kind) {
                Some(mine) => {
                    mine.count += r.count;
                    if r.last_s >= mine.last_s {
                        mine.last_s = r.last_s;
                        mine.last = r.last.clone();
                    }
                }
                None => {
                    self.records.insert(kind, r.clone());
                }
            }
        }
    }

    /// The problems seen within the last `within_s` seconds before `now_s`: the worst
    /// level and one sentence per kind, worst first, e.g.
    /// `3 batches dropped: NaN or infinite samples (last 2.1 s ago: 5 NaN or infinite samples)`.
    pub fn recent(&self, now_s: f64, within_s: f64) -> Option<(ProblemLevel, String)> {
        let mut recent: Vec<_> = self
            .iter()
            .filter(|(_, r)| now_s - r.last_s <= within_s)
            .collect();
        recent.sort_by_key(|(k, _)| std::cmp::Reverse(k.level()));
        let level = recent.first()?.0.level();
        let text: Vec<String> = recent
            .iter()
            .map(|(k, r)| {
                format!(
                    "{} {} {}: {} (last {:.1} s ago: {})",
                    r.count,
                    k.counted(),
                    if k.dropped() { "dropped" } else { "flagged" },
                    k.label(),
                    (now_s - r.last_s).max(0.0),
                    r.last
                )
            })
            .collect();
        Some((level, text.join("; ")))
    }

    /// `(key, value)` pairs for /diagnostics: `input_<kind>` = count for every kind seen.
    pub fn key_values(&self) -> Vec<(String, String)> {
        self.iter()
            .map(|(k, r)| (format!("input_{}", k.key()), r.count.to_string()))
            .collect()
    }
}

#[cfg(test)]
mod tests;

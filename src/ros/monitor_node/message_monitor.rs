//! [`MessageMonitor`]: the monitor's logic ([`MonitorCore`]) fed with the input messages
//! and an explicit time `now_s`, returning the messages to publish ([`HopOutput`], the
//! /diagnostics array). Reading a message into the core's inputs and mapping its results
//! onto messages ([`super::hop_messages`]) is all it adds. The live node's workers, the
//! offline bag replay, `bearing evaluate --monitor` and tests run it.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::bearing::Bearing;
use crate::monitor::{
    ExpectationCache, InputQuality, LongDiagnoser, MonitorCore, MonitorSettings, SpeedUnit,
    TrendResume, TrendUpdate, VibrationInput,
};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::{Imu, JointState};
use crate::ros::messages::std_msgs::{Float64, Header};
use crate::ros::messages::{
    DiagnosticSpectrum, FaultSeverity, ShaftSpeed, TachometerPulses, VibrationBatch,
};

use super::hop_messages;
use super::speed_sources::{joint_speed_rad_s, pulse_times_s, stamp_s, JOINT_UNIT};

/// The messages of one hop.
pub struct HopOutput {
    /// The fault report.
    pub severity: FaultSeverity,
    /// Raw and envelope spectra (empty when not published).
    pub spectra: Vec<DiagnosticSpectrum>,
    /// The speed estimated from the hop's vibration (`speed_estimate`), when estimated.
    pub speed_estimate: Option<ShaftSpeed>,
    /// The channel's trend point, when one fell due at this hop (`condition_trend`).
    pub trend: Option<TrendUpdate>,
}

/// A [`MonitorCore`] on messages.
pub struct MessageMonitor {
    core: MonitorCore,
}

impl MessageMonitor {
    /// A monitor with `settings` (their bearing must resolve) and the expectation `cache`
    /// ([`ExpectationCache::start`] live, [`ExpectationCache::blocking`] for replay); see
    /// [`MonitorCore::new`].
    pub fn new(settings: MonitorSettings, cache: ExpectationCache) -> Result<Self, String> {
        MonitorCore::new(settings, cache).map(|core| MessageMonitor { core })
    }

    /// See [`MonitorCore::with_trend_resume`].
    pub fn with_trend_resume(self, resume: BTreeMap<String, TrendResume>) -> Self {
        MessageMonitor {
            core: self.core.with_trend_resume(resume),
        }
    }

    /// See [`MonitorCore::with_long_diagnoser`].
    pub fn with_long_diagnoser(self, long: LongDiagnoser) -> Self {
        MessageMonitor {
            core: self.core.with_long_diagnoser(long),
        }
    }

    /// The core it drives.
    pub fn core(&self) -> &MonitorCore {
        &self.core
    }

    /// The settings in force.
    pub fn settings(&self) -> &MonitorSettings {
        self.core.settings()
    }

    /// The monitored bearing.
    pub fn bearing(&self) -> &Bearing {
        self.core.bearing()
    }

    /// Takes new settings (see [`MonitorCore::apply_settings`]).
    pub fn apply_settings(&mut self, current: &MonitorSettings) {
        self.core.apply_settings(current);
    }

    /// The tally of problems not tied to one channel (speed input, refused channels).
    pub fn input_quality(&self) -> &InputQuality {
        self.core.input_quality()
    }

    /// The tally of the channel `frame_id`, if it exists.
    pub fn channel_quality(&self, frame_id: &str) -> Option<&InputQuality> {
        self.core.channel_quality(frame_id)
    }

    /// A VibrationBatch arrived at `now_s`; `arrived` (the wall-clock arrival, when the
    /// hop latency is to be measured) is only used for the latency figures. A batch that
    /// fails the input checks is dropped and counted for /diagnostics.
    pub fn on_vibration(
        &mut self,
        m: &VibrationBatch,
        now_s: f64,
        arrived: Option<Instant>,
    ) -> Option<HopOutput> {
        let input = VibrationInput {
            frame_id: &m.header.frame_id,
            stamp_s: m.header.stamp.to_seconds(),
            sample_rate_hz: m.sample_rate,
            unit: &m.unit,
            samples: &m.samples,
        };
        let out = self.core.on_vibration(&input, now_s, arrived)?;
        Some(hop_messages::hop_output(out))
    }

    /// An Imu sample arrived at `now_s`: batched to `imu_batch_size`, then analysed.
    pub fn on_imu(&mut self, m: &Imu, now_s: f64, arrived: Option<Instant>) -> Option<HopOutput> {
        let a = &m.linear_acceleration;
        let stamp_s = m.header.stamp.to_seconds();
        let out = self
            .core
            .on_imu(&m.header.frame_id, stamp_s, (a.x, a.y, a.z), now_s, arrived)?;
        Some(hop_messages::hop_output(out))
    }

    /// A ShaftSpeed arrived at `now_s`: NaN, negative, absurd and unconfirmed jumped
    /// speeds are dropped and counted; 0 r/min is taken (analysis paused) and flagged.
    /// Stamped samples are interpolated between (an unset stamp: held).
    pub fn on_shaft_speed(&mut self, m: &ShaftSpeed, now_s: f64) {
        self.core
            .on_speed(m.rpm, SpeedUnit::Rpm, stamp_s(&m.header.stamp), now_s);
    }

    /// A Float64 speed in `speed_unit` arrived at `now_s` (checked as a ShaftSpeed, held).
    pub fn on_speed_f64(&mut self, m: &Float64, now_s: f64) {
        let unit = self.core.settings().speed_unit;
        self.core.on_speed(m.data, unit, None, now_s);
    }

    /// A JointState arrived at `now_s`: the velocity of `speed_joint` [rad/s], checked as
    /// a ShaftSpeed; one without that joint is counted as unusable.
    pub fn on_joint_state(&mut self, m: &JointState, now_s: f64) {
        match joint_speed_rad_s(m, &self.core.settings().speed_joint) {
            Ok(v) => self
                .core
                .on_speed(v, JOINT_UNIT, stamp_s(&m.header.stamp), now_s),
            Err(problem) => self.core.on_unreadable_speed(problem, now_s),
        }
    }

    /// TachometerPulses arrived at `now_s`: the pulses join the track (windows take their
    /// profile from them); the speed of the newest intervals is checked as a ShaftSpeed.
    pub fn on_tacho(&mut self, m: &TachometerPulses, now_s: f64) {
        match pulse_times_s(m) {
            Ok(times) => self.core.on_pulses(&times, m.pulses_per_revolution, now_s),
            Err(problem) => self.core.on_unreadable_speed(problem, now_s),
        }
    }

    /// The /diagnostics array at `now_s`, stamped `stamp`: one status per channel,
    /// STALE when an input is older than `stale_timeout_s`.
    pub fn diagnostics(&self, node_name: &str, stamp: Time, now_s: f64) -> DiagnosticArray {
        let status = self
            .core
            .diagnostics(node_name, now_s)
            .into_iter()
            .map(hop_messages::diagnostic_status)
            .collect();
        DiagnosticArray::new(Header::new(stamp, ""), status)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::diagnostic_msgs::DiagnosticStatus;

    fn batch(k: usize, n: usize, fs: f64) -> VibrationBatch {
        let samples = (0..n)
            .map(|i| {
                let t = (k * n + i) as f64 / fs;
                (0.01 * (2.0 * std::f64::consts::PI * 157.0 * t).sin()) as f32
            })
            .collect();
        VibrationBatch {
            header: Header::new(
                Time::from_nanos(((k * n) as f64 / fs * 1e9).round() as i64),
                "DE",
            ),
            sample_rate: fs,
            unit: "g".into(),
            samples,
        }
    }

    #[test]
    fn hops_are_stamped_in_data_time_and_staleness_follows_now() {
        let settings = MonitorSettings {
            use_model: false,
            ..MonitorSettings::default()
        };
        let mut core = MessageMonitor::new(settings, ExpectationCache::blocking()).unwrap();
        let (fs, n) = (12_000.0, 1_000);
        let speed = ShaftSpeed {
            header: Header::default(),
            rpm: 1797.0,
        };
        core.on_shaft_speed(&speed, 100.0);
        let mut reports = Vec::new();
        for k in 0..24 {
            if let Some(out) = core.on_vibration(&batch(k, n, fs), 100.0 + k as f64 / 12.0, None) {
                reports.push(out.severity);
            }
        }
        // 2 s of data, 1 s window, 0.5 s hop: hops ending at 1.0, 1.5 and 2.0 s
        let ends: Vec<f64> = reports
            .iter()
            .map(|r| r.header.stamp.to_seconds())
            .collect();
        assert_eq!(ends.len(), 3, "{ends:?}");
        assert!(
            (ends[0] - 1.0).abs() < 1e-3 && (ends[2] - 2.0).abs() < 1e-3,
            "{ends:?}"
        );
        assert!(reports.iter().all(|r| r.shaft_rpm == 1797.0));
        let fresh = core.diagnostics("m", Time::default(), 102.0);
        assert_ne!(fresh.status[0].level, DiagnosticStatus::STALE);
        let stale = core.diagnostics("m", Time::default(), 110.0);
        assert_eq!(stale.status[0].level, DiagnosticStatus::STALE);
        assert!(stale.status[0]
            .message
            .contains("no vibration and no shaft speed"));
    }

    /// The window of a channel follows its bearing: 1 s on the SKF-6205, 2 s on the
    /// SKF-6203 (its race lines 0.053 f_r from the shaft harmonics), and /diagnostics
    /// says which; a bearing change resizes the channels' windows.
    #[test]
    fn a_bearing_with_race_lines_near_shaft_harmonics_gets_a_longer_window() {
        let settings = MonitorSettings {
            use_model: false,
            bearing: "SKF-6203".into(),
            ..MonitorSettings::default()
        };
        let mut core = MessageMonitor::new(settings.clone(), ExpectationCache::blocking()).unwrap();
        let (fs, n) = (12_000.0, 1_000);
        let speed = ShaftSpeed {
            header: Header::default(),
            rpm: 1797.0,
        };
        let mut ends = Vec::new();
        for k in 0..36 {
            let now_s = 100.0 + k as f64 / 12.0;
            core.on_shaft_speed(&speed, now_s);
            if let Some(out) = core.on_vibration(&batch(k, n, fs), now_s, None) {
                ends.push(out.severity.header.stamp.to_seconds());
            }
        }
        // 3 s of data, 2 s window, 0.5 s hop: hops ending at 2.0, 2.5 and 3.0 s
        assert_eq!(ends.len(), 3, "{ends:?}");
        assert!((ends[0] - 2.0).abs() < 1e-3, "{ends:?}");
        let window = |core: &MessageMonitor| {
            let d = core.diagnostics("m", Time::default(), 103.0);
            d.status[0]
                .values
                .iter()
                .find(|kv| kv.key == "window_s")
                .map(|kv| kv.value.clone())
        };
        assert_eq!(window(&core).as_deref(), Some("2.00"));
        core.apply_settings(&MonitorSettings {
            bearing: "SKF-6205".into(),
            ..settings
        });
        assert_eq!(window(&core).as_deref(), Some("1.00"));
    }
}

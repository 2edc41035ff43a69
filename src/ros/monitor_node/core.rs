//! The monitor's logic without DDS: [`MonitorCore`] takes the input messages and an
//! explicit time `now_s`, and returns the messages to publish. The live node drives it
//! from its subscriptions (time: wall clock or `/clock`), the offline bag replay from a
//! bag in stamp order, and tests directly; all run the same code.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::bearing::Bearing;
use crate::monitor::{
    check_assembled_batch, check_vibration_batch, hop_stagger, BatchLimits, CheckedBatch,
    Freshness, ImuBatcher, InputProblem, InputQuality, LongDiagnoser, SpeedFilter, SpeedLimits,
    SpeedTrack, SpeedUnit, TrendFeed, TrendResume,
};
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticArray;
use crate::ros::messages::sensor_msgs::{Imu, JointState};
use crate::ros::messages::std_msgs::{Float64, Header};
use crate::ros::messages::{ShaftSpeed, TachometerPulses, VibrationBatch};

use super::analysis::{Channel, HopOutput};
use super::expectations::ExpectationCache;
use super::params::{resolve_bearing, MonitorSettings};
use super::speed_sources::{joint_speed_rad_s, pulse_times_s, stamp_s, SpeedInput, JOINT_UNIT};

/// The monitor's state: a rolling window per channel, the measured shaft speed (samples
/// or pulses of the last seconds, [`SpeedTrack`]), input freshness, the bearing and the
/// model-expectation cache.
pub struct MonitorCore {
    applied: MonitorSettings,
    channels: BTreeMap<String, Channel>,
    track: SpeedTrack,
    speed: Freshness,
    vibration: Freshness,
    cache: ExpectationCache,
    /// Where the channels' long blocks are diagnosed (inline unless set).
    long: LongDiagnoser,
    bearing: Bearing,
    imu: ImuBatcher,
    speed_filter: SpeedFilter,
    /// Problems not tied to one channel (speed input, refused channels).
    quality: InputQuality,
    /// Stored trends to resume, by frame_id, taken when their channel first arrives.
    trend_resume: BTreeMap<String, TrendResume>,
}

impl MonitorCore {
    /// A monitor with `settings` (their bearing must resolve) and the expectation `cache`
    /// ([`ExpectationCache::start`] live, [`ExpectationCache::blocking`] for replay).
    /// `speed_input: estimate` needs `nominal_rpm`.
    pub fn new(settings: MonitorSettings, cache: ExpectationCache) -> Result<Self, String> {
        let bearing = resolve_bearing(&settings.bearing, &settings.bearing_geometry)?;
        if SpeedInput::of(&settings.speed_input) == SpeedInput::Estimate
            && settings.nominal_rpm <= 0.0
        {
            return Err(
                "speed_input: estimate needs nominal_rpm (the nameplate speed, r/min)".into(),
            );
        }
        Ok(MonitorCore {
            applied: settings,
            channels: BTreeMap::new(),
            track: SpeedTrack::default(),
            speed: Freshness::default(),
            vibration: Freshness::default(),
            cache,
            long: LongDiagnoser::inline(),
            bearing,
            imu: ImuBatcher::default(),
            speed_filter: SpeedFilter::default(),
            quality: InputQuality::default(),
            trend_resume: BTreeMap::new(),
        })
    }

    /// The stored trends (by frame_id) that channels resume when they first arrive
    /// (their baseline, stage, degradation model and age; see [`crate::monitor::trend_feed`]).
    pub fn with_trend_resume(mut self, resume: BTreeMap<String, TrendResume>) -> Self {
        self.trend_resume = resume;
        self
    }

    /// Diagnoses the channels' long blocks with `long` ([`LongDiagnoser::background`] in
    /// the live node; without this call, inline: deterministic, for replay and tests).
    pub fn with_long_diagnoser(mut self, long: LongDiagnoser) -> Self {
        self.long = long;
        self
    }

    /// The settings in force.
    pub fn settings(&self) -> &MonitorSettings {
        &self.applied
    }

    /// The monitored bearing.
    pub fn bearing(&self) -> &Bearing {
        &self.bearing
    }

    /// Takes new settings (a parameter set): a new window/hop restarts the windows, a
    /// new bearing that does not resolve is refused with a warning.
    pub fn apply_settings(&mut self, current: &MonitorSettings) {
        if *current == self.applied {
            return;
        }
        if current.bearing != self.applied.bearing
            || current.bearing_geometry != self.applied.bearing_geometry
        {
            match resolve_bearing(&current.bearing, &current.bearing_geometry) {
                Ok(b) => self.bearing = b,
                Err(e) => eprintln!("warning: bearing not changed: {e}"),
            }
        }
        let window_s = current.analysis_window_s(&self.bearing);
        let window_changed = self.channels.values().any(|c| c.window_s != window_s);
        if window_changed
            || current.hop_s != self.applied.hop_s
            || current.evidence() != self.applied.evidence()
            || current.long_block() != self.applied.long_block()
        {
            for (k, c) in self.channels.values_mut().enumerate() {
                // the trend is the bearing's life: it goes on through a restarted window
                let trend = c.trend.take();
                *c = Channel::new(&c.frame_id, current, window_s, hop_stagger(k));
                c.set_trend(trend, current);
            }
        } else if current.trend() != self.applied.trend()
            || current.trend_interval_s != self.applied.trend_interval_s
        {
            for c in self.channels.values_mut() {
                let trend = c.trend.take();
                c.set_trend(trend, current);
            }
        }
        self.applied = current.clone();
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
        let stamp_s = m.header.stamp.to_seconds();
        let limits = self.batch_limits();
        let checked = check_vibration_batch(stamp_s, m.sample_rate, &m.unit, &m.samples, &limits);
        self.on_checked(
            &m.header.frame_id,
            stamp_s,
            m.sample_rate,
            checked,
            now_s,
            arrived,
        )
    }

    /// An Imu sample arrived at `now_s`: batched to `imu_batch_size`, then analysed.
    pub fn on_imu(&mut self, m: &Imu, now_s: f64, arrived: Option<Instant>) -> Option<HopOutput> {
        let a = &m.linear_acceleration;
        let value = self.applied.imu_axis.pick((a.x, a.y, a.z));
        let n = self.applied.imu_batch_size;
        let b = self.imu.push(m.header.stamp.to_seconds(), value, n)?;
        let limits = self.batch_limits();
        let checked = check_assembled_batch(b.stamp_s, b.rate_hz, b.samples, &limits);
        self.on_checked(
            &m.header.frame_id,
            b.stamp_s,
            b.rate_hz,
            checked,
            now_s,
            arrived,
        )
    }

    /// A ShaftSpeed arrived at `now_s`: NaN, negative, absurd and unconfirmed jumped
    /// speeds are dropped and counted; 0 r/min is taken (analysis paused) and flagged.
    /// Stamped samples are interpolated between (an unset stamp: held).
    pub fn on_shaft_speed(&mut self, m: &ShaftSpeed, now_s: f64) {
        self.on_speed(m.rpm, SpeedUnit::Rpm, stamp_s(&m.header.stamp), now_s);
    }

    /// A Float64 speed in `speed_unit` arrived at `now_s` (checked as a ShaftSpeed, held).
    pub fn on_speed_f64(&mut self, m: &Float64, now_s: f64) {
        self.on_speed(m.data, self.applied.speed_unit, None, now_s);
    }

    /// A JointState arrived at `now_s`: the velocity of `speed_joint` [rad/s], checked as
    /// a ShaftSpeed; one without that joint is counted as unusable.
    pub fn on_joint_state(&mut self, m: &JointState, now_s: f64) {
        match joint_speed_rad_s(m, &self.applied.speed_joint) {
            Ok(v) => self.on_speed(v, JOINT_UNIT, stamp_s(&m.header.stamp), now_s),
            Err(problem) => self.quality.record(problem, now_s),
        }
    }

    /// TachometerPulses arrived at `now_s`: the pulses join the track (windows take their
    /// profile from them); the speed of the newest intervals is checked as a ShaftSpeed.
    pub fn on_tacho(&mut self, m: &TachometerPulses, now_s: f64) {
        let times = match pulse_times_s(m) {
            Ok(t) => t,
            Err(problem) => return self.quality.record(problem, now_s),
        };
        if let Some(rpm) = self.track.push_pulses(&times, m.pulses_per_revolution) {
            self.on_speed(rpm, SpeedUnit::Rpm, None, now_s);
        }
    }

    fn on_speed(&mut self, value: f64, unit: SpeedUnit, stamp_s: Option<f64>, now_s: f64) {
        match self
            .speed_filter
            .check(value, unit, &SpeedLimits::default())
        {
            Ok(accepted) => {
                self.track.push_sample(stamp_s, accepted.rpm);
                self.speed.arrived(now_s);
                if let Some(flag) = accepted.flag {
                    self.quality.record(flag, now_s);
                }
            }
            Err(problem) => self.quality.record(problem, now_s),
        }
    }

    /// The tally of problems not tied to one channel (speed input, refused channels).
    pub fn input_quality(&self) -> &InputQuality {
        &self.quality
    }

    /// The tally of the channel `frame_id`, if it exists.
    pub fn channel_quality(&self, frame_id: &str) -> Option<&InputQuality> {
        self.channels.get(frame_id).map(|c| &c.quality)
    }

    fn batch_limits(&self) -> BatchLimits {
        BatchLimits {
            max_batch_samples: self.applied.max_batch_samples,
            ..BatchLimits::default()
        }
    }

    fn on_checked(
        &mut self,
        frame: &str,
        stamp_s: f64,
        rate: f64,
        checked: Result<CheckedBatch, InputProblem>,
        now_s: f64,
        arrived: Option<Instant>,
    ) -> Option<HopOutput> {
        self.vibration.arrived(now_s);
        let settings = &self.applied;
        if !self.channels.contains_key(frame) && self.channels.len() >= settings.max_channels {
            let problem = InputProblem::TooManyChannels {
                frame_id: frame.chars().take(64).collect(),
                limit: settings.max_channels,
            };
            self.quality.record(problem, now_s);
            return None;
        }
        // channels fed by one clock would all hop on the same batch: the k-th new channel's
        // hops are staggered by hop_stagger(k) of a hop
        let first_hop_delay = hop_stagger(self.channels.len());
        let bearing = &self.bearing;
        let resume = &mut self.trend_resume;
        let channel = self.channels.entry(frame.to_string()).or_insert_with(|| {
            let window_s = settings.analysis_window_s(bearing);
            let mut c = Channel::new(frame, settings, window_s, first_hop_delay);
            if let Some(r) = resume.remove(frame) {
                match TrendFeed::new(settings.trend(), settings.trend_interval_s, Some(r)) {
                    Ok(feed) => c.set_trend(Some(feed), settings),
                    Err(e) => eprintln!("warning: {frame}: stored trend not resumed: {e}"),
                }
            }
            c
        });
        let batch = match checked {
            Ok(batch) => batch,
            Err(problem) => {
                channel.quality.record(problem, now_s);
                channel.dropped_batch();
                return None;
            }
        };
        for flag in batch.flags {
            channel.quality.record(flag, now_s);
        }
        // a speed older than stale_timeout_s is not used: the hop is skipped and counted
        let track =
            Some(&self.track).filter(|_| !self.speed.is_stale(now_s, settings.stale_timeout_s));
        channel.push(
            arrived,
            now_s,
            stamp_s,
            rate,
            &batch.samples,
            track,
            &self.bearing,
            settings,
            &self.cache,
            &self.long,
        )
    }

    /// The /diagnostics array at `now_s`, stamped `stamp`: one status per channel,
    /// STALE when an input is older than `stale_timeout_s`.
    pub fn diagnostics(&self, node_name: &str, stamp: Time, now_s: f64) -> DiagnosticArray {
        let timeout = self.applied.stale_timeout_s;
        // with speed_input estimate the speed comes with the vibration
        let estimated = SpeedInput::of(&self.applied.speed_input) == SpeedInput::Estimate;
        let stale = match (
            self.vibration.is_stale(now_s, timeout),
            self.speed.is_stale(now_s, timeout) && !estimated,
        ) {
            (true, true) => Some("no vibration and no shaft speed"),
            (true, false) => Some("no vibration"),
            (false, true) => Some("no shaft speed"),
            (false, false) => None,
        };
        let name = format!("{node_name}: {}", self.bearing.id);
        let mut status: Vec<_> = self
            .channels
            .values()
            .map(|c| c.status(&name, stale, &self.quality, now_s))
            .collect();
        if status.is_empty() {
            let window_s = self.applied.analysis_window_s(&self.bearing);
            let placeholder = Channel::new("", &self.applied, window_s, 0.0);
            status.push(placeholder.status(&name, stale, &self.quality, now_s));
        }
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
        let mut core = MonitorCore::new(settings, ExpectationCache::blocking()).unwrap();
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
        let mut core = MonitorCore::new(settings.clone(), ExpectationCache::blocking()).unwrap();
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
        let window = |core: &MonitorCore| {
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

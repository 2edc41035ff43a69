//! The monitor's logic on plain values: [`MonitorCore`] takes the inputs (vibration
//! batches, IMU samples, speeds, tachometer pulses, as read from their messages by the
//! node) and an explicit time `now_s`, and returns what each hop reports
//! ([`HopResult`]) and the channels' /diagnostics statuses. The live node drives it from
//! its subscriptions (time: wall clock or `/clock`), the offline bag replay from a bag in
//! stamp order, and tests directly; all run the same code. Messages in and out are the
//! node's (`ros::monitor_node::message_monitor`).

use std::collections::BTreeMap;
use std::time::Instant;

use crate::bearing::Bearing;
use crate::monitor::channel::{Channel, ChannelStatus};
use crate::monitor::expectations::ExpectationCache;
use crate::monitor::hop_report::HopResult;
use crate::monitor::settings::{resolve_bearing, MonitorSettings, SpeedInput};
use crate::monitor::{
    check_assembled_batch, check_vibration_batch, hop_stagger, BatchLimits, CheckedBatch,
    Freshness, ImuBatcher, InputProblem, InputQuality, LongDiagnoser, SpeedFilter, SpeedLimits,
    SpeedTrack, SpeedUnit, TrendFeed, TrendResume,
};

/// A vibration batch as its message carries it (VibrationBatch).
#[derive(Debug, Clone, Copy)]
pub struct VibrationInput<'a> {
    /// The channel.
    pub frame_id: &'a str,
    /// The first sample's time [s].
    pub stamp_s: f64,
    pub sample_rate_hz: f64,
    /// `m/s^2`, `g`, ... (see [`crate::monitor::vibration_scale`]).
    pub unit: &'a str,
    pub samples: &'a [f32],
}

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

    /// A vibration batch arrived at `now_s`; `arrived` (the wall-clock arrival, when the
    /// hop latency is to be measured) is only used for the latency figures. A batch that
    /// fails the input checks is dropped and counted for /diagnostics.
    pub fn on_vibration(
        &mut self,
        m: &VibrationInput,
        now_s: f64,
        arrived: Option<Instant>,
    ) -> Option<HopResult> {
        let limits = self.batch_limits();
        let checked =
            check_vibration_batch(m.stamp_s, m.sample_rate_hz, m.unit, m.samples, &limits);
        self.on_checked(
            m.frame_id,
            m.stamp_s,
            m.sample_rate_hz,
            checked,
            now_s,
            arrived,
        )
    }

    /// An IMU sample (`linear_acceleration` (x, y, z), stamped `stamp_s`) of the channel
    /// `frame_id` arrived at `now_s`: batched to `imu_batch_size`, then analysed.
    pub fn on_imu(
        &mut self,
        frame_id: &str,
        stamp_s: f64,
        acceleration: (f64, f64, f64),
        now_s: f64,
        arrived: Option<Instant>,
    ) -> Option<HopResult> {
        let value = self.applied.imu_axis.pick(acceleration);
        let n = self.applied.imu_batch_size;
        let b = self.imu.push(stamp_s, value, n)?;
        let limits = self.batch_limits();
        let checked = check_assembled_batch(b.stamp_s, b.rate_hz, b.samples, &limits);
        self.on_checked(frame_id, b.stamp_s, b.rate_hz, checked, now_s, arrived)
    }

    /// Tachometer pulses (absolute times [s], `pulses_per_revolution`) arrived at `now_s`:
    /// the pulses join the track (windows take their profile from them); the speed of the
    /// newest intervals is checked as a speed sample.
    pub fn on_pulses(&mut self, times_s: &[f64], pulses_per_revolution: u32, now_s: f64) {
        if let Some(rpm) = self.track.push_pulses(times_s, pulses_per_revolution) {
            self.on_speed(rpm, SpeedUnit::Rpm, None, now_s);
        }
    }

    /// A speed message arrived at `now_s` that holds no usable speed (`problem`):
    /// counted for /diagnostics.
    pub fn on_unreadable_speed(&mut self, problem: InputProblem, now_s: f64) {
        self.quality.record(problem, now_s);
    }

    /// A speed sample `value` in `unit` arrived at `now_s`, stamped `stamp_s` (`None`:
    /// held until the next, else interpolated between samples): NaN, negative, absurd and
    /// unconfirmed jumped speeds are dropped and counted; 0 r/min is taken (analysis
    /// paused) and flagged.
    pub fn on_speed(&mut self, value: f64, unit: SpeedUnit, stamp_s: Option<f64>, now_s: f64) {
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
    ) -> Option<HopResult> {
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

    /// The /diagnostics statuses at `now_s`: one per channel (one placeholder before the
    /// first), STALE when an input is older than `stale_timeout_s`.
    pub fn diagnostics(&self, node_name: &str, now_s: f64) -> Vec<ChannelStatus> {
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
        status
    }
}

//! The speed of one hop of one channel, and the block the hop analyses.
//!
//! - Measured speed: the profile of the window from the speed track (interpolated
//!   samples or tachometer pulses, [`SpeedTrack::profile`]); the hop's speed is its mean.
//! - Estimate: when `nominal_rpm` is set, the speed is also read from the window's own
//!   vibration ([`SpeedEstimator`]: shaft harmonics near the nameplate speed, +-
//!   `speed_search_fraction`, then around the last estimate); it is published on
//!   `speed_estimate` and shown in /diagnostics next to the measured speed. With
//!   `speed_input: estimate` the track of the estimates ([`SpeedEstimator::profile`]:
//!   along a ramp's slope, else the last estimate held) is the window's speed profile.
//! - Order tracking: when the speed varies within the window by more than
//!   `order_tracking_speed_change` ((max - min) / mean; `order_tracking: auto`), or always
//!   (`always`), the block is resampled to constant shaft angle
//!   ([`resample_for_orders`]) and analysed as a block at the mean speed.

use crate::diagnosis::resample_for_orders;
use crate::dsp::order_tracking::SpeedProfile;
use crate::monitor::settings::{MonitorSettings, SpeedInput};
use crate::monitor::{InputProblem, NoProfile, SpeedTrack};

use super::speed_estimator::{SpeedEstimator, SPAN_S};

/// The block a hop analyses and its speed.
#[derive(Debug, Clone, PartialEq)]
pub struct HopSignal {
    /// Samples (resampled to constant angle when `order_tracked`) [m/s^2].
    pub samples: Vec<f64>,
    /// Their rate (at the mean speed when `order_tracked`) [Hz].
    pub fs: f64,
    /// The hop's shaft speed: the window's mean [Hz].
    pub shaft_hz: f64,
    /// Resampled to constant shaft angle.
    pub order_tracked: bool,
}

/// Why a due hop is not analysed.
#[derive(Debug, Clone, PartialEq)]
pub enum HopSkipped {
    /// No usable speed: counted in the channel's input problems.
    Problem(InputProblem),
    /// The shaft is stopped (flagged where the speed arrived).
    Stopped,
    /// `estimate`: the estimate waits for its first span of vibration.
    Waiting,
}

/// The hop's speed over [t0_s, t1_s] of `profile`: its mean (a constant speed exactly
/// as given: the mean, through the angle, rounds).
fn window_mean_hz(profile: &SpeedProfile, t0_s: f64, t1_s: f64) -> f64 {
    if profile.variation(t0_s, t1_s) == 0.0 {
        profile.shaft_hz_at(t0_s)
    } else {
        profile.mean_hz(t0_s, t1_s)
    }
}

/// A channel's speed state: the estimate's tracker and what the last hop used.
#[derive(Debug, Clone)]
pub struct ChannelSpeed {
    input: SpeedInput,
    tracker: Option<SpeedEstimator>,
    /// The last estimate [r/min] (None: none, or the last hop had no ridge).
    pub estimate_rpm: Option<f64>,
    /// Why the last estimate failed.
    pub estimate_error: Option<String>,
    /// The last hop's measured mean speed [r/min] (not with `estimate`).
    pub measured_rpm: Option<f64>,
    /// The last hop's speed variation within its window ((max - min) / mean).
    pub variation: f64,
    /// The last hop was analysed in orders; and how many were.
    pub order_tracked: bool,
    pub order_tracked_hops: u64,
}

impl ChannelSpeed {
    pub fn new(s: &MonitorSettings) -> ChannelSpeed {
        let tracker = (s.nominal_rpm > 0.0)
            .then(|| SpeedEstimator::new(s.nominal_rpm, s.speed_search_fraction));
        ChannelSpeed {
            input: SpeedInput::of(&s.speed_input),
            tracker,
            estimate_rpm: None,
            estimate_error: None,
            measured_rpm: None,
            variation: 0.0,
            order_tracked: false,
            order_tracked_hops: 0,
        }
    }

    /// The speed to ask the model's prediction for before the first hop [r/min].
    pub fn expected_rpm(&self, track: Option<&SpeedTrack>, s: &MonitorSettings) -> Option<f64> {
        match self.input {
            SpeedInput::Estimate => Some(s.nominal_rpm),
            _ => track.and_then(SpeedTrack::latest_rpm),
        }
        .filter(|r| *r > 0.0)
    }

    /// The hop over `block` (rate `fs`, last sample at `end_s`): its speed from `track`
    /// (None: stale) or the estimate, resampled to constant angle when the speed varies.
    pub fn hop(
        &mut self,
        block: Vec<f64>,
        fs: f64,
        end_s: f64,
        track: Option<&SpeedTrack>,
        s: &MonitorSettings,
    ) -> Result<HopSignal, HopSkipped> {
        let t0_s = end_s - (block.len().max(1) - 1) as f64 / fs;
        // the track of the estimates over the window, when this hop has an estimate
        let mut estimate_profile = None;
        if let Some(tracker) = self.tracker.as_mut() {
            match tracker.update(&block, fs, end_s) {
                Ok(Some(hz)) => {
                    // the estimate for this window: the track's mean over it
                    estimate_profile = tracker.profile(t0_s, end_s);
                    let mean = estimate_profile
                        .as_ref()
                        .map_or(hz, |p| window_mean_hz(p, t0_s, end_s));
                    self.estimate_rpm = Some(mean * 60.0);
                    self.estimate_error = None;
                }
                Ok(None) => {
                    self.estimate_rpm = None;
                    self.estimate_error = Some(format!(
                        "waiting for {SPAN_S} s of vibration before the first estimate"
                    ));
                    if self.input == SpeedInput::Estimate {
                        return Err(HopSkipped::Waiting);
                    }
                }
                Err(e) => {
                    self.estimate_rpm = None;
                    self.estimate_error = Some(e.to_string());
                }
            }
        }
        let profile = if self.input == SpeedInput::Estimate {
            estimate_profile.ok_or(HopSkipped::Problem(InputProblem::SpeedMissing))?
        } else {
            let track = track.ok_or(HopSkipped::Problem(InputProblem::SpeedMissing))?;
            track.profile(t0_s, end_s).map_err(|e| match e {
                NoProfile::Missing => HopSkipped::Problem(InputProblem::SpeedMissing),
                NoProfile::Stopped => HopSkipped::Stopped,
            })?
        };
        self.variation = profile.variation(t0_s, end_s);
        let shaft_hz = window_mean_hz(&profile, t0_s, end_s);
        if self.input != SpeedInput::Estimate {
            self.measured_rpm = Some(shaft_hz * 60.0);
        }
        let wanted = match s.order_tracking.as_str() {
            "always" => true,
            "off" => false,
            _ => self.variation > s.order_tracking_speed_change,
        };
        self.order_tracked = false;
        if wanted {
            // a block too short to resample is analysed at its mean speed
            if let Ok(b) = resample_for_orders(&block, fs, t0_s, &profile) {
                self.order_tracked = true;
                self.order_tracked_hops += 1;
                return Ok(HopSignal {
                    samples: b.samples,
                    fs: b.rate_hz,
                    shaft_hz: b.mean_shaft_hz,
                    order_tracked: true,
                });
            }
        }
        Ok(HopSignal {
            samples: block,
            fs,
            shaft_hz,
            order_tracked: false,
        })
    }

    /// The /diagnostics values of the speed: its source, the estimate next to the
    /// measured speed and their difference, the variation, order tracking.
    pub fn key_values(&self) -> Vec<(&'static str, String)> {
        let source = match self.input {
            SpeedInput::ShaftSpeed => "shaft_speed",
            SpeedInput::Float64 => "float64",
            SpeedInput::JointState => "joint_state",
            SpeedInput::Tacho => "tacho",
            SpeedInput::Estimate => "estimate",
        };
        let mut kv = vec![("speed_source", source.to_string())];
        if self.tracker.is_some() {
            let est = self
                .estimate_rpm
                .map_or("none".into(), |r| format!("{r:.1}"));
            kv.push(("speed_estimate_rpm", est));
            if let Some(e) = &self.estimate_error {
                kv.push(("speed_estimate_error", e.clone()));
            }
        }
        if let Some(m) = self.measured_rpm {
            kv.push(("speed_measured_rpm", format!("{m:.1}")));
            if let Some(e) = self.estimate_rpm {
                kv.push((
                    "speed_estimate_difference_pct",
                    format!("{:.2}", 100.0 * (e - m) / m),
                ));
            }
        }
        kv.push((
            "speed_variation_pct",
            format!("{:.2}", 100.0 * self.variation),
        ));
        kv.push(("order_tracked", self.order_tracked.to_string()));
        kv.push(("order_tracked_hops", self.order_tracked_hops.to_string()));
        kv
    }
}

//! One vibration channel of the monitor: its rolling window, the evidence accumulated
//! over hops, the alarm with hysteresis ([`verdict`]), the reports of its hops
//! ([`HopResult`]), its /diagnostics status ([`status`]) and the speed of its hops
//! ([`speed`], [`speed_estimator`]).
//!
//! Each hop: the block's per-path envelope spectra feed the channel's [`Evidence`]
//! (orders of the shaft speed, forgetting time `evidence_time_s`; a speed or load jump
//! restarts it), the verdict is decided from the accumulated spectra, and the alarm
//! latches it: a fault (or a higher level) is raised after `alarm_raise_hops`
//! consecutive hops, cleared after `alarm_clear_hops`. /diagnostics carries the
//! evidence's own verdict of the hop (`evidence_fault`) next to the alarm (`fault`).
//!
//! Beside the hop window, the channel keeps a long block (its newest `long_block_s` of
//! one steady speed, [`LongBlock`]) and diagnoses it as `bearing diagnose` diagnoses a
//! record: once a diagnosis of the current block is in, the alarm follows that verdict
//! (and its severity), so that on a stationary signal the monitor says what the diagnosis
//! says; before it (the first seconds, a speed change, a run-up in orders) the alarm
//! follows the accumulated evidence of the hops.

use std::time::Instant;

pub mod speed;
pub mod speed_estimator;
pub mod status;
pub mod verdict;

use crate::bearing::Bearing;
use crate::diagnosis::evidence::{Evidence, Restart};
use crate::diagnosis::{self, AnalysisConfig, Fault, Level, Unit};
use crate::monitor::expectations::ExpectationCache;
use crate::monitor::failures::AnalysisFailures;
use crate::monitor::hop_report::{inner_race_slip, model_lines, spectra, HopResult};
use crate::monitor::settings::MonitorSettings;
use crate::monitor::{
    continuity_problem, Continuity, InputQuality, Latch, LongBlock, LongDiagnoser, LongSlot,
    LongVerdicts, RollingWindow, SpeedTrack, TrendFeed, WindowConfig,
};

pub use speed::{ChannelSpeed, HopSignal, HopSkipped};
pub use status::{ChannelStatus, StatusLevel, PROBLEM_HOLD_S};
pub use verdict::LastResult;

/// Slip searched around the kinematic fault lines (the library's default is 3 %): the
/// monitor measures the speed on every hop, so the slip is the bearing's own (1-2 %);
/// at 1 s windows (1 Hz bins) a wider search let one family's comb sit on another's
/// lines (fan-end IR014: a BPFO comb at slip 0.970 on BPFI's shaft sidebands).
const MONITOR_SLIP: f64 = 0.02;
/// The ball and cage families are searched this much lower still, down to the library's
/// 0.97: rolling elements slip more than the races, and only downwards (on fan-end ball
/// record 291 the 2 x BSF comb sits at slip 0.975; with it the monitor names ball on
/// B014 1/2/3 HP, docs/diagnosis-evaluation.md).
const ROLLING_ELEMENT_EXTRA_SLIP: f64 = 0.01;

/// The analysis settings of every hop. The speed input is used as it is: a refinement per
/// 1 s window would move the orders grid of the accumulated evidence from hop to hop
/// (measured: 15 instead of 13 disagreements in tests/monitor_verdict.rs); the speed from
/// the vibration is `speed_input: estimate`. The kurtogram reads the samples new since
/// the previous hop (measured: with a whole kurtogram per 1 s window, the slowest hops
/// of the monitor bench were the kurtogram's, a third of a hop's cost).
fn monitor_config(settings: &MonitorSettings, window_s: f64) -> AnalysisConfig {
    AnalysisConfig {
        kurtogram_newest_fraction: (settings.hop_s / window_s).clamp(0.05, 1.0),
        slip_min: 1.0 - MONITOR_SLIP,
        slip_max: 1.0 + MONITOR_SLIP,
        rolling_element_extra_slip: ROLLING_ELEMENT_EXTRA_SLIP,
        speed_refine_range: 0.0,
        ..AnalysisConfig::default()
    }
}

/// A vibration channel (`frame_id`).
pub struct Channel {
    /// The sensor frame (hardware_id in /diagnostics).
    pub frame_id: String,
    /// Its analysis window [s] ([`MonitorSettings::analysis_window_s`]).
    pub window_s: f64,
    window: RollingWindow,
    evidence: Evidence,
    fault_alarm: Latch<Fault>,
    iso_alarm: Latch<Level>,
    /// Evidence restarts (speed or load jumps) and the latest reason.
    pub evidence_restarts: u64,
    pub last_restart: Option<String>,
    /// Latest result.
    pub last: Option<LastResult>,
    /// Hops analysed / failed / batches rejected.
    pub hops: u64,
    /// Hops whose diagnosis failed (counted, named and levelled in /diagnostics).
    pub failures: AnalysisFailures,
    /// Last diagnosis error.
    pub last_error: Option<String>,
    /// Hop latencies (arrival of the last sample -> report built) [ms], newest last.
    pub latencies_ms: Vec<f64>,
    /// Problems of this channel's input (bounded tally, see [`InputQuality`]).
    pub quality: InputQuality,
    /// The speed of its hops: estimate, order tracking.
    pub speed: ChannelSpeed,
    long: LongBlock,
    long_slot: LongSlot,
    /// The sequence of the newest long result read from the slot.
    long_seen: u64,
    long_verdicts: LongVerdicts,
    /// The channel's trend (`None` only if its settings were refused: see
    /// [`Channel::set_trend`]).
    pub trend: Option<TrendFeed>,
}

impl Channel {
    /// A new channel with `window_s` windows every `hop_s` whose first hop waits
    /// `first_hop_delay` of a hop more than the window fill (see [`crate::monitor::hop_stagger`]).
    pub fn new(
        frame_id: &str,
        s: &MonitorSettings,
        window_s: f64,
        first_hop_delay: f64,
    ) -> Channel {
        Channel {
            frame_id: frame_id.to_string(),
            window_s,
            window: RollingWindow::new(WindowConfig {
                window_s,
                hop_s: s.hop_s,
                first_hop_delay,
                ..WindowConfig::default()
            }),
            evidence: Evidence::new(s.evidence()),
            fault_alarm: Latch::new(Fault::None),
            iso_alarm: Latch::new(Level::Ok),
            evidence_restarts: 0,
            last_restart: None,
            last: None,
            hops: 0,
            failures: AnalysisFailures::default(),
            last_error: None,
            latencies_ms: Vec::new(),
            quality: InputQuality::default(),
            speed: ChannelSpeed::new(s),
            long: LongBlock::new(crate::monitor::LongBlockConfig {
                min_s: 2.0 * window_s,
                ..s.long_block()
            }),
            long_slot: LongSlot::default(),
            long_seen: 0,
            long_verdicts: LongVerdicts::default(),
            trend: TrendFeed::new(s.trend(), s.trend_interval_s, None).ok(),
        }
    }

    /// Gives the channel its trend feed (a resumed one, or the one a restarted channel
    /// carries on with), under the settings `s`.
    pub fn set_trend(&mut self, feed: Option<TrendFeed>, s: &MonitorSettings) {
        self.trend = match feed {
            Some(mut f) => {
                if f.reconfigure(s.trend(), s.trend_interval_s).is_err() {
                    eprintln!("warning: trend settings not changed (refused by the engine)");
                }
                Some(f)
            }
            None => TrendFeed::new(s.trend(), s.trend_interval_s, None).ok(),
        };
    }

    /// The long block starts again (window restart, speed or load jump, a hop in orders):
    /// its verdict is dropped with it.
    fn restart_long_block(&mut self) {
        self.long.restart();
        self.long_verdicts.forget();
    }

    /// Reads the long block's newest result: a diagnosis of the current block becomes the
    /// verdict in force; a failure is counted and named like a failed hop.
    fn read_long_result(&mut self, now_s: f64) {
        let Some(r) = self.long_slot.newer_than(self.long_seen) else {
            return;
        };
        self.long_seen = r.sequence;
        if r.generation != self.long.generation() {
            return; // the block restarted since: stale
        }
        match r.diagnosis {
            Ok(diagnosis) => self.long_verdicts.take(diagnosis, r.len_s),
            Err(e) => {
                self.failures.record(now_s, e.clone());
                self.last_error = Some(e);
            }
        }
    }

    /// The input checks dropped a batch of this channel: the window bridges its hole
    /// and the evidence goes on (see [`RollingWindow::dropped_batch`]).
    pub fn dropped_batch(&mut self) {
        self.window.dropped_batch();
    }

    /// Appends a batch (samples in m/s^2, first at `stamp_s`); when a hop is due, runs
    /// the diagnosis at the speed of `speed` (None: stale; see [`ChannelSpeed::hop`]) and
    /// returns what it reports. `arrived` (wall-clock
    /// arrival of the batch) feeds the hop-latency figures; `None` records none (replay).
    /// Stream problems (gap, rate change, duplicate or out-of-order stamp) and a due hop
    /// without a fresh speed are counted in `quality` at `now_s`.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        arrived: Option<Instant>,
        now_s: f64,
        stamp_s: f64,
        rate_hz: f64,
        samples: &[f64],
        speed: Option<&SpeedTrack>,
        bearing: &Bearing,
        settings: &MonitorSettings,
        cache: &ExpectationCache,
        long: &LongDiagnoser,
    ) -> Option<HopResult> {
        let appended = self.window.push(stamp_s, rate_hz, samples);
        if let Some(problem) = continuity_problem(&appended, rate_hz) {
            self.quality.record(problem, now_s);
        }
        match appended {
            Err(e) => {
                self.last_error = Some(e.to_string());
                return None;
            }
            Ok(Continuity::Gap(_) | Continuity::RateChanged(_)) => self.restart_long_block(),
            Ok(_) => {}
        }
        self.long.push(rate_hz, samples);
        let bins = (settings.model_speed_bin_rpm, settings.model_load_bin_n);
        if self.hops == 0 && settings.use_model {
            // ask for the model early, so that the first hop has its prediction
            if let Some(rpm) = self.speed.expected_rpm(speed, settings) {
                let _ = cache.get_or_request(bearing, rpm, settings.load_n, rate_hz, bins);
            }
        }
        let (end_s, block) = self.window.take_if_due()?;
        let hop = match self.speed.hop(block, rate_hz, end_s, speed, settings) {
            Ok(hop) => hop,
            Err(HopSkipped::Problem(p)) => {
                self.quality.record(p, now_s);
                return None;
            }
            // a stopped shaft (0 r/min) is flagged where the speed arrives
            Err(HopSkipped::Stopped | HopSkipped::Waiting) => return None,
        };
        let (block, fs, shaft_hz) = (hop.samples, hop.fs, hop.shaft_hz);
        let rpm = shaft_hz * 60.0;
        let prediction = if settings.use_model {
            cache.get_or_request(bearing, rpm, settings.load_n, rate_hz, bins)
        } else {
            None
        };
        let expectation = prediction.as_ref().map(|p| &p.expectation);
        let config = monitor_config(settings, self.window_s);
        let unit = Unit::MetersPerSecondSquared;
        let spectra_of_block =
            match diagnosis::block_spectra(&block, fs, unit, shaft_hz, bearing, &config) {
                Ok(s) => s,
                Err(e) => {
                    self.failures.record(now_s, e.to_string());
                    self.last_error = Some(e.to_string());
                    return None;
                }
            };
        self.failures.succeeded();
        let update = if hop.order_tracked {
            Evidence::update_in_orders
        } else {
            Evidence::update
        };
        let restart = update(
            &mut self.evidence,
            end_s,
            shaft_hz,
            settings.load_n,
            self.window_s,
            &spectra_of_block.paths,
        );
        if let Some(r) = restart.filter(|r| *r != Restart::Started) {
            self.evidence_restarts += 1;
            self.last_restart = Some(r.to_string());
            self.restart_long_block();
        }
        let generation = self.long.generation();
        let job = self.long.hop(end_s, shaft_hz, hop.order_tracked);
        if self.long.generation() != generation {
            self.long_verdicts.forget(); // a speed change or a hop in orders restarted it
        }
        if let Some(job) = job {
            if !long.submit(job, bearing, expectation, &self.long_slot) {
                self.long.refused();
            }
        }
        self.read_long_result(now_s);
        let accumulated = self.evidence.spectra(shaft_hz);
        let d = diagnosis::decide(
            &spectra_of_block,
            &accumulated,
            self.evidence.averages(),
            bearing,
            &config,
            expectation,
        );
        self.hops += 1;
        let verdict = self.long_verdicts.in_force().map(|v| &v.diagnosis);
        let defect_m = verdict
            .unwrap_or(&d)
            .severity
            .equivalent_defect_um
            .unwrap_or(settings.warn_defect_um)
            * 1e-6;
        let lines = model_lines(
            prediction.as_ref(),
            defect_m,
            bearing,
            shaft_hz,
            &spectra_of_block.accel,
            fs,
            inner_race_slip(&d),
        );
        let mut report = self.report(&d, end_s, bearing, rpm, settings);
        report.lines = lines;
        if let Some(last) = self.last.as_mut() {
            last.model_used = prediction.is_some();
        }
        let spectra = if settings.publish_spectrum {
            spectra(&block, fs, &d, &report, settings.spectrum_max_bins)
        } else {
            Vec::new()
        };
        // the trend point before the latency is taken: its cost is the hop's
        let trend = self.trend.as_mut().and_then(|f| {
            f.on_window(end_s, &block, fs, shaft_hz, bearing)
                .ok()
                .flatten()
        });
        if let Some(arrived) = arrived {
            self.latencies_ms
                .push(arrived.elapsed().as_secs_f64() * 1e3);
            if self.latencies_ms.len() > 10_000 {
                self.latencies_ms.drain(..5_000);
            }
        }
        Some(HopResult {
            report,
            spectra,
            speed_estimate_rpm: self.speed.estimate_rpm,
            trend,
        })
    }
}

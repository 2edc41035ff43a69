//! One vibration channel of the monitor: its rolling window, the diagnosis on each hop,
//! and the messages built from it (FaultSeverity, DiagnosticSpectrum, DiagnosticStatus).

use std::time::Instant;

use crate::bearing::{fault_frequencies, Bearing};
use crate::diagnosis::{self, AnalysisConfig, Diagnosis, Fault, Level, Unit};
use crate::dsp::{amplitude_spectrum, Spectrum, Window};
use crate::monitor::{
    continuity_problem, InputProblem, InputQuality, ProblemLevel, RollingWindow, WindowConfig,
};
use crate::ros::diagnostics::AnalysisFailures;
use crate::ros::messages::builtin_interfaces::Time;
use crate::ros::messages::diagnostic_msgs::DiagnosticStatus;
use crate::ros::messages::std_msgs::Header;
use crate::ros::messages::{DiagnosticSpectrum, FaultSeverity};
use crate::ros::reports::MarkedLine;

use super::expectations::ExpectationCache;
use super::params::MonitorSettings;

/// The wire name of a fault family (`FaultSeverity.fault`).
pub fn fault_name(f: Fault) -> &'static str {
    match f {
        Fault::InnerRace => "inner_race",
        Fault::OuterRace => "outer_race",
        Fault::Ball => "ball",
        Fault::Cage => "cage",
        Fault::None => "none",
    }
}

fn level_byte(l: Level) -> u8 {
    match l {
        Level::Ok => FaultSeverity::OK,
        Level::Warn => FaultSeverity::WARN,
        Level::Error => FaultSeverity::ERROR,
    }
}

/// The latest result of a channel, for /diagnostics.
#[derive(Debug, Clone)]
pub struct LastResult {
    /// Fault family name.
    pub fault: &'static str,
    /// Confidence 0..1.
    pub confidence: f64,
    /// Severity index 0..1.
    pub severity: f64,
    /// OK / WARN / ERROR.
    pub level: u8,
    /// Shaft speed used [r/min].
    pub rpm: f64,
    /// Kinematic BPFI at that speed [Hz].
    pub bpfi_hz: f64,
    /// The diagnosis reason.
    pub reason: String,
    /// Whether the model's curve was used.
    pub model_used: bool,
}

/// Outputs of one hop.
pub struct HopOutput {
    /// The fault report.
    pub severity: FaultSeverity,
    /// Raw and envelope spectra (empty when not published).
    pub spectra: Vec<DiagnosticSpectrum>,
}

/// A vibration channel (`frame_id`).
pub struct Channel {
    /// The sensor frame (hardware_id in /diagnostics).
    pub frame_id: String,
    window: RollingWindow,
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
}

/// Problems younger than this show in a channel's /diagnostics message and level [s]
/// (older ones stay in the `input_*` counters).
pub const PROBLEM_HOLD_S: f64 = 10.0;

impl Channel {
    /// A new channel with `window_s` / `hop_s` windows.
    pub fn new(frame_id: &str, s: &MonitorSettings) -> Channel {
        Channel {
            frame_id: frame_id.to_string(),
            window: RollingWindow::new(WindowConfig {
                window_s: s.window_s,
                hop_s: s.hop_s,
                ..WindowConfig::default()
            }),
            last: None,
            hops: 0,
            failures: AnalysisFailures::default(),
            last_error: None,
            latencies_ms: Vec::new(),
            quality: InputQuality::default(),
        }
    }

    /// Appends a batch (samples in m/s^2, first at `stamp_s`); when a hop is due, runs
    /// the diagnosis at `rpm` and returns the messages to publish. `arrived` (wall-clock
    /// arrival of the batch) feeds the hop-latency figures; `None` records none (replay).
    /// Stream problems (gap, rate change, duplicate or out-of-order stamp) and a due hop
    /// without a fresh speed (`rpm` None) are counted in `quality` at `now_s`.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        arrived: Option<Instant>,
        now_s: f64,
        stamp_s: f64,
        rate_hz: f64,
        samples: &[f64],
        rpm: Option<f64>,
        bearing: &Bearing,
        settings: &MonitorSettings,
        cache: &ExpectationCache,
    ) -> Option<HopOutput> {
        let appended = self.window.push(stamp_s, rate_hz, samples);
        if let Some(problem) = continuity_problem(&appended, rate_hz) {
            self.quality.record(problem, now_s);
        }
        if let Err(e) = appended {
            self.last_error = Some(e.to_string());
            return None;
        }
        let (end_s, block) = self.window.take_if_due()?;
        let Some(rpm) = rpm else {
            self.quality.record(InputProblem::SpeedMissing, now_s);
            return None;
        };
        // a stopped shaft (0 r/min) is flagged where the speed arrives
        let rpm = Some(rpm).filter(|r| *r > 0.0)?;
        let expectation = if settings.use_model {
            cache.get_or_request(
                bearing,
                rpm,
                settings.load_n,
                rate_hz,
                (settings.model_speed_bin_rpm, settings.model_load_bin_n),
            )
        } else {
            None
        };
        let config = AnalysisConfig::default();
        let result = diagnosis::analyze(
            &block,
            rate_hz,
            Unit::MetersPerSecondSquared,
            rpm / 60.0,
            bearing,
            &config,
            expectation.as_ref(),
        );
        let d = match result {
            Ok(d) => d,
            Err(e) => {
                self.failures.record(now_s, e.to_string());
                self.last_error = Some(e.to_string());
                return None;
            }
        };
        self.failures.succeeded();
        self.hops += 1;
        let header = Header::new(Time::from_nanos((end_s * 1e9) as i64), &self.frame_id);
        let severity = self.report(&d, header.clone(), bearing, rpm, expectation.is_some());
        let spectra = if settings.publish_spectrum {
            spectra(
                &block,
                rate_hz,
                &d,
                header,
                &severity,
                settings.spectrum_max_bins,
            )
        } else {
            Vec::new()
        };
        if let Some(arrived) = arrived {
            self.latencies_ms
                .push(arrived.elapsed().as_secs_f64() * 1e3);
            if self.latencies_ms.len() > 10_000 {
                self.latencies_ms.drain(..5_000);
            }
        }
        Some(HopOutput { severity, spectra })
    }

    fn report(
        &mut self,
        d: &Diagnosis,
        header: Header,
        bearing: &Bearing,
        rpm: f64,
        model_used: bool,
    ) -> FaultSeverity {
        let f = fault_frequencies(bearing, rpm / 60.0);
        let mut m = FaultSeverity::kinematics(header, &bearing.id, rpm, &f);
        m.fault = fault_name(d.fault).to_string();
        m.confidence = d.confidence;
        m.severity_index = d.severity.index;
        m.level = level_byte(d.severity.level);
        m.equivalent_defect_um = d.severity.equivalent_defect_um.unwrap_or(0.0);
        m.calibrated = d.severity.calibrated;
        m.velocity_rms_mm_s = d.velocity_rms_mm_s;
        m.iso_zone = format!("{:?}", d.iso_zone);
        if let Some(fam) = d
            .families
            .iter()
            .find(|fr| fr.family.name() == d.fault_family_name())
        {
            for (h, hz) in (1..=3).map(|h| (h, f64::from(h) * fam.expected_hz)) {
                let line = MarkedLine {
                    name: format!("{h}x{}", fam.family.name()),
                    hz,
                };
                let measured = d
                    .envelope_spectrum
                    .values
                    .get(d.envelope_spectrum.bin(hz))
                    .map_or(0.0, |v| v.max(0.0).sqrt());
                m.push_line(&line, 0.0, measured);
            }
        }
        self.last = Some(LastResult {
            fault: fault_name(d.fault),
            confidence: d.confidence,
            severity: d.severity.index,
            level: m.level,
            rpm,
            bpfi_hz: f.bpfi_hz,
            reason: d.reason.clone(),
            model_used,
        });
        m
    }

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
    ) -> DiagnosticStatus {
        let mut quality = self.quality.clone();
        quality.merge(shared);
        let (level, message) = match (stale, &self.last) {
            (Some(why), _) => (DiagnosticStatus::STALE, why.to_string()),
            (None, None) => (
                DiagnosticStatus::OK,
                "waiting for the first full window".into(),
            ),
            (None, Some(r)) => (r.level, format!("{}: {}", r.fault, r.reason)),
        };
        let (level, message) = match quality.recent(now_s, PROBLEM_HOLD_S) {
            Some((worst, problems)) => {
                let floor = match worst {
                    ProblemLevel::Warn => DiagnosticStatus::WARN,
                    ProblemLevel::Error => DiagnosticStatus::ERROR,
                };
                let level = if level == DiagnosticStatus::STALE {
                    level
                } else {
                    level.max(floor)
                };
                (level, format!("input problems: {problems} | {message}"))
            }
            None => (level, message),
        };
        let (level, message) = match self.failures.status(now_s, PROBLEM_HOLD_S) {
            Some((floor, failed)) if level != DiagnosticStatus::STALE => {
                (level.max(floor), format!("{failed} | {message}"))
            }
            _ => (level, message),
        };
        let r = self.last.as_ref();
        let mut s = DiagnosticStatus::new(level, name, &message, &self.frame_id)
            .with_value("fault", r.map_or("none", |r| r.fault))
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
            .with_value("hops", self.hops)
            .with_value("failed_hops", self.failures.total);
        if let Some((p50, p99, max)) = self.latency_figures() {
            s = s
                .with_value("hop_latency_p50_ms", format!("{p50:.2}"))
                .with_value("hop_latency_p99_ms", format!("{p99:.2}"))
                .with_value("hop_latency_max_ms", format!("{max:.2}"));
        }
        if let Some(e) = &self.last_error {
            s = s.with_value("last_error", e);
        }
        for (key, value) in quality.key_values() {
            s = s.with_value(&key, value);
        }
        s
    }
}

trait FaultFamilyName {
    fn fault_family_name(&self) -> &'static str;
}

impl FaultFamilyName for Diagnosis {
    fn fault_family_name(&self) -> &'static str {
        match self.fault {
            Fault::InnerRace => diagnosis::FaultFamily::InnerRace.name(),
            Fault::OuterRace => diagnosis::FaultFamily::OuterRace.name(),
            Fault::Ball => diagnosis::FaultFamily::Ball.name(),
            Fault::Cage => diagnosis::FaultFamily::Cage.name(),
            Fault::None => "",
        }
    }
}

/// Peak-hold decimation to at most `max_bins` bins (a line never disappears).
pub fn decimate(s: &Spectrum, max_bins: usize) -> Spectrum {
    let factor = s.values.len().div_ceil(max_bins.max(1)).max(1);
    Spectrum {
        start_hz: s.start_hz,
        step_hz: s.step_hz * factor as f64,
        values: s
            .values
            .chunks(factor)
            .map(|c| c.iter().copied().fold(0.0, f64::max))
            .collect(),
    }
}

fn spectra(
    block: &[f64],
    fs: f64,
    d: &Diagnosis,
    header: Header,
    report: &FaultSeverity,
    max_bins: usize,
) -> Vec<DiagnosticSpectrum> {
    let mut lines = vec![MarkedLine {
        name: "FR".into(),
        hz: report.shaft_rpm / 60.0,
    }];
    for (name, hz) in [
        ("BPFI", report.bpfi_hz),
        ("BPFO", report.bpfo_hz),
        ("BSF", report.bsf_hz),
        ("FTF", report.ftf_hz),
    ] {
        lines.push(MarkedLine {
            name: name.into(),
            hz,
        });
        lines.push(MarkedLine {
            name: format!("2x{name}"),
            hz: 2.0 * hz,
        });
    }
    let mut out = Vec::new();
    if let Ok(raw) = amplitude_spectrum(block, fs, Window::Hann) {
        out.push(DiagnosticSpectrum::from_spectrum(
            header.clone(),
            DiagnosticSpectrum::RAW,
            &decimate(&raw, max_bins),
            &lines,
        ));
    }
    out.push(DiagnosticSpectrum::from_spectrum(
        header,
        DiagnosticSpectrum::ENVELOPE,
        &decimate(&d.envelope_spectrum, max_bins),
        &lines,
    ));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_peaks_and_bounds_the_size() {
        let mut values = vec![0.0; 100_000];
        values[77_777] = 5.0;
        let s = Spectrum {
            start_hz: 0.0,
            step_hz: 0.25,
            values,
        };
        let d = decimate(&s, 4096);
        assert!(d.values.len() <= 4096);
        assert_eq!(d.values.iter().copied().fold(0.0, f64::max), 5.0);
        let k = d.values.iter().position(|&v| v == 5.0).unwrap();
        assert!((d.frequency(k) - 77_777.0 * 0.25).abs() <= d.step_hz);
    }
}

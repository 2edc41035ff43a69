//! Filling the bearing_monitor messages from the core's results (spectra, fault
//! frequencies), so the node wiring only moves values, never reformats them.

use super::messages::builtin_interfaces::Time;
use super::messages::std_msgs::Header;
use super::messages::{ConditionTrend, DiagnosticSpectrum, FaultSeverity};
use crate::bearing::FaultFrequencies;
use crate::dsp::Spectrum;
use crate::monitor::TrendUpdate;
use crate::trend::indicators::{INDICATOR_COUNT, INDICATOR_NAMES};
use crate::trend::AlarmStage;

/// A marked line of a spectrum (the core's: a hop's spectra mark them).
pub use crate::monitor::MarkedLine;

impl DiagnosticSpectrum {
    /// The message for `spectrum` of `kind` (`RAW`, `ENVELOPE`, `MODEL`) with `lines`
    /// marked. Magnitudes are narrowed to f32 (the wire type).
    pub fn from_spectrum(
        header: Header,
        kind: u8,
        spectrum: &Spectrum,
        lines: &[MarkedLine],
    ) -> Self {
        Self {
            header,
            kind,
            start_hz: spectrum.start_hz,
            step_hz: spectrum.step_hz,
            magnitudes: spectrum.values.iter().map(|&v| v as f32).collect(),
            line_names: lines.iter().map(|l| l.name.clone()).collect(),
            line_hz: lines.iter().map(|l| l.hz).collect(),
        }
    }
}

/// A one-line JSON summary of a published spectrum, wrapped as
/// `{"spectrum_summary": {header, kind, start_hz, step_hz, bins, peak_hz, peak, line_names, line_hz}}`
/// (the magnitudes themselves are left out; `peak` is the largest magnitude, at `peak_hz`).
pub fn diagnostic_spectrum_summary_json(m: &DiagnosticSpectrum) -> String {
    let (peak_k, peak) =
        m.magnitudes.iter().enumerate().fold(
            (0, 0.0_f32),
            |best, (k, &v)| if v > best.1 { (k, v) } else { best },
        );
    let summary = serde_json::json!({
        "spectrum_summary": {
            "header": m.header,
            "kind": m.kind,
            "start_hz": m.start_hz,
            "step_hz": m.step_hz,
            "bins": m.magnitudes.len(),
            "peak_hz": m.start_hz + peak_k as f64 * m.step_hz,
            "peak": peak,
            "line_names": m.line_names,
            "line_hz": m.line_hz,
        }
    });
    summary.to_string()
}

impl FaultSeverity {
    /// A report for `bearing_id` at `shaft_rpm` with the kinematic fault frequencies
    /// filled in and every diagnosis field at its "nothing found" value (fault `none`,
    /// level OK, not calibrated); the diagnosis fills the rest.
    pub fn kinematics(
        header: Header,
        bearing_id: &str,
        shaft_rpm: f64,
        f: &FaultFrequencies,
    ) -> Self {
        Self {
            header,
            bearing_id: bearing_id.to_string(),
            shaft_rpm,
            bpfi_hz: f.bpfi_hz,
            bpfo_hz: f.bpfo_hz,
            bsf_hz: f.bsf_hz,
            ftf_hz: f.ftf_hz,
            fault: "none".to_string(),
            level: Self::OK,
            ..Self::default()
        }
    }

    /// Appends one expected line with its predicted and measured amplitudes [m/s^2].
    pub fn push_line(
        &mut self,
        line: &MarkedLine,
        expected_amplitude: f64,
        measured_amplitude: f64,
    ) {
        self.expected_line_names.push(line.name.clone());
        self.expected_line_hz.push(line.hz);
        self.expected_line_amplitude.push(expected_amplitude);
        self.measured_line_amplitude.push(measured_amplitude);
    }
}

/// One FaultSeverity as one line of JSON: the serde form of the generated message struct
/// (field names and order of msg/FaultSeverity.msg). The single formatter of reports for
/// `bearing replay --json` and the live monitor's `--json` output.
pub fn fault_severity_json(m: &FaultSeverity) -> String {
    // serialising a plain struct of numbers, strings and vectors cannot fail; non-finite
    // floats become `null`
    serde_json::to_string(m).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"))
}

impl ConditionTrend {
    /// The message of the trend point `u` of channel `frame_id` (stamp: the window's
    /// end) for `bearing_id`; unknown values NaN.
    pub fn from_update(u: &TrendUpdate, frame_id: &str, bearing_id: &str) -> Self {
        let p = &u.point;
        let nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
        let baseline = u.state.baseline.as_ref();
        Self {
            header: Header::new(Time::from_nanos((u.end_s * 1e9) as i64), frame_id),
            bearing_id: bearing_id.to_string(),
            shaft_rpm: u.rpm,
            indicator_names: INDICATOR_NAMES.iter().map(|n| n.to_string()).collect(),
            indicator_values: p.indicators.values().to_vec(),
            peak_m_s2: p.indicators.peak_m_s2,
            baseline_level: (0..INDICATOR_COUNT)
                .map(|i| baseline.map_or(f64::NAN, |b| b.level(i)))
                .collect(),
            baseline_log_scatter: (0..INDICATOR_COUNT)
                .map(|i| baseline.map_or(f64::NAN, |b| b.log_scatter[i]))
                .collect(),
            baseline_frozen: u.state.baseline_frozen,
            health_index: nan(p.health_index),
            alarm_stage: match p.alarm {
                AlarmStage::Ok => Self::OK,
                AlarmStage::Alert => Self::ALERT,
                AlarmStage::Danger => Self::DANGER,
            },
            rul_s: nan(p.rul.rul_s),
            rul_low_s: nan(p.rul.low_s),
            rul_high_s: nan(p.rul.high_s),
            failure_peak_m_s2: u.failure_peak_m_s2,
        }
    }
}

/// One ConditionTrend as one line of JSON, wrapped as `{"condition_trend": {...}}` (the
/// serde form of the generated struct; NaN is `null`): the live monitor's `--json` and
/// `bearing replay --json`.
pub fn condition_trend_json(m: &ConditionTrend) -> String {
    let inner = serde_json::to_string(m).unwrap_or_else(|e| format!("{{\"error\":\"{e}\"}}"));
    format!("{{\"condition_trend\":{inner}}}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::{fault_frequencies, Catalog};
    use crate::ros::messages::builtin_interfaces::Time;

    #[test]
    fn spectrum_message_keeps_axis_and_lines() {
        let s = Spectrum {
            start_hz: 0.0,
            step_hz: 0.5,
            values: vec![0.0, 1.5, 0.25],
        };
        let line = MarkedLine {
            name: "BPFI".into(),
            hz: 0.5,
        };
        let m = DiagnosticSpectrum::from_spectrum(
            Header::default(),
            DiagnosticSpectrum::ENVELOPE,
            &s,
            &[line],
        );
        assert_eq!((m.kind, m.step_hz, m.magnitudes.len()), (1, 0.5, 3));
        assert_eq!(m.magnitudes[1], 1.5);
        assert_eq!((m.line_names[0].as_str(), m.line_hz[0]), ("BPFI", 0.5));
    }

    #[test]
    fn fault_severity_carries_the_kinematics() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let f = fault_frequencies(bearing, 1797.0 / 60.0);
        let mut m = FaultSeverity::kinematics(Header::default(), "SKF-6205", 1797.0, &f);
        let line = MarkedLine {
            name: "BPFI".into(),
            hz: f.bpfi_hz,
        };
        m.push_line(&line, 0.2, 0.1);
        assert_eq!(m.bpfi_hz, f.bpfi_hz);
        assert!(m.bpfi_hz > m.bpfo_hz && m.bpfo_hz > m.ftf_hz);
        assert_eq!(
            (m.level, m.fault.as_str(), m.calibrated),
            (FaultSeverity::OK, "none", false)
        );
        assert_eq!(m.expected_line_names.len(), m.measured_line_amplitude.len());
    }

    #[test]
    fn json_lines_round_trip_and_summarise() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let f = fault_frequencies(bearing, 30.0);
        let header = Header::new(Time::from_nanos(12_500_000_000), "de_accel");
        let mut m = FaultSeverity::kinematics(header.clone(), "SKF-6205", 1800.0, &f);
        m.fault = "inner_race".into();
        m.confidence = 0.75;
        let line = fault_severity_json(&m);
        assert!(!line.contains('\n'));
        let back: FaultSeverity = serde_json::from_str(&line).unwrap();
        assert_eq!(back, m);
        let v: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(v["header"]["stamp"]["sec"], 12);
        assert_eq!(v["header"]["stamp"]["nanosec"], 500_000_000);

        let s = Spectrum {
            start_hz: 1.0,
            step_hz: 0.5,
            values: vec![0.0, 3.0, 1.0],
        };
        let lines = [MarkedLine {
            name: "BPFI".into(),
            hz: f.bpfi_hz,
        }];
        let spec = DiagnosticSpectrum::from_spectrum(header, DiagnosticSpectrum::RAW, &s, &lines);
        let v: serde_json::Value =
            serde_json::from_str(&diagnostic_spectrum_summary_json(&spec)).unwrap();
        let sum = &v["spectrum_summary"];
        assert_eq!(
            (sum["kind"].as_u64(), sum["bins"].as_u64()),
            (Some(0), Some(3))
        );
        assert_eq!(
            (sum["peak_hz"].as_f64(), sum["peak"].as_f64()),
            (Some(1.5), Some(3.0))
        );
        assert_eq!(sum["line_names"][0], "BPFI");
    }

    #[test]
    fn fault_severity_json_is_one_line_in_msg_field_order() {
        let mut m = FaultSeverity {
            fault: "inner_race".into(),
            bpfi_hz: f64::NAN,
            ..FaultSeverity::default()
        };
        m.header.frame_id = "DE".into();
        m.header.stamp.sec = 12;
        let line = fault_severity_json(&m);
        assert!(!line.contains('\n'), "{line}");
        let v: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(v["fault"], "inner_race");
        assert_eq!(v["header"]["stamp"]["sec"], 12);
        assert!(v["bpfi_hz"].is_null());
        let header_at = line.find("\"header\"").unwrap();
        let fault_at = line.find("\"fault\"").unwrap();
        assert!(header_at < fault_at);
    }
}

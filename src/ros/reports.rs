//! Filling the bearing_monitor messages from the core's results (spectra, fault
//! frequencies), so the node wiring only moves values, never reformats them.

use super::messages::std_msgs::Header;
use super::messages::{DiagnosticSpectrum, FaultSeverity};
use crate::bearing::FaultFrequencies;
use crate::dsp::Spectrum;

/// A marked line of a spectrum: its name (`BPFI`, `2xBPFI`, `BPFI-1xFR`) and frequency [Hz].
#[derive(Debug, Clone, PartialEq)]
pub struct MarkedLine {
    /// Line name.
    pub name: String,
    /// Line frequency [Hz].
    pub hz: f64,
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::{fault_frequencies, Catalog};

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

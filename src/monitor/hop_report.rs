//! What one hop reports, as plain values: the fault report ([`HopReport`]: the latched
//! alarm, the model's expected lines and what was measured at them) and the spectra
//! ([`HopSpectrum`]: raw and accumulated envelope, the same lines marked). The node maps
//! them one to one onto FaultSeverity and DiagnosticSpectrum (`ros::monitor_node::hop_messages`).

use crate::bearing::{fault_frequencies, Bearing, FaultFrequencies};
use crate::diagnosis::{Diagnosis, Fault, FaultFamily, Level};
use crate::dsp::{amplitude_spectrum, tone_amplitudes, Spectrum, Window};
use crate::model::expected_line_frequencies;

use super::expectations::{message_line_name, Prediction, HARMONICS, SIDEBANDS};
use super::TrendUpdate;

/// A marked line of a spectrum: its name (`BPFI`, `2xBPFI`, `BPFI-1xFR`) and frequency [Hz].
#[derive(Debug, Clone, PartialEq)]
pub struct MarkedLine {
    /// Line name.
    pub name: String,
    /// Line frequency [Hz].
    pub hz: f64,
}

/// The fault report of one hop of one channel (FaultSeverity's fields).
#[derive(Debug, Clone, PartialEq)]
pub struct HopReport {
    /// The hop window's last sample [s] (the report's stamp).
    pub end_s: f64,
    /// The channel.
    pub frame_id: String,
    /// The monitored bearing.
    pub bearing_id: String,
    /// The hop's shaft speed [r/min].
    pub shaft_rpm: f64,
    /// The kinematic fault frequencies at that speed.
    pub frequencies: FaultFrequencies,
    /// The latched fault.
    pub fault: Fault,
    /// The verdict's confidence (0 when the latched fault is not the verdict's).
    pub confidence: f64,
    /// The verdict's severity index 0..1.
    pub severity_index: f64,
    /// The latched level (ISO zone and fault).
    pub level: Level,
    /// The verdict's equivalent defect [um]; NaN when not known.
    pub equivalent_defect_um: f64,
    /// Whether the severity is calibrated by the model.
    pub calibrated: bool,
    /// Overall velocity RMS [mm/s].
    pub velocity_rms_mm_s: f64,
    /// The ISO 10816-3 zone's name.
    pub iso_zone: String,
    /// The model's lines, predicted and measured.
    pub lines: Vec<ReportLine>,
}

/// Which spectrum a [`HopSpectrum`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectrumKind {
    /// The hop block's amplitude spectrum.
    Raw,
    /// The (accumulated) envelope spectrum the verdict was decided on.
    Envelope,
}

/// One published spectrum of a hop: decimated, with the lines marked.
#[derive(Debug, Clone, PartialEq)]
pub struct HopSpectrum {
    pub kind: SpectrumKind,
    pub spectrum: Spectrum,
    pub marks: Vec<MarkedLine>,
}

/// Outputs of one hop.
#[derive(Debug, Clone)]
pub struct HopResult {
    /// The fault report.
    pub report: HopReport,
    /// Raw and envelope spectra (empty when not published).
    pub spectra: Vec<HopSpectrum>,
    /// The speed estimated from the hop's vibration (`speed_estimate`) [r/min], when
    /// estimated.
    pub speed_estimate_rpm: Option<f64>,
    /// The channel's trend point, when one fell due at this hop (`condition_trend`).
    pub trend: Option<TrendUpdate>,
}

/// The wire name of a fault family (`FaultSeverity.fault`): [`Fault::name`].
pub fn fault_name(f: Fault) -> &'static str {
    f.name()
}

/// The level's name in texts.
pub fn level_text(l: Level) -> &'static str {
    match l {
        Level::Ok => "OK",
        Level::Warn => "WARN",
        Level::Error => "ERROR",
    }
}

/// One model line of a report: name, frequency at the current speed, predicted amplitude
/// (NaN until the model's prediction is ready), measured amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportLine {
    pub name: String,
    pub hz: f64,
    pub expected: f64,
    pub measured: f64,
}

/// The model's lines (1..3 x BPFI, +-1, +-2 x f_r) at `shaft_hz`: predicted at
/// `defect_m` from `prediction` (NaN without one), measured in `accel` (m/s^2, rate
/// `fs`) at the line times the inner race's fitted slip `slip`.
pub fn model_lines(
    prediction: Option<&Prediction>,
    defect_m: f64,
    bearing: &Bearing,
    shaft_hz: f64,
    accel: &[f64],
    fs: f64,
    slip: f64,
) -> Vec<ReportLine> {
    let (names, orders, expected): (Vec<String>, Vec<f64>, Vec<f64>) = match prediction {
        Some(p) => (
            p.lines.lines.iter().map(|l| l.0.clone()).collect(),
            p.lines.lines.iter().map(|l| l.1).collect(),
            p.lines.at(defect_m),
        ),
        None => {
            let bpfi = fault_frequencies(bearing, shaft_hz).bpfi_hz;
            let lines = expected_line_frequencies(bpfi, shaft_hz, HARMONICS, SIDEBANDS);
            let n = lines.len();
            (
                lines.iter().map(|l| message_line_name(&l.0)).collect(),
                lines.iter().map(|l| l.1 / shaft_hz).collect(),
                vec![f64::NAN; n],
            )
        }
    };
    let lines: Vec<(String, f64, f64)> = names
        .into_iter()
        .zip(orders)
        .zip(expected)
        .filter(|((_, order), _)| order * shaft_hz < 0.45 * fs)
        .map(|((name, order), expected)| (name, order * shaft_hz, expected))
        .collect();
    let at: Vec<f64> = lines.iter().map(|l| l.1 * slip).collect();
    let measured = tone_amplitudes(accel, fs, &at);
    lines
        .into_iter()
        .zip(measured)
        .map(|((name, hz, expected), measured)| ReportLine {
            measured,
            name,
            hz,
            expected,
        })
        .collect()
}

/// The inner race's fitted slip in the primary path (1 when not fitted).
pub fn inner_race_slip(d: &Diagnosis) -> f64 {
    d.families
        .iter()
        .find(|f| f.family == FaultFamily::InnerRace)
        .map_or(1.0, |f| f.slip)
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

/// The raw spectrum of `block` and the (accumulated) envelope spectrum of `d`, with the
/// kinematic lines of `report` and its model lines marked.
pub fn spectra(
    block: &[f64],
    fs: f64,
    d: &Diagnosis,
    report: &HopReport,
    max_bins: usize,
) -> Vec<HopSpectrum> {
    let mut marks = vec![MarkedLine {
        name: "FR".into(),
        hz: report.shaft_rpm / 60.0,
    }];
    let f = &report.frequencies;
    for (name, hz) in [
        ("BPFI", f.bpfi_hz),
        ("BPFO", f.bpfo_hz),
        ("BSF", f.bsf_hz),
        ("FTF", f.ftf_hz),
    ] {
        marks.push(MarkedLine {
            name: name.into(),
            hz,
        });
        marks.push(MarkedLine {
            name: format!("2x{name}"),
            hz: 2.0 * hz,
        });
    }
    for l in &report.lines {
        if !marks.iter().any(|m| m.name == l.name) {
            marks.push(MarkedLine {
                name: l.name.clone(),
                hz: l.hz,
            });
        }
    }
    let mut out = Vec::new();
    if let Ok(raw) = amplitude_spectrum(block, fs, Window::Hann) {
        out.push(HopSpectrum {
            kind: SpectrumKind::Raw,
            spectrum: decimate(&raw, max_bins),
            marks: marks.clone(),
        });
    }
    out.push(HopSpectrum {
        kind: SpectrumKind::Envelope,
        spectrum: decimate(&d.envelope_spectrum, max_bins),
        marks,
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;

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

    #[test]
    fn without_a_prediction_the_lines_are_named_and_measured_but_not_predicted() {
        let bearing = Catalog::builtin().get("SKF-6205").unwrap();
        let (fs, fr) = (12_000.0, 29.95);
        let bpfi = fault_frequencies(bearing, fr).bpfi_hz;
        let x = crate::dsp::synthetic::tone(12_000, fs, 2.0 * bpfi, 0.3, 0.0);
        let lines = model_lines(None, 5e-6, bearing, fr, &x, fs, 1.0);
        let names: Vec<&str> = lines.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(
            &names[..5],
            ["BPFI", "BPFI+1xFR", "BPFI-1xFR", "BPFI+2xFR", "BPFI-2xFR"]
        );
        assert_eq!(lines.len(), 15);
        let two = lines.iter().find(|l| l.name == "2xBPFI").unwrap();
        assert!((two.measured - 0.3).abs() < 0.01 && (two.hz - 2.0 * bpfi).abs() < 1e-9);
        assert!(lines.iter().all(|l| l.expected.is_nan()));
    }
}

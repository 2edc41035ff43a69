//! The report of one diagnosis (serde-serialisable) and the model expectation input.

use super::decision::{FamilyVerdict, Fault, PathVerdict};
use super::families::FaultFamily;
use super::levels::OverallLevels;
use super::search::{LineResult, Thresholds};
use super::severity::{DefectCurve, Severity};
use crate::dsp::Spectrum;
use serde::Serialize;

/// What the defect model expects, at the current speed and load.
#[derive(Debug, Clone, PartialEq)]
pub struct Expectation {
    /// The family the curve describes (the model's defect: inner race).
    pub family: FaultFamily,
    /// Predicted acceleration-spectrum amplitude [m/s^2] of the family's fundamental
    /// versus defect size [m].
    pub defect_curve: DefectCurve,
}

impl Expectation {
    /// From the model's curve points (defect_m, predicted amplitude [m/s^2]), e.g.
    /// `model::expected_lines::defect_amplitude_curve`, for `family` (inner race for the
    /// article's model).
    pub fn from_curve_points(
        family: FaultFamily,
        points: &[(f64, f64)],
    ) -> Result<Expectation, super::severity::CurveError> {
        Ok(Expectation {
            family,
            defect_curve: DefectCurve::new(points)?,
        })
    }
}

/// One family as reported (from the primary path).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyReport {
    pub family: FaultFamily,
    pub detected: bool,
    pub score: f64,
    /// Fitted common slip factor.
    pub slip: f64,
    /// Kinematic fundamental at the nominal speed [Hz].
    pub expected_hz: f64,
    /// Measured fundamental [Hz]: the strongest significant harmonic (interpolated) / h,
    /// else the fitted fundamental.
    pub found_hz: f64,
    /// Strongest harmonic's power over the local floor [dB].
    pub snr_db: f64,
    /// Significant harmonics (a shared line counts 0.5) and their list.
    pub harmonics_found: f64,
    pub harmonics: Vec<u32>,
    pub sidebands_found: f64,
    pub lines: Vec<LineResult>,
}

impl FamilyReport {
    pub(crate) fn from_verdict(v: &FamilyVerdict, ses: &Spectrum) -> FamilyReport {
        let harmonic_lines = v
            .fit
            .lines
            .iter()
            .filter_map(|l| match l.kind {
                super::families::LineKind::Harmonic { h } => Some((h, l)),
                _ => None,
            })
            .collect::<Vec<_>>();
        let best = harmonic_lines
            .iter()
            .filter(|(_, l)| l.significant && l.weight > 0.0)
            .max_by(|a, b| a.1.ratio.total_cmp(&b.1.ratio));
        let found_hz = best
            .and_then(|(h, l)| {
                crate::dsp::interpolated_peak(
                    ses,
                    l.found_hz - ses.step_hz,
                    l.found_hz + ses.step_hz,
                )
                .map(|p| p.hz / f64::from(*h))
            })
            .unwrap_or(v.fit.fitted_hz);
        FamilyReport {
            family: v.fit.family,
            detected: v.detected,
            score: v.score,
            slip: v.fit.slip,
            expected_hz: v.fit.expected_hz,
            found_hz,
            snr_db: harmonic_lines
                .iter()
                .map(|(_, l)| l.snr_db)
                .fold(f64::NEG_INFINITY, f64::max)
                .max(-120.0),
            harmonics_found: v.harmonics_found,
            harmonics: harmonic_lines
                .iter()
                .filter(|(_, l)| l.significant && l.weight > 0.0)
                .map(|(h, _)| *h)
                .collect(),
            sidebands_found: v.sidebands_found,
            lines: v.fit.lines.clone(),
        }
    }
}

/// One processing path's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathReport {
    /// `M1 raw`, `M2 prewhitened`, `M3 kurtogram band` or `M3 user band`.
    pub name: String,
    /// Raw or pre-whitened signal (the raw path alone never names a fault).
    pub signal: super::decision::PathSignal,
    pub band_hz: [f64; 2],
    #[serde(flatten)]
    pub verdict: PathVerdict,
    pub thresholds: Thresholds,
    /// Per family: (family, detected, score).
    pub scores: Vec<(FaultFamily, bool, f64)>,
    #[serde(skip)]
    pub families: Vec<FamilyReport>,
    #[serde(skip)]
    pub spectrum: Spectrum,
}

/// Everything one diagnosis found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    pub bearing: String,
    pub fs_hz: f64,
    /// Shaft speed the analysis used [Hz]: the given one, refined from the vibration's
    /// shaft harmonics when they are clear (`AnalysisConfig::speed_refine_range`).
    pub shaft_hz: f64,
    /// Shaft speed given to the analysis [Hz].
    pub given_shaft_hz: f64,
    pub fault: Fault,
    /// 0-1. For a fault: evidence strength x margin x path agreement. For `none`: how
    /// clearly no family is present (low when a family was close or paths disagreed).
    pub confidence: f64,
    pub reason: String,
    /// Demodulation band of the primary path [Hz].
    pub band_hz: [f64; 2],
    /// Name of the primary path (the one whose families are reported).
    pub primary_path: String,
    pub families: Vec<FamilyReport>,
    pub velocity_rms_mm_s: f64,
    pub iso_zone: super::levels::IsoZone,
    pub levels: OverallLevels,
    /// Acceleration-spectrum amplitude of the diagnosed fundamental [m/s^2].
    pub fault_line_amplitude_m_s2: Option<f64>,
    pub severity: Severity,
    pub paths: Vec<PathReport>,
    /// Envelope spectrum of the primary path (squared envelope, (m/s^2)^2): for plots
    /// and the monitor's DiagnosticSpectrum. Not in the JSON.
    #[serde(skip)]
    pub envelope_spectrum: Spectrum,
    /// The fast kurtogram of the band path (when the band came from it). Not in the JSON.
    #[serde(skip)]
    pub kurtogram: Option<crate::dsp::Kurtogram>,
}

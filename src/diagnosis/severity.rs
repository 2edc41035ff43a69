//! Severity: an equivalent defect size from a model amplitude curve, a 0-1 index and a level.
//!
//! Index and level (also stated in every report):
//! - ISO part: the velocity's position on the ISO 10816-3 scale (zone A 0-0.25, B
//!   0.25-0.5, C 0.5-0.75, D 0.75-1).
//! - Fault part (only when a fault is diagnosed): 0.5 + 0.5 x x, with x = calibrated
//!   equivalent defect / `error_defect_m` when calibrated, else the fault's strongest
//!   harmonic excess over the detection threshold / 20 dB; x clamped to [0, 1].
//! - index = max(ISO part, fault part); level: ok below 0.5, warn from 0.5, error from 0.75.
//!
//! So a diagnosed fault is at least `warn`; `none` is `ok` unless the ISO zone is C (warn)
//! or D (error).

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Index from which the level is `warn`.
pub const WARN_INDEX: f64 = 0.5;
/// Index from which the level is `error`.
pub const ERROR_INDEX: f64 = 0.75;
/// Uncalibrated: excess of the fault line over its threshold that maps to x = 1 [dB].
pub const FULL_SCALE_EXCESS_DB: f64 = 20.0;

/// Severity level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    Ok,
    Warn,
    Error,
}

/// The level of an index.
pub fn level_of(index: f64) -> Level {
    if index >= ERROR_INDEX {
        Level::Error
    } else if index >= WARN_INDEX {
        Level::Warn
    } else {
        Level::Ok
    }
}

/// Why a defect curve is unusable.
#[derive(Debug, Error, PartialEq)]
pub enum CurveError {
    #[error("a defect amplitude curve needs at least 2 points, got {0}")]
    TooFewPoints(usize),
    #[error("curve point {0} is not finite and positive")]
    BadPoint(usize),
    #[error("curve must be strictly increasing in both defect size and amplitude (point {0})")]
    NotMonotone(usize),
}

/// A model amplitude-versus-defect-size curve: points (defect_m, predicted amplitude),
/// strictly increasing in both. The amplitude is the envelope-spectrum amplitude of the
/// family's fundamental (same quantity and unit as the measured line it is compared to).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DefectCurve {
    points: Vec<(f64, f64)>,
}

impl DefectCurve {
    /// Validate and sort the points by defect size.
    pub fn new(points: &[(f64, f64)]) -> Result<DefectCurve, CurveError> {
        if points.len() < 2 {
            return Err(CurveError::TooFewPoints(points.len()));
        }
        if let Some(i) = points
            .iter()
            .position(|&(d, a)| !(d.is_finite() && a.is_finite() && d > 0.0 && a > 0.0))
        {
            return Err(CurveError::BadPoint(i));
        }
        let mut p = points.to_vec();
        p.sort_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(i) = (1..p.len()).find(|&i| !(p[i].0 > p[i - 1].0 && p[i].1 > p[i - 1].1)) {
            return Err(CurveError::NotMonotone(i));
        }
        Ok(DefectCurve { points: p })
    }

    /// The defect size [m] whose predicted amplitude is `amplitude`: piecewise linear in
    /// log-log coordinates (a power law between points), extrapolated with the end
    /// segments' slopes. Monotone by construction. `None` for a non-positive amplitude.
    pub fn defect_for_amplitude(&self, amplitude: f64) -> Option<f64> {
        if !(amplitude.is_finite() && amplitude > 0.0) {
            return None;
        }
        let p = &self.points;
        let n = p.len();
        let seg = p
            .windows(2)
            .position(|w| amplitude <= w[1].1)
            .unwrap_or(n - 2);
        let ((d0, a0), (d1, a1)) = (p[seg], p[seg + 1]);
        let slope = (d1.ln() - d0.ln()) / (a1.ln() - a0.ln());
        Some((d0.ln() + slope * (amplitude.ln() - a0.ln())).exp())
    }
}

/// The severity block of a report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Severity {
    /// 0-1, see the module doc.
    pub index: f64,
    pub level: Level,
    /// Equivalent defect size [um] (None without a curve or without a fault).
    pub equivalent_defect_um: Option<f64>,
    /// False: the size is relative (no calibration gain); compare trends only.
    pub calibrated: bool,
    /// The rule, in words, for readers of the JSON.
    pub rule: String,
    /// The ISO part of the index (the velocity's position on the ISO scale).
    pub iso_part: f64,
    /// The fault part of the index (None: no fault diagnosed).
    pub fault_part: Option<f64>,
    /// Why the level is what it is: which part drives the index, in words.
    pub why: String,
}

/// Inputs of [`severity`].
pub struct SeverityInput<'a> {
    pub iso_index: f64,
    /// Fundamental amplitude of the diagnosed family (None: no fault).
    pub fault_amplitude: Option<f64>,
    /// Strongest harmonic of the diagnosed family above its threshold [dB].
    pub fault_excess_db: f64,
    pub curve: Option<&'a DefectCurve>,
    pub calibration_gain: Option<f64>,
    pub error_defect_m: f64,
}

/// Combine the ISO position and the fault evidence into index and level.
pub fn severity(input: &SeverityInput) -> Severity {
    let gain = input.calibration_gain.filter(|g| g.is_finite() && *g > 0.0);
    let defect_m = match (input.fault_amplitude, input.curve) {
        (Some(a), Some(c)) => c.defect_for_amplitude(a * gain.unwrap_or(1.0)),
        _ => None,
    };
    let calibrated = gain.is_some() && defect_m.is_some();
    let fault_part = input.fault_amplitude.map(|_| {
        let x = match defect_m {
            Some(d) if calibrated && input.error_defect_m > 0.0 => d / input.error_defect_m,
            _ => input.fault_excess_db / FULL_SCALE_EXCESS_DB,
        };
        WARN_INDEX + (1.0 - WARN_INDEX) * x.clamp(0.0, 1.0)
    });
    let index = fault_part
        .unwrap_or(0.0)
        .max(input.iso_index)
        .clamp(0.0, 1.0);
    let level = level_of(index);
    let iso = format!(
        "ISO part {:.2} ({:?} alone)",
        input.iso_index,
        level_of(input.iso_index)
    );
    let why = match fault_part {
        Some(f) if f >= input.iso_index => {
            let evidence = if calibrated {
                format!(
                    "calibrated equivalent defect {:.0} um of {:.0} um",
                    defect_m.unwrap_or(0.0) * 1e6,
                    input.error_defect_m * 1e6
                )
            } else {
                format!(
                    "fault line {:.1} dB over its threshold; {FULL_SCALE_EXCESS_DB} dB is full scale",
                    input.fault_excess_db
                )
            };
            format!("{level:?} from the fault part {f:.2} ({evidence}); {iso}")
        }
        Some(f) => format!("{level:?} from the {iso}, above the fault part {f:.2}"),
        None => format!("{level:?} from the {iso}; no fault diagnosed"),
    };
    Severity {
        index,
        level,
        equivalent_defect_um: defect_m.map(|d| d * 1e6),
        calibrated,
        iso_part: input.iso_index,
        fault_part,
        why,
        rule: format!(
            "index = max(ISO position [A 0-0.25, B -0.5, C -0.75, D -1], fault part 0.5 + 0.5 x \
             min(1, calibrated defect / error defect, or line excess over threshold / {FULL_SCALE_EXCESS_DB} dB)); \
             ok < {WARN_INDEX} <= warn < {ERROR_INDEX} <= error"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curve_inverts_and_extrapolates_monotonically() {
        let c = DefectCurve::new(&[(1e-4, 1.0), (2e-4, 4.0), (4e-4, 9.0)]).unwrap();
        assert!((c.defect_for_amplitude(4.0).unwrap() - 2e-4).abs() < 1e-12);
        let mut last = 0.0;
        for i in 1..200 {
            let d = c.defect_for_amplitude(0.1 * i as f64).unwrap();
            assert!(d > last);
            last = d;
        }
        assert!(DefectCurve::new(&[(1e-4, 2.0), (2e-4, 1.0)]).is_err());
        assert!(DefectCurve::new(&[(1e-4, 2.0)]).is_err());
    }

    #[test]
    fn none_is_ok_unless_iso_says_otherwise() {
        let base = SeverityInput {
            iso_index: 0.3,
            fault_amplitude: None,
            fault_excess_db: 0.0,
            curve: None,
            calibration_gain: None,
            error_defect_m: 5e-4,
        };
        assert_eq!(severity(&base).level, Level::Ok);
        let c = SeverityInput {
            iso_index: 0.6,
            ..base
        };
        assert_eq!(severity(&c).level, Level::Warn);
        let d = SeverityInput {
            iso_index: 0.8,
            ..c
        };
        assert_eq!(severity(&d).level, Level::Error);
    }

    #[test]
    fn uncalibrated_sizes_say_so() {
        let curve = DefectCurve::new(&[(1e-4, 1.0), (1e-3, 10.0)]).unwrap();
        let s = severity(&SeverityInput {
            iso_index: 0.1,
            fault_amplitude: Some(2.0),
            fault_excess_db: 5.0,
            curve: Some(&curve),
            calibration_gain: None,
            error_defect_m: 5e-4,
        });
        assert!(!s.calibrated && s.level == Level::Warn);
        assert!((s.equivalent_defect_um.unwrap() - 200.0).abs() < 1e-6);
        let s = severity(&SeverityInput {
            iso_index: 0.1,
            fault_amplitude: Some(2.0),
            fault_excess_db: 5.0,
            curve: Some(&curve),
            calibration_gain: Some(3.0),
            error_defect_m: 5e-4,
        });
        assert!(s.calibrated && s.level == Level::Error, "{s:?}");
    }

    #[test]
    fn the_level_says_which_part_drives_it() {
        let fault = severity(&SeverityInput {
            iso_index: 0.1,
            fault_amplitude: Some(2.0),
            fault_excess_db: 25.0,
            curve: None,
            calibration_gain: None,
            error_defect_m: 5e-4,
        });
        assert_eq!(fault.level, Level::Error);
        assert!(
            fault.why.starts_with("Error from the fault part 1.00"),
            "{}",
            fault.why
        );
        assert!(
            fault.why.contains("ISO part 0.10 (Ok alone)"),
            "{}",
            fault.why
        );
        let iso = severity(&SeverityInput {
            iso_index: 0.8,
            fault_amplitude: None,
            fault_excess_db: 0.0,
            curve: None,
            calibration_gain: None,
            error_defect_m: 5e-4,
        });
        assert!(
            iso.why.starts_with("Error from the ISO part 0.80"),
            "{}",
            iso.why
        );
        assert_eq!(iso.fault_part, None);
    }
}

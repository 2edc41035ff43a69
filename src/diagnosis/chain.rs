//! The diagnosis chain: levels, paths, family search, verdict, severity.

use super::config::{AnalysisConfig, BandChoice, Unit};
use super::decision::{classify_path, combine_paths, explain_away, Fault};
use super::families::{extended_comb, family_lines, family_orders, FaultFamily};
use super::levels::{iso_boundaries_mm_s, iso_index, iso_zone, OverallLevels};
use super::lookalikes::lookalike_mask;
use super::report::{Diagnosis, Expectation, FamilyReport, PathReport};
use super::search::{fit_family, slip_step, thresholds};
use super::severity::{severity, SeverityInput};
use super::DiagnosisError;
use crate::bearing::{Bearing, FaultOrders};
use crate::dsp;
use crate::dsp::NormalizedSpectrum;

/// Fewest samples accepted (a shorter block cannot resolve a slip factor).
const MIN_SAMPLES: usize = 2048;

/// Diagnose one block of acceleration samples.
///
/// `samples` in `unit`, sampled at `fs` [Hz]; `shaft_hz` the (nominal) shaft speed;
/// `bearing` the monitored bearing; `expectation` the model's amplitude curve (for the
/// equivalent defect size), if any. Errors for an unusable block or settings: bad rate,
/// too short, non-finite samples, no speed, a fault fundamental beyond Nyquist.
pub fn analyze(
    samples: &[f64],
    fs: f64,
    unit: Unit,
    shaft_hz: f64,
    bearing: &Bearing,
    config: &AnalysisConfig,
    expectation: Option<&Expectation>,
) -> Result<Diagnosis, DiagnosisError> {
    check_config(config)?;
    if !(shaft_hz.is_finite() && shaft_hz > 0.0) {
        return Err(DiagnosisError::BadShaftSpeed(shaft_hz));
    }
    dsp::check_signal(samples, fs, MIN_SAMPLES)?;
    let orders = FaultOrders::of(bearing);
    let nyquist = 0.5 * fs;
    for family in FaultFamily::ALL {
        let hz = family_orders(family, &orders).0 * shaft_hz;
        if hz * config.slip_max >= nyquist {
            return Err(DiagnosisError::AboveNyquist {
                family: family.name(),
                hz,
                slip: config.slip_max,
                limit_hz: nyquist,
                fs,
            });
        }
    }
    let fastest = FaultFamily::ALL
        .iter()
        .map(|&f| family_orders(f, &orders).0)
        .fold(0.0, f64::max)
        * shaft_hz
        * config.slip_max;
    let need_fs = 8.0 * 2.0 * fastest;
    if fs < need_fs {
        return Err(DiagnosisError::SampleRateTooLow { fs, need_fs });
    }
    let scale = unit.to_m_s2();
    let accel: Vec<f64> = samples.iter().map(|x| x * scale).collect();
    let levels = overall_levels(&accel, fs, config)?;

    let top_hz = FaultFamily::ALL
        .iter()
        .flat_map(|&f| family_lines(f, &orders, config.harmonics))
        .map(|l| l.order)
        .fold(0.0, f64::max)
        * shaft_hz
        * config.slip_max;
    let (paths, kurtogram) = run_paths(&accel, fs, shaft_hz, &orders, top_hz, config)?;
    let verdicts: Vec<_> = paths.iter().map(|p| p.verdict.clone()).collect();
    let (fault, confidence, reason) = combine_paths(&verdicts);

    let primary = paths
        .iter()
        .enumerate()
        .filter(|(_, p)| fault != Fault::None && p.verdict.fault == fault)
        .max_by(|a, b| score_of(a.1, fault).total_cmp(&score_of(b.1, fault)))
        .map(|(i, _)| i)
        .unwrap_or(paths.len().saturating_sub(1));
    let primary_path = paths.get(primary).cloned();
    let families = primary_path
        .as_ref()
        .map(|p| p.families.clone())
        .unwrap_or_default();

    let diagnosed = families
        .iter()
        .find(|f| fault != Fault::None && Fault::from(f.family) == fault);
    let fault_line_amplitude_m_s2 = diagnosed.map(|f| dsp::tone_amplitude(&accel, fs, f.found_hz));
    let pair_db = primary_path
        .as_ref()
        .map_or(0.0, |p| p.thresholds.pair_db());
    let curve = expectation
        .filter(|e| diagnosed.is_some_and(|d| d.family == e.family))
        .map(|e| &e.defect_curve);
    let severity = severity(&SeverityInput {
        iso_index: iso_index(
            levels.velocity_rms_mm_s,
            config.machine_group,
            config.support,
        ),
        fault_amplitude: fault_line_amplitude_m_s2,
        fault_excess_db: diagnosed.map_or(0.0, |d| d.snr_db - pair_db),
        curve,
        calibration_gain: config.calibration_gain,
        error_defect_m: config.error_defect_m,
    });
    Ok(Diagnosis {
        bearing: bearing.id.clone(),
        fs_hz: fs,
        shaft_hz,
        fault,
        confidence,
        reason,
        band_hz: primary_path.as_ref().map_or([0.0, 0.0], |p| p.band_hz),
        primary_path: primary_path
            .as_ref()
            .map_or_else(String::new, |p| p.name.clone()),
        families,
        velocity_rms_mm_s: levels.velocity_rms_mm_s,
        iso_zone: levels.iso_zone,
        levels,
        fault_line_amplitude_m_s2,
        severity,
        envelope_spectrum: primary_path.map(|p| p.spectrum).unwrap_or(dsp::Spectrum {
            start_hz: 0.0,
            step_hz: 1.0,
            values: Vec::new(),
        }),
        paths,
        kurtogram,
    })
}

fn score_of(path: &PathReport, fault: Fault) -> f64 {
    path.scores
        .iter()
        .find(|(f, _, _)| Fault::from(*f) == fault)
        .map_or(0.0, |s| s.2)
}

fn check_config(c: &AnalysisConfig) -> Result<(), DiagnosisError> {
    let bad = |m: &str| Err(DiagnosisError::BadConfig(m.to_string()));
    if !(1..=12).contains(&c.harmonics) {
        return bad("harmonics must be in 1..=12");
    }
    let slip_ok = (0.8..=1.0).contains(&c.slip_min) && (1.0..=1.2).contains(&c.slip_max);
    if !slip_ok {
        return bad("slip range must satisfy 0.8 <= slip_min <= 1 <= slip_max <= 1.2");
    }
    if !(c.false_alarm > 0.0 && c.false_alarm < 0.5) {
        return bad("false_alarm must be in (0, 0.5)");
    }
    if !(c.floor_halfwidth_hz.is_finite() && c.floor_halfwidth_hz > 0.0) {
        return bad("floor_halfwidth_hz must be > 0");
    }
    if !(c.shaft_tolerance >= 0.0 && c.shaft_tolerance < 0.05) {
        return bad("shaft_tolerance must be in [0, 0.05)");
    }
    if !(c.max_score_ratio > 0.0 && c.max_score_ratio <= 1.0) {
        return bad("max_score_ratio must be in (0, 1]");
    }
    if c.line_halfwidth_bins > 10 {
        return bad("line_halfwidth_bins must be <= 10");
    }
    Ok(())
}

fn overall_levels(
    accel: &[f64],
    fs: f64,
    config: &AnalysisConfig,
) -> Result<OverallLevels, DiagnosisError> {
    let l = dsp::overall_levels(accel, fs)?;
    let v = l.velocity_rms_m_s * 1e3;
    Ok(OverallLevels {
        acceleration_rms_m_s2: l.acceleration_rms_m_s2,
        velocity_rms_mm_s: v,
        crest_factor: l.crest_factor,
        kurtosis: l.plain_kurtosis,
        iso_zone: iso_zone(v, config.machine_group, config.support),
        iso_boundaries_mm_s: iso_boundaries_mm_s(config.machine_group, config.support),
    })
}

/// The broad demodulation band of M1/M2: from three times the highest searched line
/// (so that the envelope's own content is not in the band) to 0.98 x Nyquist.
fn broad_band(fs: f64, top_hz: f64) -> (f64, f64) {
    let high = 0.49 * fs;
    let low = (3.0 * top_hz).min(0.5 * high);
    (low, high)
}

fn run_paths(
    accel: &[f64],
    fs: f64,
    shaft_hz: f64,
    orders: &FaultOrders,
    top_hz: f64,
    config: &AnalysisConfig,
) -> Result<(Vec<PathReport>, Option<dsp::Kurtogram>), DiagnosisError> {
    let broad = broad_band(fs, top_hz);
    let whitened = if config.prewhiten {
        Some(dsp::cepstral_prewhiten(accel)?)
    } else {
        None
    };
    let mut paths = vec![evaluate_path(
        "M1 raw".into(),
        accel,
        fs,
        broad,
        shaft_hz,
        orders,
        top_hz,
        config,
    )?];
    if let Some(w) = &whitened {
        paths.push(evaluate_path(
            "M2 prewhitened".into(),
            w,
            fs,
            broad,
            shaft_hz,
            orders,
            top_hz,
            config,
        )?);
    }
    let band_signal = whitened.as_deref().unwrap_or(accel);
    let mut kurtogram = None;
    let (name, band) = match config.band {
        BandChoice::Fixed { low_hz, high_hz } => {
            dsp::check_band((low_hz, high_hz), fs)?;
            ("M3 user band".to_string(), (low_hz, high_hz))
        }
        BandChoice::Kurtogram => {
            let (band, k) = kurtogram_band(band_signal, fs, top_hz)?;
            kurtogram = Some(k);
            ("M3 kurtogram band".to_string(), band)
        }
    };
    paths.push(evaluate_path(
        name,
        band_signal,
        fs,
        band,
        shaft_hz,
        orders,
        top_hz,
        config,
    )?);
    Ok((paths, kurtogram))
}

/// The fast kurtogram's most impulsive band among those at least `top_hz` wide (so that
/// the envelope spectrum reaches every searched line) and starting above the searched
/// lines and the shaft harmonics among them (at least 2 x `top_hz`), and the kurtogram.
fn kurtogram_band(
    signal: &[f64],
    fs: f64,
    top_hz: f64,
) -> Result<((f64, f64), dsp::Kurtogram), DiagnosisError> {
    let k = dsp::kurtogram(signal, fs, None)?;
    let band = match k.best_with_min_bandwidth(top_hz.min(0.25 * fs), 2.0 * top_hz) {
        Some(cell) => k.band_of(&cell)?,
        None => broad_band(fs, top_hz),
    };
    Ok((band, k))
}

#[allow(clippy::too_many_arguments)]
fn evaluate_path(
    name: String,
    signal: &[f64],
    fs: f64,
    band: (f64, f64),
    shaft_hz: f64,
    orders: &FaultOrders,
    top_hz: f64,
    config: &AnalysisConfig,
) -> Result<PathReport, DiagnosisError> {
    let ses = dsp::envelope_spectrum(signal, fs, band)?;
    let max_hz = (top_hz + config.floor_halfwidth_hz).min(ses.max_hz());
    let mask = lookalike_mask(
        ses.values.len(),
        ses.step_hz,
        max_hz,
        shaft_hz,
        config.shaft_tolerance,
        &config.mains_hz,
    );
    let ns = NormalizedSpectrum::new(
        &ses,
        max_hz,
        config.floor_halfwidth_hz,
        config.line_halfwidth_bins + 1,
        mask,
    );
    let th = thresholds(orders, &FaultFamily::ALL, shaft_hz, ses.step_hz, config);
    let fits: Vec<_> = FaultFamily::ALL
        .iter()
        .map(|&f| fit_family(f, orders, shaft_hz, &ns, &ses.values, &th, config))
        .collect();
    let verdicts = explain_away(
        fits,
        &th,
        |f| extended_comb(f.family, orders, shaft_hz, f.slip, max_hz, config.harmonics),
        ses.step_hz,
        config.line_halfwidth_bins as f64 + 1.0,
        slip_step(ses.step_hz, top_hz),
    );
    let verdict = classify_path(&verdicts, config.max_score_ratio);
    let families = verdicts
        .iter()
        .map(|v| FamilyReport::from_verdict(v, &ses))
        .collect();
    Ok(PathReport {
        name,
        band_hz: [band.0, band.1],
        verdict,
        thresholds: th,
        scores: verdicts
            .iter()
            .map(|v| (v.fit.family, v.detected, v.score))
            .collect(),
        families,
        spectrum: ses,
    })
}

//! The diagnosis chain: the spectra of a block ([`super::block`]), then the decision on
//! them (family search, verdict, severity) with the statistics of `averages` averaged
//! spectra: one decision code path for a single block and for accumulated evidence.

use super::block::{block_spectra, top_line_hz, BlockSpectra, PathSpectrum};
use super::config::{AnalysisConfig, Unit};
use super::decision::{classify_path, combine_paths, explain_away, Fault, PathSummary};
use super::evidence::dispersion::measured_averages;
use super::evidence::gamma::averaged_median;
use super::families::{extended_comb, FaultFamily};
use super::levels::iso_index;
use super::lookalikes::lookalike_mask;
use super::report::{Diagnosis, Expectation, FamilyReport, PathReport};
use super::search::{fit_family, slip_step, thresholds};
use super::severity::{severity, SeverityInput};
use super::DiagnosisError;
use crate::bearing::{Bearing, FaultOrders};
use crate::dsp;
use crate::dsp::NormalizedSpectrum;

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
    let block = block_spectra(samples, fs, unit, shaft_hz, bearing, config)?;
    Ok(decide(
        &block,
        &block.paths,
        1.0,
        bearing,
        config,
        expectation,
    ))
}

/// The verdict from per-path envelope spectra `paths` at the block's shaft speed: the
/// block's own (`averages` 1) or an average of about `averages` independent spectra
/// (floor and thresholds then follow the Gamma(averages, 1/averages) statistics). Levels
/// and the fault line's acceleration amplitude come from `block`.
pub fn decide(
    block: &BlockSpectra,
    paths: &[PathSpectrum],
    averages: f64,
    bearing: &Bearing,
    config: &AnalysisConfig,
    expectation: Option<&Expectation>,
) -> Diagnosis {
    let shaft_hz = block.shaft_hz;
    let orders = FaultOrders::of(bearing);
    let top_hz = top_line_hz(&orders, shaft_hz, config);
    let paths: Vec<PathReport> = paths
        .iter()
        .map(|p| decide_path(p, shaft_hz, &orders, top_hz, averages, config))
        .collect();
    let verdicts: Vec<_> = paths
        .iter()
        .map(|p| PathSummary {
            signal: p.signal,
            verdict: p.verdict.clone(),
            scores: p.scores.iter().map(|&(f, _, s)| (f, s)).collect(),
        })
        .collect();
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
    let fault_line_amplitude_m_s2 =
        diagnosed.map(|f| dsp::tone_amplitude(&block.accel, block.fs_hz, f.found_hz));
    let pair_db = primary_path
        .as_ref()
        .map_or(0.0, |p| p.thresholds.pair_db());
    let curve = expectation
        .filter(|e| diagnosed.is_some_and(|d| d.family == e.family))
        .map(|e| &e.defect_curve);
    let levels = block.levels;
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
    Diagnosis {
        bearing: bearing.id.clone(),
        fs_hz: block.fs_hz,
        shaft_hz,
        given_shaft_hz: block.given_shaft_hz,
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
        kurtogram: block.kurtogram.clone(),
    }
}

fn score_of(path: &PathReport, fault: Fault) -> f64 {
    path.scores
        .iter()
        .find(|(f, _, _)| Fault::from(*f) == fault)
        .map_or(0.0, |s| s.2)
}

fn decide_path(
    path: &PathSpectrum,
    shaft_hz: f64,
    orders: &FaultOrders,
    top_hz: f64,
    averages: f64,
    config: &AnalysisConfig,
) -> PathReport {
    let ses = &path.spectrum;
    let max_hz = (top_hz + config.floor_halfwidth_hz).min(ses.max_hz());
    let mask = lookalike_mask(
        ses.values.len(),
        ses.step_hz,
        max_hz,
        shaft_hz,
        config.shaft_tolerance,
        &config.mains_hz,
    );
    let mut ns = NormalizedSpectrum::with_floor_median(
        ses,
        max_hz,
        config.floor_halfwidth_hz,
        config.line_halfwidth_bins + 1,
        mask,
        averaged_median(averages),
    );
    // an average holds no more independent spectra than its floor's scatter shows
    let measured = measured_averages(&ns.z, averages);
    if measured < averages {
        ns.refloor_median(averaged_median(averages), averaged_median(measured));
    }
    let averages = measured;
    let th = thresholds(
        orders,
        &FaultFamily::ALL,
        shaft_hz,
        ses.step_hz,
        averages,
        config,
    );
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
        .map(|v| FamilyReport::from_verdict(v, ses))
        .collect();
    PathReport {
        name: path.name.clone(),
        signal: path.signal,
        band_hz: path.band_hz,
        verdict,
        thresholds: th,
        scores: verdicts
            .iter()
            .map(|v| (v.fit.family, v.detected, v.score))
            .collect(),
        families,
        spectrum: ses.clone(),
    }
}

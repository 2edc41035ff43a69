//! The spectra of one block, before any decision: levels and the squared-envelope
//! spectrum of each processing path (M1 raw, M2 pre-whitened, M3 band). The decision
//! ([`super::decide`]) runs on these, or on their average over hops
//! ([`super::evidence::Evidence`]).

use super::config::{AnalysisConfig, BandChoice, Unit};
use super::decision::PathSignal;
use super::families::{family_lines, family_orders, FaultFamily};
use super::levels::{iso_boundaries_mm_s, iso_zone, OverallLevels};
use super::DiagnosisError;
use crate::bearing::{Bearing, FaultOrders};
use crate::dsp;
use crate::dsp::envelope::{broad_demodulation_band, lowest_band_edge};

/// Fewest samples accepted (a shorter block cannot resolve a slip factor).
const MIN_SAMPLES: usize = 2048;

/// The squared-envelope spectrum of one processing path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSpectrum {
    /// `M1 raw`, `M2 prewhitened`, `M3 kurtogram band` or `M3 user band`.
    pub name: String,
    /// Raw or pre-whitened signal (see [`super::decision::combine_paths`]).
    pub signal: PathSignal,
    /// Demodulation band [Hz].
    pub band_hz: [f64; 2],
    /// Squared-envelope spectrum (amplitudes, uniform axis from 0 Hz).
    pub spectrum: dsp::Spectrum,
}

/// Everything computed from one block that the decision needs.
#[derive(Debug, Clone)]
pub struct BlockSpectra {
    pub fs_hz: f64,
    /// Shaft speed of the block [Hz]: the given speed, refined from the block's own shaft
    /// harmonics when they are clear ([`refined_shaft_hz`]).
    pub shaft_hz: f64,
    /// The shaft speed given to the analysis (file, tachometer, message) [Hz].
    pub given_shaft_hz: f64,
    /// The block in m/s^2 (for the fault line's amplitude).
    pub accel: Vec<f64>,
    pub levels: OverallLevels,
    pub paths: Vec<PathSpectrum>,
    /// The fast kurtogram of the band path (when the band came from it).
    pub kurtogram: Option<dsp::Kurtogram>,
}

/// The highest line searched at `shaft_hz` (all families, all harmonics, at slip_max) [Hz].
pub(crate) fn top_line_hz(orders: &FaultOrders, shaft_hz: f64, config: &AnalysisConfig) -> f64 {
    FaultFamily::ALL
        .iter()
        .flat_map(|&f| family_lines(f, orders, config.harmonics))
        .map(|l| l.order)
        .fold(0.0, f64::max)
        * shaft_hz
        * config.slip_max
}

/// Levels and per-path envelope spectra of one block of acceleration samples.
///
/// `samples` in `unit`, sampled at `fs` [Hz]; `shaft_hz` the (nominal) shaft speed.
/// Errors for an unusable block or settings: bad rate, too short, non-finite samples,
/// no speed, a fault fundamental beyond Nyquist.
pub fn block_spectra(
    samples: &[f64],
    fs: f64,
    unit: Unit,
    shaft_hz: f64,
    bearing: &Bearing,
    config: &AnalysisConfig,
) -> Result<BlockSpectra, DiagnosisError> {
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
    let given_shaft_hz = shaft_hz;
    let shaft_hz = refined_shaft_hz(&accel, fs, shaft_hz, config.speed_refine_range);
    let top_hz = top_line_hz(&orders, shaft_hz, config);
    let (paths, kurtogram) = run_paths(&accel, fs, top_hz, config)?;
    Ok(BlockSpectra {
        fs_hz: fs,
        shaft_hz,
        given_shaft_hz,
        accel,
        levels,
        paths,
        kurtogram,
    })
}

/// Fewest clear shaft harmonics of the ten read (ratio to the floor >= 8, see
/// [`dsp::speed_estimate`]) for the refinement to be taken: a shaft's harmonic series, not
/// two lines that happen to sit on k x f (measured: with the given speed 5 % low, CWRU
/// record 209 offers a 2-harmonic ridge 2.6 % from the given speed, while its shaft
/// shows 7 clear harmonics; fan-end and drive-end records show 5-10).
const REFINE_MIN_CLEAR_HARMONICS: usize = 4;

/// The shaft speed of `accel` within `given_hz` x (1 +- `range`): the speed whose
/// harmonics k x f_r (k <= 10, mains lines left out) stand out of the spectrum together
/// ([`dsp::speed_estimate::estimate_shaft_speed`]). The given speed is kept when the
/// refinement is off (`range` 0), when fewer than four harmonics are clear, or when the
/// estimate sits in the outer tenth of the range (a ridge at the edge is more likely
/// another line than the shaft). Speed inputs are often nominal (a file's header, a
/// drive's set point) or a little off; the fault lines scale with the true speed.
pub fn refined_shaft_hz(accel: &[f64], fs: f64, given_hz: f64, range: f64) -> f64 {
    if !(range > 0.0 && range < 0.5) {
        return given_hz;
    }
    let search = dsp::speed_estimate::SpeedSearch {
        range,
        ..dsp::speed_estimate::SpeedSearch::around(given_hz)
    };
    match dsp::speed_estimate::estimate_shaft_speed(accel, fs, &search) {
        Ok(e)
            if e.clear_harmonics >= REFINE_MIN_CLEAR_HARMONICS
                && (e.shaft_hz / given_hz - 1.0).abs() <= 0.9 * range =>
        {
            e.shaft_hz
        }
        _ => given_hz,
    }
}

fn check_config(c: &AnalysisConfig) -> Result<(), DiagnosisError> {
    let bad = |m: &str| Err(DiagnosisError::BadConfig(m.to_string()));
    if !(1..=12).contains(&c.harmonics) {
        return bad("harmonics must be in 1..=12");
    }
    let slip_ok = (0.8..=1.0).contains(&c.slip_min)
        && (1.0..=1.2).contains(&c.slip_max)
        && (0.0..=c.slip_min - 0.8).contains(&c.rolling_element_extra_slip);
    if !slip_ok {
        return bad(
            "slip range must satisfy 0.8 <= slip_min - rolling_element_extra_slip, \
             0 <= rolling_element_extra_slip, slip_min <= 1 <= slip_max <= 1.2",
        );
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
    if !(c.speed_refine_range >= 0.0 && c.speed_refine_range < 0.5) {
        return bad("speed_refine_range must be in [0, 0.5)");
    }
    if c.line_halfwidth_bins > 10 {
        return bad("line_halfwidth_bins must be <= 10");
    }
    if !(c.kurtogram_newest_fraction > 0.0 && c.kurtogram_newest_fraction <= 1.0) {
        return bad("kurtogram_newest_fraction must be in (0, 1]");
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

/// The envelope paths of one signal, one per (name, band): one forward FFT for all.
fn paths_of(
    kind: PathSignal,
    signal: &[f64],
    fs: f64,
    named_bands: &[(&str, (f64, f64))],
) -> Result<Vec<PathSpectrum>, DiagnosisError> {
    let bands: Vec<(f64, f64)> = named_bands.iter().map(|(_, band)| *band).collect();
    let spectra = dsp::envelope_spectra(signal, fs, &bands)?;
    Ok(named_bands
        .iter()
        .zip(spectra)
        .map(|((name, band), spectrum)| PathSpectrum {
            name: name.to_string(),
            signal: kind,
            band_hz: [band.0, band.1],
            spectrum,
        })
        .collect())
}

fn run_paths(
    accel: &[f64],
    fs: f64,
    top_hz: f64,
    config: &AnalysisConfig,
) -> Result<(Vec<PathSpectrum>, Option<dsp::Kurtogram>), DiagnosisError> {
    let broad = broad_demodulation_band(fs, top_hz);
    let whitened = if config.prewhiten {
        Some(dsp::cepstral_prewhiten(accel)?)
    } else {
        None
    };
    let band_signal = whitened.as_deref().unwrap_or(accel);
    let mut kurtogram = None;
    let (name, band) = match config.band {
        BandChoice::Fixed { low_hz, high_hz } => {
            dsp::check_band((low_hz, high_hz), fs)?;
            ("M3 user band", (low_hz, high_hz))
        }
        BandChoice::Kurtogram => {
            let (band, k) =
                kurtogram_band(band_signal, fs, top_hz, config.kurtogram_newest_fraction)?;
            kurtogram = Some(k);
            ("M3 kurtogram band", band)
        }
    };
    // M1 the raw signal's broad band, M2 the pre-whitened one's, M3 the chosen band of
    // the pre-whitened signal (of the raw one without pre-whitening)
    let paths = match &whitened {
        Some(w) => {
            let mut paths = paths_of(PathSignal::Raw, accel, fs, &[("M1 raw", broad)])?;
            paths.extend(paths_of(
                PathSignal::Prewhitened,
                w,
                fs,
                &[("M2 prewhitened", broad), (name, band)],
            )?);
            paths
        }
        None => paths_of(
            PathSignal::Raw,
            accel,
            fs,
            &[("M1 raw", broad), (name, band)],
        )?,
    };
    Ok((paths, kurtogram))
}

/// The fast kurtogram's band for lines up to `top_hz` (see [`band_from_kurtogram`]), and
/// the kurtogram: of the whole `signal` with every level when `newest_fraction` is 1,
/// else of its newest `newest_fraction` (at least 2048 samples) and only as deep as the
/// band can be.
fn kurtogram_band(
    signal: &[f64],
    fs: f64,
    top_hz: f64,
    newest_fraction: f64,
) -> Result<((f64, f64), dsp::Kurtogram), DiagnosisError> {
    let k = if newest_fraction < 1.0 {
        // never fewer samples than a block may have
        let keep = ((signal.len() as f64 * newest_fraction).round() as usize)
            .max(MIN_SAMPLES)
            .min(signal.len());
        let newest = &signal[signal.len() - keep..];
        let depth = kurtogram_depth_for(newest.len(), fs, top_hz);
        dsp::kurtogram(newest, fs, Some(depth))?
    } else {
        dsp::kurtogram(signal, fs, None)?
    };
    Ok((band_from_kurtogram(&k, fs, top_hz)?, k))
}

/// Narrowest band the kurtogram may choose for lines up to `top_hz`: as wide as the
/// lines reach (so that the envelope spectrum holds every searched line), at most fs / 4.
fn min_band_width_hz(fs: f64, top_hz: f64) -> f64 {
    top_hz.min(0.25 * fs)
}

/// The band the fast kurtogram `k` (of a block at `fs`) offers for lines up to `top_hz`:
/// its most impulsive cell at least as wide as the lines reach and starting at or above
/// [`lowest_band_edge`]; the broad band when no cell qualifies.
fn band_from_kurtogram(
    k: &dsp::Kurtogram,
    fs: f64,
    top_hz: f64,
) -> Result<(f64, f64), DiagnosisError> {
    let cell =
        k.best_with_min_bandwidth(min_band_width_hz(fs, top_hz), lowest_band_edge(fs, top_hz));
    Ok(match cell {
        Some(cell) => k.band_of(&cell)?,
        None => broad_demodulation_band(fs, top_hz),
    })
}

/// The depth of a kurtogram of `len` samples at `fs` that offers every cell
/// [`band_from_kurtogram`] may choose for lines up to `top_hz` (at most the default
/// depth): deeper rows are narrower than the lines reach.
fn kurtogram_depth_for(len: usize, fs: f64, top_hz: f64) -> usize {
    dsp::level_for_bandwidth(
        fs,
        min_band_width_hz(fs, top_hz),
        dsp::default_max_level(len),
    )
}

#[cfg(test)]
mod tests;

//! Shaft speed from the vibration itself (no tachometer): the speed near a nameplate
//! value whose harmonics k x f_r stand out of the spectrum's local floor together.
//!
//! The spectrum's lines are its local maxima above the local floor (median / ln 2 of the
//! power around them, as in [`crate::dsp::floor`]), at their interpolated positions
//! ([`interpolated_peak`]). For each candidate f in nominal x (1 +- range), harmonic k
//! reads z_k = amplitude / floor of the line within half a bin of k f, weighted by
//! exp(-d^2 / 2 sigma^2) of its distance d (sigma 0.2 bin: a strong line a third of a bin
//! off is another line; this is what separates two candidates 1 % apart on a 1 s
//! window), and the candidate's score is the mean of the weighted ln z_k over
//! the harmonics that do not fall on a mains line (on 60 Hz motors 2 f_r sits within a
//! fraction of a hertz of 60 Hz: a harmonic within max(2 bins, 0.3 Hz) of a mains harmonic
//! that stands out of the floor is excluded, not trusted; mains harmonics that are not in
//! the spectrum exclude nothing). The best candidate
//! on a grid fine enough that the K-th harmonic moves by a tenth of a bin is then refined:
//! the speeds f_k = line / k of its clear harmonics are combined by a weighted median
//! (weights k^2 ln z_k: a higher harmonic reads the speed k times finer).
//!
//! Where the raw spectrum has no clear shaft harmonics, the same search on the squared
//! envelope's spectrum reads them there ([`estimate_speed`], [`Ridge`]). The same search
//! on consecutive windows with the centre following the last estimates
//! ([`SpeedTracker`]) tracks a run-up beyond the nameplate range.

use super::{amplitude_spectrum, check_signal, interpolated_peak, DspError, Spectrum, Window};
use serde::Serialize;
use thiserror::Error;

mod ridges;
#[cfg(test)]
mod tests;
mod tracker;

pub use ridges::{estimate_in_envelope, estimate_speed, Ridge};
pub use tracker::SpeedTracker;

/// Fewest usable (non-mains) harmonics for an estimate.
const MIN_HARMONICS: usize = 2;
/// A harmonic counts as clear (used by the refinement) above this ratio to its floor.
const CLEAR_Z: f64 = 8.0;
/// Half-width of the floor window around a bin, in bins (at least).
const FLOOR_HALF_BINS: usize = 25;
/// A ridge needs its strongest usable harmonic at least this far above the floor: in
/// noise the power / floor-mean ratio z^2 of a bin is Exp(1), so P(z >= 3.5) = e^-12.25
/// = 5e-6 per bin, under 0.5 % over the at most ~1000 bins a search reads (without it, a
/// healthy simulated run-up "tracked" noise to 80 % off; the weakest true envelope ridge
/// of the faulty run-up is at z 3.6).
const RIDGE_Z: f64 = 3.5;
/// A local maximum counts as a line above this ratio to its floor.
const LINE_Z: f64 = 2.0;
/// A harmonic k f matches a line within this many bins of it...
const MATCH_BINS: f64 = 0.5;
/// ... weighted by a Gaussian of the distance, of this width in bins (an interpolated
/// line's position is good to a few hundredths of a bin).
const MATCH_SIGMA_BINS: f64 = 0.2;

/// Where and how to search for the shaft speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedSearch {
    /// Nameplate (or last known) shaft speed [Hz].
    pub nominal_hz: f64,
    /// Relative half-width of the search: f in nominal x (1 +- range).
    pub range: f64,
    /// Harmonics of f_r read (1..=harmonics).
    pub harmonics: usize,
    /// Mains frequencies whose harmonics, where present, are excluded [Hz].
    pub mains_hz: Vec<f64>,
}

impl SpeedSearch {
    /// The speeds searched: nominal x (1 -+ range) [Hz].
    pub fn bounds_hz(&self) -> (f64, f64) {
        (
            self.nominal_hz * (1.0 - self.range),
            self.nominal_hz * (1.0 + self.range),
        )
    }

    /// Search +-15 % around `nominal_hz` with 10 harmonics, excluding 50 and 60 Hz mains.
    pub fn around(nominal_hz: f64) -> SpeedSearch {
        SpeedSearch {
            nominal_hz,
            range: 0.15,
            harmonics: 10,
            mains_hz: vec![50.0, 60.0],
        }
    }
}

/// One harmonic as read at the estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HarmonicReading {
    pub k: usize,
    /// Line position [Hz] (interpolated).
    pub hz: f64,
    /// Ratio to the local floor (amplitude / floor amplitude).
    pub z: f64,
    /// Left out: on a mains line.
    pub mains: bool,
}

/// The estimated speed and how well the harmonics supported it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedEstimate {
    /// Shaft speed [Hz].
    pub shaft_hz: f64,
    /// Mean ln z of the usable harmonics at the best candidate (0: nothing above floor).
    pub score: f64,
    /// Clear harmonics (z above 8) that the refinement used.
    pub clear_harmonics: usize,
    /// Every harmonic at the estimate.
    pub harmonics: Vec<HarmonicReading>,
    /// The spectrum the harmonics were read on.
    pub ridge: Ridge,
}

/// Why no speed could be estimated.
#[derive(Debug, Error, PartialEq)]
pub enum SpeedEstimateError {
    #[error("invalid speed search: {0}")]
    BadSearch(String),
    #[error("no shaft harmonic stands out between {low_hz:.2} and {high_hz:.2} Hz")]
    NoRidge { low_hz: f64, high_hz: f64 },
    #[error(transparent)]
    Dsp(#[from] DspError),
}

/// The shaft speed of `signal` (rate `fs`) within the search range from the raw
/// spectrum's shaft harmonics: see the module doc.
pub fn estimate_shaft_speed(
    signal: &[f64],
    fs: f64,
    search: &SpeedSearch,
) -> Result<SpeedEstimate, SpeedEstimateError> {
    check_search(search, fs)?;
    check_signal(signal, fs, 64)?;
    let spectrum = amplitude_spectrum(signal, fs, Window::Hann)?;
    estimate_from_spectrum(&spectrum, search)
}

fn check_search(s: &SpeedSearch, fs: f64) -> Result<(), SpeedEstimateError> {
    let bad = |m: String| Err(SpeedEstimateError::BadSearch(m));
    if !(s.nominal_hz.is_finite() && s.nominal_hz > 0.0) {
        return bad(format!(
            "nominal speed must be finite and > 0 Hz, got {}",
            s.nominal_hz
        ));
    }
    if !(s.range > 0.0 && s.range < 0.5) {
        return bad(format!("range must be in (0, 0.5), got {}", s.range));
    }
    if !(1..=50).contains(&s.harmonics) {
        return bad(format!("harmonics must be in 1..=50, got {}", s.harmonics));
    }
    if s.nominal_hz * (1.0 + s.range) * 2.0 >= fs {
        return bad(format!(
            "nominal speed {} Hz is beyond Nyquist at fs {fs} Hz",
            s.nominal_hz
        ));
    }
    Ok(())
}

/// The estimate from an amplitude spectrum (Hann, axis from 0 Hz) of the vibration.
pub fn estimate_from_spectrum(
    spectrum: &Spectrum,
    search: &SpeedSearch,
) -> Result<SpeedEstimate, SpeedEstimateError> {
    let df = spectrum.step_hz;
    let (low_hz, high_hz) = search.bounds_hz();
    // harmonics that fit on the axis (with room for the floor window)
    let top = spectrum.max_hz() - FLOOR_HALF_BINS as f64 * df;
    let harmonics = (1..=search.harmonics)
        .take_while(|&k| k as f64 * high_hz <= top)
        .count();
    if harmonics < MIN_HARMONICS {
        return Err(SpeedEstimateError::NoRidge { low_hz, high_hz });
    }
    let z = floor_ratios(spectrum, harmonics as f64 * high_hz + df);
    let read = |hz: f64| {
        let i = (hz / df).round() as usize;
        z.get(i).copied().unwrap_or(0.0)
    };
    // the spectrum's lines: local maxima above the floor, at their interpolated positions
    let lines: Vec<(f64, f64)> = (1..z.len().saturating_sub(1))
        .filter(|&i| {
            let v = &spectrum.values;
            z[i] > LINE_Z && v[i] >= v[i - 1] && v[i] > v[i + 1]
        })
        .filter_map(|i| {
            let f = spectrum.frequency(i);
            interpolated_peak(spectrum, f - 0.4 * df, f + 0.4 * df).map(|p| (p.hz, z[i]))
        })
        .collect();
    // the line within half a bin of `hz`, if any
    let line_at = |hz: f64| {
        let i = lines.partition_point(|l| l.0 < hz);
        [i.checked_sub(1), Some(i)]
            .into_iter()
            .flatten()
            .filter_map(|j| lines.get(j))
            .filter(|l| (l.0 - hz).abs() <= MATCH_BINS * df)
            .min_by(|a, b| (a.0 - hz).abs().total_cmp(&(b.0 - hz).abs()))
            .copied()
    };
    // the mains harmonics that are there (a line above the floor), as the look-alike mask
    // of the diagnosis marks them: within max(2 bins, 0.3 Hz)
    let guard = (2.0 * df).max(0.3);
    let top_hz = harmonics as f64 * high_hz + guard;
    let mains_lines: Vec<f64> = search
        .mains_hz
        .iter()
        .filter(|m| **m > 0.0)
        .flat_map(|&m| {
            (1..)
                .map(move |j| j as f64 * m)
                .take_while(move |&hz| hz <= top_hz)
        })
        .filter(|&hz| read(hz) > CLEAR_Z)
        .collect();
    let on_mains = |hz: f64| mains_lines.iter().any(|&m| (hz - m).abs() < guard);
    let score_of = |f: f64| {
        let (mut sum, mut used) = (0.0, 0usize);
        for k in 1..=harmonics {
            let hz = k as f64 * f;
            if !on_mains(hz) {
                sum += line_at(hz).map_or(0.0, |l| {
                    let d = (l.0 - hz) / (MATCH_SIGMA_BINS * df);
                    l.1.ln() * (-0.5 * d * d).exp()
                });
                used += 1;
            }
        }
        (used >= MIN_HARMONICS).then(|| sum / used as f64)
    };
    let step = 0.1 * df / harmonics as f64;
    let candidates = ((high_hz - low_hz) / step).ceil() as usize;
    let (best_f, best_score) = (0..=candidates)
        .map(|i| low_hz + i as f64 * step)
        .filter_map(|f| score_of(f).map(|s| (f, s)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or(SpeedEstimateError::NoRidge { low_hz, high_hz })?;
    let strongest = (1..=harmonics)
        .map(|k| k as f64 * best_f)
        .filter(|&hz| !on_mains(hz))
        .filter_map(line_at)
        .map(|l| l.1)
        .fold(0.0, f64::max);
    if best_score <= 0.0 || strongest < RIDGE_Z {
        return Err(SpeedEstimateError::NoRidge { low_hz, high_hz });
    }
    // refinement: the matched lines of the clear harmonics, weighted median of line / k
    let mut readings = Vec::with_capacity(harmonics);
    let mut votes: Vec<(f64, f64)> = Vec::new();
    for k in 1..=harmonics {
        let centre = k as f64 * best_f;
        let mains = on_mains(centre);
        let (hz, zk) = line_at(centre).unwrap_or((centre, read(centre)));
        if !mains && zk > CLEAR_Z {
            votes.push((hz / k as f64, (k * k) as f64 * zk.ln()));
        }
        readings.push(HarmonicReading {
            k,
            hz,
            z: zk,
            mains,
        });
    }
    let shaft_hz = weighted_median(&mut votes).unwrap_or(best_f);
    Ok(SpeedEstimate {
        shaft_hz,
        score: best_score,
        clear_harmonics: votes.len(),
        harmonics: readings,
        ridge: Ridge::ShaftHarmonics,
    })
}

/// Amplitude / floor amplitude per bin up to `max_hz` (the floor: sqrt(median power /
/// ln 2) over +-FLOOR_HALF_BINS bins, the bin and its two neighbours either side left out).
fn floor_ratios(spectrum: &Spectrum, max_hz: f64) -> Vec<f64> {
    let v = &spectrum.values;
    let last = ((max_hz / spectrum.step_hz).ceil() as usize).min(v.len().saturating_sub(1));
    let power: Vec<f64> = v.iter().map(|a| a * a).collect();
    let mut window = Vec::with_capacity(2 * FLOOR_HALF_BINS);
    (0..=last)
        .map(|i| {
            window.clear();
            let lo = i.saturating_sub(FLOOR_HALF_BINS).max(1);
            let hi = (i + FLOOR_HALF_BINS).min(v.len() - 1);
            window.extend((lo..=hi).filter(|j| j.abs_diff(i) > 2).map(|j| power[j]));
            if window.len() < 8 {
                return 0.0;
            }
            let mid = window.len() / 2;
            let (_, median, _) = window.select_nth_unstable_by(mid, f64::total_cmp);
            let mean = *median / std::f64::consts::LN_2;
            if mean > 0.0 {
                (power[i] / mean).sqrt()
            } else {
                0.0
            }
        })
        .collect()
}

/// The value at half the total weight (None for no votes).
fn weighted_median(votes: &mut [(f64, f64)]) -> Option<f64> {
    votes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = votes.iter().map(|v| v.1).sum();
    let mut acc = 0.0;
    votes.iter().find_map(|&(x, w)| {
        acc += w;
        (acc >= 0.5 * total).then_some(x)
    })
}

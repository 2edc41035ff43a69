//! Noise floor of an envelope spectrum and the spectrum normalised by it.
//!
//! For Gaussian noise the bins of a squared-envelope spectrum are, to a good
//! approximation, complex Gaussian: their power |X|^2 is exponential (chi-square with 2
//! degrees of freedom), P(|X|^2 > T x mean) = exp(-T). The mean is estimated robustly as
//! median / ln 2 over a window around the bin that leaves out the bin's neighbourhood
//! (so that the line being tested does not raise its own floor) and the masked bins
//! (look-alike lines the caller knows of, e.g. shaft harmonics).

use super::Spectrum;

/// Bins excluded from the floor on either side of the tested bin (beyond the line window).
const FLOOR_GUARD_BINS: usize = 3;
/// Smallest floor half-window in bins (a median of fewer bins is too noisy).
const FLOOR_MIN_BINS: usize = 20;

/// Power-to-floor ratios of an envelope spectrum.
#[derive(Debug, Clone)]
pub struct NormalizedSpectrum {
    /// Bin spacing [Hz].
    pub step_hz: f64,
    /// |X|^2 / mean floor power, per bin (0 for masked bins and beyond `max_hz`).
    pub z: Vec<f64>,
    /// Floor amplitude (sqrt of mean floor power) per bin, in the spectrum's unit.
    pub floor_amplitude: Vec<f64>,
    /// Bins masked as look-alikes (shaft harmonics, mains harmonics).
    pub masked: Vec<bool>,
}

impl NormalizedSpectrum {
    /// Normalise `spectrum` (amplitudes, uniform axis from 0 Hz) up to `max_hz`, the floor
    /// window being `floor_halfwidth_hz` either side (at least 20 bins), excluding
    /// `exclude_bins` + 3 bins around the tested bin and every masked bin.
    pub fn new(
        spectrum: &Spectrum,
        max_hz: f64,
        floor_halfwidth_hz: f64,
        exclude_bins: usize,
        masked: Vec<bool>,
    ) -> NormalizedSpectrum {
        let median = std::f64::consts::LN_2;
        Self::with_floor_median(
            spectrum,
            max_hz,
            floor_halfwidth_hz,
            exclude_bins,
            masked,
            median,
        )
    }

    /// As [`NormalizedSpectrum::new`] for a floor whose cells have the median
    /// `floor_median` x their mean: ln 2 for one spectrum (exponential cells), closer to 1
    /// for an average of several spectra.
    pub fn with_floor_median(
        spectrum: &Spectrum,
        max_hz: f64,
        floor_halfwidth_hz: f64,
        exclude_bins: usize,
        masked: Vec<bool>,
        floor_median: f64,
    ) -> NormalizedSpectrum {
        let n = spectrum.values.len();
        let step = spectrum.step_hz;
        let power: Vec<f64> = spectrum.values.iter().map(|a| a * a).collect();
        let last = ((max_hz / step).ceil() as usize).min(n.saturating_sub(1));
        let half = ((floor_halfwidth_hz / step).round() as usize).max(FLOOR_MIN_BINS);
        let guard = exclude_bins + FLOOR_GUARD_BINS;
        let mut z = vec![0.0; n];
        let mut floor_amplitude = vec![0.0; n];
        let mut window: Vec<f64> = Vec::with_capacity(2 * half);
        let is_masked = |i: usize| masked.get(i).copied().unwrap_or(false);
        for i in 1..=last {
            window.clear();
            let lo = i.saturating_sub(half).max(1);
            let hi = (i + half).min(n.saturating_sub(1));
            window.extend(
                (lo..=hi)
                    .filter(|&j| j.abs_diff(i) > guard && !is_masked(j))
                    .filter_map(|j| power.get(j).copied()),
            );
            if window.len() < FLOOR_MIN_BINS {
                continue;
            }
            let mid = window.len() / 2;
            let (_, median, _) = window.select_nth_unstable_by(mid, f64::total_cmp);
            let mean = *median / floor_median;
            if mean > 0.0 && mean.is_finite() {
                floor_amplitude[i] = mean.sqrt();
                if !is_masked(i) {
                    z[i] = power[i] / mean;
                }
            }
        }
        NormalizedSpectrum {
            step_hz: step,
            z,
            floor_amplitude,
            masked,
        }
    }

    /// The same spectrum for floor cells whose median is `to` x their mean instead of
    /// `from` (see [`NormalizedSpectrum::with_floor_median`]), without recomputing the
    /// floor.
    pub fn refloor_median(&mut self, from: f64, to: f64) {
        if !(from > 0.0 && to > 0.0) {
            return;
        }
        let gain = to / from;
        self.z.iter_mut().for_each(|z| *z *= gain);
        let amplitude_gain = gain.sqrt().recip();
        self.floor_amplitude
            .iter_mut()
            .for_each(|a| *a *= amplitude_gain);
    }

    /// The largest ratio in the bins `centre - half ..= centre + half` (unmasked only):
    /// (bin, ratio), or `None` when the window holds no usable bin.
    pub fn window_max(&self, centre_hz: f64, half: usize) -> Option<(usize, f64)> {
        let c = (centre_hz / self.step_hz).round();
        if !(c.is_finite() && c >= 1.0) {
            return None;
        }
        let c = c as usize;
        let lo = c.saturating_sub(half).max(1);
        let hi = (c + half).min(self.z.len().saturating_sub(1));
        (lo..=hi)
            .filter(|&i| !self.masked.get(i).copied().unwrap_or(false))
            .map(|i| (i, self.z.get(i).copied().unwrap_or(0.0)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_stands_out_of_its_own_floor() {
        // Flat floor of power 1 (amplitude 1) with a line of power 100 at bin 200.
        let mut values = vec![1.0; 1000];
        values[200] = 10.0;
        let s = Spectrum {
            start_hz: 0.0,
            step_hz: 0.5,
            values,
        };
        let ns = NormalizedSpectrum::new(&s, 400.0, 10.0, 1, vec![false; 1000]);
        let (bin, z) = ns.window_max(100.0, 1).unwrap();
        assert_eq!(bin, 200);
        assert!((z - 100.0 * std::f64::consts::LN_2).abs() < 1e-9, "{z}");
        assert!((ns.z[300] - std::f64::consts::LN_2).abs() < 1e-9);
    }
}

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
        let is_masked = |i: usize| masked.get(i).copied().unwrap_or(false);
        let top = n.saturating_sub(1);
        // The floor window of bin i: [i - half, i - guard - 1] and [i + guard + 1, i + half]
        // within [1, n - 1], masked bins left out. Both parts only move up with i, so the
        // window is kept sorted and updated by the bins that leave and enter each part
        // (the same median as sorting every window, at a few bins' cost per bin).
        let mut window = SortedWindow::default();
        // half-open runs of bins; an empty run (start >= end) never ends past the next
        // run's start, so the formulas below hold for empty runs too
        let (mut left, mut right) = (0..0, 0..0);
        for i in 1..=last {
            let new_left = i.saturating_sub(half).max(1)..i.saturating_sub(guard);
            let new_right = i + guard + 1..(i + half).min(top) + 1;
            for (old, new) in [(&mut left, new_left), (&mut right, new_right)] {
                // both runs only move up: bins leave below the new start, enter past the old end
                (old.start..old.end.min(new.start))
                    .filter(|&j| !is_masked(j))
                    .for_each(|j| window.remove(power[j]));
                (new.start.max(old.end)..new.end)
                    .filter(|&j| !is_masked(j))
                    .for_each(|j| window.insert(power[j]));
                *old = new;
            }
            let Some(median) = window.median(FLOOR_MIN_BINS) else {
                continue;
            };
            let mean = median / floor_median;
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

/// A multiset of powers kept sorted (total order), for running medians.
#[derive(Debug, Default)]
struct SortedWindow(Vec<f64>);

impl SortedWindow {
    fn insert(&mut self, v: f64) {
        let at = self.0.partition_point(|x| x.total_cmp(&v).is_lt());
        self.0.insert(at, v);
    }

    fn remove(&mut self, v: f64) {
        let at = self.0.partition_point(|x| x.total_cmp(&v).is_lt());
        if self.0.get(at).is_some_and(|x| x.total_cmp(&v).is_eq()) {
            self.0.remove(at);
        }
    }

    /// The element at len / 2 (the upper median), None with fewer than `least` elements.
    fn median(&self, least: usize) -> Option<f64> {
        (self.0.len() >= least).then(|| self.0[self.0.len() / 2])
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

    /// The running median of the floor window, sorted afresh for every bin.
    fn brute_force_floor(
        power: &[f64],
        last: usize,
        half: usize,
        guard: usize,
        masked: &[bool],
    ) -> Vec<Option<f64>> {
        let n = power.len();
        (1..=last)
            .map(|i| {
                let lo = i.saturating_sub(half).max(1);
                let hi = (i + half).min(n - 1);
                let mut w: Vec<f64> = (lo..=hi)
                    .filter(|&j| j.abs_diff(i) > guard && !masked[j])
                    .map(|j| power[j])
                    .collect();
                w.sort_by(f64::total_cmp);
                (w.len() >= FLOOR_MIN_BINS).then(|| w[w.len() / 2])
            })
            .collect()
    }

    #[test]
    fn the_running_floor_is_the_median_of_each_window() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        for (n, halfwidth_hz, exclude, mask_every) in [
            (400, 10.0, 1, 7),
            (90, 30.0, 4, 0),
            (1000, 12.5, 0, 3),
            (50, 40.0, 10, 5),
        ] {
            // ties included: powers drawn from a few levels
            let values: Vec<f64> = (0..n)
                .map(|_| f64::from(rng.random_range(1..6u8)))
                .collect();
            let masked: Vec<bool> = (0..n)
                .map(|i| mask_every > 0 && i % mask_every == 0)
                .collect();
            let s = Spectrum {
                start_hz: 0.0,
                step_hz: 0.5,
                values: values.clone(),
            };
            let max_hz = 0.5 * (n - 1) as f64;
            let ns = NormalizedSpectrum::new(&s, max_hz, halfwidth_hz, exclude, masked.clone());
            let power: Vec<f64> = values.iter().map(|a| a * a).collect();
            let half = ((halfwidth_hz / 0.5).round() as usize).max(FLOOR_MIN_BINS);
            let expected =
                brute_force_floor(&power, n - 1, half, exclude + FLOOR_GUARD_BINS, &masked);
            for (i, e) in (1..n).zip(expected) {
                let want = e.map_or(0.0, |m| (m / std::f64::consts::LN_2).sqrt());
                assert_eq!(ns.floor_amplitude[i], want, "n {n}, bin {i}");
            }
        }
    }
}

//! Amplitude spectra with window correction.

use super::{check_signal, fft, DspError};
use serde::Serialize;
use std::cell::RefCell;
use std::rc::Rc;

/// Window coefficients with their sums, made once per (window, length) and thread.
#[derive(Debug)]
pub struct WindowTable {
    /// The coefficients (periodic form).
    pub coefficients: Vec<f64>,
    /// Sum of the coefficients (coherent gain times n).
    pub sum: f64,
    /// Sum of the squared coefficients (for power / PSD scaling).
    pub sum_sq: f64,
}

/// How many window tables each thread keeps (most recently used first).
const WINDOW_CACHE: usize = 8;

thread_local! {
    static WINDOWS: RefCell<Vec<(Window, usize, Rc<WindowTable>)>> = const { RefCell::new(Vec::new()) };
}

/// Data window applied before an FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Window {
    Rectangular,
    Hann,
}

impl Window {
    /// The `n` window coefficients (periodic form, as for spectral analysis).
    pub fn coefficients(self, n: usize) -> Vec<f64> {
        match self {
            Window::Rectangular => vec![1.0; n],
            Window::Hann => (0..n)
                .map(|i| {
                    let x = std::f64::consts::TAU * i as f64 / n as f64;
                    0.5 - 0.5 * x.cos()
                })
                .collect(),
        }
    }

    /// The `n` coefficients and their sums, cached per thread (plan once, use many:
    /// the hot paths call this instead of recomputing n cosines per block).
    pub fn table(self, n: usize) -> Rc<WindowTable> {
        WINDOWS.with(|cache| {
            let mut cache = cache.borrow_mut();
            if let Some(i) = cache.iter().position(|(w, len, _)| *w == self && *len == n) {
                let entry = cache.remove(i);
                let table = entry.2.clone();
                cache.insert(0, entry);
                return table;
            }
            let coefficients = self.coefficients(n);
            let table = Rc::new(WindowTable {
                sum: coefficients.iter().sum(),
                sum_sq: coefficients.iter().map(|c| c * c).sum(),
                coefficients,
            });
            cache.insert(0, (self, n, table.clone()));
            cache.truncate(WINDOW_CACHE);
            table
        })
    }
}

/// A single-sided spectrum on a uniform frequency axis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrum {
    /// Frequency of bin 0 [Hz].
    pub start_hz: f64,
    /// Bin spacing [Hz].
    pub step_hz: f64,
    /// Values per bin (amplitude in signal units unless the producer says otherwise).
    pub values: Vec<f64>,
}

impl Spectrum {
    /// A spectrum whose axis starts at 0 Hz with bins `step_hz` apart.
    pub fn from_zero(step_hz: f64, values: Vec<f64>) -> Spectrum {
        Spectrum {
            start_hz: 0.0,
            step_hz,
            values,
        }
    }

    /// Frequency of bin `i` [Hz].
    pub fn frequency(&self, i: usize) -> f64 {
        self.start_hz + self.step_hz * i as f64
    }

    /// Nearest bin to `hz`, clamped to the axis.
    pub fn bin(&self, hz: f64) -> usize {
        let i = ((hz - self.start_hz) / self.step_hz).round();
        (i.max(0.0) as usize).min(self.values.len().saturating_sub(1))
    }

    /// Bins whose frequency lies in [low_hz, high_hz] (may be empty).
    pub fn bins_in(&self, low_hz: f64, high_hz: f64) -> std::ops::Range<usize> {
        let lo = ((low_hz - self.start_hz) / self.step_hz).ceil().max(0.0) as usize;
        let hi = (((high_hz - self.start_hz) / self.step_hz).floor() + 1.0).max(0.0) as usize;
        lo.min(self.values.len())..hi.min(self.values.len())
    }

    /// Highest frequency on the axis [Hz].
    pub fn max_hz(&self) -> f64 {
        self.frequency(self.values.len().saturating_sub(1))
    }
}

/// Amplitude-correct single-sided spectrum of one block: a sinusoid of amplitude A at a
/// bin centre reads A (the window's coherent gain is divided out). The mean is kept.
pub fn amplitude_spectrum(signal: &[f64], fs: f64, window: Window) -> Result<Spectrum, DspError> {
    check_signal(signal, fs, 2)?;
    windowed_amplitude_spectrum(signal.iter().copied(), signal.len(), fs, window, usize::MAX)
}

/// The shared core of the amplitude spectra: window `n` samples, FFT, scale to
/// single-sided amplitude (DC and an even-length Nyquist bin are not doubled), keep at
/// most `max_bins` bins. The caller has checked the input.
pub(crate) fn windowed_amplitude_spectrum(
    samples: impl Iterator<Item = f64>,
    n: usize,
    fs: f64,
    window: Window,
    max_bins: usize,
) -> Result<Spectrum, DspError> {
    let table = window.table(n);
    let gain = table.sum;
    let windowed: Vec<f64> = samples
        .zip(&table.coefficients)
        .map(|(x, w)| x * w)
        .collect();
    let bins = fft::rfft(&windowed);
    let keep = max_bins.min(bins.len());
    let values = bins[..keep]
        .iter()
        .enumerate()
        .map(|(k, c)| c.norm_sqr().sqrt() * one_sided_factor(k, n) / gain)
        .collect();
    Ok(Spectrum::from_zero(fs / n as f64, values))
}

/// The factor that folds bin `k` of an `n`-point real FFT into a single-sided
/// spectrum: 2, except for DC and (even `n`) Nyquist, which have no mirror image.
pub(crate) fn one_sided_factor(k: usize, n: usize) -> f64 {
    if k == 0 || (n % 2 == 0 && k == n / 2) {
        1.0
    } else {
        2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(n: usize, fs: f64, f: f64, a: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (std::f64::consts::TAU * f * i as f64 / fs).sin())
            .collect()
    }

    #[test]
    fn bin_centred_tone_reads_its_amplitude() {
        let fs = 1000.0;
        for window in [Window::Rectangular, Window::Hann] {
            let s = amplitude_spectrum(&tone(1000, fs, 50.0, 3.0), fs, window).unwrap();
            assert!(
                (s.values[50] - 3.0).abs() < 1e-9,
                "{window:?}: {}",
                s.values[50]
            );
            assert_eq!(s.step_hz, 1.0);
        }
    }

    #[test]
    fn dc_and_nyquist_are_not_doubled_but_other_bins_are() {
        // 3 + 2 (-1)^i + a bin-centred tone of 1.5: DC 3, Nyquist 2, the tone 1.5
        let (n, fs) = (64, 64.0);
        let x: Vec<f64> = tone(n, fs, 8.0, 1.5)
            .iter()
            .enumerate()
            .map(|(i, t)| 3.0 + if i % 2 == 0 { 2.0 } else { -2.0 } + t)
            .collect();
        let s = amplitude_spectrum(&x, fs, Window::Rectangular).unwrap();
        let welch = super::super::welch::welch(&x, fs, n, 0.0, Window::Rectangular).unwrap();
        // Welch removes each segment's mean (constant detrend): its DC bin is 0
        for (spectrum, dc) in [(&s, 3.0), (&welch, 0.0)] {
            let v = &spectrum.values;
            assert!((v[0] - dc).abs() < 1e-9, "DC {}", v[0]);
            assert!((v[n / 2] - 2.0).abs() < 1e-9, "Nyquist {}", v[n / 2]);
            assert!((v[8] - 1.5).abs() < 1e-9, "tone {}", v[8]);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(amplitude_spectrum(&[1.0, f64::NAN, 2.0], 10.0, Window::Hann).is_err());
        assert!(amplitude_spectrum(&[1.0, 2.0], 0.0, Window::Hann).is_err());
        assert!(amplitude_spectrum(&[1.0], 10.0, Window::Hann).is_err());
    }

    #[test]
    fn bins_in_is_inclusive_and_clamped() {
        let s = Spectrum {
            start_hz: 0.0,
            step_hz: 1.0,
            values: vec![0.0; 11],
        };
        assert_eq!(s.bins_in(2.0, 4.0), 2..5);
        assert_eq!(s.bins_in(2.5, 40.0), 3..11);
        assert_eq!(s.bins_in(-5.0, -1.0), 0..0);
    }
}

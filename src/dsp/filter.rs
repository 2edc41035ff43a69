//! Band-pass filtering by FFT masking: zero phase, exact for components inside the
//! band, block-circular (the block is treated as one period: see [`BandMask`]).

use super::{check_signal, fft, fit_band, DspError};

/// A band-pass mask on the FFT bins of one block.
///
/// Gain 1 in [low_hz, high_hz], a raised-cosine roll-off over `taper_hz` on each side
/// outside the band (clamped to [0, Nyquist]), 0 beyond. The taper, max(5 % of the
/// bandwidth, 2 bins), keeps the impulse response short (the mask's ringing decays
/// within a few 1 / taper_hz) while leaving the nominal band flat.
///
/// Edge effects: the FFT treats the block as periodic, so a signal that does not wrap
/// smoothly (any real record) is disturbed over roughly 2 / taper_hz seconds at both
/// ends of the block; components at bin centres of a periodic block are exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BandMask {
    pub low_hz: f64,
    pub high_hz: f64,
    pub taper_hz: f64,
}

impl BandMask {
    /// Mask for `band_hz` on blocks of `n` samples at `fs` (the band fitted into
    /// [0, fs/2] by [`fit_band`]).
    pub fn new(band_hz: (f64, f64), fs: f64, n: usize) -> Result<Self, DspError> {
        let band_hz = fit_band(band_hz, fs)?;
        let df = fs / n.max(1) as f64;
        Ok(BandMask {
            low_hz: band_hz.0,
            high_hz: band_hz.1,
            taper_hz: (0.05 * (band_hz.1 - band_hz.0)).max(2.0 * df),
        })
    }

    /// Gain at frequency `hz` (>= 0).
    pub fn gain(&self, hz: f64) -> f64 {
        let outside = if hz < self.low_hz {
            self.low_hz - hz
        } else if hz > self.high_hz {
            hz - self.high_hz
        } else {
            return 1.0;
        };
        if outside >= self.taper_hz {
            0.0
        } else {
            0.5 + 0.5 * (std::f64::consts::PI * outside / self.taper_hz).cos()
        }
    }

    /// Highest frequency with non-zero gain [Hz].
    pub fn upper_edge_hz(&self) -> f64 {
        self.high_hz + self.taper_hz
    }

    /// Total width with non-zero gain [Hz] (band plus both tapers, before clamping).
    pub fn support_hz(&self) -> f64 {
        self.high_hz - self.low_hz + 2.0 * self.taper_hz
    }

    /// Range of bin indices (of an n-point FFT at fs) where the gain can be non-zero.
    pub fn bin_range(&self, fs: f64, n: usize) -> std::ops::Range<usize> {
        let df = fs / n as f64;
        let half = n / 2 + 1;
        let lo = ((self.low_hz - self.taper_hz) / df).floor().max(0.0) as usize;
        let hi = ((self.upper_edge_hz() / df).ceil() as usize + 1).min(half);
        lo.min(hi)..hi
    }
}

/// Band-pass filtered copy of `signal` (zero phase, FFT masking with [`BandMask`]).
pub fn bandpass(signal: &[f64], fs: f64, band_hz: (f64, f64)) -> Result<Vec<f64>, DspError> {
    check_signal(signal, fs, 4)?;
    let n = signal.len();
    let mask = BandMask::new(band_hz, fs, n)?;
    let mut bins = fft::rfft(signal);
    let df = fs / n as f64;
    for (k, c) in bins.iter_mut().enumerate() {
        *c *= mask.gain(k as f64 * df);
    }
    Ok(fft::irfft(&bins, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::{sum, tone};

    #[test]
    fn passes_the_band_and_stops_the_rest() {
        let (fs, n) = (10_000.0, 10_000);
        let inside = tone(n, fs, 2000.0, 1.0, 0.2);
        let below = tone(n, fs, 500.0, 3.0, 0.0);
        let above = tone(n, fs, 4000.0, 2.0, 1.0);
        let x = sum(&[&inside, &below, &above]);
        let y = bandpass(&x, fs, (1500.0, 2500.0)).unwrap();
        let err = y
            .iter()
            .zip(&inside)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "{err}");
    }

    #[test]
    fn mask_is_flat_inside_and_tapers_outside() {
        let m = BandMask::new((1000.0, 2000.0), 10_000.0, 10_000).unwrap();
        assert_eq!(m.taper_hz, 50.0);
        assert_eq!(m.gain(1500.0), 1.0);
        assert_eq!(m.gain(1000.0), 1.0);
        assert!((m.gain(2025.0) - 0.5).abs() < 1e-12);
        assert_eq!(m.gain(2050.0), 0.0);
        assert_eq!(m.gain(100.0), 0.0);
    }

    #[test]
    fn bad_band_is_an_error() {
        let x = vec![0.0; 64];
        assert!(bandpass(&x, 1000.0, (300.0, 200.0)).is_err());
        assert!(bandpass(&x, 1000.0, (600.0, 700.0)).is_err());
        assert_eq!(
            bandpass(&x, 1000.0, (100.0, 600.0)),
            bandpass(&x, 1000.0, (100.0, 500.0))
        );
        assert!(bandpass(&x, 1000.0, (f64::NAN, 200.0)).is_err());
    }
}

//! Signal processing: spectra, envelope, kurtogram, pre-whitening, peak reading.
//!
//! Pure functions over sample slices (f64, SI units). FFT plans are made once per
//! size and thread (see [`fft`]) and reused on every call.

pub mod cepstrum;
pub mod envelope;
pub mod fft;
pub mod filter;
pub mod floor;
pub mod kurtogram;
pub mod levels;
pub mod order_tracking;
pub mod peaks;
pub mod spectrum;
pub mod speed_estimate;
pub mod synthetic;
pub mod welch;

use thiserror::Error;

pub use cepstrum::cepstral_prewhiten;
pub use envelope::{
    analytic_bandpass, analytic_signal, envelope_spectra, envelope_spectrum, spectrum_of_envelope,
    squared_envelope,
};
pub use filter::{bandpass, BandMask};
pub use floor::NormalizedSpectrum;
pub use kurtogram::{
    default_max_level, kurtogram, level_for_bandwidth, max_level_for, BandSelection, Kurtogram,
    KurtogramCell,
};
pub use levels::{
    overall_levels, plain_kurtosis, rms, velocity_from_acceleration, velocity_rms, OverallLevels,
    ISO_VELOCITY_BAND_HZ,
};
pub use peaks::{
    interpolated_peak, refine_peak, refine_peaks, tone_amplitude, tone_amplitudes, Peak,
};
pub use spectrum::{amplitude_spectrum, Spectrum, Window, WindowTable};
pub use welch::{welch, welch_psd, welch_scaled, WelchScaling};

/// Why a signal could not be processed.
#[derive(Debug, Error, PartialEq)]
pub enum DspError {
    #[error("signal too short: {len} samples, need at least {need}")]
    TooShort { len: usize, need: usize },
    #[error("sample rate must be finite and > 0 Hz, got {0}")]
    BadSampleRate(f64),
    #[error("signal contains {count} non-finite samples (first at index {first})")]
    NonFinite { count: usize, first: usize },
    #[error("frequency band [{low_hz}, {high_hz}] Hz is empty or outside (0, {nyquist_hz}] Hz")]
    BadBand {
        low_hz: f64,
        high_hz: f64,
        nyquist_hz: f64,
    },
    #[error("segment length {segment_len} must be in [{min}, {len}] (the signal length)")]
    BadSegment {
        segment_len: usize,
        min: usize,
        len: usize,
    },
    #[error("overlap must be a fraction in [0, 1), got {0}")]
    BadOverlap(f64),
    #[error("kurtogram level {requested} is out of range: 1..={max} for this signal length")]
    BadLevel { requested: usize, max: usize },
    #[error("window width must be finite and > 0 Hz, got {0}")]
    BadWidth(f64),
}

/// True when the CPU has AVX2 and FMA: the one check behind every hot loop's
/// CPU-specific build (the kurtogram filter bank, the resampler, the line reader), each
/// `#[target_feature(enable = "avx2,fma")]` and unsafe to call without it.
#[cfg(target_arch = "x86_64")]
pub(crate) fn has_avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// Checks a frequency band: finite, 0 <= low < high <= Nyquist.
pub fn check_band(band_hz: (f64, f64), fs: f64) -> Result<(), DspError> {
    let (low_hz, high_hz) = band_hz;
    let nyquist_hz = fs / 2.0;
    if low_hz.is_finite()
        && high_hz.is_finite()
        && low_hz >= 0.0
        && high_hz > low_hz
        && high_hz <= nyquist_hz
    {
        Ok(())
    } else {
        Err(DspError::BadBand {
            low_hz,
            high_hz,
            nyquist_hz,
        })
    }
}

/// Fits a computed frequency band to the sample rate: the one place every demodulation,
/// filter and level band is clamped into [0, fs/2] (a band from a kurtogram cell or from
/// multiples of a line frequency may round a few ulp past Nyquist, or reach past it at a
/// low rate). Errors for a bad rate, a non-finite bound or nothing left after the clamp.
/// User-given bands are checked strictly first ([`check_band`]).
pub fn fit_band(band_hz: (f64, f64), fs: f64) -> Result<(f64, f64), DspError> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(DspError::BadSampleRate(fs));
    }
    let (low_hz, high_hz) = band_hz;
    let nyquist_hz = fs / 2.0;
    let fitted = (low_hz.max(0.0), high_hz.min(nyquist_hz));
    if low_hz.is_finite() && high_hz.is_finite() && fitted.1 > fitted.0 {
        Ok(fitted)
    } else {
        Err(DspError::BadBand {
            low_hz,
            high_hz,
            nyquist_hz,
        })
    }
}

/// Common input checks: a usable rate, enough samples, no NaN or infinity.
pub fn check_signal(signal: &[f64], fs: f64, min_len: usize) -> Result<(), DspError> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(DspError::BadSampleRate(fs));
    }
    if signal.len() < min_len {
        return Err(DspError::TooShort {
            len: signal.len(),
            need: min_len,
        });
    }
    let mut bad = signal.iter().enumerate().filter(|(_, v)| !v.is_finite());
    if let Some((first, _)) = bad.next() {
        return Err(DspError::NonFinite {
            count: 1 + bad.count(),
            first,
        });
    }
    Ok(())
}

#[cfg(test)]
mod band_tests {
    use super::*;

    #[test]
    fn fit_band_clamps_into_zero_to_nyquist() {
        // the kurtogram's top cell at 25.6 kHz rounds to 12800.000000000002 Hz
        let top = 11.5 * (25_600.0 / 24.0) + 0.5 * (25_600.0 / 24.0);
        assert!(top > 12_800.0);
        assert!(check_band((11_733.3, top), 25_600.0).is_err());
        assert_eq!(
            fit_band((11_733.3, top), 25_600.0),
            Ok((11_733.3, 12_800.0))
        );
        assert_eq!(fit_band((-5.0, 100.0), 1000.0), Ok((0.0, 100.0)));
        assert_eq!(fit_band((10.0, 1000.0), 1000.0), Ok((10.0, 500.0)));
        assert!(fit_band((600.0, 700.0), 1000.0).is_err());
        assert!(fit_band((f64::NAN, 100.0), 1000.0).is_err());
        assert!(fit_band((0.0, f64::INFINITY), 1000.0).is_err());
        assert!(fit_band((0.0, 100.0), 0.0).is_err());
    }
}

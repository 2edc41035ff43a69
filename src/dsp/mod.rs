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
pub mod peaks;
pub mod spectrum;
pub mod synthetic;
pub mod welch;

use thiserror::Error;

pub use cepstrum::cepstral_prewhiten;
pub use envelope::{
    analytic_bandpass, analytic_signal, envelope_spectrum, spectrum_of_envelope, squared_envelope,
};
pub use filter::{bandpass, BandMask};
pub use floor::NormalizedSpectrum;
pub use kurtogram::{
    default_max_level, kurtogram, max_level_for, BandSelection, Kurtogram, KurtogramCell,
};
pub use levels::{
    overall_levels, plain_kurtosis, rms, velocity_from_acceleration, velocity_rms, OverallLevels,
    ISO_VELOCITY_BAND_HZ,
};
pub use peaks::{interpolated_peak, refine_peak, tone_amplitude, Peak};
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

//! Signal processing: spectra, envelope, kurtogram, pre-whitening, peak reading.
//!
//! Pure functions over sample slices (f64, SI units). FFT plans are made once per
//! size and thread (see [`fft`]) and reused on every call.

pub mod fft;
pub mod peaks;
pub mod spectrum;

use thiserror::Error;

pub use peaks::{interpolated_peak, refine_peak, tone_amplitude, Peak};
pub use spectrum::{amplitude_spectrum, Spectrum, Window};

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

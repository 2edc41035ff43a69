//! Order tracking: analysis in shaft angle instead of time, for machines whose speed
//! varies within a block.
//!
//! - [`SpeedProfile`]: speed samples over time, linear between them, integrated exactly
//!   to the shaft angle (and back: the time at which an angle is reached);
//!   [`profile_from_pulses`]: the profile of a tachometer pulse train (as `tachorpm`),
//!   with missed and spurious pulses repaired.
//! - [`resample_to_angle`]: a block resampled to constant angle steps by band-limited
//!   (windowed-sinc) interpolation.
//! - [`envelope_order_spectrum`]: envelope in time, then angular resampling, then the
//!   amplitude spectrum on an axis in orders.

mod order_spectrum;
mod profile;
mod resample;
mod tacho;

pub use order_spectrum::{envelope_order_spectrum, OrderSpectrum};
pub use profile::SpeedProfile;
pub use resample::{resample_to_angle, resampled_span_rev, samples_per_rev_for, AngleSamples};
pub use tacho::{clean_pulses, profile_from_pulses};

use thiserror::Error;

/// Why a block could not be order-tracked.
#[derive(Debug, Error, PartialEq)]
pub enum OrderTrackingError {
    #[error("invalid speed profile: {0}")]
    BadProfile(String),
    #[error("samples per revolution must be finite and > 0, got {0}")]
    BadSamplesPerRev(f64),
    #[error("the block covers {samples} angle steps, need at least {need}")]
    TooFewTurns { samples: usize, need: usize },
    #[error(transparent)]
    Dsp(#[from] crate::dsp::DspError),
}

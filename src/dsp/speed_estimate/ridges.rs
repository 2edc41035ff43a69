//! Which ridge of the vibration carries the shaft speed: the shaft harmonics of the raw
//! spectrum (unbalance, misalignment, looseness: what a motor-driven rig like CWRU's
//! shows), or, where those are buried, the shaft harmonics of the squared envelope (a
//! defect that turns with the shaft through the load zone, runout or a rub modulates the
//! impacts' energy once per turn: the envelope carries f_r and its first harmonics even
//! where the raw spectrum has no shaft line, as on the simulated housing).

use super::{
    estimate_from_spectrum, estimate_shaft_speed, SpeedEstimate, SpeedEstimateError, SpeedSearch,
    RIDGE_Z,
};
use crate::dsp::envelope::{broad_demodulation_band, envelope_spectrum};
use serde::Serialize;

/// The spectrum a speed estimate was read on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Ridge {
    /// Shaft harmonics k f_r of the raw amplitude spectrum.
    ShaftHarmonics,
    /// Shaft harmonics k f_r of the squared envelope of the broad band above them.
    EnvelopeHarmonics,
}

impl Ridge {
    pub fn as_str(self) -> &'static str {
        match self {
            Ridge::ShaftHarmonics => "shaft harmonics",
            Ridge::EnvelopeHarmonics => "envelope shaft harmonics",
        }
    }
}

/// Harmonics of f_r read in the envelope: a once-per-turn modulation of the impacts
/// puts its power in the first few (the load zone's cos^n profile: f_r, 2 f_r, weaker
/// 3 f_r; measured on the simulated run-up, 4th at the floor).
const ENVELOPE_HARMONICS: usize = 4;

/// The shaft speed from the raw spectrum's shaft harmonics when at least one of them is
/// clear (z above 8); where none is, from the squared envelope's
/// ([`estimate_in_envelope`]) if it has a ridge, else the weak raw one. The raw ridge
/// comes first: real envelopes carry other combs near the shaft rate (the fan-end record
/// 315 has a clear 30.7 Hz comb, 4 harmonics, at 1797 r/min; preferring the envelope
/// whenever it had more clear harmonics put a monitor hop 2.6 % high). A raw ridge without
/// a clear harmonic is not trusted over the envelope: the simulated run-up's raw spectrum
/// (fault and ball-pass lines, no shaft line) offered one 1.6 % off. The envelope is that
/// of the broad band from three times the highest searched line (as the diagnosis
/// demodulates) to 0.98 x Nyquist.
pub fn estimate_speed(
    signal: &[f64],
    fs: f64,
    search: &SpeedSearch,
) -> Result<SpeedEstimate, SpeedEstimateError> {
    let raw = estimate_shaft_speed(signal, fs, search);
    if raw.as_ref().is_ok_and(|r| r.clear_harmonics > 0) {
        return raw;
    }
    estimate_in_envelope(signal, fs, search).or(raw)
}

/// The shaft speed from the squared envelope's shaft harmonics alone; no ridge unless
/// f_r itself stands out (at least as far as [`RIDGE_Z`] asks of a ridge's strongest line).
pub fn estimate_in_envelope(
    signal: &[f64],
    fs: f64,
    search: &SpeedSearch,
) -> Result<SpeedEstimate, SpeedEstimateError> {
    let mut search = search.clone();
    search.harmonics = search.harmonics.min(ENVELOPE_HARMONICS);
    let top_hz = search.harmonics as f64 * search.bounds_hz().1;
    let band = broad_demodulation_band(fs, top_hz);
    let spectrum = envelope_spectrum(signal, fs, band)?;
    let mut e = estimate_from_spectrum(&spectrum, &search)?;
    // a once-per-turn modulation's strongest line is f_r itself; a candidate carried by
    // a higher harmonic alone is another comb (an outer-race BPFO = 3.05 f_r on the
    // SKF-6203 read as "3 f_r" put a fan-end record 2 % high)
    let fundamental = e
        .harmonics
        .first()
        .filter(|h| !h.mains)
        .map_or(0.0, |h| h.z);
    if fundamental < RIDGE_Z {
        let (low_hz, high_hz) = search.bounds_hz();
        return Err(SpeedEstimateError::NoRidge { low_hz, high_hz });
    }
    e.ridge = Ridge::EnvelopeHarmonics;
    Ok(e)
}

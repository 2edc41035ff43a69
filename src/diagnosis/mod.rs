//! Bearing fault diagnosis: fault-family search on envelope spectra, classification with
//! a confidence, overall levels (ISO 10816-3) and severity.
//!
//! One entry point, [`analyze`] (one block), used by `bearing diagnose`; the monitor
//! splits it into [`block_spectra`] per hop and [`decide`] on the spectra accumulated
//! over hops ([`evidence::Evidence`]): the same decision, with the statistics of an
//! average (floor and thresholds of Gamma(n, 1/n) instead of exponential cells).
//!
//! # The chain
//! 0. The given shaft speed is refined from the block's own shaft harmonics within +-3 %
//!    ([`refined_shaft_hz`]; kept when fewer than 4 harmonics are clear): every fault line
//!    scales with the true speed, and a speed input is often nominal or a little off.
//! 1. Overall levels of the acceleration (m/s^2): RMS, velocity RMS 10-1000 Hz, crest
//!    factor, kurtosis, ISO 10816-3 zone.
//! 2. Up to three processing paths (Smith & Randall 2015): M1 the raw signal, M2 the
//!    cepstrally pre-whitened signal, both demodulated over a broad band above the fault
//!    lines; M3 the (pre-whitened) signal demodulated in the fast kurtogram's band, or in
//!    the user's band. Each gives a squared-envelope spectrum (SES).
//! 3. Per path: the SES power is divided by its local floor (median / ln 2 over a window
//!    that leaves out the tested line and the masked look-alikes: shaft harmonics k x f_r,
//!    mains harmonics). For Gaussian noise this ratio z is ~exponential: P(z > T) = e^-T.
//! 4. Per family (BPFI, BPFO, 2xBSF, FTF) one common slip factor is searched; harmonics
//!    1..K and the family's sidebands (inner race +-f_r, +-2 f_r; ball +-FTF and odd BSF
//!    multiples) are read at that slip.
//! 5. Thresholds come from the statistics, not from recordings: `single` = ln(cells / alpha)
//!    with cells = every bin swept by every harmonic of every family over the slip range;
//!    `pair` = ln(m) + 0.5 ln(families x slips x line pairs / alpha), so that two lines of
//!    one family at one slip are a false alarm with probability alpha.
//! 6. Harmonic consistency per family at one common slip ([`decision::judge_family`]):
//!    at least 2 harmonics (inner race also: the fundamental past `single` + a shaft sideband;
//!    ball: + a cage sideband, or 3; cage: 3), one of them claimed by no
//!    other family, and the fundamental's group present (or at least 3 harmonics).
//! 7. Greedy explaining-away ([`decision::explain_away`]): the family with the strongest
//!    harmonic comb explains its physical comb (inner race: all multiples of f_r - FTF and
//!    +-f_r sidebands; outer race: all multiples of FTF and k BPFO +- 1, 2 f_r; ball:
//!    2 x BSF +- FTF, odd BSF); lines of weaker families on it count 0. Sidebands weigh no
//!    more than their carrier.
//! 8. Margin: the second family's score must stay below `max_score_ratio` (0.5) of the best
//!    (ball and cage: half that, and no other family detected), else `none`. A cage comb
//!    with a 2 x BSF harmonic and one of its +-FTF sidebands (no race family detected) is
//!    a ball fault, the comb's score joining the ball's: the defect strikes the races at
//!    2 x BSF and the cage carries it through the load zone, modulating every impact at
//!    FTF; a cage comb with a lone ball line is `none` (the cage or a ball).
//! 9. Paths ([`decision::combine_paths`]): the pre-whitened paths are trusted; two of them
//!    naming different faults -> `none`; a fault needs two agreeing paths, or one very
//!    strong race-fault path; the raw path alone only when very strong and the
//!    pre-whitened paths lean the same way (a comb that vanishes after pre-whitening is
//!    discrete tones); cage needs all. Every demodulation band starts at 3 x the highest
//!    searched line. Scoreboard on the labelled dev set: docs/diagnosis-evaluation.md.
//! 10. Severity (see [`severity`]): ok < 0.5 <= warn < 0.75 <= error.

pub mod config;
pub mod decision;
pub mod evidence;
pub mod families;
pub mod levels;
pub mod lookalikes;
pub mod orders;
pub mod prediction;
pub mod search;
pub mod severity;

mod block;
mod chain;
mod report;

pub use block::{block_spectra, refined_shaft_hz, BlockSpectra, PathSpectrum};
pub use chain::{analyze, decide};
pub use config::{AnalysisConfig, BandChoice, MachineGroup, Support, Unit};
pub use decision::Fault;
pub use families::FaultFamily;
pub use levels::{IsoZone, OverallLevels};
pub use orders::{analyze_order_tracked, needs_order_tracking, resample_for_orders, OrderBlock};
pub use report::{Diagnosis, Expectation, FamilyReport, PathReport};
pub use severity::{DefectCurve, Level, Severity};

use thiserror::Error;

/// Why a block could not be diagnosed.
#[derive(Debug, Error, PartialEq)]
pub enum DiagnosisError {
    #[error("shaft speed must be finite and > 0 Hz, got {0} Hz")]
    BadShaftSpeed(f64),
    #[error(
        "{family} fundamental {hz:.1} Hz (x slip {slip}) is above the envelope limit \
         {limit_hz:.1} Hz at fs = {fs} Hz: wrong fs or speed?"
    )]
    AboveNyquist {
        family: &'static str,
        hz: f64,
        slip: f64,
        limit_hz: f64,
        fs: f64,
    },
    #[error(
        "sample rate {fs} Hz is too low for envelope analysis of these lines: the band must lie \
         above them, so fs must exceed 8 x the 2nd harmonic of the fastest family ({need_fs:.0} Hz)"
    )]
    SampleRateTooLow { fs: f64, need_fs: f64 },
    #[error("invalid analysis settings: {0}")]
    BadConfig(String),
    #[error(
        "band {low_hz}-{high_hz} Hz is too narrow for the fault lines (needs > {need_hz:.0} Hz)"
    )]
    BandTooNarrow {
        low_hz: f64,
        high_hz: f64,
        need_hz: f64,
    },
    #[error(transparent)]
    Dsp(#[from] crate::dsp::DspError),
    #[error(transparent)]
    OrderTracking(#[from] crate::dsp::order_tracking::OrderTrackingError),
}

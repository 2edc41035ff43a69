//! Condition indicators of one analysed window or snapshot: the overall levels (from
//! [`crate::dsp::levels`]), the RMS of a high-frequency band and of the demodulation
//! band, and the fault-family line amplitudes where the resolution allows.
//!
//! Shocks: runs to failure show isolated transients (one ringing of ~0.4 ms in a 0.1 s
//! snapshot, 10-30 g, in bursts over minutes that then settle: PRONOSTIA Bearing1_2 has
//! hundreds) that are not the bearing's wear, whose impacts repeat at the fault
//! frequencies, every few ms. So the indicators the health index reads are taken in
//! [`BLOCKS`] equal blocks of the window, and the mean over the blocks without the
//! [`TRIMMED_BLOCKS`] largest is kept: one transient moves one or two blocks, a
//! repeating impact moves them all. The RMS, the peak, the kurtosis and the two band
//! levels are such trimmed block means; the window's own peak is kept too (`peak_m_s2`:
//! the failure threshold is on it); the velocity, whose band starts at 10 Hz, is the
//! window's.
//!
//! Resolution: a window of T seconds has 1/T Hz bins. The family lines are read only when
//! BPFO and BPFI both lie [`RESOLVED_BINS`] bins from the nearest shaft harmonic (the
//! monitor's window rule). A PRONOSTIA snapshot (0.1 s, 10 Hz bins) has BPFO and BPFI
//! 11.7 Hz (1.2 bins) from the 5th/6th and 7th/8th shaft harmonics at 1800 r/min, so its
//! family lines are `None`: the degradation is followed by the broadband indicators.

use crate::bearing::{fault_frequencies, Bearing};
use crate::dsp::envelope::{lowest_band_edge, squared_envelope};
use crate::dsp::{
    bandpass, fit_band, overall_levels, plain_kurtosis, rms, tone_amplitudes, DspError,
};
use crate::monitor::window_length::RESOLVED_BINS;
use serde::{Deserialize, Serialize};

/// Highest envelope line a diagnosis reads, in multiples of the highest fault
/// fundamental (three harmonics of BPFI): the demodulation band starts at 3 x it.
pub const ENVELOPE_HARMONICS: f64 = 3.5;
/// Blocks a window is cut into for the shock-robust indicators: 10 blocks of 10 ms in
/// a PRONOSTIA snapshot, each longer than the period of a race fault at these speeds
/// (BPFO 140-170 Hz: 6-7 ms).
pub const BLOCKS: usize = 10;
/// The largest blocks left out of the block means: a shock straddles at most two.
pub const TRIMMED_BLOCKS: usize = 2;
/// Upper edge of the high-frequency band [Hz]: the accelerometers such rigs carry are
/// flat (+-5 %) to about 10 kHz; above, the level says more about the mounting.
pub const HIGH_FREQUENCY_TOP_HZ: f64 = 10_000.0;

/// Where the indicators are read, for one bearing at one speed and one window length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IndicatorBands {
    pub fs_hz: f64,
    pub shaft_hz: f64,
    /// High-frequency band: from fs/4 to min(10 kHz, 0.45 fs) [Hz].
    pub high_frequency_hz: (f64, f64),
    /// Demodulation band: from 3 x the highest envelope line summed (the diagnosis's
    /// lowest band edge) to 0.49 fs [Hz].
    pub demodulation_hz: (f64, f64),
    /// Highest envelope line of interest [Hz].
    pub envelope_top_hz: f64,
    /// BPFO, BPFI, 2 x BSF, FTF [Hz] when the window resolves them, else `None`.
    pub family_lines_hz: Option<[f64; 4]>,
}

impl IndicatorBands {
    /// The bands for `bearing` at `rpm`, sampled at `fs_hz` in windows of `n` samples.
    pub fn new(bearing: &Bearing, rpm: f64, fs_hz: f64, n: usize) -> Result<Self, DspError> {
        let shaft_hz = rpm / 60.0;
        let f = fault_frequencies(bearing, shaft_hz);
        let highest = f.bpfi_hz.max(f.bpfo_hz).max(2.0 * f.bsf_hz);
        let envelope_top_hz = ENVELOPE_HARMONICS * highest;
        let high_frequency_hz = fit_band(
            (0.25 * fs_hz, HIGH_FREQUENCY_TOP_HZ.min(0.45 * fs_hz)),
            fs_hz,
        )?;
        let demodulation_hz = fit_band(
            (lowest_band_edge(fs_hz, envelope_top_hz), 0.49 * fs_hz),
            fs_hz,
        )?;
        let bin_hz = fs_hz / n.max(1) as f64;
        let gap = |line: f64| {
            let k = (line / shaft_hz).round();
            (line - k * shaft_hz).abs() / bin_hz
        };
        let resolved =
            shaft_hz > 0.0 && gap(f.bpfo_hz) >= RESOLVED_BINS && gap(f.bpfi_hz) >= RESOLVED_BINS;
        Ok(IndicatorBands {
            fs_hz,
            shaft_hz,
            high_frequency_hz,
            demodulation_hz,
            envelope_top_hz: envelope_top_hz.min(0.5 * (demodulation_hz.1 - demodulation_hz.0)),
            family_lines_hz: resolved.then_some([f.bpfo_hz, f.bpfi_hz, 2.0 * f.bsf_hz, f.ftf_hz]),
        })
    }
}

/// The indicators of one window. Accelerations in m/s^2, velocity in m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Indicators {
    /// Trimmed mean over the blocks of each block's RMS [m/s^2] (the window's own RMS rises
    /// with a shock's energy).
    pub rms_m_s2: f64,
    /// The window's largest |a - mean| [m/s^2] (what a failure threshold is set on).
    pub peak_m_s2: f64,
    /// Trimmed mean over the blocks of each block's largest |a - mean| [m/s^2].
    pub block_peak_m_s2: f64,
    /// block_peak / rms (both trimmed block means).
    pub crest_factor: f64,
    /// Trimmed mean over the blocks of each block's plain kurtosis (3 for Gaussian noise).
    pub kurtosis: f64,
    /// Velocity RMS, ISO 10-1000 Hz [m/s].
    pub velocity_rms_m_s: f64,
    /// Trimmed mean over the blocks of the high-frequency band's RMS [m/s^2].
    pub high_frequency_rms_m_s2: f64,
    /// Trimmed mean over the blocks of the demodulation band's RMS [m/s^2].
    pub demodulation_rms_m_s2: f64,
    /// Squared-envelope amplitudes at BPFO, BPFI, 2 x BSF, FTF [(m/s^2)^2], where the
    /// window resolves them.
    pub family_lines_m2_s4: Option<[f64; 4]>,
}

/// Number of broadband indicators the health index reads ([`Indicators::values`]).
pub const INDICATOR_COUNT: usize = 7;
/// Their names, in the order of [`Indicators::values`].
pub const INDICATOR_NAMES: [&str; INDICATOR_COUNT] = [
    "rms",
    "block_peak",
    "crest_factor",
    "kurtosis",
    "velocity_rms",
    "high_frequency_rms",
    "demodulation_rms",
];

impl Indicators {
    /// The broadband indicators in the order of [`INDICATOR_NAMES`].
    pub fn values(&self) -> [f64; INDICATOR_COUNT] {
        [
            self.rms_m_s2,
            self.block_peak_m_s2,
            self.crest_factor,
            self.kurtosis,
            self.velocity_rms_m_s,
            self.high_frequency_rms_m_s2,
            self.demodulation_rms_m_s2,
        ]
    }

    /// Element-wise larger of two axes' indicators (a bearing watched by two
    /// accelerometers is as bad as its worse axis says).
    pub fn worse_of(&self, other: &Indicators) -> Indicators {
        let lines = match (self.family_lines_m2_s4, other.family_lines_m2_s4) {
            (Some(a), Some(b)) => Some(std::array::from_fn(|i| a[i].max(b[i]))),
            (a, b) => a.or(b),
        };
        Indicators {
            rms_m_s2: self.rms_m_s2.max(other.rms_m_s2),
            peak_m_s2: self.peak_m_s2.max(other.peak_m_s2),
            block_peak_m_s2: self.block_peak_m_s2.max(other.block_peak_m_s2),
            crest_factor: self.crest_factor.max(other.crest_factor),
            kurtosis: self.kurtosis.max(other.kurtosis),
            velocity_rms_m_s: self.velocity_rms_m_s.max(other.velocity_rms_m_s),
            high_frequency_rms_m_s2: self
                .high_frequency_rms_m_s2
                .max(other.high_frequency_rms_m_s2),
            demodulation_rms_m_s2: self.demodulation_rms_m_s2.max(other.demodulation_rms_m_s2),
            family_lines_m2_s4: lines,
        }
    }
}

/// The indicators of one acceleration window [m/s^2] read in `bands`.
pub fn indicators(accel_m_s2: &[f64], bands: &IndicatorBands) -> Result<Indicators, DspError> {
    let fs = bands.fs_hz;
    let levels = overall_levels(accel_m_s2, fs)?;
    let mean = accel_m_s2.iter().sum::<f64>() / accel_m_s2.len() as f64;
    let high = bandpass(accel_m_s2, fs, bands.high_frequency_hz)?;
    let demodulation = bandpass(accel_m_s2, fs, bands.demodulation_hz)?;
    let block_len = (accel_m_s2.len() / BLOCKS).max(4);
    let trimmed_block_mean = |signal: &[f64], stat: &dyn Fn(&[f64]) -> f64| {
        let mut v: Vec<f64> = signal.chunks_exact(block_len).map(stat).collect();
        if v.len() <= TRIMMED_BLOCKS {
            return stat(signal);
        }
        v.sort_by(f64::total_cmp);
        let kept = &v[..v.len() - TRIMMED_BLOCKS];
        kept.iter().sum::<f64>() / kept.len() as f64
    };
    let block_peak = trimmed_block_mean(accel_m_s2, &|b: &[f64]| {
        b.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max)
    });
    let rms_all = trimmed_block_mean(accel_m_s2, &rms);
    let family_lines_m2_s4 = match bands.family_lines_hz {
        Some(hz) => {
            let env = squared_envelope(accel_m_s2, fs, bands.demodulation_hz)?;
            let env_mean = env.iter().sum::<f64>() / env.len() as f64;
            let ac: Vec<f64> = env.iter().map(|e| e - env_mean).collect();
            let a = tone_amplitudes(&ac, fs, &hz);
            Some(std::array::from_fn(|i| a[i]))
        }
        None => None,
    };
    Ok(Indicators {
        rms_m_s2: rms_all,
        peak_m_s2: levels.acceleration_peak_m_s2,
        block_peak_m_s2: block_peak,
        crest_factor: if rms_all > 0.0 {
            block_peak / rms_all
        } else {
            0.0
        },
        kurtosis: trimmed_block_mean(accel_m_s2, &plain_kurtosis),
        velocity_rms_m_s: levels.velocity_rms_m_s,
        high_frequency_rms_m_s2: trimmed_block_mean(&high, &rms),
        demodulation_rms_m_s2: trimmed_block_mean(&demodulation, &rms),
        family_lines_m2_s4,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bearing::Catalog;
    use crate::dsp::synthetic::{sum, tone, white_noise};

    fn bands(id: &str, rpm: f64, fs: f64, n: usize) -> IndicatorBands {
        IndicatorBands::new(Catalog::builtin().get(id).unwrap(), rpm, fs, n).unwrap()
    }

    #[test]
    fn short_snapshots_do_not_resolve_the_family_lines_long_windows_do() {
        let snapshot = bands("SKF-6205", 1800.0, 25_600.0, 2560);
        assert!(snapshot.family_lines_hz.is_none());
        let long = bands("SKF-6205", 1800.0, 25_600.0, 25_600);
        let hz = long.family_lines_hz.unwrap();
        assert!((hz[0] / 30.0 - 3.5848).abs() < 1e-3, "{hz:?}");
        assert_eq!(snapshot.high_frequency_hz, (6_400.0, 10_000.0));
        assert!(snapshot.demodulation_hz.0 >= 3.0 * snapshot.envelope_top_hz);
    }

    #[test]
    fn one_shock_moves_the_window_peak_not_the_block_indicators() {
        let (fs, n) = (25_600.0, 2560);
        let b = bands("PRONOSTIA", 1800.0, fs, n);
        let noise = white_noise(n, 3.0, 4);
        let mut shocked = noise.clone();
        for i in 0..10 {
            shocked[1200 + i] +=
                150.0 * (-(i as f64) / 3.0).exp() * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        let a = indicators(&noise, &b).unwrap();
        let c = indicators(&shocked, &b).unwrap();
        assert!(c.peak_m_s2 > 10.0 * a.peak_m_s2 / 3.0);
        for (k, (x, y)) in a.values().iter().zip(c.values()).enumerate() {
            if k == 4 {
                // the velocity is the whole window's: a shock's 10-1000 Hz part shows
                continue;
            }
            // the trimmed block means leave the shock's blocks out
            assert!((y / x - 1.0).abs() < 0.05, "{a:?} {c:?}");
        }
    }

    #[test]
    fn a_tone_and_noise_give_their_known_levels() {
        let (fs, n) = (25_600.0, 25_600);
        let b = bands("SKF-6205", 1800.0, fs, n);
        let x = sum(&[&tone(n, fs, 100.0, 1.0, 0.0), &white_noise(n, 0.01, 3)]);
        let ind = indicators(&x, &b).unwrap();
        assert!((ind.rms_m_s2 - 0.5f64.sqrt()).abs() < 1e-3);
        assert!((ind.kurtosis - 1.5).abs() < 0.01);
        // white noise of sigma 0.01 over 3.6 of 12.8 kHz
        let expected_hf = 0.01 * (3_600.0f64 / 12_800.0).sqrt();
        assert!((ind.high_frequency_rms_m_s2 / expected_hf - 1.0).abs() < 0.1);
        assert!(ind.family_lines_m2_s4.is_some());
        assert!(indicators(&[0.0, f64::NAN, 1.0, 2.0], &b).is_err());
    }

    #[test]
    fn impacts_raise_the_envelope_and_kurtosis_more_than_the_rms() {
        let (fs, n) = (25_600.0, 2560);
        let b = bands("SKF-6205", 1800.0, fs, n);
        let noise = white_noise(n, 1.0, 9);
        let mut impacts = noise.clone();
        // a ringing impact every 1/107.5 s at 4 kHz (outer race on the 6205 at 1800 r/min)
        for k in 0..11 {
            let start = (k as f64 * fs / 107.5) as usize;
            for i in 0..200.min(n - start) {
                let t = i as f64 / fs;
                impacts[start + i] +=
                    6.0 * (-t * 2000.0).exp() * (std::f64::consts::TAU * 4000.0 * t).sin();
            }
        }
        let a = indicators(&noise, &b).unwrap();
        let c = indicators(&impacts, &b).unwrap();
        assert!(c.kurtosis > 1.5 * a.kurtosis);
        assert!(
            c.demodulation_rms_m_s2 > 1.2 * a.demodulation_rms_m_s2,
            "{c:?} {a:?}"
        );
        assert!(c.block_peak_m_s2 > 1.5 * a.block_peak_m_s2, "{c:?} {a:?}");
        let worse = a.worse_of(&c);
        assert_eq!(worse.kurtosis, c.kurtosis);
        assert_eq!(worse.rms_m_s2, a.rms_m_s2.max(c.rms_m_s2));
    }
}

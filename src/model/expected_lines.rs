//! The lines an inner-race defect produces: k x BPFI (k = 1..K) and the load-zone
//! sidebands k x BPFI +- m x f_r (m = 1..M), read from a simulated signal with the
//! crate's peak reader; and the 1 x BPFI amplitude versus defect size curve that the
//! diagnosis inverts into an equivalent defect size.

use super::defect::DefectSpec;
use super::error::ModelError;
use super::params::ModelConfig;
use super::simulate::simulate;
use crate::bearing::Bearing;
use crate::dsp::refine_peaks;
use serde::Serialize;

/// One expected line and what the signal shows there.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpectedLine {
    /// `1xBPFI`, `2xBPFI`, `1xBPFI+1xFr`, `1xBPFI-1xFr`, ...
    pub name: String,
    /// Kinematic frequency [Hz].
    pub hz: f64,
    /// Frequency of the strongest component near it [Hz].
    pub measured_hz: f64,
    /// Its amplitude (signal units, peak).
    pub amplitude: f64,
}

/// Names and kinematic frequencies of k x BPFI and k x BPFI +- m x f_r, k = 1..=harmonics,
/// m = 1..=sidebands, in that order per k (harmonic, then +1, -1, +2, -2, ...).
/// Lines at or below 0 Hz are left out.
pub fn expected_line_frequencies(
    bpfi_hz: f64,
    shaft_hz: f64,
    harmonics: u32,
    sidebands: u32,
) -> Vec<(String, f64)> {
    let mut lines = Vec::new();
    for k in 1..=harmonics {
        let center = f64::from(k) * bpfi_hz;
        lines.push((format!("{k}xBPFI"), center));
        for m in 1..=sidebands {
            let off = f64::from(m) * shaft_hz;
            lines.push((format!("{k}xBPFI+{m}xFr"), center + off));
            if center - off > 0.0 {
                lines.push((format!("{k}xBPFI-{m}xFr"), center - off));
            }
        }
    }
    lines
}

/// Read the expected lines from `signal` sampled at `fs`: for each line, the strongest
/// component within +-max(0.2 %, one bin) of it, at most f_r / 4 (so a sideband never
/// reads its neighbour). Lines above 0.45 fs are left out. Where a line has no energy
/// the value is the leakage of its neighbours: compare with the healthy state.
pub fn expected_lines(
    signal: &[f64],
    fs: f64,
    bpfi_hz: f64,
    shaft_hz: f64,
    harmonics: u32,
    sidebands: u32,
) -> Result<Vec<ExpectedLine>, ModelError> {
    let lines: Vec<(String, f64)> =
        expected_line_frequencies(bpfi_hz, shaft_hz, harmonics, sidebands)
            .into_iter()
            .filter(|&(_, hz)| hz <= 0.45 * fs)
            .collect();
    // The model has no slip: its lines sit at the kinematic frequencies, so a narrow
    // band (0.2 %, at least one bin) keeps neighbouring families out (on the
    // SKF-6205, 3 x BPFO is 0.7 % below 2 x BPFI).
    let bin = fs / signal.len().max(1) as f64;
    let bands: Vec<(f64, f64)> = lines
        .iter()
        .map(|&(_, hz)| {
            let half = (0.002 * hz).max(bin).min(0.25 * shaft_hz);
            (hz - half, hz + half)
        })
        .collect();
    let peaks = refine_peaks(signal, fs, &bands)?;
    Ok(lines
        .into_iter()
        .zip(peaks)
        .map(|((name, hz), p)| ExpectedLine {
            name,
            hz,
            measured_hz: p.hz,
            amplitude: p.amplitude,
        })
        .collect())
}

/// 1 x BPFI amplitude of the measured signal (see `Signals::measured`) against the
/// defect amplitude Ra, for each of `defect_sizes_m`, with `config` otherwise (its
/// defect shape if it has one, else the defaults of `params/model.yaml`).
pub fn defect_amplitude_curve_with(
    bearing: &Bearing,
    config: &ModelConfig,
    defect_sizes_m: &[f64],
) -> Result<Vec<(f64, f64)>, ModelError> {
    let shape = config
        .defect
        .unwrap_or_else(|| DefectSpec::with_amplitude(0.0));
    defect_sizes_m
        .iter()
        .map(|&ra| {
            let cfg = ModelConfig {
                defect: Some(DefectSpec {
                    amplitude_m: ra,
                    ..shape
                }),
                ..config.clone()
            };
            let r = simulate(bearing, &cfg)?;
            let lines = expected_lines(
                r.signals.measured(),
                r.sample_rate_hz,
                r.frequencies.bpfi_hz,
                r.frequencies.shaft_hz,
                1,
                0,
            )?;
            Ok((ra, lines.first().map_or(0.0, |l| l.amplitude)))
        })
        .collect()
}

/// [`defect_amplitude_curve_with`] at `rpm` and `load_n` with the default configuration.
pub fn defect_amplitude_curve(
    bearing: &Bearing,
    rpm: f64,
    load_n: f64,
    defect_sizes_m: &[f64],
) -> Result<Vec<(f64, f64)>, ModelError> {
    defect_amplitude_curve_with(bearing, &ModelConfig::at(rpm, load_n), defect_sizes_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_convention() {
        let l = expected_line_frequencies(68.44, 15.0, 2, 1);
        let names: Vec<&str> = l.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(
            names,
            [
                "1xBPFI",
                "1xBPFI+1xFr",
                "1xBPFI-1xFr",
                "2xBPFI",
                "2xBPFI+1xFr",
                "2xBPFI-1xFr"
            ]
        );
        assert!((l[2].1 - 53.44).abs() < 1e-12 && (l[3].1 - 136.88).abs() < 1e-12);
    }

    #[test]
    fn reads_a_synthetic_modulated_line() {
        let fs = 5000.0;
        let (bpfi, fr) = (68.44, 15.0);
        let x: Vec<f64> = (0..10000)
            .map(|i| {
                let t = i as f64 / fs;
                let env = 1.0 + 0.5 * (std::f64::consts::TAU * fr * t).cos();
                env * (std::f64::consts::TAU * bpfi * t).cos()
            })
            .collect();
        let l = expected_lines(&x, fs, bpfi, fr, 1, 1).unwrap();
        assert!((l[0].amplitude - 1.0).abs() < 0.01, "{:?}", l[0]);
        assert!((l[1].amplitude - 0.25).abs() < 0.01, "{:?}", l[1]);
        assert!((l[2].amplitude - 0.25).abs() < 0.01, "{:?}", l[2]);
        assert!((l[0].measured_hz - bpfi).abs() < 0.01);
    }
}

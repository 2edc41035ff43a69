//! Overall vibration levels of an acceleration block: RMS, peak, crest factor,
//! plain kurtosis, and the velocity RMS in the ISO 10816 / 20816 band (10-1000 Hz)
//! by frequency-domain integration.
//!
//! Input acceleration in m/s^2 (the caller converts g), velocity out in m/s.
//! Statistics are taken about the block mean (a sensor offset is not vibration).

use super::{check_signal, fft, fit_band, DspError};
use serde::Serialize;
use std::f64::consts::TAU;

/// The ISO 10816 / 20816 band for broadband velocity severity [Hz].
pub const ISO_VELOCITY_BAND_HZ: (f64, f64) = (10.0, 1000.0);

/// Overall levels of one acceleration block.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OverallLevels {
    /// RMS acceleration about the mean [m/s^2].
    pub acceleration_rms_m_s2: f64,
    /// Largest |a - mean| [m/s^2].
    pub acceleration_peak_m_s2: f64,
    /// Peak / RMS (sqrt 2 for a sinusoid, ~3-4 for Gaussian noise).
    pub crest_factor: f64,
    /// Plain (Pearson) kurtosis m4 / m2^2: 3 for Gaussian noise, 1.5 for a sinusoid.
    /// NOT the excess kurtosis.
    pub plain_kurtosis: f64,
    /// Velocity RMS in `velocity_band_hz` [m/s].
    pub velocity_rms_m_s: f64,
    /// Band actually used for the velocity: ISO 10-1000 Hz, the upper edge clamped to
    /// Nyquist for low sample rates [Hz].
    pub velocity_band_hz: (f64, f64),
}

/// All overall levels of an acceleration block (m/s^2) sampled at `fs` Hz.
pub fn overall_levels(accel_m_s2: &[f64], fs: f64) -> Result<OverallLevels, DspError> {
    check_signal(accel_m_s2, fs, 4)?;
    let band = fit_band(ISO_VELOCITY_BAND_HZ, fs)?;
    let rms = rms(accel_m_s2);
    let mean = accel_m_s2.iter().sum::<f64>() / accel_m_s2.len() as f64;
    let peak = accel_m_s2
        .iter()
        .map(|v| (v - mean).abs())
        .fold(0.0, f64::max);
    Ok(OverallLevels {
        acceleration_rms_m_s2: rms,
        acceleration_peak_m_s2: peak,
        crest_factor: if rms > 0.0 { peak / rms } else { 0.0 },
        plain_kurtosis: plain_kurtosis(accel_m_s2),
        velocity_rms_m_s: velocity_rms(accel_m_s2, fs, band)?,
        velocity_band_hz: band,
    })
}

/// RMS about the mean (0 for an empty slice).
pub fn rms(signal: &[f64]) -> f64 {
    if signal.is_empty() {
        return 0.0;
    }
    let n = signal.len() as f64;
    let mean = signal.iter().sum::<f64>() / n;
    (signal.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// Plain (Pearson) kurtosis m4 / m2^2 about the mean: 3 for Gaussian, 1.5 for a
/// sinusoid, large for impulsive signals. 0 for a constant or empty block.
pub fn plain_kurtosis(signal: &[f64]) -> f64 {
    if signal.is_empty() {
        return 0.0;
    }
    let n = signal.len() as f64;
    let mean = signal.iter().sum::<f64>() / n;
    let (m2, m4) = signal.iter().fold((0.0, 0.0), |(m2, m4), v| {
        let d2 = (v - mean) * (v - mean);
        (m2 + d2, m4 + d2 * d2)
    });
    let (m2, m4) = (m2 / n, m4 / n);
    if m2 > 0.0 {
        m4 / (m2 * m2)
    } else {
        0.0
    }
}

/// Velocity RMS [m/s] in `band_hz` of an acceleration block [m/s^2]: each FFT bin in
/// the band divided by j 2 pi f, summed by Parseval (rectangular window: the energy of
/// a line between bins is kept as long as its leakage stays in the band).
pub fn velocity_rms(accel_m_s2: &[f64], fs: f64, band_hz: (f64, f64)) -> Result<f64, DspError> {
    check_signal(accel_m_s2, fs, 4)?;
    let band_hz = fit_band(band_hz, fs)?;
    let n = accel_m_s2.len();
    let df = fs / n as f64;
    let bins = fft::rfft(accel_m_s2);
    let mut sum = 0.0;
    for (k, c) in bins.iter().enumerate().skip(1) {
        let f = k as f64 * df;
        if f < band_hz.0 || f > band_hz.1 {
            continue;
        }
        let single = n % 2 == 0 && k == n / 2;
        let w = TAU * f;
        sum += c.norm_sqr() / (w * w) * if single { 1.0 } else { 2.0 };
    }
    Ok(sum.sqrt() / n as f64)
}

/// Velocity signal [m/s] from acceleration [m/s^2], band-limited to `band_hz`
/// (frequency-domain integration, zero mean; block-circular like any FFT filter).
pub fn velocity_from_acceleration(
    accel_m_s2: &[f64],
    fs: f64,
    band_hz: (f64, f64),
) -> Result<Vec<f64>, DspError> {
    check_signal(accel_m_s2, fs, 4)?;
    let band_hz = fit_band(band_hz, fs)?;
    let n = accel_m_s2.len();
    let df = fs / n as f64;
    let mut bins = fft::rfft(accel_m_s2);
    for (k, c) in bins.iter_mut().enumerate() {
        let f = k as f64 * df;
        *c = if k == 0 || f < band_hz.0 || f > band_hz.1 {
            fft::Complex64::new(0.0, 0.0)
        } else {
            // V = A / (j w)
            *c / fft::Complex64::new(0.0, TAU * f)
        };
    }
    Ok(fft::irfft(&bins, n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::{sum, tone, white_noise};

    #[test]
    fn velocity_rms_of_a_100_hz_sinusoid() {
        let (fs, n, a) = (25_600.0, 25_600, 9.81);
        let x = tone(n, fs, 100.0, a, 0.3);
        let expected = a / (TAU * 100.0) / 2f64.sqrt();
        let v = velocity_rms(&x, fs, ISO_VELOCITY_BAND_HZ).unwrap();
        assert!((v / expected - 1.0).abs() < 1e-9, "{v} vs {expected}");
        let lv = overall_levels(&x, fs).unwrap();
        assert!((lv.velocity_rms_m_s / expected - 1.0).abs() < 1e-9);
        assert!((lv.crest_factor - 2f64.sqrt()).abs() < 1e-3);
        assert!((lv.plain_kurtosis - 1.5).abs() < 1e-6);
        assert!((lv.acceleration_rms_m_s2 - a / 2f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn out_of_band_content_is_excluded() {
        let (fs, n) = (10_000.0, 10_000);
        let inside = tone(n, fs, 100.0, 1.0, 0.0);
        let x = sum(&[
            &inside,
            &tone(n, fs, 3.0, 50.0, 0.0),
            &tone(n, fs, 2000.0, 50.0, 0.0),
        ]);
        let v = velocity_rms(&x, fs, ISO_VELOCITY_BAND_HZ).unwrap();
        let expected = 1.0 / (TAU * 100.0) / 2f64.sqrt();
        assert!((v / expected - 1.0).abs() < 1e-9);
        // the velocity signal is the integral: amplitude A / w, 90 degrees behind
        let vel = velocity_from_acceleration(&x, fs, ISO_VELOCITY_BAND_HZ).unwrap();
        let truth = tone(
            n,
            fs,
            100.0,
            1.0 / (TAU * 100.0),
            -std::f64::consts::FRAC_PI_2,
        );
        let err = vel
            .iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "{err}");
    }

    #[test]
    fn gaussian_noise_has_kurtosis_three() {
        let x = white_noise(200_000, 2.0, 5);
        assert!((plain_kurtosis(&x) - 3.0).abs() < 0.05);
        assert!((rms(&x) - 2.0).abs() < 0.02);
    }

    #[test]
    fn low_rate_clamps_the_band_and_bad_input_errors() {
        let x = tone(1000, 1000.0, 100.0, 1.0, 0.0);
        let lv = overall_levels(&x, 1000.0).unwrap();
        assert_eq!(lv.velocity_band_hz, (10.0, 500.0));
        assert_eq!(
            velocity_rms(&x, 1000.0, (10.0, 1000.0)),
            velocity_rms(&x, 1000.0, (10.0, 500.0))
        );
        assert!(velocity_rms(&x, 1000.0, (600.0, 1000.0)).is_err());
        assert!(overall_levels(&[0.0, f64::NAN, 0.0, 0.0], 1000.0).is_err());
    }
}

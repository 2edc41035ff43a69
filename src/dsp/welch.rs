//! Welch's averaged, windowed periodogram.
//!
//! The signal is cut into segments of `segment_len` samples overlapping by a fraction
//! `overlap`; each segment has its mean removed (constant detrend, as scipy's default),
//! is windowed and transformed; the squared magnitudes are averaged. Two scalings:
//! [`welch`] (amplitude: a sinusoid of amplitude A at a bin centre reads A, in signal
//! units, peak) and [`welch_psd`] (one-sided power spectral density, units^2/Hz, whose
//! integral over frequency is the signal variance).

use super::spectrum::one_sided_factor;
use super::{check_signal, fft, DspError, Spectrum, Window};

/// How the averaged periodogram is scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WelchScaling {
    /// Peak amplitude of a sinusoid (signal units): sqrt of the averaged power,
    /// divided by the window's coherent gain.
    Amplitude,
    /// One-sided power spectral density (signal units^2 / Hz).
    Psd,
}

/// Amplitude-scaled Welch spectrum: a sinusoid of amplitude A at a bin centre reads A.
///
/// `segment_len` in samples (2 ..= signal length), `overlap` a fraction in [0, 1)
/// (0.5 is usual with Hann). Bin spacing fs / segment_len. Samples after the last full
/// segment are not used.
pub fn welch(
    signal: &[f64],
    fs: f64,
    segment_len: usize,
    overlap: f64,
    window: Window,
) -> Result<Spectrum, DspError> {
    welch_scaled(
        signal,
        fs,
        segment_len,
        overlap,
        window,
        WelchScaling::Amplitude,
    )
}

/// Welch power spectral density (one-sided, units^2/Hz): sum(values) * step_hz is the
/// variance of the signal (white noise of variance s^2 reads 2 s^2 / fs).
pub fn welch_psd(
    signal: &[f64],
    fs: f64,
    segment_len: usize,
    overlap: f64,
    window: Window,
) -> Result<Spectrum, DspError> {
    welch_scaled(signal, fs, segment_len, overlap, window, WelchScaling::Psd)
}

/// Welch spectrum with an explicit [`WelchScaling`].
pub fn welch_scaled(
    signal: &[f64],
    fs: f64,
    segment_len: usize,
    overlap: f64,
    window: Window,
    scaling: WelchScaling,
) -> Result<Spectrum, DspError> {
    check_signal(signal, fs, 2)?;
    if segment_len < 2 || segment_len > signal.len() {
        return Err(DspError::BadSegment {
            segment_len,
            min: 2,
            len: signal.len(),
        });
    }
    if !(overlap.is_finite() && (0.0..1.0).contains(&overlap)) {
        return Err(DspError::BadOverlap(overlap));
    }
    let n = segment_len;
    let hop = ((n as f64 * (1.0 - overlap)).round() as usize).clamp(1, n);
    let segments = 1 + (signal.len() - n) / hop;
    let table = window.table(n);
    let w = &table.coefficients;
    let plan = fft::real_forward(n);
    let mut buf = plan.make_input_vec();
    let mut bins = plan.make_output_vec();
    let mut scratch = plan.make_scratch_vec();
    let mut power = vec![0.0; bins.len()];
    for s in 0..segments {
        let seg = &signal[s * hop..s * hop + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((b, x), w) in buf.iter_mut().zip(seg).zip(w) {
            *b = (x - mean) * w;
        }
        plan.process_with_scratch(&mut buf, &mut bins, &mut scratch)
            .expect("buffer sizes come from the plan");
        for (p, c) in power.iter_mut().zip(&bins) {
            *p += c.norm_sqr();
        }
    }
    let scale_all = match scaling {
        WelchScaling::Amplitude => 1.0 / (table.sum * table.sum),
        WelchScaling::Psd => 1.0 / (fs * table.sum_sq),
    } / segments as f64;
    let values = power
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let one_sided = one_sided_factor(k, n);
            match scaling {
                // amplitude: |X| * 2 / gain, i.e. sqrt(|X|^2 * 4 / gain^2)
                WelchScaling::Amplitude => (p * scale_all * one_sided * one_sided).sqrt(),
                WelchScaling::Psd => p * scale_all * one_sided,
            }
        })
        .collect();
    Ok(Spectrum::from_zero(fs / n as f64, values))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::white_noise;

    fn tone(n: usize, fs: f64, f: f64, a: f64) -> Vec<f64> {
        crate::dsp::synthetic::tone(n, fs, f, a, 0.7)
    }

    #[test]
    fn sinusoid_reads_its_amplitude() {
        let fs = 25_600.0;
        // 1 s, segments of 2048 (12.5 Hz bins), 50 % overlap: 1000 Hz is bin 80.
        let x = tone(25_600, fs, 1000.0, 2.5);
        let s = welch(&x, fs, 2048, 0.5, Window::Hann).unwrap();
        assert_eq!(s.step_hz, 12.5);
        let k = s.bin(1000.0);
        assert!((s.values[k] - 2.5).abs() < 1e-9, "{}", s.values[k]);
        // far from the line the Hann leakage is tiny
        assert!(s.values[s.bin(3000.0)] < 1e-6);
    }

    #[test]
    fn psd_integrates_to_the_variance() {
        let fs = 10_000.0;
        let x = white_noise(100_000, 1.5, 7);
        let s = welch_psd(&x, fs, 1024, 0.5, Window::Hann).unwrap();
        let variance: f64 = s.values.iter().sum::<f64>() * s.step_hz;
        assert!((variance - 2.25).abs() < 0.05, "{variance}");
        // white: the level 2 s^2 / fs everywhere
        let mid = s.values[s.bin(2500.0)];
        assert!((mid / (2.0 * 2.25 / fs) - 1.0).abs() < 0.3, "{mid}");
    }

    #[test]
    fn bad_input_is_a_clear_error() {
        let x = tone(1000, 1000.0, 50.0, 1.0);
        assert!(matches!(
            welch(&x, 1000.0, 2000, 0.5, Window::Hann),
            Err(DspError::BadSegment { .. })
        ));
        assert!(matches!(
            welch(&x, 1000.0, 256, 1.0, Window::Hann),
            Err(DspError::BadOverlap(_))
        ));
        assert!(matches!(
            welch(&x, -1.0, 256, 0.5, Window::Hann),
            Err(DspError::BadSampleRate(_))
        ));
        let mut y = x.clone();
        y[10] = f64::NAN;
        assert!(matches!(
            welch(&y, 1000.0, 256, 0.5, Window::Hann),
            Err(DspError::NonFinite { first: 10, .. })
        ));
    }
}

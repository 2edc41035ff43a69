//! Envelope analysis: analytic signal by FFT (Hilbert transform), the squared envelope
//! of a demodulation band, and the (squared-)envelope spectrum.
//!
//! The band is applied in the same FFT as the Hilbert transform (mask of
//! [`BandMask`]: flat in the band, short raised-cosine tapers outside), so the whole
//! demodulation is one forward real FFT and one inverse complex FFT.
//!
//! Edge effects: the FFT treats the block as one period. For x = (1 + m cos 2 pi fm t)
//! cos 2 pi fc t with fm, fc on bin centres (whole periods in the block) and the
//! carrier +- fm inside the band, the envelope is exactly 1 + m cos 2 pi fm t to
//! rounding everywhere. A block that does not wrap smoothly is disturbed near its two
//! ends, over about 2 / taper_hz seconds (taper_hz = max(5 % of the bandwidth, 2 bins)).

use super::filter::BandMask;
use super::spectrum::windowed_amplitude_spectrum;
use super::{check_signal, fft, DspError, Spectrum, Window};
use fft::Complex64;

/// Analytic signal z = x + j H{x} of a real block (full band, as scipy.signal.hilbert):
/// Re z == x.
pub fn analytic_signal(signal: &[f64]) -> Result<Vec<Complex64>, DspError> {
    check_signal(signal, 1.0, 2)?;
    let n = signal.len();
    let bins = fft::rfft(signal);
    let mut z = vec![Complex64::new(0.0, 0.0); n];
    for (k, c) in bins.iter().enumerate() {
        let single = k == 0 || (n % 2 == 0 && k == n / 2);
        z[k] = if single { *c } else { *c * 2.0 };
    }
    fft::ifft_normalized(&mut z);
    Ok(z)
}

/// Analytic signal of the band `band_hz` = (low, high) [Hz] of `signal`: the positive
/// frequencies in the band (masked by [`BandMask`]), doubled; Re z is the band-passed
/// signal, |z| its envelope.
pub fn analytic_bandpass(
    signal: &[f64],
    fs: f64,
    band_hz: (f64, f64),
) -> Result<Vec<Complex64>, DspError> {
    check_signal(signal, fs, 4)?;
    let n = signal.len();
    let mask = BandMask::new(band_hz, fs, n)?;
    let df = fs / n as f64;
    let bins = fft::rfft(signal);
    let mut z = vec![Complex64::new(0.0, 0.0); n];
    for k in mask.bin_range(fs, n) {
        let single = k == 0 || (n % 2 == 0 && k == n / 2);
        let g = mask.gain(k as f64 * df) * if single { 1.0 } else { 2.0 };
        z[k] = bins[k] * g;
    }
    fft::ifft_normalized(&mut z);
    Ok(z)
}

/// Squared envelope |z|^2 of the band `band_hz` (signal units^2), one value per sample.
pub fn squared_envelope(
    signal: &[f64],
    fs: f64,
    band_hz: (f64, f64),
) -> Result<Vec<f64>, DspError> {
    Ok(analytic_bandpass(signal, fs, band_hz)?
        .iter()
        .map(|c| c.norm_sqr())
        .collect())
}

/// Envelope spectrum of the band `band_hz`: the amplitude spectrum (Hann, amplitude
/// correct: a component a cos(2 pi f t) of the squared envelope reads a) of the squared
/// envelope with its mean removed. Units: signal units^2. Bin spacing fs / n; the axis
/// stops where the squared envelope has no content: at the band's width (plus its
/// tapers), at most Nyquist.
///
/// For the AM signal (1 + m cos 2 pi fm t) cos 2 pi fc t the squared envelope is
/// 1 + m^2/2 + 2 m cos(2 pi fm t) + (m^2/2) cos(4 pi fm t): lines 2m at fm, m^2/2 at 2 fm.
///
/// Same values as `spectrum_of_envelope(&squared_envelope(..))`, computed at a reduced
/// rate: the band is shifted to baseband, and as the windowed squared envelope is
/// band-limited to the band's width (+1 bin for the Hann window), M >= 2 K + 3 samples
/// over the block (K = bins in the band) represent it exactly. Cost: one real FFT of n
/// and two of about 2 K.
pub fn envelope_spectrum(
    signal: &[f64],
    fs: f64,
    band_hz: (f64, f64),
) -> Result<Spectrum, DspError> {
    let mut spectra = envelope_spectra(signal, fs, &[band_hz])?;
    Ok(spectra.remove(0))
}

/// [`envelope_spectrum`] of each of `bands_hz` of one signal, its forward FFT computed
/// once for all of them.
pub fn envelope_spectra(
    signal: &[f64],
    fs: f64,
    bands_hz: &[(f64, f64)],
) -> Result<Vec<Spectrum>, DspError> {
    check_signal(signal, fs, 4)?;
    let n = signal.len();
    let df = fs / n as f64;
    let mut bins: Option<Vec<Complex64>> = None;
    let mut spectra = Vec::with_capacity(bands_hz.len());
    for &band_hz in bands_hz {
        let mask = BandMask::new(band_hz, fs, n)?;
        let range = mask.bin_range(fs, n);
        let keep = (mask.support_hz() / df).floor() as usize + 1;
        let m = fft::fast_len_at_least((2 * range.len() + 3).max(2 * keep));
        if m >= n {
            let env = squared_envelope(signal, fs, band_hz)?;
            spectra.push(spectrum_of_envelope(&env, fs, mask.support_hz())?);
            continue;
        }
        let bins = bins.get_or_insert_with(|| fft::rfft(signal));
        let mut z = vec![Complex64::new(0.0, 0.0); m];
        for (slot, k) in z.iter_mut().zip(range) {
            let single = k == 0 || (n % 2 == 0 && k == n / 2);
            let g = mask.gain(k as f64 * df) * if single { 1.0 } else { 2.0 };
            *slot = bins[k] * g;
        }
        // unnormalised M-point inverse / n: the full-rate analytic signal at t = i n / M
        fft::complex_inverse(m).process(&mut z);
        let scale = 1.0 / (n as f64 * n as f64);
        let env: Vec<f64> = z.iter().map(|c| c.norm_sqr() * scale).collect();
        // M-point DFT = (M / n) x n-point DFT, and the Hann sum is M / 2 instead of n / 2:
        // the amplitude scaling of spectrum_of_envelope holds unchanged, with step fs / n.
        let mut spectrum = spectrum_of_envelope(&env, df * m as f64, mask.support_hz())?;
        spectrum.step_hz = df;
        spectrum.values.truncate(keep);
        spectra.push(spectrum);
    }
    Ok(spectra)
}

/// Amplitude spectrum (Hann, mean removed, amplitude-correct) of an envelope (or any
/// block), truncated to `max_hz` (at most Nyquist).
pub fn spectrum_of_envelope(envelope: &[f64], fs: f64, max_hz: f64) -> Result<Spectrum, DspError> {
    check_signal(envelope, fs, 4)?;
    let n = envelope.len();
    let mean = envelope.iter().sum::<f64>() / n as f64;
    let df = fs / n as f64;
    let max_bins = if max_hz.is_finite() && max_hz >= 0.0 {
        (max_hz / df).floor() as usize + 1
    } else {
        usize::MAX
    };
    windowed_amplitude_spectrum(
        envelope.iter().map(|e| e - mean),
        n,
        fs,
        Window::Hann,
        max_bins,
    )
}

/// Lowest edge of any computed demodulation band: three times the highest searched
/// line, so that neither the envelope's own lines nor the shaft-harmonic region below
/// them are in the band (an envelope of the lines themselves is no demodulated
/// resonance), at most a quarter of fs.
pub fn lowest_band_edge(fs: f64, top_hz: f64) -> f64 {
    (3.0 * top_hz).min(0.25 * fs)
}

/// The broad demodulation band: from [`lowest_band_edge`] to 0.98 x Nyquist.
pub fn broad_demodulation_band(fs: f64, top_hz: f64) -> (f64, f64) {
    (lowest_band_edge(fs, top_hz), 0.49 * fs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::{sum, tone, white_noise};
    use std::f64::consts::TAU;

    #[test]
    fn bands_of_one_signal_together_equal_one_call_per_band() {
        let fs = 12_000.0;
        let x = sum(&[
            &am(12_000, fs, 3000.0, 87.0, 0.5),
            &white_noise(12_000, 0.1, 5),
        ]);
        // a narrow band (reduced-rate path) and one wider than half the rate (full path)
        let bands = [(2500.0, 3500.0), (400.0, 5900.0), (1000.0, 5000.0)];
        let together = envelope_spectra(&x, fs, &bands).unwrap();
        assert_eq!(together.len(), bands.len());
        for (band, spectrum) in bands.iter().zip(&together) {
            assert_eq!(spectrum, &envelope_spectrum(&x, fs, *band).unwrap());
        }
        assert!(envelope_spectra(&x, fs, &[(2500.0, 3500.0), (3000.0, 2000.0)]).is_err());
    }

    fn am(n: usize, fs: f64, fc: f64, fm: f64, m: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 / fs;
                (1.0 + m * (TAU * fm * t).cos()) * (TAU * fc * t).cos()
            })
            .collect()
    }

    #[test]
    fn envelope_of_am_signal_is_exact() {
        let (fs, n, fc, fm, m) = (12_000.0, 12_000, 3000.0, 50.0, 0.6);
        let x = am(n, fs, fc, fm, m);
        // plus an out-of-band tone that the band-pass must remove
        let x = sum(&[&x, &tone(n, fs, 800.0, 2.0, 0.0)]);
        let env = squared_envelope(&x, fs, (2800.0, 3200.0)).unwrap();
        let err = env
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let truth = 1.0 + m * (TAU * fm * i as f64 / fs).cos();
                (e.sqrt() - truth).abs()
            })
            .fold(0.0, f64::max);
        assert!(err < 1e-9, "max envelope error {err}");
    }

    #[test]
    fn off_bin_am_is_exact_away_from_the_block_edges() {
        // 0.5 s, carrier and modulation not on bin centres: only the edges are disturbed
        let (fs, n, fc, fm, m) = (12_000.0, 6000, 3001.3, 47.3, 0.5);
        let x = am(n, fs, fc, fm, m);
        let band = (2700.0, 3300.0); // taper 30 Hz: edge zone ~ 2 / 30 s = 800 samples
        let env = squared_envelope(&x, fs, band).unwrap();
        let err = |range: std::ops::Range<usize>| {
            range
                .map(|i| {
                    let truth = 1.0 + m * (TAU * fm * i as f64 / fs).cos();
                    (env[i].sqrt() - truth).abs()
                })
                .fold(0.0, f64::max)
        };
        let interior = err(800..n - 800);
        assert!(interior < 2e-3, "interior error {interior}");
        assert!(err(0..n) > interior, "edges should be the worst part");
    }

    #[test]
    fn envelope_spectrum_reads_the_modulation_lines() {
        let (fs, n, fc, fm, m) = (25_600.0, 25_600, 5000.0, 87.0, 0.4);
        let noise = white_noise(n, 0.05, 3);
        let x = sum(&[&am(n, fs, fc, fm, m), &noise]);
        let s = envelope_spectrum(&x, fs, (4500.0, 5500.0)).unwrap();
        assert!(
            (s.values[s.bin(fm)] - 2.0 * m).abs() < 0.02,
            "{}",
            s.values[87]
        );
        assert!((s.values[s.bin(2.0 * fm)] - m * m / 2.0).abs() < 0.02);
        assert!(
            s.max_hz() <= 1100.0 && s.max_hz() >= 1000.0,
            "{}",
            s.max_hz()
        );
        assert!(s.values[s.bin(300.0)] < 0.02);
    }

    #[test]
    fn reduced_rate_envelope_spectrum_equals_the_full_rate_one() {
        let (fs, n) = (25_600.0, 25_600);
        let x = sum(&[
            &am(n, fs, 6100.3, 91.7, 0.3),
            &white_noise(n, 0.2, 8),
            &tone(n, fs, 1234.5, 1.0, 0.0),
        ]);
        for band in [(5800.0, 6400.0), (0.0, 3000.0), (11_000.0, 12_800.0)] {
            let fast = envelope_spectrum(&x, fs, band).unwrap();
            let env = squared_envelope(&x, fs, band).unwrap();
            let mask = BandMask::new(band, fs, n).unwrap();
            let full = spectrum_of_envelope(&env, fs, mask.support_hz()).unwrap();
            assert_eq!(fast.values.len(), full.values.len(), "{band:?}");
            assert_eq!(fast.step_hz, full.step_hz);
            let peak = full.values.iter().copied().fold(0.0, f64::max);
            for (a, b) in fast.values.iter().zip(&full.values) {
                assert!((a - b).abs() < 1e-9 * peak, "{band:?}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn hilbert_of_cosine_is_sine() {
        let (fs, n) = (1000.0, 1000);
        let z = analytic_signal(&tone(n, fs, 40.0, 1.5, 0.0)).unwrap();
        for (i, c) in z.iter().enumerate() {
            let t = TAU * 40.0 * i as f64 / fs;
            assert!((c.re - 1.5 * t.cos()).abs() < 1e-9);
            assert!((c.im - 1.5 * t.sin()).abs() < 1e-9);
        }
    }

    #[test]
    fn bad_band_is_an_error() {
        let x = tone(1000, 1000.0, 40.0, 1.0, 0.0);
        assert!(envelope_spectrum(&x, 1000.0, (600.0, 700.0)).is_err());
        // a band reaching past Nyquist is fitted into it (dsp::fit_band)
        assert_eq!(
            envelope_spectrum(&x, 1000.0, (400.0, 600.0)),
            envelope_spectrum(&x, 1000.0, (400.0, 500.0))
        );
        assert!(squared_envelope(&x, 1000.0, (300.0, 100.0)).is_err());
    }
}

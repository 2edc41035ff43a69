//! Cepstral pre-whitening (Sawalhi, Randall & Endo 2007; Borghesani, Pennacchi,
//! Randall, Sawalhi & Ricci 2013): x_w = IFFT(X / |X|), i.e. the real cepstrum set to
//! zero at every quefrency but zero. Removes discrete tones (shaft, gear-mesh
//! harmonics) and the resonance colouring alike, leaving a flat spectrum in which
//! broadband impulses (a bearing fault) dominate: the usual first step before the
//! kurtogram and envelope analysis.

use super::{check_signal, fft, DspError};

/// Cepstrally pre-whitened copy of `signal`: every FFT bin set to unit magnitude with
/// its phase kept (DC set to zero), then scaled to the RMS of the input (mean
/// removed), so that levels stay comparable. Bins with |X| below 1e-12 of the largest
/// are set to zero instead of being amplified. A constant input gives zeros.
pub fn cepstral_prewhiten(signal: &[f64]) -> Result<Vec<f64>, DspError> {
    check_signal(signal, 1.0, 4)?;
    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n as f64;
    let rms = (signal.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let mut bins = fft::rfft(signal);
    let largest = bins.iter().skip(1).map(|c| c.norm()).fold(0.0, f64::max);
    if largest == 0.0 {
        return Ok(vec![0.0; n]);
    }
    let floor = 1e-12 * largest;
    let mut kept = 0.0_f64;
    for (k, c) in bins.iter_mut().enumerate() {
        let mag = c.norm();
        if k == 0 || mag <= floor {
            *c = fft::Complex64::new(0.0, 0.0);
        } else {
            *c /= mag;
            let single = n % 2 == 0 && k == n / 2;
            kept += if single { 1.0 } else { 2.0 };
        }
    }
    // Parseval: sum x_w^2 = kept / n, so rms(x_w) = sqrt(kept) / n.
    let scale = rms * n as f64 / kept.sqrt();
    let mut out = fft::irfft(&bins, n);
    out.iter_mut().for_each(|v| *v *= scale);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::{impulse_train_resonance, sum, tone, white_noise};
    use crate::dsp::{welch, Window};

    fn plain_kurtosis(x: &[f64]) -> f64 {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let m2 = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
        let m4 = x.iter().map(|v| (v - mean).powi(4)).sum::<f64>() / n;
        m4 / (m2 * m2)
    }

    #[test]
    fn flattens_the_spectrum_and_uncovers_the_impulses() {
        let (fs, n) = (12_000.0, 24_000);
        // strong shaft/mesh tones, a weak impulsive fault ringing 3 kHz, some noise
        let tones = sum(&[
            &tone(n, fs, 29.5, 5.0, 0.0),
            &tone(n, fs, 590.0, 3.0, 0.4),
            &tone(n, fs, 1180.0, 2.0, 1.0),
        ]);
        let fault = impulse_train_resonance(n, fs, 107.0, 3000.0, 0.03, 1.0);
        let noise = white_noise(n, 0.05, 11);
        let x = sum(&[&tones, &fault, &noise]);
        let xw = cepstral_prewhiten(&x).unwrap();

        let tone_to_floor = |y: &[f64]| {
            let s = welch(y, fs, 2048, 0.5, Window::Hann).unwrap();
            let mut v = s.values.clone();
            v.sort_by(f64::total_cmp);
            s.values[s.bin(590.0)] / v[v.len() / 2]
        };
        let before = tone_to_floor(&x);
        let after = tone_to_floor(&xw);
        assert!(before > 100.0, "tone should stand out before: {before}");
        assert!(after < before / 30.0, "tone/floor {before} -> {after}");
        assert!(
            plain_kurtosis(&xw) > plain_kurtosis(&x) + 1.0,
            "{} -> {}",
            plain_kurtosis(&x),
            plain_kurtosis(&xw)
        );
        // RMS is kept
        let rms = |y: &[f64]| (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        let mean = x.iter().sum::<f64>() / n as f64;
        let x0: Vec<f64> = x.iter().map(|v| v - mean).collect();
        assert!((rms(&xw) / rms(&x0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn constant_and_bad_input() {
        assert_eq!(cepstral_prewhiten(&[2.0; 16]).unwrap(), vec![0.0; 16]);
        assert!(cepstral_prewhiten(&[1.0, f64::INFINITY, 0.0, 1.0]).is_err());
        assert!(cepstral_prewhiten(&[1.0]).is_err());
    }
}

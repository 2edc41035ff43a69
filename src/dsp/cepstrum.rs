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
///
/// Block edges: the FFT sees the block as one period, and the wrap-around jump of any
/// tone not on a bin centre would become, once whitened, an impulse at both ends of
/// the block (measured on a 1 s block with shaft tones: 2 % of the energy in the first
/// 100 samples, and a spurious spectral kurtosis of 3.8 in the lowest kurtogram band).
/// So the block is whitened as its symmetric extension [x, reversed x] (no jump at
/// either join) and the first half is returned: 0.5 % of the energy left in the first
/// 100 samples (the fair share is 0.4 %), low-band kurtosis 0.2. Cost: one forward and
/// one inverse real FFT of 2 n.
pub fn cepstral_prewhiten(signal: &[f64]) -> Result<Vec<f64>, DspError> {
    check_signal(signal, 1.0, 4)?;
    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n as f64;
    let rms = (signal.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    if rms == 0.0 {
        return Ok(vec![0.0; n]);
    }
    let extended: Vec<f64> = signal.iter().chain(signal.iter().rev()).copied().collect();
    let mut bins = fft::rfft(&extended);
    let largest = bins
        .iter()
        .skip(1)
        .map(|c| c.norm_sqr())
        .fold(0.0, f64::max)
        .sqrt();
    let floor = 1e-12 * largest;
    for (k, c) in bins.iter_mut().enumerate() {
        // |c| without hypot's overflow care (bins of finite samples are far from it)
        let mag = c.norm_sqr().sqrt();
        if k == 0 || mag <= floor {
            *c = fft::Complex64::new(0.0, 0.0);
        } else {
            *c /= mag;
        }
    }
    let mut out = fft::irfft(&bins, 2 * n);
    out.truncate(n);
    let out_mean = out.iter().sum::<f64>() / n as f64;
    let out_rms = (out.iter().map(|v| (v - out_mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let scale = if out_rms > 0.0 { rms / out_rms } else { 0.0 };
    out.iter_mut().for_each(|v| *v = (*v - out_mean) * scale);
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
    fn block_edges_get_no_spurious_impulse() {
        // a strong off-bin shaft tone (40 dB over the noise): whitened without the
        // symmetric extension, 26 % of the energy lands in the first 100 samples
        let (fs, n) = (25_600.0, 25_600);
        let x = sum(&[&tone(n, fs, 29.5, 10.0, 0.3), &white_noise(n, 0.1, 2)]);
        let y = cepstral_prewhiten(&x).unwrap();
        let total: f64 = y.iter().map(|v| v * v).sum();
        for edge in [&y[..100], &y[n - 100..]] {
            let share = edge.iter().map(|v| v * v).sum::<f64>() / total;
            assert!(
                share < 0.012,
                "edge energy share {share} (fair share 0.0039)"
            );
        }
    }

    #[test]
    fn constant_and_bad_input() {
        assert_eq!(cepstral_prewhiten(&[2.0; 16]).unwrap(), vec![0.0; 16]);
        assert!(cepstral_prewhiten(&[1.0, f64::INFINITY, 0.0, 1.0]).is_err());
        assert!(cepstral_prewhiten(&[1.0]).is_err());
    }
}

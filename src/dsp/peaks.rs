//! Reading spectral lines between FFT bins.
//!
//! Two ways: [`interpolated_peak`] works on an existing Hann spectrum (three-point
//! Gaussian interpolation with scalloping correction); [`refine_peak`] goes back to
//! the samples and maximises the Hann-windowed DTFT, which reads a line's frequency
//! to a small fraction of a bin and its amplitude without scalloping loss.

use super::{check_signal, fit_band, DspError, Spectrum};
use serde::Serialize;

/// A spectral line: frequency [Hz] and amplitude (signal units, peak).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    pub hz: f64,
    pub amplitude: f64,
}

/// Amplitude of the component at exactly `hz`: the Hann-windowed DTFT at that
/// frequency, scaled so that a sinusoid of amplitude A reads A. O(n).
pub fn tone_amplitude(signal: &[f64], fs: f64, hz: f64) -> f64 {
    tone_amplitudes(signal, fs, &[hz])[0]
}

/// Lines read together by [`tone_amplitudes`]: independent phasor recurrences in one pass
/// over the samples (the recurrence is latency-bound; several in flight fill the pipeline).
const TONES_PER_PASS: usize = 8;

/// [`tone_amplitude`] at each of `hz`, in one pass over the samples per eight lines.
pub fn tone_amplitudes(signal: &[f64], fs: f64, hz: &[f64]) -> Vec<f64> {
    let n = signal.len();
    if n < 2 || fs.is_nan() || fs <= 0.0 {
        return vec![0.0; hz.len()];
    }
    let mut out = Vec::with_capacity(hz.len());
    for chunk in hz.chunks(TONES_PER_PASS) {
        out.extend(match chunk.len() {
            1 => tone_pass::<1>(signal, fs, chunk),
            2 => tone_pass::<2>(signal, fs, chunk),
            3 | 4 => tone_pass::<4>(signal, fs, chunk),
            _ => tone_pass::<TONES_PER_PASS>(signal, fs, chunk),
        });
    }
    out
}

/// One pass: up to `K` lines. Rotates a phasor per line instead of calling sin/cos per
/// sample, renormalised every 1024 samples.
fn tone_pass<const K: usize>(signal: &[f64], fs: f64, hz: &[f64]) -> Vec<f64> {
    let n = signal.len();
    let (mut ws, mut wc) = ([0.0_f64; K], [1.0_f64; K]);
    for (k, &f) in hz.iter().enumerate().take(K) {
        (ws[k], wc[k]) = (-std::f64::consts::TAU * f / fs).sin_cos();
    }
    let (hs, hc) = (std::f64::consts::TAU / n as f64).sin_cos();
    let (mut pr, mut pi) = ([1.0_f64; K], [0.0_f64; K]); // e^{-j w_k i}
    let (mut hr, mut hi) = (1.0_f64, 0.0_f64); // e^{j 2 pi i / n}, for the window
    let (mut re, mut im, mut gain) = ([0.0_f64; K], [0.0_f64; K], 0.0);
    for (i, &x) in signal.iter().enumerate() {
        let w = 0.5 - 0.5 * hr;
        let wx = w * x;
        gain += w;
        for k in 0..K {
            re[k] += wx * pr[k];
            im[k] += wx * pi[k];
            let npr = pr[k] * wc[k] - pi[k] * ws[k];
            pi[k] = pr[k] * ws[k] + pi[k] * wc[k];
            pr[k] = npr;
        }
        let nhr = hr * hc - hi * hs;
        hi = hr * hs + hi * hc;
        hr = nhr;
        if i % 1024 == 1023 {
            for k in 0..K {
                let m = (pr[k] * pr[k] + pi[k] * pi[k]).sqrt();
                pr[k] /= m;
                pi[k] /= m;
            }
            let m = (hr * hr + hi * hi).sqrt();
            hr /= m;
            hi /= m;
        }
    }
    (0..hz.len().min(K))
        .map(|k| {
            if gain <= 0.0 {
                0.0
            } else {
                2.0 * (re[k] * re[k] + im[k] * im[k]).sqrt() / gain
            }
        })
        .collect()
}

/// The strongest line in [low_hz, high_hz], read from the samples: the best FFT bin
/// of the band (Hann, no padding), then a golden-section search of the windowed DTFT
/// within one bin either side. Resolution: far below a bin for an isolated line.
pub fn refine_peak(signal: &[f64], fs: f64, low_hz: f64, high_hz: f64) -> Result<Peak, DspError> {
    check_signal(signal, fs, 16)?;
    let (low_hz, high_hz) = fit_band((low_hz, high_hz), fs)?;
    let df = fs / signal.len() as f64;
    // Coarse scan at half-bin spacing: never misses a line between two bins.
    let mut best = Peak {
        hz: low_hz,
        amplitude: -1.0,
    };
    let steps = (((high_hz - low_hz) / (0.5 * df)).ceil() as usize).max(1);
    for k in 0..=steps {
        let hz = low_hz + (high_hz - low_hz) * k as f64 / steps as f64;
        let a = tone_amplitude(signal, fs, hz);
        if a > best.amplitude {
            best = Peak { hz, amplitude: a };
        }
    }
    let (mut a, mut b) = (
        (best.hz - 0.5 * df).max(low_hz),
        (best.hz + 0.5 * df).min(high_hz),
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (tone_amplitude(signal, fs, c), tone_amplitude(signal, fs, d));
    while b - a > 1e-6 * df {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = tone_amplitude(signal, fs, c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = tone_amplitude(signal, fs, d);
        }
    }
    let hz = 0.5 * (a + b);
    let peak = Peak {
        hz,
        amplitude: tone_amplitude(signal, fs, hz),
    };
    Ok(if peak.amplitude >= best.amplitude {
        peak
    } else {
        best
    })
}

/// The strongest bin of a Hann amplitude spectrum in [low_hz, high_hz], refined by
/// Gaussian (log-parabolic) interpolation over three bins, with the Hann scalloping
/// loss at the fractional offset divided out. `None` when the band holds no bin.
pub fn interpolated_peak(spectrum: &Spectrum, low_hz: f64, high_hz: f64) -> Option<Peak> {
    let range = spectrum.bins_in(low_hz, high_hz);
    let v = &spectrum.values;
    let k = range.clone().max_by(|&a, &b| v[a].total_cmp(&v[b]))?;
    if k == 0 || k + 1 >= v.len() || v[k] <= 0.0 {
        return Some(Peak {
            hz: spectrum.frequency(k),
            amplitude: v[k],
        });
    }
    let (l, c, r) = (
        v[k - 1].max(1e-300).ln(),
        v[k].ln(),
        v[k + 1].max(1e-300).ln(),
    );
    let denom = l - 2.0 * c + r;
    let delta = if denom < 0.0 {
        (0.5 * (l - r) / denom).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some(Peak {
        hz: spectrum.frequency(k) + delta * spectrum.step_hz,
        amplitude: v[k] / hann_scalloping(delta),
    })
}

/// Hann window response at a fractional bin offset, relative to the centre (1 at 0).
fn hann_scalloping(delta: f64) -> f64 {
    if delta.abs() < 1e-9 {
        return 1.0;
    }
    let x = std::f64::consts::PI * delta;
    (x.sin() / x) / (1.0 - delta * delta)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::{amplitude_spectrum, Window};

    fn tone(n: usize, fs: f64, f: f64, a: f64) -> Vec<f64> {
        (0..n)
            .map(|i| a * (std::f64::consts::TAU * f * i as f64 / fs + 0.3).cos())
            .collect()
    }

    #[test]
    fn tone_amplitude_is_exact_off_bin() {
        let x = tone(4096, 5000.0, 68.437, 2.5);
        assert!((tone_amplitude(&x, 5000.0, 68.437) - 2.5).abs() < 2e-3);
    }

    #[test]
    fn lines_read_together_equal_lines_read_one_by_one() {
        let fs = 25_600.0;
        let x: Vec<f64> = (0..25_600)
            .map(|i| {
                let t = i as f64 / fs;
                (1..=11)
                    .map(|k| k as f64 * (std::f64::consts::TAU * 31.7 * k as f64 * t).cos())
                    .sum::<f64>()
            })
            .collect();
        for count in [1, 2, 3, 5, 8, 11] {
            let hz: Vec<f64> = (1..=count).map(|k| 31.7 * k as f64).collect();
            let together = tone_amplitudes(&x, fs, &hz);
            assert_eq!(together.len(), count);
            for (k, (&f, &a)) in hz.iter().zip(&together).enumerate() {
                let alone = tone_amplitude(&x, fs, f);
                assert!((a - alone).abs() <= 1e-12 * alone.max(1.0), "{count} {f}");
                assert!((a - (k + 1) as f64).abs() < 2e-3, "{f}: {a}");
            }
        }
        assert!(tone_amplitudes(&x, fs, &[]).is_empty());
        assert_eq!(tone_amplitudes(&x[..1], fs, &[10.0, 20.0]), vec![0.0, 0.0]);
    }

    #[test]
    fn refine_peak_reads_far_below_a_bin() {
        // 2048 samples at 5 kHz: bins of 2.44 Hz, as in the article.
        let x = tone(2048, 5000.0, 61.9, 1.0);
        let p = refine_peak(&x, 5000.0, 50.0, 75.0).unwrap();
        assert!((p.hz - 61.9).abs() < 0.02, "{}", p.hz);
        assert!((p.amplitude - 1.0).abs() < 0.01, "{}", p.amplitude);
    }

    #[test]
    fn interpolated_peak_corrects_scalloping() {
        let fs = 1000.0;
        let x = tone(1000, fs, 100.4, 1.0);
        let s = amplitude_spectrum(&x, fs, Window::Hann).unwrap();
        let p = interpolated_peak(&s, 90.0, 110.0).unwrap();
        assert!((p.hz - 100.4).abs() < 0.05, "{}", p.hz);
        assert!((p.amplitude - 1.0).abs() < 0.03, "{}", p.amplitude);
    }

    #[test]
    fn bad_band_is_an_error() {
        let x = tone(256, 1000.0, 100.0, 1.0);
        assert!(refine_peak(&x, 1000.0, 200.0, 100.0).is_err());
        assert!(refine_peak(&x, 1000.0, 600.0, 900.0).is_err());
    }
}

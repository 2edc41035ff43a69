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

/// Lines read together by [`tone_amplitudes`]: independent Goertzel resonators in one
/// pass over the samples (each is latency-bound; several in flight fill the pipeline and
/// the vector lanes).
const TONES_PER_PASS: usize = 16;

/// [`tone_amplitude`] at each of `hz`, in one pass over the samples per sixteen lines.
pub fn tone_amplitudes(signal: &[f64], fs: f64, hz: &[f64]) -> Vec<f64> {
    HannSamples::of(signal).amplitudes(fs, hz)
}

/// The Hann-windowed samples and the window's sum: what every read of the windowed DTFT
/// of one signal shares, computed once ([`refine_peak`] reads the same signal in many
/// passes).
struct HannSamples {
    windowed: Vec<f64>,
    gain: f64,
}

impl HannSamples {
    fn of(signal: &[f64]) -> HannSamples {
        let n = signal.len();
        // the window from one rotating phasor e^(j 2 pi i / n), renormalised every 1024
        // samples (a cosine per sample costs more than every pass after it)
        let (hs, hc) = (std::f64::consts::TAU / n.max(1) as f64).sin_cos();
        let (mut hr, mut hi) = (1.0_f64, 0.0_f64);
        let mut windowed = Vec::with_capacity(n);
        for (i, &x) in signal.iter().enumerate() {
            windowed.push((0.5 - 0.5 * hr) * x);
            (hr, hi) = (hr * hc - hi * hs, hr * hs + hi * hc);
            if i % 1024 == 1023 {
                let m = hr.hypot(hi);
                (hr, hi) = (hr / m, hi / m);
            }
        }
        // sum of 0.5 - 0.5 cos(2 pi i / n) over i < n: n / 2 (n > 1)
        let gain = if n > 1 { 0.5 * n as f64 } else { 0.0 };
        HannSamples { windowed, gain }
    }

    /// The windowed DTFT's amplitude at each of `hz`.
    fn amplitudes(&self, fs: f64, hz: &[f64]) -> Vec<f64> {
        if self.windowed.len() < 2 || fs.is_nan() || fs <= 0.0 {
            return vec![0.0; hz.len()];
        }
        #[cfg(target_arch = "x86_64")]
        if crate::dsp::has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            return unsafe { tone_passes_avx2_fma(self, fs, hz) };
        }
        tone_passes(self, fs, hz)
    }
}

/// [`tone_passes`] with AVX2 + FMA vectors: four resonators per register, up to four
/// registers in flight per pass (the same recurrence and the same sums as
/// [`tone_passes`], so the two agree to rounding). Safety: the CPU must have both.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn tone_passes_avx2_fma(samples: &HannSamples, fs: f64, hz: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(hz.len());
    for chunk in hz.chunks(TONES_PER_PASS) {
        let coeff = resonator_coefficients(fs, chunk);
        let (s1, s2) = match chunk.len().div_ceil(4) {
            1 => resonate_avx2_fma::<1>(&samples.windowed, &coeff),
            2 => resonate_avx2_fma::<2>(&samples.windowed, &coeff),
            3 => resonate_avx2_fma::<3>(&samples.windowed, &coeff),
            _ => resonate_avx2_fma::<4>(&samples.windowed, &coeff),
        };
        out.extend(
            (0..chunk.len()).map(|k| resonator_amplitude(s1[k], s2[k], coeff[k], samples.gain)),
        );
    }
    out
}

/// `2 cos(2 pi f / fs)` of each line, padded with zeros to [`TONES_PER_PASS`].
fn resonator_coefficients(fs: f64, hz: &[f64]) -> [f64; TONES_PER_PASS] {
    let mut coeff = [0.0_f64; TONES_PER_PASS];
    for (c, &f) in coeff.iter_mut().zip(hz) {
        *c = 2.0 * (std::f64::consts::TAU * f / fs).cos();
    }
    coeff
}

/// The windowed DTFT's amplitude from a resonator's last two states.
fn resonator_amplitude(s1: f64, s2: f64, coeff: f64, gain: f64) -> f64 {
    let power = s1 * s1 + s2 * s2 - coeff * s1 * s2;
    if gain <= 0.0 {
        0.0
    } else {
        2.0 * power.max(0.0).sqrt() / gain
    }
}

/// The resonators of the first `4 V` coefficients over `windowed`: their last two states.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn resonate_avx2_fma<const V: usize>(
    windowed: &[f64],
    coeff: &[f64; TONES_PER_PASS],
) -> ([f64; TONES_PER_PASS], [f64; TONES_PER_PASS]) {
    use std::arch::x86_64::{
        __m256d, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd, _mm256_sub_pd,
    };
    let mut c = [_mm256_setzero_pd(); V];
    for (v, c) in c.iter_mut().enumerate() {
        // SAFETY: 4 v + 3 < 4 V <= TONES_PER_PASS, inside `coeff`
        *c = unsafe { _mm256_loadu_pd(coeff.as_ptr().add(4 * v)) };
    }
    let (mut s1, mut s2): ([__m256d; V], [__m256d; V]) =
        ([_mm256_setzero_pd(); V], [_mm256_setzero_pd(); V]);
    for &wx in windowed {
        let x = _mm256_set1_pd(wx);
        for v in 0..V {
            let s0 = _mm256_fmadd_pd(c[v], s1[v], _mm256_sub_pd(x, s2[v]));
            s2[v] = s1[v];
            s1[v] = s0;
        }
    }
    let (mut out1, mut out2) = ([0.0; TONES_PER_PASS], [0.0; TONES_PER_PASS]);
    for v in 0..V {
        // SAFETY: as above, 4 lanes from 4 v inside the arrays
        unsafe {
            _mm256_storeu_pd(out1.as_mut_ptr().add(4 * v), s1[v]);
            _mm256_storeu_pd(out2.as_mut_ptr().add(4 * v), s2[v]);
        }
    }
    (out1, out2)
}

/// Every chunk of up to sixteen lines in one pass each (the portable build).
fn tone_passes(samples: &HannSamples, fs: f64, hz: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(hz.len());
    for chunk in hz.chunks(TONES_PER_PASS) {
        let coeff = resonator_coefficients(fs, chunk);
        let (mut s1, mut s2) = ([0.0_f64; TONES_PER_PASS], [0.0_f64; TONES_PER_PASS]);
        for &wx in &samples.windowed {
            for k in 0..chunk.len() {
                let s0 = wx + coeff[k] * s1[k] - s2[k];
                s2[k] = s1[k];
                s1[k] = s0;
            }
        }
        out.extend(
            (0..chunk.len()).map(|k| resonator_amplitude(s1[k], s2[k], coeff[k], samples.gain)),
        );
    }
    out
}

/// Points of the windowed DTFT read per narrowing pass of [`refine_peak`].
const REFINE_POINTS: usize = 8;

/// Where [`refine_peak`] stops narrowing: the interval's width in bins. The Hann main
/// lobe is flat to 1e-6 of the peak within a thousandth of a bin of it.
const REFINED_TO_BINS: f64 = 1e-3;

/// The strongest line in [low_hz, high_hz], read from the samples: the best point of a
/// half-bin scan of the Hann-windowed DTFT, then a grid search narrowing on the best
/// point within one bin either side, to a thousandth of a bin (the amplitude's error
/// there is below 1e-6 of it). Resolution: far below a bin for an isolated line.
pub fn refine_peak(signal: &[f64], fs: f64, low_hz: f64, high_hz: f64) -> Result<Peak, DspError> {
    Ok(refine_peaks(signal, fs, &[(low_hz, high_hz)])?[0])
}

/// [`refine_peak`] in each of `bands_hz` of one signal, windowed once for all of them.
pub fn refine_peaks(
    signal: &[f64],
    fs: f64,
    bands_hz: &[(f64, f64)],
) -> Result<Vec<Peak>, DspError> {
    check_signal(signal, fs, 16)?;
    let samples = HannSamples::of(signal);
    let df = fs / signal.len() as f64;
    bands_hz
        .iter()
        .map(|&band| Ok(samples.strongest_line(fs, df, fit_band(band, fs)?)))
        .collect()
}

impl HannSamples {
    /// [`refine_peak`]'s search in a band already checked; `df` the bin width [Hz].
    fn strongest_line(&self, fs: f64, df: f64, (low_hz, high_hz): (f64, f64)) -> Peak {
        // Coarse scan at half-bin spacing: never misses a line between two bins.
        let mut best = Peak {
            hz: low_hz,
            amplitude: -1.0,
        };
        let steps = (((high_hz - low_hz) / (0.5 * df)).ceil() as usize).max(1);
        let scan: Vec<f64> = (0..=steps)
            .map(|k| low_hz + (high_hz - low_hz) * k as f64 / steps as f64)
            .collect();
        for (&hz, a) in scan.iter().zip(self.amplitudes(fs, &scan)) {
            if a > best.amplitude {
                best = Peak { hz, amplitude: a };
            }
        }
        // Then narrow one bin around it: eight points per pass (read together, about the
        // cost of one), the interval shrunk to the two spacings around the best of them.
        let (mut a, mut b) = (
            (best.hz - 0.5 * df).max(low_hz),
            (best.hz + 0.5 * df).min(high_hz),
        );
        let mut peak = best;
        while b - a > REFINED_TO_BINS * df {
            let step = (b - a) / (REFINE_POINTS + 1) as f64;
            let points: Vec<f64> = (1..=REFINE_POINTS).map(|k| a + step * k as f64).collect();
            let amplitudes = self.amplitudes(fs, &points);
            let j = (0..REFINE_POINTS)
                .max_by(|&i, &k| amplitudes[i].total_cmp(&amplitudes[k]))
                .unwrap_or(0);
            peak = Peak {
                hz: points[j],
                amplitude: amplitudes[j],
            };
            (a, b) = (points[j] - step, points[j] + step);
        }
        if peak.amplitude >= best.amplitude {
            peak
        } else {
            best
        }
    }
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

    /// The Hann-windowed DTFT magnitude by definition: a sine and cosine per sample.
    fn direct_tone_amplitude(signal: &[f64], fs: f64, hz: f64) -> f64 {
        let n = signal.len() as f64;
        let (mut re, mut im, mut gain) = (0.0, 0.0, 0.0);
        for (i, &x) in signal.iter().enumerate() {
            let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n).cos();
            let (s, c) = (std::f64::consts::TAU * hz * i as f64 / fs).sin_cos();
            re += w * x * c;
            im -= w * x * s;
            gain += w;
        }
        2.0 * (re * re + im * im).sqrt() / gain
    }

    #[test]
    fn goertzel_reads_the_windowed_dtft_from_near_dc_to_near_nyquist() {
        // Long records and low frequencies are the hard case for a resonator (its poles
        // near z = 1): 100 000 samples, lines down to 0.5 Hz at 25.6 kHz, read to 1e-8 (the
        // error there is about 1e-9; a line a tenth of a bin off reads a few percent less).
        let fs = 25_600.0;
        let x: Vec<f64> = (0..100_000)
            .map(|i| {
                let t = i as f64 / fs;
                (0.73 * std::f64::consts::TAU * t).cos()
                    + 0.2 * (std::f64::consts::TAU * 68.437 * t).sin()
                    + 0.05 * (std::f64::consts::TAU * 12_700.3 * t).cos()
                    + 1e-3 * ((i * 7919) % 101) as f64
            })
            .collect();
        let hz = [0.5, 0.73, 3.0, 68.437, 68.9, 5000.1, 12_700.3, 12_799.0];
        for (&f, a) in hz.iter().zip(tone_amplitudes(&x, fs, &hz)) {
            let direct = direct_tone_amplitude(&x, fs, f);
            let error = (a - direct).abs() / direct.max(1e-3);
            eprintln!("{f} Hz: relative error {error:.1e}");
            assert!(error <= 1e-8, "{f}: {a} vs {direct}");
        }
    }

    #[test]
    fn the_portable_and_the_cpu_specific_builds_agree() {
        let fs = 12_000.0;
        let x = crate::dsp::synthetic::white_noise(12_000, 1.0, 12);
        let hz: Vec<f64> = (1..=21).map(|k| 13.7 * k as f64).collect();
        let portable = tone_passes(&HannSamples::of(&x), fs, &hz);
        for (a, b) in tone_amplitudes(&x, fs, &hz).iter().zip(&portable) {
            assert!((a - b).abs() <= 1e-9 * b.max(1e-3), "{a} vs {b}");
        }
    }

    #[test]
    fn lines_read_together_equal_lines_read_one_by_one() {
        let fs = 25_600.0;
        let x: Vec<f64> = (0..25_600)
            .map(|i| {
                let t = i as f64 / fs;
                (1..=17)
                    .map(|k| k as f64 * (std::f64::consts::TAU * 31.7 * k as f64 * t).cos())
                    .sum::<f64>()
            })
            .collect();
        for count in [1, 2, 3, 5, 8, 11, 16, 17] {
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

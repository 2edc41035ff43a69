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
        self.amplitudes_with(fs, hz, true)
    }

    /// [`Self::amplitudes`], in AVX2 + FMA vectors when `vectors` and the CPU has them,
    /// else the portable loop (the two agree to rounding: the same recurrence).
    fn amplitudes_with(&self, fs: f64, hz: &[f64], vectors: bool) -> Vec<f64> {
        if self.windowed.len() < 2 || fs.is_nan() || fs <= 0.0 {
            return vec![0.0; hz.len()];
        }
        let mut out = Vec::with_capacity(hz.len());
        for chunk in hz.chunks(TONES_PER_PASS) {
            let coeff = resonator_coefficients(fs, chunk);
            let (s1, s2) = self.resonate(&coeff, chunk.len(), vectors);
            // the window's sum, n / 2, is > 0 here (n >= 2)
            out.extend((0..chunk.len()).map(|k| {
                let power = s1[k] * s1[k] + s2[k] * s2[k] - coeff[k] * s1[k] * s2[k];
                2.0 * power.max(0.0).sqrt() / self.gain
            }));
        }
        out
    }

    /// The first `lines` resonators of `coeff` over the windowed samples, in one pass:
    /// their last two states.
    fn resonate(
        &self,
        coeff: &[f64; TONES_PER_PASS],
        lines: usize,
        vectors: bool,
    ) -> ([f64; TONES_PER_PASS], [f64; TONES_PER_PASS]) {
        #[cfg(target_arch = "x86_64")]
        if vectors && crate::dsp::has_avx2_fma() {
            let w = &self.windowed;
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            return unsafe {
                match lines.div_ceil(4) {
                    1 => resonate_avx2_fma::<1>(w, coeff),
                    2 => resonate_avx2_fma::<2>(w, coeff),
                    3 => resonate_avx2_fma::<3>(w, coeff),
                    _ => resonate_avx2_fma::<4>(w, coeff),
                }
            };
        }
        let (mut s1, mut s2) = ([0.0_f64; TONES_PER_PASS], [0.0_f64; TONES_PER_PASS]);
        for &wx in &self.windowed {
            for k in 0..lines.min(TONES_PER_PASS) {
                let s0 = wx + coeff[k] * s1[k] - s2[k];
                s2[k] = s1[k];
                s1[k] = s0;
            }
        }
        (s1, s2)
    }
}

/// `2 cos(2 pi f / fs)` of each line, padded with zeros to [`TONES_PER_PASS`].
fn resonator_coefficients(fs: f64, hz: &[f64]) -> [f64; TONES_PER_PASS] {
    let mut coeff = [0.0_f64; TONES_PER_PASS];
    for (c, &f) in coeff.iter_mut().zip(hz) {
        *c = 2.0 * (std::f64::consts::TAU * f / fs).cos();
    }
    coeff
}

/// The resonators of the first `4 V` coefficients over `windowed` in AVX2 + FMA vectors,
/// four per register: their last two states. Safety: the CPU must have both.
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
mod tests;

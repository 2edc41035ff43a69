//! The analysis filter bank of the fast kurtogram: Antoni's quasi-analytic filters and
//! a polyphase implementation of "FIR filter, then keep every D-th output".

use rustfft::num_complex::Complex64;
use std::f64::consts::{PI, TAU};

/// Outputs computed together in the filter loop (two AVX registers of f64).
const LANES: usize = 8;
/// Longest analysis filter (h1, h2, h3 have 25 taps).
pub(super) const MAX_TAPS: usize = 25;

/// The analysis filters of the reference implementation.
pub(super) struct FilterBank {
    pub(super) h: Vec<Complex64>,
    pub(super) g: Vec<Complex64>,
    pub(super) h3: [Vec<Complex64>; 3],
}

impl FilterBank {
    pub(super) fn antoni() -> Self {
        let modulate = |b: &[f64], cycles_per_sample: f64| -> Vec<Complex64> {
            b.iter()
                .enumerate()
                .map(|(i, &v)| Complex64::from_polar(v, TAU * cycles_per_sample * i as f64))
                .collect()
        };
        let h = modulate(&fir1_lowpass(16, 0.4), 0.125);
        // g[k] = (-1)^(k+1) h[15 - k], k = 0..16: the mirror of h, centred on 3 fs / 8
        let g = (0..16)
            .map(|k| h[15 - k] * if k % 2 == 0 { -1.0 } else { 1.0 })
            .collect();
        let b1 = fir1_lowpass(24, 0.4 * 2.0 / 3.0);
        let h1 = modulate(&b1, 0.25 / 3.0);
        let h2 = modulate(&b1, 0.25 / 3.0 + 1.0 / 6.0);
        let h3 = modulate(&b1, 0.25 / 3.0 + 1.0 / 3.0);
        FilterBank {
            h,
            g,
            h3: [h1, h2, h3],
        }
    }

    pub(super) fn max_taps(&self) -> usize {
        MAX_TAPS
    }
}

/// Linear-phase low-pass of order `order`, cut-off `cutoff` x Nyquist: Hamming-windowed
/// sinc with unit DC gain (MATLAB's fir1).
fn fir1_lowpass(order: usize, cutoff: f64) -> Vec<f64> {
    let mid = order as f64 / 2.0;
    let b: Vec<f64> = (0..=order)
        .map(|i| {
            let x = i as f64 - mid;
            let ideal = if x == 0.0 {
                cutoff
            } else {
                (PI * cutoff * x).sin() / (PI * x)
            };
            ideal * (0.54 - 0.46 * (TAU * i as f64 / order as f64).cos())
        })
        .collect();
    let dc: f64 = b.iter().sum();
    b.iter().map(|v| v / dc).collect()
}

/// Polyphase components of one complex input, front-padded with zeros so that a
/// decimating FIR becomes one contiguous multiply-add per tap:
/// phase[r][j] = x[D (j - pad) + r] (0 outside the input).
#[derive(Default)]
pub(super) struct Polyphase {
    re: Vec<Vec<f64>>,
    im: Vec<Vec<f64>>,
    d: usize,
    pad: usize,
    outputs: usize,
    /// The input is real (imaginary part zero): half the multiplications.
    real: bool,
}

impl Polyphase {
    /// Loads `x_re + j x_im`; `real` declares x_im all zero (it is then not read).
    pub(super) fn load(
        &mut self,
        x_re: &[f64],
        x_im: &[f64],
        real: bool,
        d: usize,
        max_taps: usize,
    ) {
        let len = if real {
            x_re.len()
        } else {
            x_re.len().min(x_im.len())
        };
        let x_im = if real { &[][..] } else { x_im };
        self.real = real;
        self.d = d;
        self.pad = (max_taps - 1).div_ceil(d);
        self.outputs = len / d;
        let size = self.outputs + self.pad + LANES;
        self.re.resize_with(d, Vec::new);
        self.im.resize_with(d, Vec::new);
        for (phases, src) in [(&mut self.re, x_re), (&mut self.im, x_im)] {
            for dst in phases.iter_mut() {
                dst.clear();
                dst.resize(size, 0.0);
            }
            for (j, chunk) in src.chunks_exact(d).enumerate() {
                for (dst, &v) in phases.iter_mut().zip(chunk) {
                    dst[self.pad + j] = v;
                }
            }
        }
    }

    /// y[m] = sum_k taps[k] x[D m + D - 1 - k] for m < len / D (MATLAB's
    /// filter(taps, 1, x) kept at D, 2D, 3D, ... in 1-based indices). Runs the
    /// AVX2 + FMA build of the loop when the CPU has them (checked at run time).
    pub(super) fn filter(&self, taps: &[Complex64], y_re: &mut [f64], y_im: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if crate::dsp::has_avx2_fma() {
            // SAFETY: the CPU has AVX2 and FMA, checked just above.
            unsafe { self.filter_avx2_fma(taps, y_re, y_im) };
            return;
        }
        if self.real {
            self.filter_with::<false, true>(taps, y_re, y_im);
        } else {
            self.filter_with::<false, false>(taps, y_re, y_im);
        }
    }

    /// [`Self::filter_with`] in AVX2 + FMA vectors: the same sums in the same order per
    /// output (so the same results as the FMA build of the portable loop, to the bit),
    /// `LANES` outputs in two registers per sum. Safety: the CPU must have both.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn filter_avx2_fma(&self, taps: &[Complex64], y_re: &mut [f64], y_im: &mut [f64]) {
        use std::arch::x86_64::{
            _mm256_add_pd, _mm256_fmadd_pd, _mm256_loadu_pd, _mm256_set1_pd, _mm256_setzero_pd,
            _mm256_storeu_pd, _mm256_sub_pd,
        };
        const _: () = assert!(LANES == 8, "two registers of four lanes per sum");
        let (plan, count) = self.tap_plan(taps);
        let plan = &plan[..count];
        let m_total = self.outputs.min(y_re.len()).min(y_im.len());
        let mut m = 0;
        while m < m_total {
            let zero = _mm256_setzero_pd();
            let (mut rr, mut ii, mut ri, mut ir) = ([zero; 2], [zero; 2], [zero; 2], [zero; 2]);
            for &(r, off, cr, ci) in plan {
                let at = off + m;
                let (Some(pr), Some(pi)) = (
                    self.re[r].get(at..at + LANES),
                    self.im[r].get(at..at + LANES),
                ) else {
                    continue; // unreachable: the components are padded by LANES
                };
                let (cr, ci) = (_mm256_set1_pd(cr), _mm256_set1_pd(ci));
                for h in 0..2 {
                    // SAFETY: `pr` and `pi` hold LANES = 8 values, lanes 4 h .. 4 h + 3
                    let xr = unsafe { _mm256_loadu_pd(pr.as_ptr().add(4 * h)) };
                    rr[h] = _mm256_fmadd_pd(cr, xr, rr[h]);
                    ir[h] = _mm256_fmadd_pd(ci, xr, ir[h]);
                    if !self.real {
                        // SAFETY: as above
                        let xi = unsafe { _mm256_loadu_pd(pi.as_ptr().add(4 * h)) };
                        ii[h] = _mm256_fmadd_pd(ci, xi, ii[h]);
                        ri[h] = _mm256_fmadd_pd(cr, xi, ri[h]);
                    }
                }
            }
            let (mut ar, mut ai) = ([0.0; LANES], [0.0; LANES]);
            for h in 0..2 {
                // SAFETY: `ar` and `ai` hold LANES = 8 values, lanes 4 h .. 4 h + 3
                unsafe {
                    _mm256_storeu_pd(ar.as_mut_ptr().add(4 * h), _mm256_sub_pd(rr[h], ii[h]));
                    _mm256_storeu_pd(ai.as_mut_ptr().add(4 * h), _mm256_add_pd(ri[h], ir[h]));
                }
            }
            let n = LANES.min(m_total - m);
            y_re[m..m + n].copy_from_slice(&ar[..n]);
            y_im[m..m + n].copy_from_slice(&ai[..n]);
            m += LANES;
        }
    }

    /// Per tap: its polyphase component, the offset of output 0 in it, and the tap; and
    /// the number of taps used (at most [`MAX_TAPS`]).
    #[allow(clippy::type_complexity)]
    fn tap_plan(&self, taps: &[Complex64]) -> ([(usize, usize, f64, f64); MAX_TAPS], usize) {
        let d = self.d as isize;
        let mut plan = [(0usize, 0usize, 0.0f64, 0.0f64); MAX_TAPS];
        let count = taps.len().min(MAX_TAPS);
        for (k, (slot, t)) in plan.iter_mut().zip(taps).enumerate() {
            let s = d - 1 - k as isize;
            let (q, r) = (s.div_euclid(d), s.rem_euclid(d) as usize);
            *slot = (r, (q + self.pad as isize) as usize, t.re, t.im);
        }
        (plan, count)
    }

    /// The filter loop: `LANES` outputs at a time accumulated in registers over all
    /// taps (the portable build; `FMA` uses fused multiply-adds, as the vector build
    /// does), `REAL` skips the zero
    /// imaginary part of a real input.
    #[inline(always)]
    fn filter_with<const FMA: bool, const REAL: bool>(
        &self,
        taps: &[Complex64],
        y_re: &mut [f64],
        y_im: &mut [f64],
    ) {
        let m_total = self.outputs.min(y_re.len()).min(y_im.len());
        let (plan, count) = self.tap_plan(taps);
        let plan = &plan[..count];
        let mut m = 0;
        while m < m_total {
            // four independent sums (re*re, im*im, re*im, im*re): short dependency chains
            let (mut rr, mut ii) = ([0.0; LANES], [0.0; LANES]);
            let (mut ri, mut ir) = ([0.0; LANES], [0.0; LANES]);
            for &(r, off, cr, ci) in plan {
                let at = off + m;
                let (Some(pr), Some(pi)) = (
                    self.re[r].get(at..at + LANES),
                    self.im[r].get(at..at + LANES),
                ) else {
                    continue; // unreachable: the components are padded by LANES
                };
                for u in 0..LANES {
                    if REAL {
                        if FMA {
                            rr[u] = cr.mul_add(pr[u], rr[u]);
                            ir[u] = ci.mul_add(pr[u], ir[u]);
                        } else {
                            rr[u] += cr * pr[u];
                            ir[u] += ci * pr[u];
                        }
                    } else if FMA {
                        rr[u] = cr.mul_add(pr[u], rr[u]);
                        ii[u] = ci.mul_add(pi[u], ii[u]);
                        ri[u] = cr.mul_add(pi[u], ri[u]);
                        ir[u] = ci.mul_add(pr[u], ir[u]);
                    } else {
                        rr[u] += cr * pr[u];
                        ii[u] += ci * pi[u];
                        ri[u] += cr * pi[u];
                        ir[u] += ci * pr[u];
                    }
                }
            }
            let ar: [f64; LANES] = std::array::from_fn(|u| rr[u] - ii[u]);
            let ai: [f64; LANES] = std::array::from_fn(|u| ri[u] + ir[u]);
            let n = LANES.min(m_total - m);
            y_re[m..m + n].copy_from_slice(&ar[..n]);
            y_im[m..m + n].copy_from_slice(&ai[..n]);
            m += LANES;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vector_build_gives_the_fused_loops_sums_to_the_bit() {
        #[cfg(target_arch = "x86_64")]
        if crate::dsp::has_avx2_fma() {
            let bank = FilterBank::antoni();
            let x_re = crate::dsp::synthetic::white_noise(1001, 1.0, 3);
            let x_im = crate::dsp::synthetic::white_noise(1001, 1.0, 4);
            for (real, d, taps) in [
                (true, 2, &bank.h),
                (false, 2, &bank.g),
                (false, 3, &bank.h3[1]),
            ] {
                let mut poly = Polyphase::default();
                poly.load(&x_re, &x_im, real, d, bank.max_taps());
                let n = 1001 / d;
                let (mut v_re, mut v_im) = (vec![0.0; n], vec![0.0; n]);
                // SAFETY: the CPU has AVX2 and FMA, checked above
                unsafe { poly.filter_avx2_fma(taps, &mut v_re, &mut v_im) };
                let (mut f_re, mut f_im) = (vec![0.0; n], vec![0.0; n]);
                let (mut p_re, mut p_im) = (vec![0.0; n], vec![0.0; n]);
                if real {
                    poly.filter_with::<true, true>(taps, &mut f_re, &mut f_im);
                    poly.filter_with::<false, true>(taps, &mut p_re, &mut p_im);
                } else {
                    poly.filter_with::<true, false>(taps, &mut f_re, &mut f_im);
                    poly.filter_with::<false, false>(taps, &mut p_re, &mut p_im);
                }
                assert_eq!((&v_re, &v_im), (&f_re, &f_im), "real {real}, d {d}");
                for (v, p) in v_re.iter().chain(&v_im).zip(p_re.iter().chain(&p_im)) {
                    assert!((v - p).abs() <= 1e-12, "{v} vs {p}");
                }
                assert!(v_re.iter().any(|&v| v != 0.0));
            }
            return;
        }
        eprintln!("SKIPPED: no AVX2 + FMA on this CPU, nothing to compare");
    }
}

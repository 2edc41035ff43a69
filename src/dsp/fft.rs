//! FFT plans, made once per (size, direction) and thread, then reused: the one place
//! in the crate that talks to realfft / rustfft planners.

use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};
use std::cell::RefCell;
use std::sync::Arc;

pub use rustfft::num_complex::Complex64;

thread_local! {
    static REAL: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
    static COMPLEX: RefCell<FftPlanner<f64>> = RefCell::new(FftPlanner::new());
}

/// True when `n` is 2^a 3^b 5^c: a length the planners split into fast butterflies
/// (others need Rader's or Bluestein's algorithm: the whole chain on a 1 s block of
/// 25568 samples took 1.3x as long as on 25600 here).
fn is_fast_len(n: usize) -> bool {
    let mut r = n;
    for p in [2, 3, 5] {
        while r % p == 0 {
            r /= p;
        }
    }
    r == 1
}

/// Smallest fast FFT length (2^a 3^b 5^c) >= `n`.
pub fn fast_len_at_least(n: usize) -> usize {
    (n.max(1)..).find(|&c| is_fast_len(c)).unwrap_or(n)
}

/// Real-to-complex forward plan of length `n` (output has n/2 + 1 bins).
pub fn real_forward(n: usize) -> Arc<dyn RealToComplex<f64>> {
    REAL.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// Complex-to-real inverse plan of length `n` (unnormalised).
pub fn real_inverse(n: usize) -> Arc<dyn ComplexToReal<f64>> {
    REAL.with(|p| p.borrow_mut().plan_fft_inverse(n))
}

/// Complex forward plan of length `n`.
pub fn complex_forward(n: usize) -> Arc<dyn Fft<f64>> {
    COMPLEX.with(|p| p.borrow_mut().plan_fft_forward(n))
}

/// Complex inverse plan of length `n` (unnormalised).
pub fn complex_inverse(n: usize) -> Arc<dyn Fft<f64>> {
    COMPLEX.with(|p| p.borrow_mut().plan_fft_inverse(n))
}

/// Forward real FFT of `input` (copied; the caller's slice is untouched).
pub fn rfft(input: &[f64]) -> Vec<Complex<f64>> {
    let plan = real_forward(input.len());
    let mut buf = input.to_vec();
    let mut out = plan.make_output_vec();
    plan.process(&mut buf, &mut out)
        .expect("buffer sizes come from the plan");
    out
}

/// Inverse real FFT of the `n / 2 + 1` bins of a length-`n` signal, normalised by 1/n
/// (so `irfft(&rfft(x), x.len()) == x`). The imaginary parts of DC and (even n) Nyquist
/// are ignored, as they must be zero for a real signal.
pub fn irfft(bins: &[Complex<f64>], n: usize) -> Vec<f64> {
    let plan = real_inverse(n);
    let mut input = plan.make_input_vec();
    let m = input.len().min(bins.len());
    input[..m].copy_from_slice(&bins[..m]);
    if let Some(first) = input.first_mut() {
        first.im = 0.0;
    }
    if n % 2 == 0 {
        if let Some(last) = input.last_mut() {
            last.im = 0.0;
        }
    }
    let mut out = plan.make_output_vec();
    plan.process(&mut input, &mut out)
        .expect("buffer sizes come from the plan");
    let scale = 1.0 / n as f64;
    out.iter_mut().for_each(|v| *v *= scale);
    out
}

/// In-place inverse complex FFT, normalised by 1/n.
pub fn ifft_normalized(buffer: &mut [Complex<f64>]) {
    let n = buffer.len();
    if n == 0 {
        return;
    }
    complex_inverse(n).process(buffer);
    let scale = 1.0 / n as f64;
    buffer.iter_mut().for_each(|v| *v *= scale);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_lengths_are_the_next_2_3_5_smooth_number() {
        assert_eq!(fast_len_at_least(25_568), 25_600);
        assert_eq!(fast_len_at_least(25_600), 25_600);
        assert_eq!(fast_len_at_least(0), 1);
        for n in [7, 97, 1009, 25_567, 65_537] {
            let hi = fast_len_at_least(n);
            // fast lengths are dense: within 10 % above any length past 100
            assert!(is_fast_len(hi) && n <= hi && (n < 100 || (hi as f64) < 1.1 * n as f64));
            assert!((n..hi).all(|m| !is_fast_len(m)), "{n}");
        }
    }
}

//! The fast kurtogram (J. Antoni, "Fast computation of the kurtogram for the detection
//! of transient faults", MSSP 21 (2007) 108-124): spectral kurtosis on a 1/3-binary
//! tree of frequency bands, computed with a decimated filter bank.
//!
//! Filter bank, as in Antoni's reference implementation: a quasi-analytic low-pass /
//! high-pass pair h, g (16th-order Hamming-windowed sinc, cut-off 0.4 x Nyquist,
//! modulated to +-fs/8 and 3fs/8) splits each band in two and decimates by 2; the
//! high branch is shifted by (-1)^m so that every band keeps a natural frequency order.
//! A triple bank h1, h2, h3 (24th order, modulated to fs/12, fs/4, 5fs/12) with
//! decimation by 3 gives the intermediate levels k + log2(3) - 1. Levels are
//! 0, 1, 1.6, 2, 2.6, ..., max_level; level L has bandwidth fs / 2^(L+1).
//!
//! Spectral kurtosis of a complex band signal c: E|c - mean|^4 / (E|c - mean|^2)^2 - 2
//! (0 for stationary Gaussian noise); level 0 is the real signal, minus 3. The first
//! 17 samples of every band (the filter transient) are left out, as in the reference.
//!
//! Cost: about 230 complex multiply-adds per input sample for max_level 6, O(n) per
//! level, on buffers allocated once per call.

use super::{check_band, check_signal, DspError};
use rustfft::num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// Samples skipped at the start of each band (length of h, as in the reference).
const SKIP: usize = 17;
/// Output block length of the filter loops (keeps the working set in L1/L2 cache).
const BLOCK: usize = 512;

/// One (level, band) cell of the kurtogram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct KurtogramCell {
    /// Decomposition level (0, 1, 1.585, 2, ...).
    pub level: f64,
    /// Band index at this level, from 0 (lowest frequencies).
    pub band_index: usize,
    /// Band centre [Hz].
    pub center_hz: f64,
    /// Band width [Hz] (fs / 2^(level + 1)).
    pub bandwidth_hz: f64,
    /// Spectral kurtosis (0 for Gaussian noise).
    pub kurtosis: f64,
}

impl KurtogramCell {
    /// The cell's band (low, high) [Hz].
    pub fn band(&self) -> (f64, f64) {
        (
            self.center_hz - self.bandwidth_hz / 2.0,
            self.center_hz + self.bandwidth_hz / 2.0,
        )
    }
}

/// A computed fast kurtogram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kurtogram {
    /// Sample rate of the analysed signal [Hz].
    pub fs: f64,
    /// Deepest (binary) level.
    pub max_level: usize,
    /// The level of each row: 0, 1, 1.585, 2, 2.585, ..., max_level (2 max_level rows).
    pub levels: Vec<f64>,
    /// Spectral kurtosis per row and band: row r has fs/2 / bandwidth(levels[r]) bands
    /// (1, 2, 3, 4, 6, 8, 12, ...), lowest frequency first. Raw values (the reference
    /// clips negatives to 0 for display; here they are kept).
    pub kurtosis: Vec<Vec<f64>>,
    /// The cell of largest kurtosis.
    pub best: KurtogramCell,
}

impl Kurtogram {
    /// The most impulsive band (low, high) [Hz].
    pub fn band(&self) -> (f64, f64) {
        self.best.band()
    }

    /// The cell in `row` (index into `levels`) and `band_index`.
    pub fn cell(&self, row: usize, band_index: usize) -> Option<KurtogramCell> {
        let level = *self.levels.get(row)?;
        let kurtosis = *self.kurtosis.get(row)?.get(band_index)?;
        let bandwidth_hz = self.fs / 2f64.powf(level + 1.0);
        Some(KurtogramCell {
            level,
            band_index,
            center_hz: (band_index as f64 + 0.5) * bandwidth_hz,
            bandwidth_hz,
            kurtosis,
        })
    }

    /// All cells, row by row.
    pub fn cells(&self) -> impl Iterator<Item = KurtogramCell> + '_ {
        self.kurtosis
            .iter()
            .enumerate()
            .flat_map(move |(r, row)| (0..row.len()).filter_map(move |b| self.cell(r, b)))
    }

    /// The most impulsive cell among those at least `min_bandwidth_hz` wide (so that the
    /// envelope spectrum reaches the fault harmonics of interest). `None` if no cell is
    /// that wide (min_bandwidth_hz > fs/2).
    pub fn best_with_min_bandwidth(&self, min_bandwidth_hz: f64) -> Option<KurtogramCell> {
        self.cells()
            .filter(|c| c.bandwidth_hz >= min_bandwidth_hz * (1.0 - 1e-12))
            .fold(None, |best: Option<KurtogramCell>, c| match best {
                Some(b) if b.kurtosis >= c.kurtosis => Some(b),
                _ => Some(c),
            })
    }

    /// The kurtogram as the reference's rectangular matrix (for plots): 2 max_level rows
    /// of 3 * 2^max_level columns, each band's value repeated over its columns.
    pub fn matrix(&self) -> Vec<Vec<f64>> {
        let cols = 3usize << self.max_level;
        self.kurtosis
            .iter()
            .map(|row| {
                let per = cols / row.len().max(1);
                row.iter()
                    .flat_map(|&k| std::iter::repeat_n(k, per))
                    .collect()
            })
            .collect()
    }
}

/// Deepest level allowed for `len` samples: log2(len) - 7 (Antoni: keep well below
/// log2(len), so that the deepest bands still hold >= 128 samples).
pub fn max_level_for(len: usize) -> usize {
    (usize::BITS - 1 - len.max(1).leading_zeros()).saturating_sub(7) as usize
}

/// Default depth: `max_level_for(len)`, at most 6 (bands of fs/128: 200 Hz at 25.6 kHz).
pub fn default_max_level(len: usize) -> usize {
    max_level_for(len).min(6)
}

/// How the demodulation band is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum BandSelection {
    /// The fast kurtogram's most impulsive band at least `min_bandwidth_hz` wide;
    /// `max_level` None uses [`default_max_level`].
    Kurtogram {
        max_level: Option<usize>,
        min_bandwidth_hz: f64,
    },
    /// A fixed band (low, high) [Hz] (bypasses the kurtogram).
    Fixed { low_hz: f64, high_hz: f64 },
}

impl BandSelection {
    /// The band (low, high) [Hz] for `signal` at `fs`.
    pub fn select(&self, signal: &[f64], fs: f64) -> Result<(f64, f64), DspError> {
        match *self {
            BandSelection::Fixed { low_hz, high_hz } => {
                check_band((low_hz, high_hz), fs)?;
                Ok((low_hz, high_hz))
            }
            BandSelection::Kurtogram {
                max_level,
                min_bandwidth_hz,
            } => {
                let k = kurtogram(signal, fs, max_level)?;
                k.best_with_min_bandwidth(min_bandwidth_hz)
                    .map(|c| c.band())
                    .ok_or(DspError::BadBand {
                        low_hz: 0.0,
                        high_hz: min_bandwidth_hz,
                        nyquist_hz: fs / 2.0,
                    })
            }
        }
    }
}

/// Fast kurtogram of `signal` (sampled at `fs` Hz) down to `max_level` (None:
/// [`default_max_level`]). Needs at least 256 samples; `max_level` must be in
/// 1 ..= [`max_level_for`]`(len)`.
pub fn kurtogram(signal: &[f64], fs: f64, max_level: Option<usize>) -> Result<Kurtogram, DspError> {
    check_signal(signal, fs, 256)?;
    let n = signal.len();
    let limit = max_level_for(n);
    let nlevel = max_level.unwrap_or(default_max_level(n));
    if nlevel < 1 || nlevel > limit {
        return Err(DspError::BadLevel {
            requested: nlevel,
            max: limit,
        });
    }
    let bank = FilterBank::antoni();
    let mut levels = vec![0.0];
    let mut kurtosis = vec![vec![real_kurtosis(signal)]];

    // Current level: `bands` signals of `len` samples, band b at [b * len, (b + 1) * len).
    let mut cur_re = signal.to_vec();
    let mut cur_im = vec![0.0; n];
    let (mut next_re, mut next_im) = (vec![0.0; n], vec![0.0; n]);
    let (mut y_re, mut y_im) = (vec![0.0; n / 3 + 1], vec![0.0; n / 3 + 1]);
    let mut poly = Polyphase::default();
    let (mut bands, mut len) = (1usize, n);
    for k in 0..nlevel {
        // binary split of every band: level k + 1
        let half = len / 2;
        let mut row = Vec::with_capacity(2 * bands);
        for b in 0..bands {
            let (xr, xi) = (&cur_re[b * len..][..len], &cur_im[b * len..][..len]);
            poly.load(xr, xi, 2, bank.max_taps());
            for (branch, taps) in [&bank.h, &bank.g].into_iter().enumerate() {
                let at = (2 * b + branch) * half;
                let (or, oi) = (&mut next_re[at..at + half], &mut next_im[at..at + half]);
                poly.filter(taps, or, oi);
                if branch == 1 {
                    // shift the high band by half its new rate: natural frequency order
                    or.iter_mut()
                        .zip(oi.iter_mut())
                        .step_by(2)
                        .for_each(|(r, i)| {
                            *r = -*r;
                            *i = -*i;
                        });
                }
                let skip = taps.len() - 1;
                row.push(complex_kurtosis(
                    or.get(skip..).unwrap_or(&[]),
                    oi.get(skip..).unwrap_or(&[]),
                ));
            }
        }
        levels.push((k + 1) as f64);
        kurtosis.push(row);
        // triple split of the current level: level k + log2(3)
        if k + 2 <= nlevel {
            let third = len / 3;
            let mut row = Vec::with_capacity(3 * bands);
            for b in 0..bands {
                let (xr, xi) = (&cur_re[b * len..][..len], &cur_im[b * len..][..len]);
                poly.load(xr, xi, 3, bank.max_taps());
                for taps in &bank.h3 {
                    let (or, oi) = (&mut y_re[..third], &mut y_im[..third]);
                    poly.filter(taps, or, oi);
                    row.push(complex_kurtosis(
                        or.get(SKIP - 1..).unwrap_or(&[]),
                        oi.get(SKIP - 1..).unwrap_or(&[]),
                    ));
                }
            }
            levels.push(k as f64 + 3f64.log2());
            kurtosis.push(row);
        }
        std::mem::swap(&mut cur_re, &mut next_re);
        std::mem::swap(&mut cur_im, &mut next_im);
        bands *= 2;
        len = half;
    }
    let mut result = Kurtogram {
        fs,
        max_level: nlevel,
        levels,
        kurtosis,
        best: KurtogramCell {
            level: 0.0,
            band_index: 0,
            center_hz: fs / 4.0,
            bandwidth_hz: fs / 2.0,
            kurtosis: f64::NEG_INFINITY,
        },
    };
    if let Some(best) = result.best_with_min_bandwidth(0.0) {
        result.best = best;
    }
    Ok(result)
}

/// The analysis filters of the reference implementation.
struct FilterBank {
    h: Vec<Complex64>,
    g: Vec<Complex64>,
    h3: [Vec<Complex64>; 3],
}

impl FilterBank {
    fn antoni() -> Self {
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

    fn max_taps(&self) -> usize {
        25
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
struct Polyphase {
    re: Vec<Vec<f64>>,
    im: Vec<Vec<f64>>,
    d: usize,
    pad: usize,
    outputs: usize,
}

impl Polyphase {
    fn load(&mut self, x_re: &[f64], x_im: &[f64], d: usize, max_taps: usize) {
        let len = x_re.len();
        self.d = d;
        self.pad = (max_taps - 1).div_ceil(d);
        self.outputs = len / d;
        let size = self.outputs + self.pad;
        self.re.resize_with(d, Vec::new);
        self.im.resize_with(d, Vec::new);
        for r in 0..d {
            for (dst, src) in [(&mut self.re[r], x_re), (&mut self.im[r], x_im)] {
                dst.clear();
                dst.resize(self.pad, 0.0);
                dst.extend(src.iter().skip(r).step_by(d).take(self.outputs));
                dst.resize(size, 0.0);
            }
        }
    }

    /// y[m] = sum_k taps[k] x[D m + D - 1 - k] for m < len / D (MATLAB's
    /// filter(taps, 1, x) kept at D, 2D, 3D, ... in 1-based indices). Runs the
    /// AVX2 + FMA build of the loop when the CPU has them (checked at run time).
    fn filter(&self, taps: &[Complex64], y_re: &mut [f64], y_im: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            // SAFETY: the CPU supports AVX2 and FMA, checked just above.
            unsafe { self.filter_avx2_fma(taps, y_re, y_im) };
            return;
        }
        self.filter_with::<false>(taps, y_re, y_im);
    }

    /// [`Self::filter_with`] compiled for AVX2 + FMA. Safety: the CPU must have both.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn filter_avx2_fma(&self, taps: &[Complex64], y_re: &mut [f64], y_im: &mut [f64]) {
        self.filter_with::<true>(taps, y_re, y_im);
    }

    /// The filter loop: per block of outputs, one contiguous complex multiply-add per
    /// tap (vectorises); `FMA` uses fused multiply-adds.
    #[inline(always)]
    fn filter_with<const FMA: bool>(&self, taps: &[Complex64], y_re: &mut [f64], y_im: &mut [f64]) {
        let (d, m_total) = (
            self.d as isize,
            self.outputs.min(y_re.len()).min(y_im.len()),
        );
        y_re[..m_total].fill(0.0);
        y_im[..m_total].fill(0.0);
        for start in (0..m_total).step_by(BLOCK) {
            let count = BLOCK.min(m_total - start);
            let (yr, yi) = (
                &mut y_re[start..start + count],
                &mut y_im[start..start + count],
            );
            for (k, t) in taps.iter().enumerate() {
                let s = d - 1 - k as isize;
                let (q, r) = (s.div_euclid(d), s.rem_euclid(d) as usize);
                let off = (start as isize + q + self.pad as isize) as usize;
                let (pr, pi) = (&self.re[r][off..off + count], &self.im[r][off..off + count]);
                let (cr, ci) = (t.re, t.im);
                for (((yr, yi), &a), &b) in yr.iter_mut().zip(yi.iter_mut()).zip(pr).zip(pi) {
                    if FMA {
                        *yr = cr.mul_add(a, (-ci).mul_add(b, *yr));
                        *yi = cr.mul_add(b, ci.mul_add(a, *yi));
                    } else {
                        *yr += cr * a - ci * b;
                        *yi += cr * b + ci * a;
                    }
                }
            }
        }
    }
}

/// Kurtosis of a complex band signal about its mean, minus 2 (0 for circular Gaussian).
fn complex_kurtosis(re: &[f64], im: &[f64]) -> f64 {
    let n = re.len().min(im.len());
    if n == 0 {
        return 0.0;
    }
    let (re, im) = (&re[..n], &im[..n]);
    let mr = re.iter().sum::<f64>() / n as f64;
    let mi = im.iter().sum::<f64>() / n as f64;
    let (mut e2, mut e4) = (0.0, 0.0);
    for (a, b) in re.iter().zip(im) {
        let p = (a - mr) * (a - mr) + (b - mi) * (b - mi);
        e2 += p;
        e4 += p * p;
    }
    let (e2, e4) = (e2 / n as f64, e4 / n as f64);
    if e2 <= f64::MIN_POSITIVE {
        0.0
    } else {
        e4 / (e2 * e2) - 2.0
    }
}

/// Kurtosis of a real signal about its mean, minus 3 (0 for Gaussian).
fn real_kurtosis(x: &[f64]) -> f64 {
    let k = super::levels::plain_kurtosis(x);
    if k == 0.0 {
        0.0
    } else {
        k - 3.0
    }
}

#[cfg(test)]
#[path = "kurtogram_tests.rs"]
mod tests;

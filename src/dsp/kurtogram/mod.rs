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

mod filter_bank;

use super::{check_band, check_signal, fit_band, DspError};
use filter_bank::{FilterBank, Polyphase};
use serde::Serialize;

/// Samples skipped at the start of each band (length of h, as in the reference).
const SKIP: usize = 17;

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
    /// The most impulsive band (low, high) [Hz], fitted into [0, fs/2].
    pub fn band(&self) -> (f64, f64) {
        self.band_of(&self.best).unwrap_or((0.0, self.fs / 2.0))
    }

    /// The band of `cell` fitted into [0, fs/2] (the top cell's edge is a sum that can
    /// round past Nyquist).
    pub fn band_of(&self, cell: &KurtogramCell) -> Result<(f64, f64), DspError> {
        fit_band(cell.band(), self.fs)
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
    /// envelope spectrum reaches the fault harmonics of interest) whose low edge is at
    /// least `min_low_hz` (so that the band holds no shaft harmonics and no searched
    /// line itself). `None` if no cell qualifies.
    pub fn best_with_min_bandwidth(
        &self,
        min_bandwidth_hz: f64,
        min_low_hz: f64,
    ) -> Option<KurtogramCell> {
        let tol = 1.0 - 1e-12;
        self.cells()
            .filter(|c| c.bandwidth_hz >= min_bandwidth_hz * tol && c.band().0 >= min_low_hz * tol)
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
                let cell =
                    k.best_with_min_bandwidth(min_bandwidth_hz, 0.0)
                        .ok_or(DspError::BadBand {
                            low_hz: 0.0,
                            high_hz: min_bandwidth_hz,
                            nyquist_hz: fs / 2.0,
                        })?;
                k.band_of(&cell)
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
            poly.load(xr, xi, k == 0, 2, bank.max_taps());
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
                poly.load(xr, xi, k == 0, 3, bank.max_taps());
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
    if let Some(best) = result.best_with_min_bandwidth(0.0, 0.0) {
        result.best = best;
    }
    Ok(result)
}

/// The deepest level whose rows hold a cell at least `min_bandwidth_hz` wide (level L
/// is fs / 2^(L+1) wide; a triple row L + log2(3) - 1 needs the binary level above it),
/// within 1 ..= `limit`: a kurtogram this deep offers every cell that
/// [`Kurtogram::best_with_min_bandwidth`] may choose, at a fraction of the cost.
pub fn level_for_bandwidth(fs: f64, min_bandwidth_hz: f64, limit: usize) -> usize {
    // deepest level value wide enough: fs / 2^(L+1) >= min (as best_with_min_bandwidth's
    // tolerance has it)
    let d = (fs / (min_bandwidth_hz * (1.0 - 1e-12))).log2() - 1.0;
    let limit = limit.max(1);
    if !d.is_finite() {
        return limit;
    }
    let third = 3f64.log2() - 1.0;
    let binary = d.floor();
    let triple = (d - third).floor() + third;
    // a binary row L needs depth L; a triple row k + log2(3) needs depth k + 2
    let deepest = binary.max(triple);
    (deepest.ceil().max(1.0) as usize).min(limit)
}

/// Kurtosis of a complex band signal about its mean, minus 2 (0 for circular Gaussian).
fn complex_kurtosis(re: &[f64], im: &[f64]) -> f64 {
    let n = re.len().min(im.len());
    if n == 0 {
        return 0.0;
    }
    let (re, im) = (&re[..n], &im[..n]);
    let mr = lane_sum(re) / n as f64;
    let mi = lane_sum(im) / n as f64;
    let power = |a: f64, b: f64| (a - mr) * (a - mr) + (b - mi) * (b - mi);
    // (sum p, sum p^2) in 4 interleaved partial sums (vectorises)
    let (mut s1, mut s2) = ([0.0; 4], [0.0; 4]);
    let (cr, ci) = (re.chunks_exact(4), im.chunks_exact(4));
    let (tail_r, tail_i) = (cr.remainder(), ci.remainder());
    for (a, b) in cr.zip(ci) {
        for u in 0..4 {
            let p = power(a[u], b[u]);
            s1[u] += p;
            s2[u] += p * p;
        }
    }
    for (&a, &b) in tail_r.iter().zip(tail_i) {
        let p = power(a, b);
        s1[0] += p;
        s2[0] += p * p;
    }
    let e2 = s1.iter().sum::<f64>() / n as f64;
    let e4 = s2.iter().sum::<f64>() / n as f64;
    if e2 <= f64::MIN_POSITIVE {
        0.0
    } else {
        e4 / (e2 * e2) - 2.0
    }
}

/// Sum in 4 interleaved partial sums (lets the compiler vectorise the reduction).
fn lane_sum(values: &[f64]) -> f64 {
    let chunks = values.chunks_exact(4);
    let tail: f64 = chunks.remainder().iter().sum();
    let mut acc = [0.0; 4];
    for c in chunks {
        for u in 0..4 {
            acc[u] += c[u];
        }
    }
    acc.iter().sum::<f64>() + tail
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
mod tests;

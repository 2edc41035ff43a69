//! The speed a channel's vibration shows, hop by hop ([`estimate_speed`]: the raw
//! spectrum's shaft harmonics, else the squared envelope's): read on
//! the last [`SPAN_S`] of the channel's samples (its consecutive windows joined; a 1 s
//! window alone resolves 1 Hz and now and then names a harmonic for its neighbour, 10 %
//! off), searched around `nominal_rpm` +- `speed_search_fraction` on every hop (a search
//! narrowed around the last estimate kept the first hop's error: on 4 of 49 CWRU records
//! a 1 s first window locked 10 % low). No estimate before [`SPAN_S`] have arrived: on
//! 1 s the estimate was 10 % off on the first hop of 5 of 49 CWRU records.

use crate::dsp::speed_estimate::{estimate_speed, SpeedEstimateError, SpeedSearch};

/// Seconds of vibration an estimate reads (at least the window).
pub const SPAN_S: f64 = 2.0;

/// The estimate's state for one channel.
#[derive(Debug, Clone)]
pub struct SpeedEstimator {
    nominal: SpeedSearch,
    /// The latest samples, ending at `end_s`.
    history: Vec<f64>,
    end_s: f64,
    fs: f64,
}

impl SpeedEstimator {
    /// Around `nominal_rpm`, +- `fraction` at first.
    pub fn new(nominal_rpm: f64, fraction: f64) -> SpeedEstimator {
        let mut nominal = SpeedSearch::around(nominal_rpm / 60.0);
        nominal.range = fraction;
        SpeedEstimator {
            nominal,
            history: Vec::new(),
            end_s: f64::NAN,
            fs: f64::NAN,
        }
    }

    /// The shaft speed [Hz] of the samples up to `block` (rate `fs`, last sample at
    /// `end_s`); `None` until [`SPAN_S`] (or one block, if longer) have arrived.
    pub fn update(
        &mut self,
        block: &[f64],
        fs: f64,
        end_s: f64,
    ) -> Result<Option<f64>, SpeedEstimateError> {
        self.join(block, fs, end_s);
        if self.history.len() < self.span(block.len(), fs) {
            return Ok(None);
        }
        estimate_speed(&self.history, fs, &self.nominal).map(|e| Some(e.shaft_hz))
    }

    /// Samples an estimate reads: [`SPAN_S`], or the block when longer.
    fn span(&self, block_len: usize, fs: f64) -> usize {
        ((SPAN_S * fs).round() as usize).max(block_len)
    }

    /// Appends the samples of `block` after the history's end when it continues it
    /// (same rate, overlapping or adjacent), else starts over from it; keeps [`SPAN_S`].
    fn join(&mut self, block: &[f64], fs: f64, end_s: f64) {
        let new = ((end_s - self.end_s) * fs).round();
        let continues = fs == self.fs && new >= 0.0 && (new as usize) <= block.len();
        if continues {
            let new = new as usize;
            self.history.extend_from_slice(&block[block.len() - new..]);
        } else {
            self.history = block.to_vec();
        }
        let keep = self.span(block.len(), fs);
        if self.history.len() > keep {
            self.history.drain(..self.history.len() - keep);
        }
        self.end_s = end_s;
        self.fs = fs;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::synthetic::{sum, tone, white_noise};

    #[test]
    fn consecutive_windows_are_joined_and_the_speed_followed() {
        let (fs, shaft) = (12_000.0, 29.93);
        let n = 12_000 * 4;
        let parts: Vec<Vec<f64>> = (1..=6)
            .map(|k| tone(n, fs, k as f64 * shaft, 0.2 / k as f64, 0.1 * k as f64))
            .chain([white_noise(n, 0.3, 3)])
            .collect();
        let refs: Vec<&[f64]> = parts.iter().map(Vec::as_slice).collect();
        let x = sum(&refs);
        let mut e = SpeedEstimator::new(1800.0, 0.15);
        for k in 0..7 {
            // 1 s windows every 0.5 s
            let start = k * 6000;
            let end_s = (start + 11_999) as f64 / fs;
            let hz = e.update(&x[start..start + 12_000], fs, end_s).unwrap();
            // the first two hops have less than 2 s
            if k < 2 {
                assert_eq!(hz, None);
                continue;
            }
            let hz = hz.unwrap();
            assert!((hz / shaft - 1.0).abs() < 1e-3, "hop {k}: {hz}");
            let expect = (12_000 + 6000 * k).min(24_000);
            assert_eq!(e.history.len(), expect, "hop {k}");
        }
        // a gap: starts over from the window
        assert_eq!(e.update(&x[40_000..46_000], fs, 100.0), Ok(None));
        assert_eq!(e.history.len(), 6000);
    }
}

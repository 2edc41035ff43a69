//! The speed a channel's vibration shows, hop by hop ([`estimate_speed`]: the raw
//! spectrum's shaft harmonics, else the squared envelope's): read on the last
//! [`SPAN_S`] of the channel's samples (its consecutive windows joined; a 1 s window
//! alone resolves 1 Hz and now and then names a harmonic for its neighbour, 10 % off),
//! searched around `nominal_rpm` +- `speed_search_fraction` on every hop (a search
//! narrowed around the last estimate alone kept the first hop's error: on 4 of 49 CWRU
//! records a 1 s first window locked 10 % low) and, once the last three estimates agree
//! on a slope (the track moves: [`SpeedEstimator::slope`]), also around the track's
//! prediction with the same relative range (a run-up or a coast-down beyond the
//! nameplate range): the better-supported of the two is kept. While the track moves,
//! only the newest window is read (2 s of a run-up smear the lines over twice the
//! change). No estimate before [`SPAN_S`] have arrived: on 1 s the estimate was 10 % off
//! on the first hop of 5 of 49 CWRU records. [`SpeedEstimator::profile`] gives the
//! window's speed profile: along the track's slope while it moves, else the last
//! estimate held, so a run-up without a tachometer is still analysed in orders.

use crate::dsp::order_tracking::SpeedProfile;
use crate::dsp::speed_estimate::{estimate_speed, SpeedEstimate, SpeedEstimateError, SpeedSearch};

/// Seconds of vibration an estimate reads (at least the window).
pub const SPAN_S: f64 = 2.0;
/// Relative speed change over [`SPAN_S`] beyond which only the newest window is read.
pub const SPAN_CHANGE: f64 = 0.01;

/// The estimate's state for one channel.
#[derive(Debug, Clone)]
pub struct SpeedEstimator {
    nominal: SpeedSearch,
    /// The latest samples, ending at `end_s`.
    history: Vec<f64>,
    end_s: f64,
    fs: f64,
    /// The last three estimates: (centre of the span read [s], speed [Hz]).
    track: Vec<(f64, f64)>,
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
            track: Vec::new(),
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
        if !self.join(block, fs, end_s) {
            self.track.clear();
        }
        if self.history.len() < self.span(block.len(), fs) {
            return Ok(None);
        }
        // the whole span, unless the track moves; the newest window alone when the span
        // has no ridge (the first 2 s of a run-up smear the lines over 4 Hz)
        let window = block.len().min(self.history.len());
        let first = if self.moving() {
            window
        } else {
            self.history.len()
        };
        let (centre_s, e) = match self.estimate_on(first, fs, end_s) {
            Err(_) if first != window => self.estimate_on(window, fs, end_s),
            read => read,
        }?;
        self.track.push((centre_s, e.shaft_hz));
        if self.track.len() > 3 {
            self.track.remove(0);
        }
        Ok(Some(e.shaft_hz))
    }

    /// The estimate on the newest `read` samples of the history (last at `end_s`): around
    /// the nameplate speed and around the track's prediction, the better; with the centre
    /// time of the samples read.
    fn estimate_on(
        &self,
        read: usize,
        fs: f64,
        end_s: f64,
    ) -> Result<(f64, SpeedEstimate), SpeedEstimateError> {
        let signal = &self.history[self.history.len() - read..];
        let centre_s = end_s - 0.5 * (read.max(1) - 1) as f64 / fs;
        let around_nominal = estimate_speed(signal, fs, &self.nominal);
        let around_track = self.predict(centre_s).map(|hz| {
            let mut search = self.nominal.clone();
            search.nominal_hz = hz;
            estimate_speed(signal, fs, &search)
        });
        let best = match around_track {
            Some(tracked) => better(around_nominal, tracked),
            None => around_nominal,
        };
        best.map(|e| (centre_s, e))
    }

    /// The speed profile over [t0_s, t1_s]: linear along the track's slope while it moves
    /// ([`Self::slope`]), else the last estimate held; `None` before the first estimate.
    pub fn profile(&self, t0_s: f64, t1_s: f64) -> Option<SpeedProfile> {
        let &(tb, fb) = self.track.last()?;
        match self.slope() {
            Some(slope) => {
                let at = |t: f64| (fb + slope * (t - tb)).clamp(0.5 * fb, 2.0 * fb);
                SpeedProfile::from_samples(&[t0_s, t1_s], &[at(t0_s), at(t1_s)]).ok()
            }
            None => SpeedProfile::constant(fb).ok(),
        }
    }

    /// The track's slope [Hz/s] when the last three estimates agree that the speed moves:
    /// both steps of the same sign, within a factor 2 of each other, and more than
    /// [`SPAN_CHANGE`] over [`SPAN_S`]. One estimate off (a 1 s window now and then names
    /// a neighbouring harmonic, 10 % off) is no ramp: on constant-speed CWRU records a
    /// slope from two estimates ran the profile 40 % away.
    fn slope(&self) -> Option<f64> {
        let [(t0, f0), (t1, f1), (t2, f2)] = *self.track.as_slice() else {
            return None;
        };
        if !(t1 > t0 && t2 > t1) {
            return None;
        }
        let (a, b) = ((f1 - f0) / (t1 - t0), (f2 - f1) / (t2 - t1));
        let agree = a * b > 0.0 && (a / b).abs() <= 2.0 && (b / a).abs() <= 2.0;
        (agree && (b * SPAN_S / f2).abs() > SPAN_CHANGE).then_some(b)
    }

    /// The track's speed at `t_s` along its slope, if it moves and its prediction lies
    /// off the nameplate search's centre by more than half the search range.
    fn predict(&self, t_s: f64) -> Option<f64> {
        let &(tb, fb) = self.track.last()?;
        let hz = (fb + self.slope()? * (t_s - tb)).max(0.5 * fb);
        ((hz / self.nominal.nominal_hz - 1.0).abs() > 0.5 * self.nominal.range).then_some(hz)
    }

    /// Whether the track moves ([`Self::slope`]).
    fn moving(&self) -> bool {
        self.slope().is_some()
    }

    /// Samples an estimate reads at most: [`SPAN_S`], or the block when longer.
    fn span(&self, block_len: usize, fs: f64) -> usize {
        ((SPAN_S * fs).round() as usize).max(block_len)
    }

    /// Appends the samples of `block` after the history's end when it continues it
    /// (same rate, overlapping or adjacent), else starts over from it; keeps [`SPAN_S`].
    /// Returns whether it continued.
    fn join(&mut self, block: &[f64], fs: f64, end_s: f64) -> bool {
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
        continues
    }
}

/// The better-supported of two estimates: an estimate over none, then more clear
/// harmonics, then the higher mean ln z.
fn better(
    a: Result<SpeedEstimate, SpeedEstimateError>,
    b: Result<SpeedEstimate, SpeedEstimateError>,
) -> Result<SpeedEstimate, SpeedEstimateError> {
    match (a, b) {
        (Ok(x), Ok(y)) => Ok(
            if (y.clear_harmonics, y.score) > (x.clear_harmonics, x.score) {
                y
            } else {
                x
            },
        ),
        (Ok(x), Err(_)) | (Err(_), Ok(x)) => Ok(x),
        (Err(e), Err(_)) => Err(e),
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

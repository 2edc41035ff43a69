//! The rolling analysis window of one vibration channel.
//!
//! Batches arrive with the stamp of their first sample. The window checks that each
//! batch continues the previous one (same rate, stamp where the last batch ended),
//! keeps the newest `window` seconds and says when a hop's worth of new samples is in.
//! Memory is bounded by the window length whatever arrives.
//!
//! A batch the input checks dropped (NaN, bad rate, ...) leaves a hole where it was:
//! after [`RollingWindow::dropped_batch`] the next batch bridges a hole of up to half a
//! window (the samples on both sides are joined) instead of restarting, so that spoiled
//! batches now and then never keep the window from filling.
//!
//! Channels fed by one clock all fill their windows on the same batch: with
//! [`WindowConfig::first_hop_delay`] each channel's first hop (after a start or a restart)
//! waits a fraction of a hop more, so that the hops of many channels are spread over the
//! hop instead of all falling due together (their queueing was most of the hop latency).

use std::collections::VecDeque;
use thiserror::Error;

/// Window and hop lengths, in seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowConfig {
    /// Length of the analysed block [s].
    pub window_s: f64,
    /// Time between two analyses [s].
    pub hop_s: f64,
    /// How far a batch stamp may sit from where the previous batch ended before it
    /// counts as a gap (later) or as a duplicate / out-of-order batch (earlier) [s].
    pub stamp_tolerance_s: f64,
    /// The first hop after a start waits this fraction of a hop more than the window
    /// fill, in [0, 1) (see [`hop_stagger`]).
    pub first_hop_delay: f64,
}

/// The first-hop delay of the `k`-th channel of a monitor, a fraction of a hop in [0, 1):
/// the golden-ratio sequence frac(k / phi), which spreads any number of channels nearly
/// evenly over the hop without knowing how many there will be (0 for the first channel).
pub fn hop_stagger(k: usize) -> f64 {
    const INVERSE_GOLDEN_RATIO: f64 = 0.618_033_988_749_894_8;
    (k as f64 * INVERSE_GOLDEN_RATIO).fract()
}

impl Default for WindowConfig {
    fn default() -> Self {
        WindowConfig {
            window_s: 1.0,
            hop_s: 0.5,
            stamp_tolerance_s: 2e-3,
            first_hop_delay: 0.0,
        }
    }
}

/// Why a batch was not appended.
#[derive(Debug, Error, PartialEq)]
pub enum BatchRejected {
    /// The batch has the stamp of the previous batch.
    #[error("batch repeats the stamp {stamp_s:.6} s of the previous one: duplicate, dropped")]
    Duplicate { stamp_s: f64 },
    /// The batch starts before the previous one ended.
    #[error("batch starts at {stamp_s:.6} s but the previous one ended at {expected_s:.6} s: out of order, dropped")]
    OutOfOrder { stamp_s: f64, expected_s: f64 },
    /// The rate is not finite or not positive.
    #[error("sample rate must be finite and > 0 Hz, got {0}")]
    BadRate(f64),
    /// No samples.
    #[error("empty batch")]
    Empty,
}

/// What appending a batch did besides adding samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Continuity {
    /// The batch continued the stream.
    Continuous,
    /// First batch, or the window was empty.
    Started,
    /// A gap of this many seconds: the window restarted at this batch.
    Gap(f64),
    /// The sample rate changed from this value: the window restarted.
    RateChanged(f64),
    /// A hole of this many seconds where dropped batches were: joined, not restarted.
    Bridged(f64),
}

/// Rolling window of one channel.
#[derive(Debug, Clone)]
pub struct RollingWindow {
    config: WindowConfig,
    rate_hz: f64,
    samples: VecDeque<f64>,
    /// Stamp of the sample after the newest one [s].
    next_stamp_s: Option<f64>,
    /// Stamp of the newest batch's first sample [s].
    last_start_s: Option<f64>,
    since_hop: usize,
    /// No hop was taken since the start or the last restart: the first one waits for
    /// the window plus the first-hop delay.
    first_hop_pending: bool,
    /// A batch was dropped since the last one appended: its hole may be bridged.
    dropped: bool,
}

impl RollingWindow {
    pub fn new(config: WindowConfig) -> Self {
        RollingWindow {
            config,
            rate_hz: 0.0,
            samples: VecDeque::new(),
            next_stamp_s: None,
            last_start_s: None,
            since_hop: 0,
            first_hop_pending: true,
            dropped: false,
        }
    }

    /// The input checks dropped a batch of this stream: the hole it leaves is bridged by
    /// the next batch (up to half a window), not taken as a gap.
    pub fn dropped_batch(&mut self) {
        self.dropped = true;
    }

    /// Sample rate of the current stream [Hz] (0 before the first batch).
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    fn window_len(&self) -> usize {
        ((self.config.window_s * self.rate_hz).round() as usize).max(1)
    }

    fn hop_len(&self) -> usize {
        ((self.config.hop_s * self.rate_hz).round() as usize).max(1)
    }

    /// Forget everything (e.g. after a sensor change).
    pub fn reset(&mut self) {
        self.samples.clear();
        self.next_stamp_s = None;
        self.last_start_s = None;
        self.since_hop = 0;
        self.first_hop_pending = true;
    }

    /// Append a batch whose first sample is at `stamp_s`, sampled at `rate_hz`. The
    /// samples must already be validated (finite, in m/s^2).
    pub fn push(
        &mut self,
        stamp_s: f64,
        rate_hz: f64,
        samples: &[f64],
    ) -> Result<Continuity, BatchRejected> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(BatchRejected::BadRate(rate_hz));
        }
        if samples.is_empty() {
            return Err(BatchRejected::Empty);
        }
        let tol = self.config.stamp_tolerance_s.max(1.5 / rate_hz);
        let continuity = match self.next_stamp_s {
            _ if self.samples.is_empty() => Continuity::Started,
            _ if rate_hz != self.rate_hz => Continuity::RateChanged(self.rate_hz),
            Some(expected) if stamp_s < expected - tol => {
                if self
                    .last_start_s
                    .is_some_and(|s| (stamp_s - s).abs() <= tol)
                {
                    return Err(BatchRejected::Duplicate { stamp_s });
                }
                return Err(BatchRejected::OutOfOrder {
                    stamp_s,
                    expected_s: expected,
                });
            }
            Some(expected) if stamp_s > expected + tol => {
                let hole = stamp_s - expected;
                if self.dropped && hole <= 0.5 * self.config.window_s {
                    Continuity::Bridged(hole)
                } else {
                    Continuity::Gap(hole)
                }
            }
            _ => Continuity::Continuous,
        };
        self.dropped = false;
        if !matches!(continuity, Continuity::Continuous | Continuity::Bridged(_)) {
            self.reset();
        }
        self.rate_hz = rate_hz;
        let cap = self.window_len();
        let keep = samples.len().min(cap);
        let drop = (self.samples.len() + keep).saturating_sub(cap);
        self.samples.drain(..drop);
        self.samples.extend(&samples[samples.len() - keep..]);
        self.since_hop += samples.len();
        self.next_stamp_s = Some(stamp_s + samples.len() as f64 / rate_hz);
        self.last_start_s = Some(stamp_s);
        Ok(continuity)
    }

    /// The window's samples when a full window is in and at least one hop of new
    /// samples arrived since the last call that returned some; then `None` until the
    /// next hop. Returns the stamp of the window's last sample as well.
    pub fn take_if_due(&mut self) -> Option<(f64, Vec<f64>)> {
        let len = self.window_len();
        // before the first hop, since_hop counts every sample since the start
        let due = if self.first_hop_pending {
            let delay = self.config.first_hop_delay.clamp(0.0, 1.0) * self.hop_len() as f64;
            self.since_hop >= len.max(self.hop_len()) + delay.round() as usize
        } else {
            self.since_hop >= self.hop_len()
        };
        if self.samples.len() < len || !due {
            return None;
        }
        // A burst that brought several hops at once is analysed once: hops are shed, not queued.
        self.since_hop = 0;
        self.first_hop_pending = false;
        let end = self.next_stamp_s? - 1.0 / self.rate_hz;
        Some((end, self.samples.iter().copied().collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg() -> WindowConfig {
        WindowConfig {
            window_s: 1.0,
            hop_s: 0.5,
            stamp_tolerance_s: 1e-3,
            first_hop_delay: 0.0,
        }
    }

    /// Stamps (of the last sample) of the hops taken from `secs` of 0.1 s batches at 1 kHz.
    fn hop_stamps(w: &mut RollingWindow, secs: usize) -> Vec<f64> {
        let mut stamps = Vec::new();
        for i in 0..secs * 10 {
            w.push(i as f64 * 0.1, 1000.0, &[1.0; 100]).unwrap();
            stamps.extend(w.take_if_due().map(|(end, _)| (end * 10.0).round() / 10.0));
        }
        stamps
    }

    #[test]
    fn the_first_hop_delay_shifts_every_hop_and_comes_back_after_a_restart() {
        let plain = hop_stamps(&mut RollingWindow::new(cfg()), 3);
        assert_eq!(plain, vec![1.0, 1.5, 2.0, 2.5, 3.0]);
        let delayed_cfg = WindowConfig {
            first_hop_delay: 0.6,
            ..cfg()
        };
        let mut w = RollingWindow::new(delayed_cfg);
        // 0.6 of a 0.5 s hop: 0.3 s later, every hop
        assert_eq!(hop_stamps(&mut w, 3), vec![1.3, 1.8, 2.3, 2.8]);
        w.reset();
        assert_eq!(hop_stamps(&mut w, 2), vec![1.3, 1.8]);
    }

    #[test]
    fn the_stagger_spreads_channels_over_the_hop() {
        assert_eq!(hop_stagger(0), 0.0);
        let mut delays: Vec<f64> = (0..32).map(hop_stagger).collect();
        assert!(delays.iter().all(|d| (0.0..1.0).contains(d)));
        delays.sort_by(f64::total_cmp);
        // of 32 channels, no tenth of the hop holds more than 5 first hops
        for tenth in 0..10 {
            let lo = tenth as f64 / 10.0;
            let n = delays
                .iter()
                .filter(|d| (lo..lo + 0.1).contains(*d))
                .count();
            assert!((2..=5).contains(&n), "{n} delays in [{lo}, {lo}+0.1)");
        }
    }

    #[test]
    fn continuous_batches_fill_then_hop() {
        let mut w = RollingWindow::new(cfg());
        let batch = vec![1.0; 100];
        assert_eq!(w.push(0.0, 1000.0, &batch), Ok(Continuity::Started));
        let mut taken = 0;
        for i in 1..30 {
            assert_eq!(
                w.push(i as f64 * 0.1, 1000.0, &batch),
                Ok(Continuity::Continuous)
            );
            if let Some((_, s)) = w.take_if_due() {
                assert_eq!(s.len(), 1000);
                taken += 1;
            }
        }
        // 3 s of data: first window full at 1 s, then a hop every 0.5 s.
        assert_eq!(taken, 5);
    }

    #[test]
    fn gaps_rate_changes_and_duplicates() {
        let mut w = RollingWindow::new(cfg());
        w.push(0.0, 1000.0, &[0.0; 100]).unwrap();
        assert_eq!(
            w.push(0.0, 1000.0, &[0.0; 100]),
            Err(BatchRejected::Duplicate { stamp_s: 0.0 })
        );
        assert!(matches!(
            w.push(0.05, 1000.0, &[0.0; 100]),
            Err(BatchRejected::OutOfOrder { .. })
        ));
        assert!(matches!(
            w.push(0.1, 1000.0, &[0.0; 100]),
            Ok(Continuity::Continuous)
        ));
        match w.push(0.5, 1000.0, &[0.0; 100]) {
            Ok(Continuity::Gap(g)) => assert!((g - 0.3).abs() < 1e-9),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            w.push(0.6, 2000.0, &[0.0; 100]),
            Ok(Continuity::RateChanged(1000.0))
        );
        assert_eq!(w.push(0.65, 2000.0, &[]), Err(BatchRejected::Empty));
        assert!(w.push(0.65, f64::NAN, &[1.0]).is_err());
    }

    #[test]
    fn the_hole_of_a_dropped_batch_is_bridged_once() {
        let mut w = RollingWindow::new(cfg());
        for i in 0..8 {
            w.push(i as f64 * 0.1, 1000.0, &[1.0; 100]).unwrap();
        }
        // batch 8 dropped by the checks: 9 joins the window
        w.dropped_batch();
        match w.push(0.9, 1000.0, &[1.0; 100]) {
            Ok(Continuity::Bridged(h)) => assert!((h - 0.1).abs() < 1e-9),
            other => panic!("{other:?}"),
        }
        assert_eq!(w.samples.len(), 900);
        assert!(w.push(1.0, 1000.0, &[1.0; 100]).is_ok());
        assert!(
            w.take_if_due().is_some(),
            "the window filled across the hole"
        );
        // a hole with no dropped batch, or longer than half a window, is a gap
        assert!(matches!(
            w.push(1.2, 1000.0, &[1.0; 100]),
            Ok(Continuity::Gap(_))
        ));
        w.dropped_batch();
        assert!(matches!(
            w.push(2.0, 1000.0, &[1.0; 100]),
            Ok(Continuity::Gap(_))
        ));
    }

    #[test]
    fn memory_is_bounded_by_the_window() {
        let mut w = RollingWindow::new(cfg());
        w.push(0.0, 1000.0, &vec![0.0; 50_000]).unwrap();
        assert_eq!(w.samples.len(), 1000);
        assert!(w.take_if_due().is_some());
        assert!(
            w.take_if_due().is_none(),
            "a burst is analysed once, not queued"
        );
    }
}

//! A channel's long block: its newest `block_s` seconds of one steady speed, diagnosed
//! the way `bearing diagnose` diagnoses a record (the same call, the same settings),
//! every `interval_s` of new samples.
//!
//! Why a second, longer block beside the hop's window: a stationary outer race on a stiff
//! rig strikes so regularly that inside one 1 s window its harmonics are discrete tones;
//! the cepstral pre-whitening of each window removes them, and an average of what is
//! left keeps nothing (dev set 144 and 246: `OuterRace seen only before pre-whitening`).
//! Over 10 s the slip jitter spreads the lines, the pre-whitened paths keep them, and
//! `bearing diagnose` names the fault. Diagnosing the long block with the same call makes
//! the monitor's verdict on a stationary signal converge to diagnose's verdict on the
//! same signal by construction; the hop windows stay for the levels, the spectra, the
//! speed and the first seconds.
//!
//! The block holds one steady speed only: a hop whose speed departs from the block's mean
//! by more than `max_speed_change`, or one analysed in orders (the speed varies within it),
//! restarts it, as does a restart of the channel's window (gap, rate change) or of its
//! evidence (speed or load jump). Until it is full it is diagnosed each time its length has
//! doubled since the last diagnosis (first at `min_s`), so that a verdict comes early.
//! Memory: at most `block_s` x rate samples (f64) per channel.

use std::collections::VecDeque;

/// Lengths and limits of a long block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongBlockConfig {
    /// Longest block [s]; 0 disables the long block.
    pub block_s: f64,
    /// New samples between two diagnoses of a full block [s].
    pub interval_s: f64,
    /// Shortest block diagnosed [s].
    pub min_s: f64,
    /// Relative departure of a hop's speed from the block's mean that restarts it.
    pub max_speed_change: f64,
}

impl Default for LongBlockConfig {
    fn default() -> Self {
        LongBlockConfig {
            block_s: 10.0,
            interval_s: 10.0,
            min_s: 2.0,
            max_speed_change: 0.02,
        }
    }
}

/// A block due for diagnosis: its samples (m/s^2), rate, mean shaft speed and the
/// block's generation (a result of an older generation is stale: the block restarted).
#[derive(Debug, Clone, PartialEq)]
pub struct LongBlockJob {
    pub generation: u64,
    pub samples: Vec<f64>,
    pub fs: f64,
    pub shaft_hz: f64,
    /// Stamp of the block's last sample [s].
    pub end_s: f64,
}

/// The long block of one channel.
#[derive(Debug, Clone)]
pub struct LongBlock {
    config: LongBlockConfig,
    rate_hz: f64,
    samples: VecDeque<f64>,
    /// Samples appended since the last job.
    since_job: usize,
    /// The block's length at the last job (0: none since the restart).
    len_at_job: usize,
    speed_sum_hz: f64,
    speed_hops: u32,
    generation: u64,
    /// The last job was refused (a full queue): the next hop offers the block again.
    retry: bool,
}

impl LongBlock {
    pub fn new(config: LongBlockConfig) -> Self {
        LongBlock {
            config,
            rate_hz: 0.0,
            samples: VecDeque::new(),
            since_job: 0,
            len_at_job: 0,
            speed_sum_hz: 0.0,
            speed_hops: 0,
            generation: 0,
            retry: false,
        }
    }

    /// The current generation: it changes at every restart.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The block's length [s].
    pub fn len_s(&self) -> f64 {
        if self.rate_hz > 0.0 {
            self.samples.len() as f64 / self.rate_hz
        } else {
            0.0
        }
    }

    /// Forgets the samples and the speed; results of the old generation are stale.
    pub fn restart(&mut self) {
        self.samples.clear();
        self.since_job = 0;
        self.len_at_job = 0;
        self.speed_sum_hz = 0.0;
        self.speed_hops = 0;
        self.generation += 1;
        self.retry = false;
    }

    /// The job of the last hop was not taken (a full queue): the next hop offers it again.
    pub fn refused(&mut self) {
        self.retry = true;
    }

    fn capacity(&self) -> usize {
        (self.config.block_s * self.rate_hz).round() as usize
    }

    /// Appends validated samples (m/s^2) at `rate_hz`; a new rate restarts the block.
    pub fn push(&mut self, rate_hz: f64, samples: &[f64]) {
        if self.config.block_s <= 0.0 || !(rate_hz.is_finite() && rate_hz > 0.0) {
            return;
        }
        if rate_hz != self.rate_hz {
            self.restart();
            self.rate_hz = rate_hz;
        }
        let cap = self.capacity().max(1);
        let keep = samples.len().min(cap);
        let drop = (self.samples.len() + keep).saturating_sub(cap);
        self.samples.drain(..drop);
        self.samples.extend(&samples[samples.len() - keep..]);
        self.since_job += samples.len();
    }

    /// A hop ending at `end_s` was analysed at `shaft_hz` (`order_tracked`: its speed
    /// varied within it). Restarts the block when the speed is not the block's; returns
    /// the block when a diagnosis is due.
    pub fn hop(&mut self, end_s: f64, shaft_hz: f64, order_tracked: bool) -> Option<LongBlockJob> {
        if self.config.block_s <= 0.0 {
            return None;
        }
        if order_tracked || !(shaft_hz.is_finite() && shaft_hz > 0.0) {
            self.restart();
            return None;
        }
        if self.speed_hops > 0 {
            let mean = self.speed_sum_hz / f64::from(self.speed_hops);
            if (shaft_hz / mean - 1.0).abs() > self.config.max_speed_change {
                self.restart();
            }
        }
        self.speed_sum_hz += shaft_hz;
        self.speed_hops += 1;
        let len = self.samples.len();
        let min_len = (self.config.min_s * self.rate_hz).round() as usize;
        let interval = (self.config.interval_s * self.rate_hz).round() as usize;
        let full = len >= self.capacity();
        let due = if self.retry {
            true
        } else if self.len_at_job == 0 {
            len >= min_len
        } else if full {
            self.since_job >= interval.max(1)
        } else {
            len >= 2 * self.len_at_job || self.since_job >= interval.max(1)
        };
        if !due || len < 2 {
            return None;
        }
        self.since_job = 0;
        self.len_at_job = len;
        self.retry = false;
        Some(LongBlockJob {
            generation: self.generation,
            samples: self.samples.iter().copied().collect(),
            fs: self.rate_hz,
            shaft_hz: self.speed_sum_hz / f64::from(self.speed_hops),
            end_s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `secs` of 0.1 s batches at 1 kHz with a hop every 0.5 s at `speed(t)`: the block
    /// lengths [s] of the jobs, and their times.
    fn jobs(b: &mut LongBlock, secs: f64, speed: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut t = 0.0;
        for k in 0..(secs * 10.0).round() as usize {
            b.push(1000.0, &[1.0; 100]);
            t = (k + 1) as f64 * 0.1;
            if (k + 1) % 5 == 0 {
                if let Some(job) = b.hop(t, speed(t), false) {
                    out.push(((job.samples.len() as f64 / 1000.0), t));
                }
            }
        }
        let _ = t;
        out
    }

    #[test]
    fn a_growing_block_is_diagnosed_at_each_doubling_then_every_interval() {
        let mut b = LongBlock::new(LongBlockConfig::default());
        let got = jobs(&mut b, 30.0, |_| 30.0);
        let lengths: Vec<f64> = got.iter().map(|j| j.0).collect();
        let times: Vec<f64> = got.iter().map(|j| (j.1 * 10.0).round() / 10.0).collect();
        // 2, 4, 8 s (doublings), then 10 s blocks every 10 s of new samples
        assert_eq!(lengths, vec![2.0, 4.0, 8.0, 10.0, 10.0]);
        assert_eq!(times, vec![2.0, 4.0, 8.0, 18.0, 28.0]);
    }

    #[test]
    fn a_speed_change_or_an_order_tracked_hop_restarts_the_block() {
        let mut b = LongBlock::new(LongBlockConfig::default());
        let before = jobs(&mut b, 5.0, |_| 30.0);
        assert_eq!(before.len(), 2);
        let g = b.generation();
        // 3 % faster: the block starts again and waits for 2 s of the new speed
        let after = jobs(&mut b, 5.0, |_| 30.9);
        assert!(b.generation() > g);
        assert_eq!(after[0].0, 2.0, "{after:?}");
        let job = b.hop(10.0, 30.9, true);
        assert!(job.is_none());
        assert_eq!(b.len_s(), 0.0);
        // within 2 %: one block, and its speed is the mean of the hops'
        let mut b = LongBlock::new(LongBlockConfig::default());
        let mut speeds = Vec::new();
        for k in 0..40 {
            b.push(1000.0, &[0.0; 100]);
            if k % 5 == 4 {
                let hz = 30.0 + 0.1 * (k % 3) as f64;
                speeds.push(hz);
                if let Some(job) = b.hop(k as f64 * 0.1, hz, false) {
                    let mean = speeds.iter().sum::<f64>() / speeds.len() as f64;
                    assert!((job.shaft_hz - mean).abs() < 1e-12);
                }
            }
        }
        assert_eq!(b.len_s(), 4.0);
    }

    #[test]
    fn memory_is_bounded_and_a_rate_change_restarts() {
        let mut b = LongBlock::new(LongBlockConfig::default());
        b.push(1000.0, &vec![0.0; 50_000]);
        assert_eq!(b.len_s(), 10.0);
        let g = b.generation();
        b.push(2000.0, &[0.0; 100]);
        assert!(b.generation() > g);
        assert_eq!(b.len_s(), 0.05);
        let mut off = LongBlock::new(LongBlockConfig {
            block_s: 0.0,
            ..LongBlockConfig::default()
        });
        off.push(1000.0, &[0.0; 5000]);
        assert!(off.hop(5.0, 30.0, false).is_none());
    }
}

//! The measured shaft speed over the last seconds, as the monitor keeps it: accepted
//! speed samples with their stamps (ShaftSpeed, JointState: interpolated between them),
//! or tachometer pulse times (converted as `tachorpm` does, with
//! [`crate::dsp::order_tracking::profile_from_pulses`]), and the latest value (a speed
//! without a stamp, std_msgs/Float64, is held until the next). The speed profile of an
//! analysis window ([`SpeedTrack::profile`]) comes from the samples or pulses around it;
//! without any near it, from the latest value, held.

use std::collections::VecDeque;

use crate::dsp::order_tracking::{profile_from_pulses, SpeedProfile};

/// Seconds of samples or pulses kept before the newest (a window plus this margin must
/// fit: windows are at most 60 s).
const KEEP_S: f64 = 65.0;
/// Samples or pulses this far outside a window still shape its profile [s]; when none is
/// within it the track's clock is not the vibration's and the latest speed is held.
const NEAR_S: f64 = 2.0;
/// Most samples or pulses kept (a 100 Hz speed topic or a 60-tooth wheel at 3600 r/min
/// over KEEP_S stays far below).
const MAX_POINTS: usize = 100_000;

/// Why a window has no usable speed profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoProfile {
    /// No speed arrived yet.
    Missing,
    /// The shaft is stopped (0 r/min at or around the window): the analysis pauses.
    Stopped,
}

/// Stamped speed samples or tachometer pulses, and the latest speed.
#[derive(Debug, Clone, Default)]
pub struct SpeedTrack {
    /// (stamp [s], speed [Hz]) in stamp order.
    samples: VecDeque<(f64, f64)>,
    /// Absolute pulse times [s], increasing.
    pulses: VecDeque<f64>,
    pulses_per_rev: u32,
    /// The latest accepted speed [r/min].
    latest_rpm: Option<f64>,
}

impl SpeedTrack {
    /// An accepted speed `rpm` measured at `stamp_s` (`None`: no stamp, held until the
    /// next). A sample stamped before the newest one is taken as the latest value only.
    pub fn push_sample(&mut self, stamp_s: Option<f64>, rpm: f64) {
        self.latest_rpm = Some(rpm);
        let Some(t) = stamp_s.filter(|t| t.is_finite()) else {
            return;
        };
        if self.samples.back().is_some_and(|&(last, _)| t <= last) {
            return;
        }
        self.samples.push_back((t, rpm / 60.0));
        while self.samples.len() > MAX_POINTS
            || self.samples.front().is_some_and(|&(t0, _)| t - t0 > KEEP_S)
        {
            self.samples.pop_front();
        }
    }

    /// Tachometer pulses at absolute times `times_s` (increasing; earlier than the
    /// newest kept pulse: ignored), `pulses_per_rev` per turn (a change restarts the
    /// pulse train). Returns the speed of the newest pulse intervals [r/min] (the median
    /// of the last few), if there are two pulses.
    pub fn push_pulses(&mut self, times_s: &[f64], pulses_per_rev: u32) -> Option<f64> {
        if pulses_per_rev != self.pulses_per_rev {
            self.pulses.clear();
            self.pulses_per_rev = pulses_per_rev;
        }
        for &t in times_s.iter().filter(|t| t.is_finite()) {
            if self.pulses.back().is_none_or(|&last| t > last) {
                self.pulses.push_back(t);
            }
        }
        let newest = *self.pulses.back()?;
        while self.pulses.len() > MAX_POINTS
            || self.pulses.front().is_some_and(|&t0| newest - t0 > KEEP_S)
        {
            self.pulses.pop_front();
        }
        let n = self.pulses.len();
        let mut intervals: Vec<f64> = (n.saturating_sub(6).max(1)..n)
            .map(|i| self.pulses[i] - self.pulses[i - 1])
            .collect();
        if intervals.is_empty() || pulses_per_rev == 0 {
            return None;
        }
        intervals.sort_by(f64::total_cmp);
        let median = intervals[intervals.len() / 2];
        Some(60.0 / (f64::from(pulses_per_rev) * median))
    }

    /// The latest accepted speed [r/min].
    pub fn latest_rpm(&self) -> Option<f64> {
        self.latest_rpm
    }

    /// The speed profile over the window [t0_s, t1_s] (data time): from the pulses or the
    /// stamped samples within [`NEAR_S`] of it, else the latest speed held.
    pub fn profile(&self, t0_s: f64, t1_s: f64) -> Result<SpeedProfile, NoProfile> {
        let latest = self.latest_rpm.ok_or(NoProfile::Missing)?;
        let near = |t: f64| t >= t0_s - NEAR_S && t <= t1_s + NEAR_S;
        if self.pulses_per_rev > 0 {
            let pulses: Vec<f64> = self.pulses.iter().copied().filter(|&t| near(t)).collect();
            if let Ok(p) = profile_from_pulses(&pulses, self.pulses_per_rev) {
                let (mut times, mut hz) = (p.times_s().to_vec(), p.samples_hz().to_vec());
                extrapolate(&mut times, &mut hz, t0_s, t1_s);
                return SpeedProfile::from_samples(&times, &hz).or(Ok(p));
            }
        }
        let (mut times, mut hz): (Vec<f64>, Vec<f64>) = self
            .samples
            .iter()
            .copied()
            .filter(|&(t, _)| near(t))
            .unzip();
        if !times.is_empty() {
            if hz.iter().any(|&f| f <= 0.0) {
                return Err(NoProfile::Stopped);
            }
            extrapolate(&mut times, &mut hz, t0_s, t1_s);
            if let Ok(p) = SpeedProfile::from_samples(&times, &hz) {
                return Ok(p);
            }
        }
        if latest > 0.0 {
            SpeedProfile::constant(latest / 60.0).map_err(|_| NoProfile::Stopped)
        } else {
            Err(NoProfile::Stopped)
        }
    }
}

/// Extends the speed samples `times`/`hz` (increasing, at least one) linearly to cover
/// [t0, t1]: the newest samples lag the window's end (a speed sent before its batch, a
/// pulse interval's midpoint), and a held value there would bias a ramp's mean. The slope
/// is that of the last (first) few samples; the extension stays within half to twice the
/// end value.
fn extrapolate(times: &mut Vec<f64>, hz: &mut Vec<f64>, t0: f64, t1: f64) {
    const SPAN: usize = 4;
    let n = times.len();
    if n < 2 {
        return;
    }
    let slope = |t: &[f64], f: &[f64], i: usize, j: usize| (f[j] - f[i]) / (t[j] - t[i]);
    let last = n - 1;
    let (late, early) = (
        slope(times, hz, last.saturating_sub(SPAN), last),
        slope(times, hz, 0, SPAN.min(last)),
    );
    if times[last] < t1 {
        let f = hz[last] + late * (t1 - times[last]);
        times.push(t1);
        hz.push(f.clamp(0.5 * hz[last], 2.0 * hz[last]));
    }
    if times[0] > t0 {
        let f = hz[0] - early * (times[0] - t0);
        times.insert(0, t0);
        hz.insert(0, f.clamp(0.5 * hz[0], 2.0 * hz[0]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamped_samples_are_interpolated_and_unstamped_ones_held() {
        let mut track = SpeedTrack::default();
        assert_eq!(track.profile(0.0, 1.0), Err(NoProfile::Missing));
        for k in 0..=20 {
            let t = 100.0 + 0.1 * k as f64;
            track.push_sample(Some(t), 600.0 + 120.0 * (t - 100.0));
        }
        let p = track.profile(100.5, 101.5).unwrap();
        // 600 r/min + 120 r/min/s: 11 Hz at 100.5 s, 12 at 101, 13 at 101.5
        assert!((p.shaft_hz_at(101.0) * 60.0 - 720.0).abs() < 1e-9);
        assert!((p.shaft_hz_at(101.05) * 60.0 - 726.0).abs() < 1e-9);
        assert!((p.variation(100.5, 101.5) - 2.0 / 12.0).abs() < 1e-9);
        // a window far from every stamp (another clock): the latest speed, held
        let far = track.profile(5000.0, 5001.0).unwrap();
        assert_eq!(far.shaft_hz_at(5000.5) * 60.0, 840.0);
        let mut held = SpeedTrack::default();
        held.push_sample(None, 1797.0);
        assert_eq!(held.profile(0.0, 1.0).unwrap().variation(0.0, 1.0), 0.0);
        held.push_sample(None, 0.0);
        assert_eq!(held.profile(0.0, 1.0), Err(NoProfile::Stopped));
    }

    #[test]
    fn pulses_give_the_speed_and_its_profile() {
        let mut track = SpeedTrack::default();
        // 30 Hz, 2 pulses per turn, in messages of 0.1 s
        let mut rpm = None;
        for m in 0..30 {
            let times: Vec<f64> = (0..6)
                .map(|i| 50.0 + 0.1 * m as f64 + i as f64 / 60.0)
                .collect();
            rpm = track.push_pulses(&times, 2);
        }
        assert!((rpm.unwrap() - 1800.0).abs() < 1e-6);
        track.push_sample(None, 1800.0);
        let p = track.profile(51.0, 52.0).unwrap();
        assert!((p.mean_hz(51.0, 52.0) - 30.0).abs() < 1e-9);
        // a change of pulses per turn restarts the train
        assert!(track.push_pulses(&[60.0], 1).is_none());
    }
}

//! A shaft speed profile: speed samples over time, linearly interpolated between them
//! (held beyond the first and last), and the shaft angle as its exact integral.

use super::OrderTrackingError;

/// Shaft speed against time, and the angle it turns through.
///
/// Speed [Hz = rev/s] is linear between the samples and constant outside them; the
/// angle [rev] is its integral from the first sample (angle 0 at `times_s[0]`), so it is
/// piecewise quadratic and strictly increasing while the speed is > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedProfile {
    times_s: Vec<f64>,
    shaft_hz: Vec<f64>,
    /// Angle at each sample time [rev].
    angle_rev: Vec<f64>,
}

impl SpeedProfile {
    /// A profile through the samples (`times_s` strictly increasing, speeds finite and
    /// > 0). One sample is a constant speed.
    pub fn from_samples(
        times_s: &[f64],
        shaft_hz: &[f64],
    ) -> Result<SpeedProfile, OrderTrackingError> {
        if times_s.is_empty() || times_s.len() != shaft_hz.len() {
            return Err(OrderTrackingError::BadProfile(format!(
                "{} times and {} speeds: need the same number, at least one",
                times_s.len(),
                shaft_hz.len()
            )));
        }
        if let Some(i) = times_s.iter().position(|t| !t.is_finite()) {
            return Err(OrderTrackingError::BadProfile(format!(
                "time {i} is not finite"
            )));
        }
        if let Some(i) = times_s.windows(2).position(|w| w[1] <= w[0]) {
            return Err(OrderTrackingError::BadProfile(format!(
                "times must increase strictly: {} then {}",
                times_s[i],
                times_s[i + 1]
            )));
        }
        if let Some(&f) = shaft_hz.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
            return Err(OrderTrackingError::BadProfile(format!(
                "speeds must be finite and > 0 Hz, got {f}"
            )));
        }
        let mut angle_rev = Vec::with_capacity(times_s.len());
        let mut angle = 0.0;
        angle_rev.push(angle);
        for i in 1..times_s.len() {
            angle += 0.5 * (shaft_hz[i - 1] + shaft_hz[i]) * (times_s[i] - times_s[i - 1]);
            angle_rev.push(angle);
        }
        Ok(SpeedProfile {
            times_s: times_s.to_vec(),
            shaft_hz: shaft_hz.to_vec(),
            angle_rev,
        })
    }

    /// A constant speed `shaft_hz` (angle 0 at t = 0).
    pub fn constant(shaft_hz: f64) -> Result<SpeedProfile, OrderTrackingError> {
        SpeedProfile::from_samples(&[0.0], &[shaft_hz])
    }

    /// The sample times [s].
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// The sampled speeds [Hz].
    pub fn samples_hz(&self) -> &[f64] {
        &self.shaft_hz
    }

    /// Index of the segment holding `t`: the last sample at or before it (0 before the first).
    fn segment(&self, t: f64) -> usize {
        self.times_s.partition_point(|&s| s <= t).saturating_sub(1)
    }

    /// Speed at `t` [Hz]: linear between samples, held outside.
    pub fn shaft_hz_at(&self, t: f64) -> f64 {
        let i = self.segment(t);
        match (self.times_s.get(i + 1), t >= self.times_s[i]) {
            (Some(&t1), true) => {
                let u = (t - self.times_s[i]) / (t1 - self.times_s[i]);
                self.shaft_hz[i] + u * (self.shaft_hz[i + 1] - self.shaft_hz[i])
            }
            _ => self.shaft_hz[i],
        }
    }

    /// Shaft angle at `t` [rev], 0 at the first sample time.
    pub fn angle_rev_at(&self, t: f64) -> f64 {
        let i = self.segment(t);
        let dt = t - self.times_s[i];
        if dt < 0.0 || i + 1 == self.times_s.len() {
            return self.angle_rev[i] + self.shaft_hz[i] * dt;
        }
        let slope =
            (self.shaft_hz[i + 1] - self.shaft_hz[i]) / (self.times_s[i + 1] - self.times_s[i]);
        self.angle_rev[i] + self.shaft_hz[i] * dt + 0.5 * slope * dt * dt
    }

    /// The time at which the shaft reaches `angle_rev` (inverse of [`Self::angle_rev_at`]).
    pub fn time_at_angle(&self, angle_rev: f64) -> f64 {
        let i = self
            .angle_rev
            .partition_point(|&a| a <= angle_rev)
            .saturating_sub(1);
        self.time_at_angle_in_segment(angle_rev, i)
    }

    /// [`Self::time_at_angle`] for angles read in increasing order: `cursor` (start at 0)
    /// is the profile segment of the previous angle and only moves forward.
    pub fn time_at_increasing_angle(&self, angle_rev: f64, cursor: &mut usize) -> f64 {
        while self
            .angle_rev
            .get(*cursor + 1)
            .is_some_and(|&a| a <= angle_rev)
        {
            *cursor += 1;
        }
        self.time_at_angle_in_segment(angle_rev, *cursor)
    }

    /// The time at `angle_rev` within segment `i` (from sample i; before the first or
    /// after the last sample, at that sample's speed).
    fn time_at_angle_in_segment(&self, angle_rev: f64, i: usize) -> f64 {
        let da = angle_rev - self.angle_rev[i];
        let (t0, f0) = (self.times_s[i], self.shaft_hz[i]);
        if da < 0.0 || i + 1 == self.times_s.len() {
            return t0 + da / f0;
        }
        let slope = (self.shaft_hz[i + 1] - f0) / (self.times_s[i + 1] - t0);
        // 0.5 slope dt^2 + f0 dt - da = 0, in the form without cancellation
        let disc = (f0 * f0 + 2.0 * slope * da).max(0.0);
        t0 + 2.0 * da / (f0 + disc.sqrt())
    }

    /// Mean speed over [t0, t1] [Hz] (turns / time; the speed at t0 when t1 <= t0).
    pub fn mean_hz(&self, t0: f64, t1: f64) -> f64 {
        if t1 > t0 {
            (self.angle_rev_at(t1) - self.angle_rev_at(t0)) / (t1 - t0)
        } else {
            self.shaft_hz_at(t0)
        }
    }

    /// Lowest and highest speed over [t0, t1] [Hz] (the extremes are at the ends or at samples).
    pub fn range_hz(&self, t0: f64, t1: f64) -> (f64, f64) {
        let inside = self
            .times_s
            .iter()
            .zip(&self.shaft_hz)
            .filter(|(t, _)| **t > t0 && **t < t1)
            .map(|(_, f)| *f);
        let ends = [self.shaft_hz_at(t0), self.shaft_hz_at(t1)];
        ends.into_iter()
            .chain(inside)
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), f| {
                (lo.min(f), hi.max(f))
            })
    }

    /// (max - min) / mean of the speed over [t0, t1]: the fraction by which it varies
    /// within a window (0 for a constant speed).
    pub fn variation(&self, t0: f64, t1: f64) -> f64 {
        let (lo, hi) = self.range_hz(t0, t1);
        (hi - lo) / self.mean_hz(t0, t1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_linear_ramp_integrates_to_a_parabola() {
        // 10 Hz -> 30 Hz over 10 s: angle = 10 t + t^2
        let p = SpeedProfile::from_samples(&[0.0, 10.0], &[10.0, 30.0]).unwrap();
        for t in [0.0, 1.0, 2.5, 7.0, 10.0] {
            assert!(
                (p.angle_rev_at(t) - (10.0 * t + t * t)).abs() < 1e-12,
                "{t}"
            );
            assert!((p.time_at_angle(10.0 * t + t * t) - t).abs() < 1e-12, "{t}");
        }
        assert!((p.shaft_hz_at(5.0) - 20.0).abs() < 1e-12);
        // held beyond the samples
        assert_eq!(p.shaft_hz_at(12.0), 30.0);
        assert!((p.angle_rev_at(11.0) - 200.0 - 30.0).abs() < 1e-9);
        assert!((p.mean_hz(2.0, 4.0) - 16.0).abs() < 1e-12);
        assert!((p.variation(2.0, 4.0) - 4.0 / 16.0).abs() < 1e-12);
    }

    #[test]
    fn bad_profiles_are_errors() {
        assert!(SpeedProfile::from_samples(&[], &[]).is_err());
        assert!(SpeedProfile::from_samples(&[0.0, 1.0], &[1.0]).is_err());
        assert!(SpeedProfile::from_samples(&[0.0, 0.0], &[1.0, 2.0]).is_err());
        assert!(SpeedProfile::from_samples(&[0.0, 1.0], &[1.0, 0.0]).is_err());
        assert!(SpeedProfile::from_samples(&[0.0, f64::NAN], &[1.0, 1.0]).is_err());
        assert!(SpeedProfile::constant(f64::INFINITY).is_err());
    }

    proptest! {
        #[test]
        fn time_at_angle_inverts_angle_at(
            speeds in prop::collection::vec(0.5f64..100.0, 1..20),
            t in -2.0f64..30.0,
        ) {
            let times: Vec<f64> = (0..speeds.len()).map(|i| 1.3 * i as f64).collect();
            let p = SpeedProfile::from_samples(&times, &speeds).unwrap();
            let a = p.angle_rev_at(t);
            prop_assert!((p.time_at_angle(a) - t).abs() < 1e-9 * (1.0 + t.abs()));
            // angle increases with time
            prop_assert!(p.angle_rev_at(t + 1e-3) > a);
            let (lo, hi) = p.range_hz(t, t + 3.0);
            let mean = p.mean_hz(t, t + 3.0);
            prop_assert!(lo <= mean * (1.0 + 1e-12) && mean <= hi * (1.0 + 1e-12));
        }

        #[test]
        fn increasing_angles_read_with_a_cursor_give_the_same_times(
            speeds in prop::collection::vec(0.5f64..100.0, 1..20),
            start in -5.0f64..40.0,
            step in 0.01f64..3.0,
        ) {
            let times: Vec<f64> = (0..speeds.len()).map(|i| 1.3 * i as f64).collect();
            let p = SpeedProfile::from_samples(&times, &speeds).unwrap();
            let mut cursor = 0;
            for k in 0..200 {
                let a = start + k as f64 * step;
                prop_assert_eq!(p.time_at_increasing_angle(a, &mut cursor), p.time_at_angle(a));
            }
        }
    }
}

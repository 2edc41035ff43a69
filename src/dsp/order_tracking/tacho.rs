//! Speed from tachometer pulse times (as MATLAB's `tachorpm`): one speed sample per
//! pulse interval, at its midpoint, after repairing the two usual faults of a pulse
//! train: a missed pulse (an interval about twice the local median: split) and a
//! spurious one (an interval well below the median: the pulse is dropped).

use super::{OrderTrackingError, SpeedProfile};

/// Intervals either side that form the local median an interval is judged against.
const MEDIAN_HALF_WINDOW: usize = 4;
/// An interval shorter than this fraction of the local median comes from a spurious pulse.
const SPURIOUS_BELOW: f64 = 0.6;
/// An interval within this fraction of a whole multiple m >= 2 of the median hides m - 1
/// missed pulses.
const MISSED_TOLERANCE: f64 = 0.2;

/// The pulse times after repair: spurious pulses dropped, missed ones put back at
/// equal spacing. Returns the cleaned times and how many pulses were dropped and added.
pub fn clean_pulses(times_s: &[f64]) -> (Vec<f64>, usize, usize) {
    let (mut dropped, mut added) = (0, 0);
    let mut kept: Vec<f64> = Vec::with_capacity(times_s.len());
    let intervals: Vec<f64> = times_s.windows(2).map(|w| w[1] - w[0]).collect();
    let median_at = |i: usize| {
        let lo = i.saturating_sub(MEDIAN_HALF_WINDOW);
        let hi = (i + MEDIAN_HALF_WINDOW + 1).min(intervals.len());
        let mut w: Vec<f64> = intervals[lo..hi].to_vec();
        w.sort_by(f64::total_cmp);
        w[w.len() / 2]
    };
    for (i, &t) in times_s.iter().enumerate() {
        let Some(&last) = kept.last() else {
            kept.push(t);
            continue;
        };
        let gap = t - last;
        let median = median_at(i.saturating_sub(1).min(intervals.len().saturating_sub(1)));
        if gap.is_nan() || gap <= 0.0 || gap < SPURIOUS_BELOW * median {
            dropped += 1;
            continue;
        }
        let m = (gap / median).round();
        if m >= 2.0 && (gap / median - m).abs() < MISSED_TOLERANCE * m {
            for j in 1..m as usize {
                kept.push(last + gap * j as f64 / m);
                added += 1;
            }
        }
        kept.push(t);
    }
    (kept, dropped, added)
}

/// The speed profile of a pulse train with `pulses_per_rev` pulses per shaft turn
/// (pulse times in s, increasing): speed 1 / (ppr x interval) at each interval's
/// midpoint, after [`clean_pulses`]. Needs at least 3 pulses.
pub fn profile_from_pulses(
    times_s: &[f64],
    pulses_per_rev: u32,
) -> Result<SpeedProfile, OrderTrackingError> {
    if pulses_per_rev == 0 {
        return Err(OrderTrackingError::BadProfile(
            "pulses_per_rev must be >= 1".into(),
        ));
    }
    if let Some(i) = times_s.iter().position(|t| !t.is_finite()) {
        return Err(OrderTrackingError::BadProfile(format!(
            "pulse {i} is not finite"
        )));
    }
    let (pulses, _, _) = clean_pulses(times_s);
    if pulses.len() < 3 {
        return Err(OrderTrackingError::BadProfile(format!(
            "{} usable pulses: need at least 3",
            pulses.len()
        )));
    }
    let ppr = f64::from(pulses_per_rev);
    let mids: Vec<f64> = pulses.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    let hz: Vec<f64> = pulses
        .windows(2)
        .map(|w| 1.0 / (ppr * (w[1] - w[0])))
        .collect();
    SpeedProfile::from_samples(&mids, &hz)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Pulse times of a shaft ramping from f0 to f1 Hz over `duration` s, `ppr` per turn.
    fn ramp_pulses(f0: f64, f1: f64, duration: f64, ppr: u32) -> Vec<f64> {
        let p = SpeedProfile::from_samples(&[0.0, duration], &[f0, f1]).unwrap();
        let turns = p.angle_rev_at(duration);
        let n = (turns * f64::from(ppr)).floor() as usize;
        (0..=n)
            .map(|k| p.time_at_angle(k as f64 / f64::from(ppr)))
            .collect()
    }

    #[test]
    fn a_ramp_is_read_to_a_small_fraction() {
        let pulses = ramp_pulses(10.0, 30.0, 10.0, 2);
        let p = profile_from_pulses(&pulses, 2).unwrap();
        for t in [1.0, 3.3, 5.0, 9.0] {
            let truth = 10.0 + 2.0 * t;
            let err = (p.shaft_hz_at(t) - truth).abs() / truth;
            assert!(err < 1e-4, "t {t}: {} vs {truth}", p.shaft_hz_at(t));
        }
    }

    #[test]
    fn missed_and_spurious_pulses_are_repaired() {
        let mut pulses = ramp_pulses(20.0, 20.0, 2.0, 1);
        let truth = pulses.len();
        pulses.remove(10); // missed
        pulses.remove(20); // missed
        pulses.insert(30, pulses[29] + 0.004); // spurious (interval 50 ms)
        let (cleaned, dropped, added) = clean_pulses(&pulses);
        assert_eq!((dropped, added), (1, 2));
        assert_eq!(cleaned.len(), truth);
        let p = profile_from_pulses(&pulses, 1).unwrap();
        for t in [0.5, 0.55, 1.0, 1.5] {
            assert!(
                (p.shaft_hz_at(t) - 20.0).abs() < 1e-9,
                "{t}: {}",
                p.shaft_hz_at(t)
            );
        }
    }

    #[test]
    fn too_few_pulses_are_an_error() {
        assert!(profile_from_pulses(&[0.0, 0.1], 1).is_err());
        assert!(profile_from_pulses(&[0.0, 0.1, 0.2, 0.3], 0).is_err());
        assert!(profile_from_pulses(&[0.0, f64::NAN, 0.2, 0.3], 1).is_err());
    }

    proptest! {
        #[test]
        fn any_steady_ramp_reads_within_a_tenth_of_a_percent(
            f0 in 2.0f64..60.0, f1 in 2.0f64..60.0, ppr in 1u32..8,
        ) {
            let pulses = ramp_pulses(f0, f1, 5.0, ppr);
            let p = profile_from_pulses(&pulses, ppr).unwrap();
            for t in [1.0, 2.5, 4.0] {
                let truth = f0 + (f1 - f0) * t / 5.0;
                prop_assert!((p.shaft_hz_at(t) - truth).abs() < 1e-3 * truth);
            }
        }
    }
}

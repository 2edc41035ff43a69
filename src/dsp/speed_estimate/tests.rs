use super::*;
use crate::dsp::synthetic::{sum, tone, white_noise};

/// Shaft harmonics 1..=6 of `shaft_hz` (decreasing), a strong mains comb, noise.
fn motor(shaft_hz: f64, fs: f64, n: usize, mains: f64) -> Vec<f64> {
    let mut parts: Vec<Vec<f64>> = (1..=6)
        .map(|k| tone(n, fs, k as f64 * shaft_hz, 0.2 / k as f64, 0.3 * k as f64))
        .collect();
    for m in 1..=4 {
        parts.push(tone(n, fs, m as f64 * mains, 3.0, 0.1));
    }
    parts.push(white_noise(n, 0.3, 11));
    let refs: Vec<&[f64]> = parts.iter().map(|p| p.as_slice()).collect();
    sum(&refs)
}

#[test]
fn the_shaft_speed_is_found_beside_a_strong_mains_comb() {
    let (fs, n) = (12_000.0, 120_000);
    for shaft in [29.93, 28.9, 30.6] {
        let x = motor(shaft, fs, n, 60.0);
        let e = estimate_shaft_speed(&x, fs, &SpeedSearch::around(30.0)).unwrap();
        let err = (e.shaft_hz - shaft).abs() / shaft;
        assert!(err < 1e-4, "{shaft}: {} ({err})", e.shaft_hz);
        assert_eq!(
            e.harmonics[1].mains,
            shaft == 29.93,
            "2 f_r near 60 Hz is excluded"
        );
    }
}

#[test]
fn noise_alone_has_no_ridge_or_a_weak_one() {
    let x = white_noise(24_000, 1.0, 5);
    match estimate_shaft_speed(&x, 12_000.0, &SpeedSearch::around(30.0)) {
        Err(SpeedEstimateError::NoRidge { .. }) => {}
        Ok(e) => assert!(e.clear_harmonics <= 1, "{e:?}"),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn bad_searches_are_errors() {
    let x = white_noise(4096, 1.0, 5);
    let mut s = SpeedSearch::around(30.0);
    s.range = 0.0;
    assert!(estimate_shaft_speed(&x, 12_000.0, &s).is_err());
    assert!(estimate_shaft_speed(&x, 12_000.0, &SpeedSearch::around(f64::NAN)).is_err());
    assert!(estimate_shaft_speed(&x, 50.0, &SpeedSearch::around(30.0)).is_err());
}

#[test]
fn a_tracker_follows_a_stepwise_run_up() {
    let (fs, n) = (12_000.0, 12_000);
    let mut tracker = SpeedTracker::new(SpeedSearch::around(10.0));
    for (i, shaft) in [10.0, 11.0, 12.2, 13.4, 14.9, 16.3, 18.0]
        .iter()
        .enumerate()
    {
        let x = motor(*shaft, fs, n, 50.0);
        let e = tracker.update(&x, fs, i as f64).unwrap();
        assert!(
            (e.shaft_hz - shaft).abs() < 0.01 * shaft,
            "{shaft}: {}",
            e.shaft_hz
        );
    }
}

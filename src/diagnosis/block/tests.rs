use super::{band_from_kurtogram, block_spectra, refined_shaft_hz};
use crate::bearing::Catalog;
use crate::diagnosis::{AnalysisConfig, DiagnosisError, Unit};
use crate::dsp;
use crate::dsp::synthetic::{impulse_train_resonance, sum, tone, white_noise};

/// `k` shaft harmonics of `shaft_hz` in white noise, 4 s at 12 kHz.
fn shaft_signal(shaft_hz: f64, harmonics: usize) -> Vec<f64> {
    let (n, fs) = (48_000, 12_000.0);
    let tones: Vec<Vec<f64>> = (1..=harmonics)
        .map(|k| tone(n, fs, k as f64 * shaft_hz, 0.5, 0.3 * k as f64))
        .collect();
    let noise = white_noise(n, 1.0, 7);
    let mut parts: Vec<&[f64]> = tones.iter().map(|t| t.as_slice()).collect();
    parts.push(&noise);
    sum(&parts)
}

#[test]
fn the_speed_is_refined_from_a_clear_harmonic_series_and_kept_otherwise() {
    let x = shaft_signal(30.15, 8);
    let refined = refined_shaft_hz(&x, 12_000.0, 30.0, 0.03);
    assert!((refined / 30.15 - 1.0).abs() < 5e-4, "{refined}");
    // off: the given speed
    assert_eq!(refined_shaft_hz(&x, 12_000.0, 30.0, 0.0), 30.0);
    // the true speed outside the range: the given one, not a ridge at the edge
    assert_eq!(refined_shaft_hz(&x, 12_000.0, 28.0, 0.03), 28.0);
    // two harmonics are not a shaft's series
    let two = shaft_signal(30.15, 2);
    assert_eq!(refined_shaft_hz(&two, 12_000.0, 30.0, 0.03), 30.0);
    // noise alone
    let noise = white_noise(48_000, 1.0, 3);
    assert_eq!(refined_shaft_hz(&noise, 12_000.0, 30.0, 0.03), 30.0);
}

#[test]
fn the_kurtogram_can_read_the_newest_part_of_the_block() {
    let bearing = Catalog::builtin().get("SKF-6205").unwrap().clone();
    let (fs, fr, n) = (25_600.0, 29.95, 25_600);
    let unit = Unit::MetersPerSecondSquared;
    // impacts ringing a 9 kHz resonance in the newest half only, 5 kHz in the oldest
    let old = impulse_train_resonance(n / 2, fs, 162.0, 5_000.0, 0.02, 4.0);
    let new = impulse_train_resonance(n / 2, fs, 162.0, 9_000.0, 0.02, 4.0);
    let impacts: Vec<f64> = old.into_iter().chain(new).collect();
    let x = sum(&[&impacts, &white_noise(n, 1.0, 3)]);
    let band_of = |fraction: f64| {
        let config = AnalysisConfig {
            kurtogram_newest_fraction: fraction,
            prewhiten: false,
            ..AnalysisConfig::default()
        };
        let s = block_spectra(&x, fs, unit, fr, &bearing, &config).unwrap();
        (s.paths.last().unwrap().band_hz, s.kurtogram.unwrap())
    };
    let (half, k) = band_of(0.5);
    assert!(half[0] <= 9_000.0 && 9_000.0 <= half[1], "{half:?}");
    // the same band as a kurtogram of every level of those samples
    let top_hz = super::top_line_hz(
        &crate::bearing::FaultOrders::of(&bearing),
        fr,
        &AnalysisConfig::default(),
    );
    let full = dsp::kurtogram(&x[n / 2..], fs, None).unwrap();
    assert!(k.max_level < full.max_level);
    let (lo, hi) = band_from_kurtogram(&full, fs, top_hz).unwrap();
    assert_eq!(half, [lo, hi]);
    // the whole block: every level
    let (_, whole) = band_of(1.0);
    assert_eq!(whole.max_level, dsp::default_max_level(n));
    for bad in [0.0, -0.5, 1.5, f64::NAN] {
        let config = AnalysisConfig {
            kurtogram_newest_fraction: bad,
            ..AnalysisConfig::default()
        };
        let e = block_spectra(&x, fs, unit, fr, &bearing, &config).unwrap_err();
        assert!(matches!(e, DiagnosisError::BadConfig(_)), "{bad}: {e}");
    }
}

use super::filter_bank::{FilterBank, Polyphase};
use super::*;
use crate::dsp::synthetic::{impulse_train_resonance, sum, white_noise};
use rustfft::num_complex::Complex64;
use std::f64::consts::TAU;

/// Direct evaluation of y[m] = sum_k taps[k] x[D m + D - 1 - k].
fn naive(x: &[Complex64], taps: &[Complex64], d: usize) -> Vec<Complex64> {
    (0..x.len() / d)
        .map(|m| {
            let i = d * m + d - 1;
            taps.iter()
                .enumerate()
                .filter(|(k, _)| *k <= i)
                .map(|(k, t)| t * x[i - k])
                .sum()
        })
        .collect()
}

#[test]
fn polyphase_filter_matches_direct_convolution() {
    let bank = FilterBank::antoni();
    for len in [5, 31, 100, 2500] {
        for real in [false, true] {
            let re = white_noise(len, 1.0, 1);
            let im = if real {
                vec![0.0; len]
            } else {
                white_noise(len, 1.0, 2)
            };
            let x: Vec<Complex64> = re
                .iter()
                .zip(&im)
                .map(|(&a, &b)| Complex64::new(a, b))
                .collect();
            let mut poly = Polyphase::default();
            for (taps, d) in [
                (&bank.h, 2),
                (&bank.g, 2),
                (&bank.h3[1], 3),
                (&bank.h3[2], 3),
            ] {
                poly.load(&re, if real { &[] } else { &im }, real, d, bank.max_taps());
                let (mut yr, mut yi) = (vec![0.0; len / d], vec![0.0; len / d]);
                poly.filter(taps, &mut yr, &mut yi);
                let want = naive(&x, taps, d);
                assert_eq!(want.len(), yr.len());
                for (m, w) in want.iter().enumerate() {
                    let got = Complex64::new(yr[m], yi[m]);
                    assert!((w - got).norm() < 1e-12, "{len} {real} {d} {m}");
                }
            }
        }
    }
}

#[test]
fn filters_pass_their_band_and_reject_the_mirror() {
    let bank = FilterBank::antoni();
    let response = |taps: &[Complex64], f: f64| -> f64 {
        taps.iter()
            .enumerate()
            .map(|(k, t)| t * Complex64::from_polar(1.0, -TAU * f * k as f64))
            .sum::<Complex64>()
            .norm()
    };
    // h: [0, 1/4] of the rate, g: [1/4, 1/2], overlapping (short filters: -0.3 dB
    // at the shared edge, -18 dB at the other's centre), each stops the far side
    assert!((response(&bank.h, 0.125) - 1.0).abs() < 0.02);
    assert!((response(&bank.g, 0.375) - 1.0).abs() < 0.02);
    assert!(response(&bank.h, 0.25) > 0.9 && response(&bank.g, 0.25) > 0.9);
    assert!(response(&bank.h, 0.375) < 0.15 && response(&bank.g, 0.125) < 0.15);
    assert!(response(&bank.h, 0.5) < 0.01 && response(&bank.g, 0.0) < 0.01);
    // quasi-analytic: negative frequencies stopped
    assert!(response(&bank.h, -0.25) < 0.01);
    for (j, taps) in bank.h3.iter().enumerate() {
        let centre = (2 * j + 1) as f64 / 12.0;
        assert!((response(taps, centre) - 1.0).abs() < 0.02, "h{}", j + 1);
    }
}

fn resonance_case(fs: f64, n: usize, resonance_hz: f64, seed: u64) -> Kurtogram {
    let fault = impulse_train_resonance(n, fs, 37.0, resonance_hz, 0.02, 1.0);
    let noise = white_noise(n, 0.2 * (fs / 12_000.0).sqrt(), seed);
    kurtogram(&sum(&[&fault, &noise]), fs, None).unwrap()
}

#[test]
fn finds_a_3_khz_resonance_at_12_khz() {
    // 3 kHz = fs/4 is a band edge at every binary level: the hardest place
    let k = resonance_case(12_000.0, 12_000, 3000.0, 4);
    let (lo, hi) = k.band();
    assert!(lo <= 3000.0 && 3000.0 <= hi, "band {lo}..{hi}");
    assert!(k.best.kurtosis > 2.0, "{:?}", k.best);
    assert!(hi - lo <= 1000.0, "band should be narrow: {lo}..{hi}");
    // the full band is much less impulsive than the best band
    assert!(k.kurtosis[0][0] < k.best.kurtosis - 0.3);
}

#[test]
fn finds_a_7_3_khz_resonance_at_25_6_khz() {
    let k = resonance_case(25_600.0, 25_600, 7300.0, 5);
    let (lo, hi) = k.band();
    assert!(lo <= 7300.0 && 7300.0 <= hi, "band {lo}..{hi}");
    assert!(k.best.kurtosis > 3.0, "{:?}", k.best);
    // bands far from the resonance stay Gaussian
    let low_band = k.cell(1, 0).unwrap(); // level 1, 0..6.4 kHz
    assert!(low_band.kurtosis.abs() < 0.5, "{low_band:?}");
    // a minimum width is honoured
    let wide = k.best_with_min_bandwidth(2000.0, 0.0).unwrap();
    assert!(wide.bandwidth_hz >= 2000.0);
    let (lo, hi) = wide.band();
    assert!(lo <= 7300.0 && 7300.0 <= hi, "wide band {lo}..{hi}");
    // a band low edge above 8 kHz excludes the resonance's cells
    let high = k.best_with_min_bandwidth(1000.0, 8000.0).unwrap();
    assert!(high.band().0 >= 8000.0 && high.kurtosis < 1.0, "{high:?}");
    // every band, the top cell's too, ends at or below Nyquist
    for c in k.cells() {
        let (lo, hi) = k.band_of(&c).unwrap();
        assert!(0.0 <= lo && lo < hi && hi <= 12_800.0, "{c:?}");
    }
}

#[test]
fn white_noise_has_near_zero_kurtosis_everywhere() {
    let x = white_noise(1 << 17, 1.0, 9);
    let k = kurtogram(&x, 25_600.0, Some(6)).unwrap();
    let worst = k.cells().map(|c| c.kurtosis.abs()).fold(0.0, f64::max);
    assert!(worst < 0.3, "largest |SK| {worst}");
}

#[test]
fn layout_follows_the_reference() {
    let k = kurtogram(&white_noise(25_600, 1.0, 3), 25_600.0, Some(4)).unwrap();
    let expected = [0.0, 1.0, 1.585, 2.0, 2.585, 3.0, 3.585, 4.0];
    assert_eq!(k.levels.len(), expected.len());
    for (l, e) in k.levels.iter().zip(expected) {
        assert!((l - e).abs() < 1e-3, "{l} vs {e}");
    }
    let widths: Vec<usize> = k.kurtosis.iter().map(|r| r.len()).collect();
    assert_eq!(widths, vec![1, 2, 3, 4, 6, 8, 12, 16]);
    // every row tiles [0, fs/2]
    for r in 0..k.levels.len() {
        let cells: Vec<_> = (0..k.kurtosis[r].len())
            .map(|b| k.cell(r, b).unwrap())
            .collect();
        let total: f64 = cells.iter().map(|c| c.bandwidth_hz).sum();
        assert!((total - 12_800.0).abs() < 1e-6);
        assert!((cells[0].band().0).abs() < 1e-9);
    }
    let m = k.matrix();
    assert!(m.iter().all(|row| row.len() == 48));
}

#[test]
fn bad_input_and_fixed_band_bypass() {
    assert!(matches!(
        kurtogram(&white_noise(100, 1.0, 1), 1000.0, None),
        Err(DspError::TooShort { .. })
    ));
    assert!(matches!(
        kurtogram(&white_noise(4096, 1.0, 1), 1000.0, Some(6)),
        Err(DspError::BadLevel { max: 5, .. })
    ));
    assert_eq!(default_max_level(25_600), 6);
    assert_eq!(max_level_for(25_600), 7);
    let x = white_noise(4096, 1.0, 1);
    let fixed = BandSelection::Fixed {
        low_hz: 100.0,
        high_hz: 300.0,
    };
    assert_eq!(fixed.select(&x, 1000.0).unwrap(), (100.0, 300.0));
    let bad = BandSelection::Fixed {
        low_hz: 100.0,
        high_hz: 700.0,
    };
    assert!(bad.select(&x, 1000.0).is_err());
}

#[test]
fn a_kurtogram_as_deep_as_the_bandwidth_needs_offers_the_same_cell() {
    let fs = 25_600.0;
    for (resonance_hz, min_bandwidth_hz) in [
        (5_000.0, 535.0),
        (9_000.0, 900.0),
        (3_000.0, 1_700.0),
        (7_000.0, 250.0),
    ] {
        let x = sum(&[
            &impulse_train_resonance(25_600, fs, 87.0, resonance_hz, 0.02, 1.0),
            &white_noise(25_600, 0.5, 4),
        ]);
        let full = kurtogram(&x, fs, None).unwrap();
        let depth = level_for_bandwidth(fs, min_bandwidth_hz, full.max_level);
        let shallow = kurtogram(&x, fs, Some(depth)).unwrap();
        assert!(depth <= full.max_level);
        let pick = |k: &Kurtogram| k.best_with_min_bandwidth(min_bandwidth_hz, 1_000.0);
        assert_eq!(
            pick(&shallow),
            pick(&full),
            "{resonance_hz} Hz, {min_bandwidth_hz} Hz"
        );
        // every row wide enough is there, and one level less would miss one
        let wide_enough = |k: &Kurtogram| -> Vec<f64> {
            k.levels
                .iter()
                .copied()
                .filter(|l| fs / 2f64.powf(l + 1.0) >= min_bandwidth_hz)
                .collect()
        };
        assert_eq!(wide_enough(&shallow), wide_enough(&full));
        if depth > 1 {
            let shallower = kurtogram(&x, fs, Some(depth - 1)).unwrap();
            assert!(wide_enough(&shallower).len() < wide_enough(&full).len());
        }
    }
    assert_eq!(level_for_bandwidth(25_600.0, 535.0, 6), 4);
    assert_eq!(level_for_bandwidth(25_600.0, 530.0, 6), 5);
    assert_eq!(level_for_bandwidth(12_000.0, 535.0, 6), 3);
    assert_eq!(level_for_bandwidth(25_600.0, 100.0, 6), 6);
    assert_eq!(level_for_bandwidth(25_600.0, 20_000.0, 6), 1);
}

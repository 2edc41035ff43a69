use super::*;
use crate::dsp::{amplitude_spectrum, Window};

fn tone(n: usize, fs: f64, f: f64, a: f64) -> Vec<f64> {
    (0..n)
        .map(|i| a * (std::f64::consts::TAU * f * i as f64 / fs + 0.3).cos())
        .collect()
}

#[test]
fn tone_amplitude_is_exact_off_bin() {
    let x = tone(4096, 5000.0, 68.437, 2.5);
    assert!((tone_amplitude(&x, 5000.0, 68.437) - 2.5).abs() < 2e-3);
}

/// The Hann-windowed DTFT magnitude by definition: a sine and cosine per sample.
fn direct_tone_amplitude(signal: &[f64], fs: f64, hz: f64) -> f64 {
    let n = signal.len() as f64;
    let (mut re, mut im, mut gain) = (0.0, 0.0, 0.0);
    for (i, &x) in signal.iter().enumerate() {
        let w = 0.5 - 0.5 * (std::f64::consts::TAU * i as f64 / n).cos();
        let (s, c) = (std::f64::consts::TAU * hz * i as f64 / fs).sin_cos();
        re += w * x * c;
        im -= w * x * s;
        gain += w;
    }
    2.0 * (re * re + im * im).sqrt() / gain
}

#[test]
fn goertzel_reads_the_windowed_dtft_from_near_dc_to_near_nyquist() {
    // Long records and low frequencies are the hard case for a resonator (its poles
    // near z = 1): 100 000 samples, lines down to 0.5 Hz at 25.6 kHz, read to 1e-8 (the
    // error there is about 1e-9; a line a tenth of a bin off reads a few percent less).
    let fs = 25_600.0;
    let x: Vec<f64> = (0..100_000)
        .map(|i| {
            let t = i as f64 / fs;
            (0.73 * std::f64::consts::TAU * t).cos()
                + 0.2 * (std::f64::consts::TAU * 68.437 * t).sin()
                + 0.05 * (std::f64::consts::TAU * 12_700.3 * t).cos()
                + 1e-3 * ((i * 7919) % 101) as f64
        })
        .collect();
    let hz = [0.5, 0.73, 3.0, 68.437, 68.9, 5000.1, 12_700.3, 12_799.0];
    for (&f, a) in hz.iter().zip(tone_amplitudes(&x, fs, &hz)) {
        let direct = direct_tone_amplitude(&x, fs, f);
        let error = (a - direct).abs() / direct.max(1e-3);
        eprintln!("{f} Hz: relative error {error:.1e}");
        assert!(error <= 1e-8, "{f}: {a} vs {direct}");
    }
}

#[test]
fn the_portable_and_the_cpu_specific_builds_agree() {
    let fs = 12_000.0;
    let x = crate::dsp::synthetic::white_noise(12_000, 1.0, 12);
    let hz: Vec<f64> = (1..=21).map(|k| 13.7 * k as f64).collect();
    let portable = HannSamples::of(&x).amplitudes_with(fs, &hz, false);
    for (a, b) in tone_amplitudes(&x, fs, &hz).iter().zip(&portable) {
        assert!((a - b).abs() <= 1e-9 * b.max(1e-3), "{a} vs {b}");
    }
}

#[test]
fn lines_read_together_equal_lines_read_one_by_one() {
    let fs = 25_600.0;
    let x: Vec<f64> = (0..25_600)
        .map(|i| {
            let t = i as f64 / fs;
            (1..=17)
                .map(|k| k as f64 * (std::f64::consts::TAU * 31.7 * k as f64 * t).cos())
                .sum::<f64>()
        })
        .collect();
    for count in [1, 2, 3, 5, 8, 11, 16, 17] {
        let hz: Vec<f64> = (1..=count).map(|k| 31.7 * k as f64).collect();
        let together = tone_amplitudes(&x, fs, &hz);
        assert_eq!(together.len(), count);
        for (k, (&f, &a)) in hz.iter().zip(&together).enumerate() {
            let alone = tone_amplitude(&x, fs, f);
            assert!((a - alone).abs() <= 1e-12 * alone.max(1.0), "{count} {f}");
            assert!((a - (k + 1) as f64).abs() < 2e-3, "{f}: {a}");
        }
    }
    assert!(tone_amplitudes(&x, fs, &[]).is_empty());
    assert_eq!(tone_amplitudes(&x[..1], fs, &[10.0, 20.0]), vec![0.0, 0.0]);
}

#[test]
fn refine_peak_reads_far_below_a_bin() {
    // 2048 samples at 5 kHz: bins of 2.44 Hz, as in the article.
    let x = tone(2048, 5000.0, 61.9, 1.0);
    let p = refine_peak(&x, 5000.0, 50.0, 75.0).unwrap();
    assert!((p.hz - 61.9).abs() < 0.02, "{}", p.hz);
    assert!((p.amplitude - 1.0).abs() < 0.01, "{}", p.amplitude);
}

#[test]
fn interpolated_peak_corrects_scalloping() {
    let fs = 1000.0;
    let x = tone(1000, fs, 100.4, 1.0);
    let s = amplitude_spectrum(&x, fs, Window::Hann).unwrap();
    let p = interpolated_peak(&s, 90.0, 110.0).unwrap();
    assert!((p.hz - 100.4).abs() < 0.05, "{}", p.hz);
    assert!((p.amplitude - 1.0).abs() < 0.03, "{}", p.amplitude);
}

#[test]
fn bad_band_is_an_error() {
    let x = tone(256, 1000.0, 100.0, 1.0);
    assert!(refine_peak(&x, 1000.0, 200.0, 100.0).is_err());
    assert!(refine_peak(&x, 1000.0, 600.0, 900.0).is_err());
}

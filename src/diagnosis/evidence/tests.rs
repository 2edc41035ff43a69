use super::*;
use crate::bearing::{fault_frequencies, Bearing, Catalog};
use crate::diagnosis::{
    block_spectra, decide, AnalysisConfig, BlockSpectra, Diagnosis, Fault, Unit,
};
use crate::dsp::synthetic::{sum, white_noise, ImpulseTrain};

fn line_spectrum(step_hz: f64, bins: usize, line_hz: f64, seed: u64) -> PathSpectrum {
    let noise = white_noise(bins, 1.0, seed);
    let mut values: Vec<f64> = noise.iter().map(|v| 0.1 * (1.0 + 0.1 * v)).collect();
    let k = (line_hz / step_hz).round() as usize;
    values[k] = 1.0;
    PathSpectrum {
        name: "M1 raw".into(),
        signal: PathSignal::Raw,
        band_hz: [100.0, 1000.0],
        spectrum: Spectrum {
            start_hz: 0.0,
            step_hz,
            values,
        },
    }
}

#[test]
fn hann_blocks_half_overlapping_correlate_by_one_sixth_squared() {
    assert!((overlap_correlation(0.5, 1.0) - 1.0 / 36.0).abs() < 1e-4);
    assert!((overlap_correlation(0.0, 1.0) - 1.0).abs() < 1e-9);
    assert_eq!(overlap_correlation(1.0, 1.0), 0.0);
}

#[test]
fn averages_follow_the_weights_and_restart_on_jumps() {
    let mut e = Evidence::new(EvidenceConfig::default());
    let s = line_spectrum(1.0, 2000, 150.0, 1);
    assert_eq!(
        e.update(0.0, 30.0, 50.0, 1.0, std::slice::from_ref(&s)),
        Some(Restart::Started)
    );
    for k in 1..200 {
        assert_eq!(
            e.update(k as f64, 30.0, 50.0, 1.0, std::slice::from_ref(&s)),
            None
        );
    }
    // disjoint blocks, 1 s apart, tau 30 s: n -> (1 + d) / (1 - d), d = exp(-1/30)
    let d = (-1.0f64 / 30.0).exp();
    let stationary = (1.0 + d) / (1.0 - d);
    assert!(
        (e.averages() / stationary - 1.0).abs() < 0.02,
        "{}",
        e.averages()
    );
    // half-overlapping blocks count less than twice as many
    let mut o = Evidence::new(EvidenceConfig::default());
    for k in 0..400 {
        o.update(0.5 * k as f64, 30.0, 50.0, 1.0, std::slice::from_ref(&s));
    }
    let ratio = o.averages() / e.averages();
    assert!(ratio > 1.8 && ratio < 2.0, "{ratio}");
    // a speed jump, a load jump and time going back restart; a small drift does not
    assert_eq!(
        e.update(200.0, 30.3, 50.0, 1.0, std::slice::from_ref(&s)),
        None
    );
    assert!(matches!(
        e.update(201.0, 33.0, 50.0, 1.0, std::slice::from_ref(&s)),
        Some(Restart::SpeedJump { .. })
    ));
    assert_eq!(e.hops(), 1);
    assert!(matches!(
        e.update(202.0, 33.0, 80.0, 1.0, std::slice::from_ref(&s)),
        Some(Restart::LoadJump { .. })
    ));
    assert_eq!(
        e.update(100.0, 33.0, 80.0, 1.0, std::slice::from_ref(&s)),
        Some(Restart::TimeWentBack)
    );
    assert_eq!(e.averages(), 1.0);
}

#[test]
fn a_line_at_a_fixed_order_stays_sharp_while_the_speed_drifts() {
    // 5.43 orders; the speed drifts by 6 % over 60 hops (0.1 % per hop)
    let mut e = Evidence::new(EvidenceConfig::default());
    let mut shaft = 25.0;
    for k in 0..60 {
        let s = line_spectrum(0.5, 4000, 5.43 * shaft, k);
        e.update(k as f64, shaft, 0.0, 1.0, &[s]);
        shaft *= 1.001;
    }
    shaft /= 1.001;
    let avg = &e.spectra(shaft)[0].spectrum;
    let (peak, value) = avg
        .values
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let line_hz = 5.43 * shaft;
    assert!(
        (peak as f64 * avg.step_hz - line_hz).abs() <= avg.step_hz,
        "{peak}"
    );
    // linear interpolation keeps most of the line's power (one bin wide, on grid)
    assert!(*value > 0.6, "{value}");
}

/// The decision on the evidence after `block` was added (at the block's speed).
fn decide_accumulated(
    e: &Evidence,
    block: &BlockSpectra,
    bearing: &Bearing,
    config: &AnalysisConfig,
) -> Diagnosis {
    let spectra = e.spectra(block.shaft_hz);
    decide(block, &spectra, e.averages(), bearing, config, None)
}

/// A weak inner-race impulse train (BPFI, amplitude-modulated at f_r) in white noise.
fn weak_fault_block(k: u64, fs: f64, n: usize, bpfi: f64, fr: f64, amplitude: f64) -> Vec<f64> {
    let train = ImpulseTrain {
        rate_hz: bpfi,
        resonance_hz: 3_000.0,
        damping: 0.05,
        amplitude,
        jitter: 0.003,
        seed: 100 + k,
    }
    .samples(n, fs);
    let t0 = k as f64 * n as f64 / fs;
    let modulated: Vec<f64> = train
        .iter()
        .enumerate()
        .map(|(i, v)| {
            let t = t0 + i as f64 / fs;
            v * (1.0 + 0.5 * (std::f64::consts::TAU * fr * t).cos())
        })
        .collect();
    sum(&[&modulated, &white_noise(n, 1.0, k)])
}

#[test]
fn noise_stays_none_and_a_weak_fault_emerges_only_in_the_average() {
    let bearing = Catalog::builtin().get("SKF-6205").unwrap().clone();
    let (fs, n, fr) = (12_000.0, 12_000, 29.95);
    let bpfi = fault_frequencies(&bearing, fr).bpfi_hz;
    let config = AnalysisConfig::default();
    let hops = 24u64;
    for (amplitude, want) in [(0.0, Fault::None), (WEAK, Fault::InnerRace)] {
        let mut e = Evidence::new(EvidenceConfig::default());
        let mut single_named = 0;
        let mut late = Vec::new();
        for k in 0..hops {
            let x = weak_fault_block(k, fs, n, bpfi, fr, amplitude);
            let block =
                block_spectra(&x, fs, Unit::MetersPerSecondSquared, fr, &bearing, &config).unwrap();
            let one = decide(&block, &block.paths, 1.0, &bearing, &config, None);
            single_named += usize::from(one.fault != Fault::None);
            e.update(k as f64, fr, 0.0, 1.0, &block.paths);
            let acc = decide_accumulated(&e, &block, &bearing, &config);
            if amplitude == 0.0 {
                assert_eq!(acc.fault, Fault::None, "hop {k}: {}", acc.reason);
            }
            if k >= 2 * hops / 3 {
                late.push(acc.fault);
            }
        }
        // measured: 1.9 is seen in at most 2 single blocks, and in the average from hop 14
        // on (the raw path sees it from hop 4, but a raw-path verdict needs the pre-whitened
        // paths to lean the same way, and in white noise they need more averages)
        assert!(
            late.iter().all(|f| *f == want),
            "amplitude {amplitude}: {late:?}"
        );
        if amplitude > 0.0 {
            assert!(
                single_named <= 2,
                "single blocks already see it: {single_named}"
            );
        } else {
            assert_eq!(single_named, 0);
        }
    }
}

/// Impulse amplitude (noise sigma 1) too weak for one block, clear in 12.
const WEAK: f64 = 1.9;

/// A healthy machine whose vibration repeats exactly every second (as bearing_loadgen
/// loops one second of noise; a frozen sensor buffer, a strictly periodic machine): the
/// hops add the same cells, so the average is one spectrum's scatter, not n averages.
/// Measured before the floor's own count of averages: inner race named from hop 12
/// (6 s, 12 averages by the weights) on this seed.
#[test]
fn a_signal_that_repeats_every_second_stays_none_for_120_s_of_hops() {
    let bearing = Catalog::builtin().get("SKF-6205").unwrap().clone();
    let (fs, fr) = (25_600.0, 1797.0 / 60.0);
    let n = 25_600usize;
    let config = AnalysisConfig::default();
    let shaft: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            (1..=3)
                .map(|h| (std::f64::consts::TAU * f64::from(h) * fr * t).cos() / f64::from(h))
                .sum()
        })
        .collect();
    let second = sum(&[&white_noise(n, 2.0, 8), &shaft]);
    let looped: Vec<f64> = second.iter().chain(&second).copied().collect();
    let mut e = Evidence::new(EvidenceConfig::default());
    for k in 0..240usize {
        let start = (k * n / 2) % n;
        let x = &looped[start..start + n];
        let block =
            block_spectra(x, fs, Unit::MetersPerSecondSquared, fr, &bearing, &config).unwrap();
        e.update(0.5 * k as f64 + 1.0, fr, 50.0, 1.0, &block.paths);
        let acc = decide_accumulated(&e, &block, &bearing, &config);
        assert_eq!(acc.fault, Fault::None, "hop {k}: {}", acc.reason);
        if k >= 20 {
            // the weights count ~20 averages and more; the floor shows about two (the
            // Hann window of a shifted period mixes each cell with its neighbours)
            for p in &acc.paths {
                assert!(
                    p.thresholds.averages < 4.0,
                    "hop {k} {}: {:?}",
                    p.name,
                    p.thresholds
                );
            }
        }
    }
    assert!(e.averages() > 100.0, "{}", e.averages());
}

//! The diagnosis chain on synthetic signals with known answers: bearing-fault impulse
//! trains ringing a resonance, in noise down to -10 dB SNR, and look-alike traps
//! (white noise, shaft harmonics, a line of no family, a wrong speed, a bearing whose
//! BPFI - f_r lies next to its 2 x BSF).
//!
//! Signals of the model's simulator fit the same mould: pass its housing acceleration
//! with `Unit::MetersPerSecondSquared`, its rate and shaft speed, the model bearing
//! (e.g. `DFM-85`), and optionally
//! `Expectation::from_curve_points(FaultFamily::InnerRace, &defect_amplitude_curve)` for
//! the equivalent defect size; expect `Fault::InnerRace` (or `Fault::None` for a
//! healthy run) as in the tests below.

use bearing_monitor::bearing::{Catalog, FaultOrders};
use bearing_monitor::diagnosis::{analyze, AnalysisConfig, Diagnosis, Fault, Level, Unit};
use bearing_monitor::dsp::synthetic::{tone, white_noise, ImpulseTrain};
use std::f64::consts::TAU;

const FS: f64 = 12_000.0;
const N: usize = 60_000; // 5 s
const SHAFT_HZ: f64 = 29.95;

fn power(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64
}

/// Impulses at `rate_hz` with a 0.5 % jitter of the period (ball slip) ringing a
/// 3 kHz resonance (damping 0.05).
fn jittered_impulses(rate_hz: f64, seed: u64) -> Vec<f64> {
    ImpulseTrain {
        rate_hz,
        resonance_hz: 3_000.0,
        damping: 0.05,
        amplitude: 1.0,
        jitter: 0.005,
        seed,
    }
    .samples(N, FS)
}

/// Jittered impulses at `rate_hz`, amplitude-modulated at `mod_hz` with depth `depth`,
/// plus white noise at `snr_db` (signal power / noise power), in g.
fn fault_signal(rate_hz: f64, mod_hz: f64, depth: f64, snr_db: f64, seed: u64) -> Vec<f64> {
    let train = jittered_impulses(rate_hz, seed + 1000);
    let signal: Vec<f64> = train
        .iter()
        .enumerate()
        .map(|(i, v)| v * (1.0 + depth * (TAU * mod_hz * i as f64 / FS).cos()))
        .collect();
    let sigma = (power(&signal) / 10f64.powf(snr_db / 10.0)).sqrt();
    let noise = white_noise(N, sigma, seed);
    signal
        .iter()
        .zip(&noise)
        .map(|(s, n)| 0.05 * (s + n))
        .collect()
}

fn diagnose(x: &[f64], bearing: &str, shaft_hz: f64) -> Diagnosis {
    let b = Catalog::builtin().get(bearing).unwrap();
    analyze(
        x,
        FS,
        Unit::G,
        shaft_hz,
        b,
        &AnalysisConfig::default(),
        None,
    )
    .unwrap()
}

fn orders(bearing: &str) -> FaultOrders {
    FaultOrders::of(Catalog::builtin().get(bearing).unwrap())
}

#[test]
fn inner_race_impulses_modulated_at_shaft_speed_are_inner_race_down_to_minus_10_db() {
    let o = orders("SKF-6205");
    // 1 % slip below the kinematic BPFI.
    let bpfi = 0.99 * o.bpfi * SHAFT_HZ;
    for (snr_db, seed) in [(0.0, 1), (-6.0, 2), (-10.0, 3)] {
        let d = diagnose(
            &fault_signal(bpfi, SHAFT_HZ, 0.8, snr_db, seed),
            "SKF-6205",
            SHAFT_HZ,
        );
        let paths: Vec<String> = d
            .paths
            .iter()
            .map(|p| {
                format!(
                    "{} {:?} {:.2} {} scores {:?}",
                    p.name, p.verdict.fault, p.verdict.confidence, p.verdict.reason, p.scores
                )
            })
            .collect();
        assert_eq!(
            d.fault,
            Fault::InnerRace,
            "SNR {snr_db} dB: {} {paths:?}",
            d.reason
        );
        assert!(
            d.confidence > 0.3,
            "SNR {snr_db} dB: confidence {}",
            d.confidence
        );
        let ir = &d.families[0];
        assert!(
            (ir.found_hz / bpfi - 1.0).abs() < 0.003,
            "found {} vs {bpfi}",
            ir.found_hz
        );
        assert_ne!(d.severity.level, Level::Ok);
    }
}

#[test]
fn outer_race_impulses_are_outer_race_down_to_minus_10_db() {
    let o = orders("SKF-6205");
    let bpfo = 1.012 * o.bpfo * SHAFT_HZ;
    for (snr_db, seed) in [(0.0, 11), (-10.0, 12)] {
        let d = diagnose(
            &fault_signal(bpfo, 0.0, 0.0, snr_db, seed),
            "SKF-6205",
            SHAFT_HZ,
        );
        assert_eq!(d.fault, Fault::OuterRace, "SNR {snr_db} dB: {}", d.reason);
        let or = &d.families[1];
        assert!((or.found_hz / bpfo - 1.0).abs() < 0.003, "{}", or.found_hz);
    }
}

#[test]
fn ball_impulses_modulated_at_cage_speed_are_not_a_race_fault() {
    let o = orders("SKF-6205");
    let two_bsf = 0.995 * 2.0 * o.bsf * SHAFT_HZ;
    for (snr_db, seed) in [(0.0, 21), (-6.0, 22)] {
        let x = fault_signal(two_bsf, o.ftf * SHAFT_HZ, 0.7, snr_db, seed);
        let d = diagnose(&x, "SKF-6205", SHAFT_HZ);
        assert!(
            matches!(d.fault, Fault::Ball | Fault::None),
            "SNR {snr_db} dB: {:?} ({})",
            d.fault,
            d.reason
        );
    }
    // A clean ball signal is named.
    let x = fault_signal(two_bsf, o.ftf * SHAFT_HZ, 0.7, 6.0, 23);
    let d = diagnose(&x, "SKF-6205", SHAFT_HZ);
    let paths: Vec<String> = d
        .paths
        .iter()
        .map(|p| format!("{}: {:?} {}", p.name, p.verdict.fault, p.verdict.reason))
        .collect();
    assert_eq!(d.fault, Fault::Ball, "{}: {paths:?}", d.reason);
}

#[test]
fn white_noise_is_none_with_level_ok() {
    for seed in 31..36 {
        let x = white_noise(N, 0.05, seed);
        let d = diagnose(&x, "SKF-6205", SHAFT_HZ);
        assert_eq!(d.fault, Fault::None, "seed {seed}: {}", d.reason);
        assert_eq!(d.severity.level, Level::Ok);
    }
}

#[test]
fn shaft_harmonics_are_not_a_bearing_fault() {
    // Raw shaft harmonics (unbalance, misalignment, looseness) plus noise whose
    // envelope is modulated by the shaft harmonics (looseness: impacts once per turn).
    let mut x = white_noise(N, 0.05, 41);
    let carrier_mod: Vec<f64> = (0..N)
        .map(|i| {
            let t = i as f64 / FS;
            1.0 + (1..=20)
                .map(|k| 0.3 * (TAU * k as f64 * SHAFT_HZ * t).cos() / k as f64)
                .sum::<f64>()
        })
        .collect();
    for (v, m) in x.iter_mut().zip(&carrier_mod) {
        *v *= m;
    }
    for k in 1..=10 {
        let t = tone(N, FS, k as f64 * SHAFT_HZ, 0.5 / k as f64, 0.1 * k as f64);
        for (v, s) in x.iter_mut().zip(&t) {
            *v += s;
        }
    }
    let d = diagnose(&x, "SKF-6205", SHAFT_HZ);
    assert_eq!(d.fault, Fault::None, "{}", d.reason);
}

#[test]
fn a_strong_line_of_no_family_is_none() {
    // Impulses at 4.2 x f_r: outside every family's slip window.
    let x = fault_signal(4.2 * SHAFT_HZ, 0.0, 0.0, 0.0, 51);
    let d = diagnose(&x, "SKF-6205", SHAFT_HZ);
    assert_eq!(d.fault, Fault::None, "{}", d.reason);
}

#[test]
fn a_wrong_speed_never_gives_a_confident_wrong_family() {
    let o = orders("SKF-6205");
    let x = fault_signal(o.bpfi * SHAFT_HZ, SHAFT_HZ, 0.8, -3.0, 61);
    for factor in [0.90, 0.93, 0.95, 1.05, 1.07, 1.10] {
        let d = diagnose(&x, "SKF-6205", SHAFT_HZ * factor);
        assert!(
            matches!(d.fault, Fault::InnerRace | Fault::None),
            "speed x {factor}: {:?} ({})",
            d.fault,
            d.reason
        );
    }
}

#[test]
fn inner_race_sideband_next_to_two_bsf_is_not_called_ball() {
    // SKF 6203: BPFI - f_r = 3.947 f_r lies 1 % from 2 x BSF = 3.988 f_r.
    let o = orders("SKF-6203");
    assert!(((o.bpfi - 1.0) / (2.0 * o.bsf) - 1.0).abs() < 0.015);
    let x = fault_signal(o.bpfi * SHAFT_HZ, SHAFT_HZ, 0.9, -3.0, 71);
    let d = diagnose(&x, "SKF-6203", SHAFT_HZ);
    assert!(
        matches!(d.fault, Fault::InnerRace | Fault::None),
        "{:?} ({})",
        d.fault,
        d.reason
    );
}

#[test]
fn unusable_input_is_an_error() {
    let b = Catalog::builtin().get("SKF-6205").unwrap();
    let c = AnalysisConfig::default();
    let x = white_noise(N, 0.05, 81);
    assert!(analyze(&x, FS, Unit::G, 0.0, b, &c, None).is_err());
    assert!(analyze(&x, FS, Unit::G, f64::NAN, b, &c, None).is_err());
    assert!(analyze(&x, 0.0, Unit::G, SHAFT_HZ, b, &c, None).is_err());
    // BPFI of 5.4 x 100 Hz is above the Nyquist frequency of 1 kHz sampling.
    let err = analyze(&x, 1_000.0, Unit::G, 100.0, b, &c, None).unwrap_err();
    assert!(
        err.to_string().contains("Nyquist") || err.to_string().contains("above"),
        "{err}"
    );
    // 2 kHz cannot hold a demodulation band above 2 x BPFI (~334 Hz) of a 30 Hz shaft.
    let err = analyze(&x, 2_000.0, Unit::G, SHAFT_HZ, b, &c, None).unwrap_err();
    assert!(err.to_string().contains("too low"), "{err}");
    assert!(analyze(&x[..100], FS, Unit::G, SHAFT_HZ, b, &c, None).is_err());
    let mut bad = x.clone();
    bad[7] = f64::INFINITY;
    assert!(analyze(&bad, FS, Unit::G, SHAFT_HZ, b, &c, None).is_err());
}

#[test]
fn report_serialises_with_the_promised_fields() {
    let o = orders("SKF-6205");
    let d = diagnose(
        &fault_signal(o.bpfi * SHAFT_HZ, SHAFT_HZ, 0.8, 0.0, 91),
        "SKF-6205",
        SHAFT_HZ,
    );
    let v = serde_json::to_value(&d).unwrap();
    for key in [
        "fault",
        "confidence",
        "families",
        "band_hz",
        "velocity_rms_mm_s",
        "iso_zone",
        "severity",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["fault"], "inner_race");
    let fam = &v["families"][0];
    for key in ["expected_hz", "found_hz", "snr_db", "harmonics"] {
        assert!(fam.get(key).is_some(), "family misses {key}");
    }
    for key in ["index", "level", "equivalent_defect_um", "calibrated"] {
        assert!(v["severity"].get(key).is_some(), "severity misses {key}");
    }
    assert_eq!(v["severity"]["calibrated"], false);
}

/// A tally over many seeds and traps: every case has a set of acceptable answers; a
/// named family outside it is a wrong family. Prints the counts; fails on any wrong one.
#[test]
fn trap_tally_names_no_wrong_family() {
    let o = orders("SKF-6205");
    let mut cases: Vec<(String, Vec<f64>, f64, Vec<Fault>)> = Vec::new();
    let ir_ok = vec![Fault::InnerRace, Fault::None];
    let or_ok = vec![Fault::OuterRace, Fault::None];
    for seed in 0..4u64 {
        let ir = fault_signal(o.bpfi * SHAFT_HZ, SHAFT_HZ, 0.8, -6.0, 100 + seed);
        let or = fault_signal(1.01 * o.bpfo * SHAFT_HZ, 0.0, 0.0, -6.0, 200 + seed);
        let ball = fault_signal(
            2.0 * o.bsf * SHAFT_HZ,
            o.ftf * SHAFT_HZ,
            0.7,
            -3.0,
            300 + seed,
        );
        cases.push((
            format!("IR seed {seed}"),
            ir.clone(),
            SHAFT_HZ,
            ir_ok.clone(),
        ));
        cases.push((
            format!("OR seed {seed}"),
            or.clone(),
            SHAFT_HZ,
            or_ok.clone(),
        ));
        let ball_ok = vec![Fault::Ball, Fault::None];
        cases.push((format!("ball seed {seed}"), ball, SHAFT_HZ, ball_ok));
        for f in [0.93, 1.07] {
            cases.push((
                format!("IR seed {seed} rpm x{f}"),
                ir.clone(),
                SHAFT_HZ * f,
                vec![Fault::None],
            ));
            cases.push((
                format!("OR seed {seed} rpm x{f}"),
                or.clone(),
                SHAFT_HZ * f,
                vec![Fault::None],
            ));
        }
        cases.push((
            format!("noise seed {seed}"),
            white_noise(N, 0.05, 400 + seed),
            SHAFT_HZ,
            vec![Fault::None],
        ));
        // Electrical: noise amplitude-modulated at 2 x 60 Hz and 60 Hz.
        let mains: Vec<f64> = white_noise(N, 0.05, 500 + seed)
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let t = i as f64 / FS;
                v * (1.0 + 0.5 * (TAU * 120.0 * t).cos() + 0.3 * (TAU * 60.0 * t).cos())
            })
            .collect();
        cases.push((
            format!("mains seed {seed}"),
            mains,
            SHAFT_HZ,
            vec![Fault::None],
        ));
        let odd = fault_signal(
            (4.2 + 0.1 * seed as f64) * SHAFT_HZ,
            0.0,
            0.0,
            0.0,
            600 + seed,
        );
        cases.push((
            format!("no-family line seed {seed}"),
            odd,
            SHAFT_HZ,
            vec![Fault::None],
        ));
    }
    let (mut wrong, mut named) = (Vec::new(), 0);
    for (name, x, shaft, ok) in &cases {
        let d = diagnose(x, "SKF-6205", *shaft);
        if d.fault != Fault::None {
            named += 1;
            eprintln!("  {name}: {:?} ({:.2})", d.fault, d.confidence);
        }
        if !ok.contains(&d.fault) {
            wrong.push(format!(
                "{name}: {:?} ({:.2}) {}",
                d.fault, d.confidence, d.reason
            ));
        }
    }
    eprintln!(
        "trap tally: {} cases, {named} named a fault, {} wrong family",
        cases.len(),
        wrong.len()
    );
    assert!(wrong.is_empty(), "wrong families: {wrong:#?}");
}

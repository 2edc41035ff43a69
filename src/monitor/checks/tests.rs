use super::*;
use crate::monitor::problems::ProblemKind;
use crate::monitor::{RollingWindow, WindowConfig};

fn sine(n: usize, fs: f64, amp: f64) -> Vec<f32> {
    (0..n)
        .map(|k| (amp * (std::f64::consts::TAU * 157.0 * k as f64 / fs).sin()) as f32)
        .collect()
}

fn kind(r: Result<CheckedBatch, InputProblem>) -> ProblemKind {
    r.map(|b| b.flags).unwrap_err().kind()
}

#[test]
fn good_batches_pass_with_no_flags_in_si_units() {
    let l = BatchLimits::default();
    let b = check_vibration_batch(1.0, 12_800.0, "g", &sine(1024, 12_800.0, 1.0), &l).unwrap();
    assert!(b.flags.is_empty(), "{:?}", b.flags);
    let peak = b.samples.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!((peak - 9.80665).abs() < 0.01, "{peak}");
}

#[test]
fn each_bad_batch_is_dropped_with_its_reason() {
    let l = BatchLimits {
        max_batch_samples: 2048,
        ..BatchLimits::default()
    };
    let good = sine(1024, 12_800.0, 1.0);
    let mut nan = good.clone();
    nan[10] = f32::NAN;
    nan[11] = f32::INFINITY;
    match check_vibration_batch(0.0, 12_800.0, "m/s^2", &nan, &l) {
        Err(InputProblem::NonFinite { count }) => assert_eq!(count, 2),
        other => panic!("{other:?}"),
    }
    let cases: [(f64, f64, &str, Vec<f32>, ProblemKind); 9] = [
        (0.0, 12_800.0, "m/s^2", vec![], ProblemKind::EmptyBatch),
        (0.0, 0.0, "m/s^2", good.clone(), ProblemKind::BadRate),
        (0.0, -1.0, "m/s^2", good.clone(), ProblemKind::BadRate),
        (0.0, f64::NAN, "m/s^2", good.clone(), ProblemKind::BadRate),
        (0.0, 1e12, "m/s^2", good.clone(), ProblemKind::BadRate),
        (
            0.0,
            12_800.0,
            "mm/s",
            good.clone(),
            ProblemKind::UnknownUnit,
        ),
        (
            0.0,
            12_800.0,
            "m/s^2",
            vec![0.1; 4096],
            ProblemKind::BatchTooLarge,
        ),
        (
            f64::NAN,
            12_800.0,
            "m/s^2",
            good.clone(),
            ProblemKind::BadStamp,
        ),
        (0.0, 12_800.0, "G", good.clone(), ProblemKind::UnknownUnit),
    ];
    for (stamp, rate, unit, samples, expected) in cases {
        let got = kind(check_vibration_batch(stamp, rate, unit, &samples, &l));
        assert_eq!(
            got,
            expected,
            "rate {rate} unit {unit} len {}",
            samples.len()
        );
    }
    let e = check_vibration_batch(0.0, 12_800.0, "m/s^2", &vec![0.1; 4096], &l).unwrap_err();
    assert_eq!(
        e.to_string(),
        "batch of 4096 samples exceeds max_batch_samples = 2048"
    );
}

#[test]
fn clipped_and_flat_signals_are_flagged_not_dropped() {
    let l = BatchLimits::default();
    let clipped: Vec<f32> = sine(2048, 12_800.0, 3.0)
        .into_iter()
        .map(|x| x.clamp(-2.0, 2.0))
        .collect();
    let b = check_vibration_batch(0.0, 12_800.0, "m/s^2", &clipped, &l).unwrap();
    match b.flags.as_slice() {
        [InputProblem::Clipped {
            samples,
            level_m_s2,
        }] => {
            assert!(*samples > 100, "{samples}");
            assert!((level_m_s2 - 2.0).abs() < 1e-6);
        }
        other => panic!("{other:?}"),
    }
    let flat = check_assembled_batch(0.0, 1000.0, vec![0.0; 256], &l).unwrap();
    assert_eq!(flat.flags[0].kind(), ProblemKind::Flatline);
    // noise-like signal with a single sharp peak: not clipped
    let mut spiky = sine(2048, 12_800.0, 1.0);
    spiky[500] = 8.0;
    let b = check_vibration_batch(0.0, 12_800.0, "m/s^2", &spiky, &l).unwrap();
    assert!(b.flags.is_empty(), "{:?}", b.flags);
}

#[test]
fn stream_problems_come_from_the_window() {
    let mut w = RollingWindow::new(WindowConfig::default());
    let batch = [0.0; 100];
    let mut step = |stamp: f64, rate: f64| {
        let r = w.push(stamp, rate, &batch);
        continuity_problem(&r, rate).map(|p| p.kind())
    };
    assert_eq!(step(0.0, 1000.0), None);
    assert_eq!(step(0.0, 1000.0), Some(ProblemKind::DuplicateStamp));
    assert_eq!(step(0.05, 1000.0), Some(ProblemKind::OutOfOrderStamp));
    assert_eq!(step(0.1, 1000.0), None);
    assert_eq!(step(0.5, 1000.0), Some(ProblemKind::Gap));
    assert_eq!(step(0.6, 2000.0), Some(ProblemKind::RateChanged));
    assert_eq!(step(0.65, 2000.0), None);
}

#[test]
fn speed_samples_are_refused_held_or_flagged() {
    let l = SpeedLimits::default();
    let mut f = SpeedFilter::default();
    let rpm = SpeedUnit::Rpm;
    let k = |r: Result<AcceptedSpeed, InputProblem>| r.unwrap_err().kind();
    assert_eq!(k(f.check(f64::NAN, rpm, &l)), ProblemKind::SpeedNotFinite);
    assert_eq!(
        k(f.check(f64::INFINITY, rpm, &l)),
        ProblemKind::SpeedNotFinite
    );
    assert_eq!(k(f.check(-5.0, rpm, &l)), ProblemKind::SpeedNegative);
    assert_eq!(k(f.check(1e7, rpm, &l)), ProblemKind::SpeedTooHigh);
    assert_eq!(f.rpm(), None, "nothing bad was accepted");
    assert_eq!(f.check(1800.0, rpm, &l).unwrap().rpm, 1800.0);
    // a one-sample spike is refused and the next normal sample accepted
    assert_eq!(k(f.check(9000.0, rpm, &l)), ProblemKind::SpeedJump);
    assert_eq!(f.check(1790.0, rpm, &l).unwrap().rpm, 1790.0);
    // a real step: refused once, then confirmed
    assert_eq!(k(f.check(900.0, rpm, &l)), ProblemKind::SpeedJump);
    assert_eq!(f.check(905.0, rpm, &l).unwrap().rpm, 905.0);
    assert_eq!(f.rpm(), Some(905.0));
    // slowing down to a stop through ordinary steps: zero is accepted and flagged
    let mut g = SpeedFilter::default();
    let zero = g.check(0.0, SpeedUnit::Hz, &l).unwrap();
    assert_eq!(zero.flag, Some(InputProblem::SpeedZero));
    assert_eq!(g.check(10.0, SpeedUnit::Hz, &l).unwrap().rpm, 600.0);
}

//! Path combination and path reasons.

use super::*;

fn summary(signal: PathSignal, (fault, confidence): (Fault, f64)) -> PathSummary {
    let scores = FaultFamily::ALL
        .iter()
        .map(|&f| (f, if Fault::from(f) == fault { 5.0 } else { 0.0 }))
        .collect();
    PathSummary {
        signal,
        verdict: PathVerdict {
            fault,
            confidence,
            score_ratio: 0.0,
            decisive_ball: false,
            reason: String::new(),
        },
        scores,
    }
}

fn paths(raw: (Fault, f64), m2: (Fault, f64), m3: (Fault, f64)) -> Vec<PathSummary> {
    vec![
        summary(PathSignal::Raw, raw),
        summary(PathSignal::Prewhitened, m2),
        summary(PathSignal::Prewhitened, m3),
    ]
}

#[test]
fn the_raw_path_alone_names_a_fault_only_when_the_whitened_paths_point_at_it() {
    use Fault::{InnerRace, None as NoFault, OuterRace};
    let mut p = paths((InnerRace, 0.95), (NoFault, 0.9), (NoFault, 0.9));
    let (f, _, reason) = combine_paths(&p);
    assert_eq!(f, NoFault);
    assert!(reason.contains("only before pre-whitening"), "{reason}");
    // A scrap of a score after pre-whitening does not lean anywhere.
    p[1].scores[0].1 = 0.9 * MIN_LEAN_SCORE;
    assert_eq!(combine_paths(&p).0, NoFault);
    // Below detection, the whitened paths lean to the same family: kept.
    p[1].scores[0].1 = 1.0;
    assert_eq!(combine_paths(&p).0, InnerRace);
    // ... but a raw path below RAW_ALONE_CONFIDENCE is not enough.
    p[0].verdict.confidence = 0.85;
    assert_eq!(combine_paths(&p).0, NoFault);
    p[0].verdict.confidence = 0.95;
    // ... to another family: not.
    p[2].scores[1].1 = 2.0;
    assert_eq!(combine_paths(&p).0, NoFault);
    // A weak raw path alone needs a second path in any case.
    let mut weak = paths((OuterRace, 0.5), (NoFault, 0.9), (NoFault, 0.9));
    weak[1].scores[1].1 = 1.0;
    assert_eq!(combine_paths(&weak).0, NoFault);
}

#[test]
fn a_raw_path_that_disagrees_does_not_veto_the_prewhitened_paths() {
    use Fault::{InnerRace, None as NoFault, OuterRace};
    let p = paths((InnerRace, 0.6), (OuterRace, 0.6), (OuterRace, 0.6));
    assert_eq!(combine_paths(&p).0, OuterRace);
    // One pre-whitened path against a raw one: only when strong.
    let weak = paths((InnerRace, 0.6), (OuterRace, 0.6), (NoFault, 0.5));
    assert_eq!(combine_paths(&weak).0, NoFault);
    let strong = paths((InnerRace, 0.6), (OuterRace, 0.85), (NoFault, 0.5));
    assert_eq!(combine_paths(&strong).0, OuterRace);
}

#[test]
fn agreement_of_two_paths_or_one_strong_trusted_path_names_a_race_fault() {
    use Fault::{Cage, InnerRace, None as NoFault, OuterRace};
    let two = paths((OuterRace, 0.4), (OuterRace, 0.4), (NoFault, 0.5));
    let (f, conf, _) = combine_paths(&two);
    assert_eq!(f, OuterRace);
    assert!((conf - 0.4 * (2.0f64 / 3.0).sqrt()).abs() < 1e-12);
    let conflict = paths((NoFault, 0.4), (OuterRace, 0.9), (InnerRace, 0.9));
    assert_eq!(combine_paths(&conflict).0, NoFault);
    let cage = paths((Cage, 0.9), (Cage, 0.9), (NoFault, 0.9));
    assert_eq!(combine_paths(&cage).0, NoFault);
}

#[test]
fn without_prewhitened_paths_every_path_is_trusted() {
    let p = vec![
        summary(PathSignal::Raw, (Fault::InnerRace, 0.9)),
        summary(PathSignal::Raw, (Fault::None, 0.5)),
    ];
    assert_eq!(combine_paths(&p).0, Fault::InnerRace);
}

#[test]
fn a_path_reason_counts_significant_lines_as_integers() {
    use super::super::search::{FamilyFit, LineResult};
    let line = |kind: LineKind, weight: f64| LineResult {
        label: String::new(),
        kind,
        expected_hz: 100.0,
        found_hz: 100.0,
        ratio: 50.0,
        snr_db: 17.0,
        amplitude: 1.0,
        floor_amplitude: 0.1,
        significant: true,
        weight,
        bin: 0,
    };
    let fit = FamilyFit {
        family: FaultFamily::OuterRace,
        expected_hz: 100.0,
        fitted_hz: 100.0,
        slip: 1.0,
        lines: vec![
            line(LineKind::Harmonic { h: 1 }, 1.0),
            line(LineKind::Harmonic { h: 2 }, 1.0),
            line(LineKind::Harmonic { h: 3 }, 0.0),
            line(LineKind::Sideband { h: 1, m: 1 }, 0.5),
        ],
    };
    let v = FamilyVerdict {
        fit,
        score: 6.0,
        harmonic_score: 5.0,
        harmonics_found: 2.0,
        sidebands_found: 0.5,
        detected: true,
        decisive: false,
    };
    let p = classify_path(&[v], 0.5);
    assert_eq!(p.fault, Fault::OuterRace);
    assert!(
        p.reason.contains("2 harmonics and 1 sidebands"),
        "{}",
        p.reason
    );
    assert!(!p.reason.contains(".0 "), "{}", p.reason);
}

/// A family verdict with the given significant lines (kind, ratio) and score.
fn verdict_with(
    family: FaultFamily,
    lines: &[(LineKind, f64)],
    score: f64,
    detected: bool,
) -> FamilyVerdict {
    use crate::diagnosis::search::{FamilyFit, LineResult};
    let lines = lines
        .iter()
        .map(|&(kind, ratio)| LineResult {
            label: String::new(),
            kind,
            expected_hz: 100.0,
            found_hz: 100.0,
            ratio,
            snr_db: 10.0 * ratio.log10(),
            amplitude: 1.0,
            floor_amplitude: 0.1,
            significant: ratio >= 12.0,
            weight: 1.0,
            bin: 0,
        })
        .collect();
    FamilyVerdict {
        fit: FamilyFit {
            family,
            expected_hz: 100.0,
            fitted_hz: 100.0,
            slip: 1.0,
            lines,
        },
        score,
        harmonic_score: score,
        harmonics_found: 0.0,
        sidebands_found: 0.0,
        detected,
        decisive: false,
    }
}

#[test]
fn a_cage_comb_with_two_bsf_and_its_cage_sideband_is_a_ball_fault_and_a_lone_ball_line_is_not() {
    use crate::diagnosis::families::LineKind::{Harmonic, Sideband};
    let cage = verdict_with(
        FaultFamily::Cage,
        &[
            (Harmonic { h: 1 }, 400.0),
            (Harmonic { h: 2 }, 200.0),
            (Harmonic { h: 3 }, 50.0),
        ],
        20.0,
        true,
    );
    let ball = |lines: &[(LineKind, f64)]| verdict_with(FaultFamily::Ball, lines, 3.0, false);
    let quiet = |f| verdict_with(f, &[], 0.0, false);
    let families = |ball: FamilyVerdict, outer: FamilyVerdict| {
        vec![quiet(FaultFamily::InnerRace), outer, ball, cage.clone()]
    };
    // 2 x BSF and 2 x BSF + FTF over the cage comb: ball, its score with the comb's
    let pattern = [(Harmonic { h: 1 }, 37.0), (Sideband { h: 1, m: 1 }, 19.8)];
    let v = classify_path(
        &families(ball(&pattern), quiet(FaultFamily::OuterRace)),
        0.5,
    );
    assert_eq!(v.fault, Fault::Ball, "{}", v.reason);
    assert!(
        (v.confidence - strength(23.0)).abs() < 1e-12,
        "{}",
        v.confidence
    );
    assert!(v.reason.contains("cage-rate comb"), "{}", v.reason);
    // a lone 2 x BSF line (no sideband) over the comb: the cage or a ball, not named
    let v = classify_path(
        &families(
            ball(&[(Harmonic { h: 1 }, 37.0)]),
            quiet(FaultFamily::OuterRace),
        ),
        0.5,
    );
    assert_eq!(v.fault, Fault::None, "{}", v.reason);
    assert!(v.reason.contains("cage-rate modulation"), "{}", v.reason);
    // a sideband below significance does not make the pattern
    let weak = [(Harmonic { h: 1 }, 37.0), (Sideband { h: 1, m: 1 }, 7.7)];
    let v = classify_path(&families(ball(&weak), quiet(FaultFamily::OuterRace)), 0.5);
    assert_eq!(v.fault, Fault::None, "{}", v.reason);
    // a race fault detected on the path: the pattern does not name ball
    let outer = verdict_with(
        FaultFamily::OuterRace,
        &[(Harmonic { h: 1 }, 30.0)],
        4.0,
        true,
    );
    let v = classify_path(&families(ball(&pattern), outer), 0.5);
    assert_ne!(v.fault, Fault::Ball, "{}", v.reason);
    // the comb alone is the cage's
    let v = classify_path(&families(ball(&[]), quiet(FaultFamily::OuterRace)), 0.5);
    assert_eq!(v.fault, Fault::Cage, "{}", v.reason);
}

#[test]
fn a_strong_ball_fundamental_with_its_second_harmonic_at_the_conditional_level_is_detected() {
    use crate::diagnosis::families::LineKind::Harmonic;
    use crate::diagnosis::search::{FamilyFit, LineResult, Thresholds};
    // record 222's pre-whitened path: 2 x BSF at z 24.1, its 2nd harmonic at z 7.7
    let t = Thresholds {
        single: 14.8,
        pair: 10.8,
        conditional: (3.0f64 / 0.01).ln(),
        cells: 2600.0,
        slip_steps: 866,
        averages: 1.0,
    };
    let fit = |family, h1: f64, h2: f64, h2_weight: f64| FamilyFit {
        family,
        expected_hz: 141.1,
        fitted_hz: 139.8,
        slip: 0.991,
        lines: [(1, h1, 1.0), (2, h2, h2_weight), (3, 1.0, 1.0)]
            .into_iter()
            .map(|(h, ratio, weight)| LineResult {
                label: String::new(),
                kind: Harmonic { h },
                expected_hz: 141.1 * h as f64,
                found_hz: 139.8 * h as f64,
                ratio,
                snr_db: 10.0 * ratio.log10(),
                amplitude: 1.0,
                floor_amplitude: 0.1,
                significant: ratio >= t.pair,
                weight,
                bin: 0,
            })
            .collect(),
    };
    let detected = |f| judge_family(f, &t).detected;
    assert!(detected(fit(FaultFamily::Ball, 24.1, 7.7, 1.0)));
    // decisive: the fundamental ln 100 past the single-line threshold (14.8 + 4.6)
    assert!(judge_family(fit(FaultFamily::Ball, 24.1, 7.7, 1.0), &t).decisive);
    let past_single_only = judge_family(fit(FaultFamily::Ball, 18.0, 7.7, 1.0), &t);
    assert!(past_single_only.detected && !past_single_only.decisive);
    // the 2nd harmonic below the conditional level: a lone line, not a ball
    assert!(!detected(fit(FaultFamily::Ball, 24.1, 5.0, 1.0)));
    // the fundamental past the pair threshold only: not strong enough alone
    assert!(!detected(fit(FaultFamily::Ball, 13.0, 7.7, 1.0)));
    // the 2nd harmonic on another family's comb does not follow the fundamental
    assert!(!detected(fit(FaultFamily::Ball, 24.1, 7.7, 0.5)));
    // the rule is the ball's: a race family needs its two significant harmonics
    assert!(!detected(fit(FaultFamily::OuterRace, 24.1, 7.7, 1.0)));
}

#[test]
fn the_conditional_threshold_is_one_lines_window_at_its_false_alarm_and_off_for_averages() {
    use crate::bearing::FaultOrders;
    use crate::diagnosis::search::{thresholds, CONDITIONAL_FALSE_ALARM};
    use crate::diagnosis::AnalysisConfig;
    let orders = FaultOrders {
        ftf: 0.398,
        bpfo: 3.585,
        bpfi: 5.415,
        bsf: 2.357,
    };
    let config = AnalysisConfig::default();
    let at = |averages| thresholds(&orders, &FaultFamily::ALL, 29.95, 0.1, averages, &config);
    let one = at(1.0);
    let window = (2 * config.line_halfwidth_bins + 1) as f64;
    assert!((one.conditional - (window / CONDITIONAL_FALSE_ALARM).ln()).abs() < 1e-12);
    // far below the searched thresholds: the line is looked for at one spot only
    assert!(one.conditional < 0.6 * one.pair && one.pair < one.single);
    // an average of spectra (the monitor's evidence): never, its lines must follow the
    // block's diagnosis
    let averaged = at(8.0);
    assert!(averaged.conditional.is_infinite(), "{averaged:?}");
    assert!(
        averaged.pair.is_finite() && averaged.pair < one.pair,
        "{averaged:?}"
    );
}

#[test]
fn a_decisive_ball_path_names_the_ball_alone_and_cage_lines_below_detection_do_not_rival_it() {
    use crate::diagnosis::families::LineKind::Harmonic;
    use Fault::{Ball, InnerRace, None as NoFault};
    // combination: one pre-whitened path names ball; only a decisive one suffices
    let mut p = paths((NoFault, 0.5), (Ball, 0.4), (NoFault, 0.7));
    assert_eq!(combine_paths(&p).0, NoFault, "a ball needs two paths");
    p[1].verdict.decisive_ball = true;
    let (fault, conf, reason) = combine_paths(&p);
    assert_eq!(fault, Ball, "{reason}");
    assert!((conf - 0.4 * (1.0f64 / 3.0).sqrt()).abs() < 1e-12);
    // ... but not against another trusted path's family
    let mut conflict = paths((NoFault, 0.5), (Ball, 0.4), (InnerRace, 0.5));
    conflict[1].verdict.decisive_ball = true;
    assert_eq!(combine_paths(&conflict).0, NoFault);
    // one path: a ball with a cage score of half its own, the cage not detected
    let mut ball = verdict_with(FaultFamily::Ball, &[(Harmonic { h: 1 }, 28.8)], 2.0, true);
    ball.decisive = true;
    let cage = |detected| {
        verdict_with(
            FaultFamily::Cage,
            &[(Harmonic { h: 2 }, 13.0)],
            1.0,
            detected,
        )
    };
    let quiet = |f| verdict_with(f, &[], 0.0, false);
    let families = |cage| {
        vec![
            quiet(FaultFamily::InnerRace),
            quiet(FaultFamily::OuterRace),
            ball.clone(),
            cage,
        ]
    };
    let v = classify_path(&families(cage(false)), 0.5);
    assert_eq!(v.fault, Ball, "{}", v.reason);
    assert!(v.decisive_ball && v.score_ratio == 0.0, "{v:?}");
    assert!(
        v.reason
            .contains("alone past the whole search's threshold, decisive"),
        "{}",
        v.reason
    );
    // a detected cage is another explanation: not named
    let v = classify_path(&families(cage(true)), 0.5);
    assert_eq!(v.fault, NoFault, "{}", v.reason);
    assert!(!v.decisive_ball);
    // an inner-race score of half the ball's still rivals it
    let mut rival = families(cage(false));
    rival[0] = verdict_with(
        FaultFamily::InnerRace,
        &[(Harmonic { h: 1 }, 13.0)],
        1.0,
        false,
    );
    assert_eq!(classify_path(&rival, 0.5).fault, NoFault);
}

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

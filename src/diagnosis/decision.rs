//! From family fits to a verdict: shared lines, harmonic consistency, margin, paths.

use super::families::{FaultFamily, LineKind};
use super::search::{kind_weight, line_evidence, FamilyFit, Thresholds};
use serde::Serialize;

/// The classification.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Fault {
    InnerRace,
    OuterRace,
    Ball,
    Cage,
    None,
}

impl Fault {
    /// The wire and JSON name: `inner_race`, `outer_race`, `ball`, `cage`, `none`.
    pub fn name(self) -> &'static str {
        match self {
            Fault::InnerRace => "inner_race",
            Fault::OuterRace => "outer_race",
            Fault::Ball => "ball",
            Fault::Cage => "cage",
            Fault::None => "none",
        }
    }
}

impl From<FaultFamily> for Fault {
    fn from(f: FaultFamily) -> Fault {
        match f {
            FaultFamily::InnerRace => Fault::InnerRace,
            FaultFamily::OuterRace => Fault::OuterRace,
            FaultFamily::Ball => Fault::Ball,
            FaultFamily::Cage => Fault::Cage,
        }
    }
}

/// A family fit with its evidence and detection.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyVerdict {
    #[serde(flatten)]
    pub fit: FamilyFit,
    /// Sum over significant lines of weight x kind weight x (-ln p) [nats].
    pub score: f64,
    /// The harmonics' part of the score (orders the explaining-away).
    pub harmonic_score: f64,
    /// Significant harmonics (weighted: a shared line counts 0.5).
    pub harmonics_found: f64,
    /// Significant sidebands and supporting lines (weighted).
    pub sidebands_found: f64,
    /// Passed the harmonic-consistency rule of its family.
    pub detected: bool,
}

/// Halve the weight of every significant line of `fit` that lies on `comb_hz` (another
/// family's extended comb), within `tolerance_bins` plus the comb's slip uncertainty
/// (`slip_step` x frequency).
fn halve_lines_on_comb(
    fit: &mut FamilyFit,
    comb_hz: &[f64],
    step_hz: f64,
    tolerance_bins: f64,
    slip_step: f64,
) {
    for line in fit.lines.iter_mut().filter(|l| l.significant) {
        let hz = line.found_hz;
        if comb_hz
            .iter()
            .any(|&c| (c - hz).abs() <= tolerance_bins * step_hz + slip_step * c)
        {
            line.weight = line.weight.min(0.0);
        }
    }
}

/// Greedy explaining-away. Families are judged on their own; then, strongest harmonic
/// comb first (sidebands do not count for the order: they are secondary evidence),
/// every family that is (still) detected "explains" its extended comb (see
/// [`super::families::extended_comb`]): the significant lines of the families not yet
/// processed that lie on it count half. A family thus cannot win with lines that a
/// stronger family already accounts for (e.g. 2 x BPFI vs 3 x BPFO of a 6205).
pub fn explain_away(
    fits: Vec<FamilyFit>,
    thresholds: &Thresholds,
    comb_of: impl Fn(&FamilyFit) -> Vec<f64>,
    step_hz: f64,
    tolerance_bins: f64,
    slip_step: f64,
) -> Vec<FamilyVerdict> {
    let mut fits = fits;
    let mut order: Vec<(usize, f64)> = fits
        .iter()
        .enumerate()
        .map(|(i, f)| (i, judge_family(f.clone(), thresholds)))
        .filter(|(_, v)| v.detected)
        .map(|(i, v)| (i, v.harmonic_score))
        .collect();
    order.sort_by(|a, b| b.1.total_cmp(&a.1));
    let mut done: Vec<usize> = Vec::new();
    for (i, _) in order {
        done.push(i);
        let Some(fit) = fits.get(i) else { continue };
        if !judge_family(fit.clone(), thresholds).detected {
            continue;
        }
        let comb = comb_of(fit);
        for (j, other) in fits.iter_mut().enumerate() {
            if !done.contains(&j) {
                halve_lines_on_comb(other, &comb, step_hz, tolerance_bins, slip_step);
            }
        }
    }
    fits.into_iter()
        .map(|f| judge_family(f, thresholds))
        .collect()
}

/// Sidebands and supporting lines weigh no more than their carrier harmonic (0.5 when the
/// carrier is not significant): a sideband of a line that another family explains, or
/// of no line at all, is weaker evidence.
fn inherit_carrier_weights(fit: &mut FamilyFit) {
    let carrier: Vec<(u32, f64)> = fit
        .lines
        .iter()
        .filter_map(|l| match l.kind {
            LineKind::Harmonic { h } => Some((h, if l.significant { l.weight } else { 0.5 })),
            _ => None,
        })
        .collect();
    for l in fit.lines.iter_mut() {
        if let LineKind::Sideband { h, .. } = l.kind {
            let w = carrier
                .iter()
                .find(|(c, _)| *c == h)
                .map_or(0.5, |(_, w)| *w);
            l.weight = l.weight.min(w);
        }
    }
}

/// Evidence and the harmonic-consistency rule of one family:
/// - inner race: >= 2 harmonics, or the fundamental past the single-line threshold
///   plus >= 1 shaft sideband;
/// - outer race: >= 2 harmonics;
/// - ball: >= 3 harmonics, or >= 2 harmonics plus >= 1 FTF sideband / odd-BSF line;
/// - cage: >= 3 harmonics.
///
/// All counts are at ONE common slip, weighted (a shared line counts 0.5, a line in
/// a masked look-alike window 0); at least one harmonic must be claimed by no other
/// family, and the fundamental's group (the fundamental, or one of its sidebands) must be
/// present unless >= 3 harmonics are: two higher harmonics alone are more likely a
/// coincidence with lines of another source (e.g. k x BPFI - m x f_r of another bearing).
pub fn judge_family(mut fit: FamilyFit, thresholds: &Thresholds) -> FamilyVerdict {
    inherit_carrier_weights(&mut fit);
    let (mut score, mut harmonic_score) = (0.0, 0.0);
    let (mut harmonics_found, mut sidebands_found) = (0.0, 0.0);
    let mut strong_fundamental = false;
    let mut unshared_harmonic = false;
    let mut first_group = false;
    for l in fit.lines.iter().filter(|l| l.significant) {
        first_group |= l.weight > 0.0
            && matches!(
                l.kind,
                LineKind::Harmonic { h: 1 }
                    | LineKind::Sideband { h: 1, .. }
                    | LineKind::Support { k: 1 }
            );
        let evidence = l.weight * kind_weight(&l.kind) * line_evidence(l.ratio, thresholds.pair);
        score += evidence;
        match l.kind {
            LineKind::Harmonic { h } => {
                harmonic_score += evidence;
                harmonics_found += l.weight;
                unshared_harmonic |= l.weight >= 1.0;
                if h == 1 && l.weight >= 1.0 && l.ratio >= thresholds.single {
                    strong_fundamental = true;
                }
            }
            _ => sidebands_found += l.weight,
        }
    }
    let detected = unshared_harmonic
        && (first_group || harmonics_found >= 3.0)
        && match fit.family {
            FaultFamily::InnerRace => {
                harmonics_found >= 2.0 || (strong_fundamental && sidebands_found >= 1.0)
            }
            FaultFamily::OuterRace => harmonics_found >= 2.0,
            FaultFamily::Ball => {
                harmonics_found >= 3.0 || (harmonics_found >= 2.0 && sidebands_found >= 1.0)
            }
            FaultFamily::Cage => harmonics_found >= 3.0,
        };
    FamilyVerdict {
        fit,
        score,
        harmonic_score,
        harmonics_found,
        sidebands_found,
        detected,
    }
}

/// The verdict of one processing path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathVerdict {
    pub fault: Fault,
    /// 0-1: strength of the winner x (1 - second / best score).
    pub confidence: f64,
    /// Second-best family score / best family score (0 when no competitor).
    pub score_ratio: f64,
    pub reason: String,
}

/// Significant lines that count for the family (weight > 0): harmonics, or the others.
fn count_lines(v: &FamilyVerdict, harmonics: bool) -> usize {
    v.fit
        .lines
        .iter()
        .filter(|l| l.significant && l.weight > 0.0)
        .filter(|l| matches!(l.kind, LineKind::Harmonic { .. }) == harmonics)
        .count()
}

/// Score at which the strength is 1 - 1/e (about four lines just past the threshold).
pub const STRENGTH_SCALE: f64 = 4.0;

/// Strength 0-1 of a family score: 1 - exp(-score / 4).
pub fn strength(score: f64) -> f64 {
    1.0 - (-score.max(0.0) / STRENGTH_SCALE).exp()
}

/// Choose among detected families: the best score must beat every other family's score
/// by the margin (`max_score_ratio`; half of it for ball and cage, which must also be
/// the only detected family). Otherwise `none` ("ambiguous"). A cage comb with any
/// significant ball line is `none` too: a rolling element that is damaged also modulates
/// its impacts at the cage rate (FTF), so the two are not told apart by the FTF comb.
pub fn classify_path(verdicts: &[FamilyVerdict], max_score_ratio: f64) -> PathVerdict {
    let best = verdicts
        .iter()
        .filter(|v| v.detected)
        .max_by(|a, b| a.score.total_cmp(&b.score));
    let Some(best) = best else {
        let top = verdicts.iter().map(|v| v.score).fold(0.0, f64::max);
        return PathVerdict {
            fault: Fault::None,
            confidence: 1.0 - strength(top),
            score_ratio: 0.0,
            reason: "no family passes its harmonic-consistency rule".into(),
        };
    };
    let family = best.fit.family;
    if family == FaultFamily::Cage {
        let ball_lines = verdicts
            .iter()
            .filter(|v| v.fit.family == FaultFamily::Ball)
            .flat_map(|v| v.fit.lines.iter())
            .filter(|l| l.significant && l.weight > 0.0)
            .count();
        if ball_lines > 0 {
            return PathVerdict {
                fault: Fault::None,
                confidence: 0.0,
                score_ratio: 0.0,
                reason: format!(
                    "cage-rate modulation with {ball_lines} rolling-element line(s): a damaged \
                     ball (its impacts vary once per cage turn) or the cage, not named"
                ),
            };
        }
    }
    let second = verdicts
        .iter()
        .filter(|v| v.fit.family != family)
        .map(|v| v.score)
        .fold(0.0, f64::max);
    let others: Vec<&str> = verdicts
        .iter()
        .filter(|v| v.detected && v.fit.family != family)
        .map(|v| v.fit.family.name())
        .collect();
    let others_detected = !others.is_empty();
    let ratio = if best.score > 0.0 {
        second / best.score
    } else {
        1.0
    };
    let demanding = matches!(family, FaultFamily::Ball | FaultFamily::Cage);
    let limit = if demanding {
        0.5 * max_score_ratio
    } else {
        max_score_ratio
    };
    if ratio >= limit || (demanding && others_detected) {
        return PathVerdict {
            fault: Fault::None,
            confidence: 0.5 * (1.0 - strength(best.score)),
            score_ratio: ratio,
            reason: format!(
                "ambiguous: {} leads, second family scores {:.0} % of it (limit {:.0} %){}",
                family.name(),
                100.0 * ratio,
                100.0 * limit,
                if others_detected {
                    format!(", also detected: {}", others.join(", "))
                } else {
                    String::new()
                }
            ),
        };
    }
    PathVerdict {
        fault: family.into(),
        confidence: strength(best.score) * (1.0 - ratio),
        score_ratio: ratio,
        reason: format!(
            "{} detected: {} harmonics and {} sidebands or supporting lines significant, score {:.0}",
            family.name(),
            count_lines(best, true),
            count_lines(best, false),
            best.score
        ),
    }
}

/// Path confidence from which one path alone may name a race fault (strength >= 0.8,
/// i.e. a score of about 6.4: several lines well past the pair threshold, no competitor).
pub const SINGLE_PATH_CONFIDENCE: f64 = 0.8;

/// What signal a path demodulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PathSignal {
    /// The raw acceleration: deterministic components (tones, their beats) are still in it.
    Raw,
    /// The cepstrally pre-whitened signal: discrete spectral components removed, so
    /// envelope lines come from (cyclo-stationary) impacts, as a bearing fault's do.
    Prewhitened,
}

/// Path confidence from which the raw path alone may name a fault (when the pre-whitened
/// paths lean to the same family): it competes with the deterministic-tone explanation,
/// so it must be stronger than a trusted single path. A dev-set figure with its margin:
/// between the healthy drive-end channel of CWRU fan-end record 302 (raw path 0.80, a
/// false alarm) and a jittered inner-race impulse train at -10 dB in white noise (0.99).
pub const RAW_ALONE_CONFIDENCE: f64 = 0.9;

/// What [`combine_paths`] needs of one path.
#[derive(Debug, Clone, PartialEq)]
pub struct PathSummary {
    pub signal: PathSignal,
    pub verdict: PathVerdict,
    /// Every family's score on this path (detected or not).
    pub scores: Vec<(FaultFamily, f64)>,
}

/// The family with the largest score summed over the pre-whitened paths, if any scores.
fn whitened_leader(paths: &[PathSummary]) -> Option<Fault> {
    FaultFamily::ALL
        .iter()
        .map(|&f| {
            let total: f64 = paths
                .iter()
                .filter(|p| p.signal == PathSignal::Prewhitened)
                .flat_map(|p| p.scores.iter())
                .filter(|(g, _)| *g == f)
                .map(|(_, s)| s)
                .sum();
            (f, total)
        })
        .filter(|(_, total)| *total > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(f, _)| f.into())
}

/// Combine the verdicts of several paths (M1 raw, M2 pre-whitened, M3 band):
/// - the trusted paths are the pre-whitened ones (all paths when none ran). A fault that
///   only the raw path names is kept only when the pre-whitened paths, below detection,
///   still point at the same family (largest summed score): a comb that vanishes after
///   pre-whitening is made of discrete tones (beats of deterministic components),
///   which a bearing fault's jittered impacts are not (measured on the CWRU fan-end
///   outer-race records, whose raw path alone shows an inner-race-like comb with no
///   trace of it after pre-whitening); and the raw path must then be very strong
///   ([`RAW_ALONE_CONFIDENCE`]);
/// - trusted paths naming two different faults -> `none` (conflict);
/// - a fault needs two agreeing paths (the raw path's agreement counts), except an
///   inner- or outer-race verdict of one path that is strong and unambiguous (path
///   confidence >= [`SINGLE_PATH_CONFIDENCE`]); a cage fault needs all paths;
/// - confidence = mean confidence of the agreeing paths x sqrt(agreeing / run).
pub fn combine_paths(paths: &[PathSummary]) -> (Fault, f64, String) {
    let any_whitened = paths.iter().any(|p| p.signal == PathSignal::Prewhitened);
    let raw_only: Vec<&PathVerdict> = paths
        .iter()
        .filter(|p| any_whitened && p.signal == PathSignal::Raw && p.verdict.fault != Fault::None)
        .map(|p| &p.verdict)
        .collect();
    let mut named: Vec<&PathVerdict> = paths
        .iter()
        .filter(|p| !any_whitened || p.signal == PathSignal::Prewhitened)
        .map(|p| &p.verdict)
        .filter(|v| v.fault != Fault::None)
        .collect();
    if named.is_empty() {
        if let Some(raw) = raw_only.first() {
            if whitened_leader(paths) != Some(raw.fault) || raw.confidence < RAW_ALONE_CONFIDENCE {
                return (
                    Fault::None,
                    0.0,
                    format!(
                        "{:?} seen only before pre-whitening, with no trace of it after \
                         (discrete tones, not impacts): no diagnosis",
                        raw.fault
                    ),
                );
            }
            named = raw_only.clone();
        }
    }
    let Some(first) = named.first() else {
        let conf = paths
            .iter()
            .map(|p| p.verdict.confidence)
            .fold(1.0, f64::min);
        return (Fault::None, conf, "no path names a fault".into());
    };
    if named.iter().any(|p| p.fault != first.fault) {
        let list: Vec<String> = named.iter().map(|p| format!("{:?}", p.fault)).collect();
        return (
            Fault::None,
            0.0,
            format!("paths disagree ({}): no diagnosis", list.join(" vs ")),
        );
    }
    let agreeing: Vec<&PathVerdict> = paths
        .iter()
        .map(|p| &p.verdict)
        .filter(|p| p.fault == first.fault)
        .collect();
    let n_run = paths.len().max(1) as f64;
    let n_agree = agreeing.len() as f64;
    let strong_single = matches!(first.fault, Fault::InnerRace | Fault::OuterRace)
        && named.iter().any(|p| p.confidence >= SINGLE_PATH_CONFIDENCE);
    let needed = match first.fault {
        Fault::Cage => paths.len(),
        _ if strong_single => 1,
        _ => paths.len().min(2),
    };
    if agreeing.len() < needed {
        return (
            Fault::None,
            0.0,
            format!(
                "{:?} seen by {} of {} paths (needs {needed}): no diagnosis",
                first.fault,
                agreeing.len(),
                paths.len()
            ),
        );
    }
    let mean = agreeing.iter().map(|p| p.confidence).sum::<f64>() / n_agree;
    let conf = (mean * (n_agree / n_run).sqrt()).clamp(0.0, 1.0);
    (
        first.fault,
        conf,
        format!("{} of {} paths agree", agreeing.len(), paths.len()),
    )
}

#[cfg(test)]
mod tests {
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
}

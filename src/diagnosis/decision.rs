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
            line.weight = line.weight.min(0.5);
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

/// Score at which the strength is 1 - 1/e (about four lines just past the threshold).
pub const STRENGTH_SCALE: f64 = 4.0;

/// Strength 0-1 of a family score: 1 - exp(-score / 4).
pub fn strength(score: f64) -> f64 {
    1.0 - (-score.max(0.0) / STRENGTH_SCALE).exp()
}

/// Choose among detected families: the best score must beat every other family's score
/// by the margin (`max_score_ratio`; half of it for ball and cage, which must also be
/// the only detected family). Otherwise `none` ("ambiguous").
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
            "{} detected: {:.1} harmonics, {:.1} sidebands, score {:.0}",
            family.name(),
            best.harmonics_found,
            best.sidebands_found,
            best.score
        ),
    }
}

/// Path confidence from which one path alone may name a race fault (strength >= 0.8,
/// i.e. a score of about 6.4: several lines well past the pair threshold, no competitor).
pub const SINGLE_PATH_CONFIDENCE: f64 = 0.8;

/// Combine the verdicts of several paths (M1 raw, M2 pre-whitened, M3 band):
/// - paths naming two different faults -> `none` (conflict);
/// - a fault needs at least two agreeing paths when two or more ran (one path against
///   the others' `none` is a disagreement -> `none`), except an inner- or outer-race
///   verdict whose single path is strong and unambiguous (path confidence >=
///   [`SINGLE_PATH_CONFIDENCE`]); a cage fault needs all paths;
/// - confidence = mean confidence of the agreeing paths x sqrt(agreeing / run).
pub fn combine_paths(paths: &[PathVerdict]) -> (Fault, f64, String) {
    let named: Vec<&PathVerdict> = paths.iter().filter(|p| p.fault != Fault::None).collect();
    let Some(first) = named.first() else {
        let conf = paths.iter().map(|p| p.confidence).fold(1.0, f64::min);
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
    let n_run = paths.len().max(1) as f64;
    let n_agree = named.len() as f64;
    let strong_single = matches!(first.fault, Fault::InnerRace | Fault::OuterRace)
        && named.iter().any(|p| p.confidence >= SINGLE_PATH_CONFIDENCE);
    let needed = match first.fault {
        Fault::Cage => paths.len(),
        _ if strong_single => 1,
        _ => paths.len().min(2),
    };
    if named.len() < needed {
        return (
            Fault::None,
            0.0,
            format!(
                "{:?} seen by {} of {} paths (needs {needed}): no diagnosis",
                first.fault,
                named.len(),
                paths.len()
            ),
        );
    }
    let mean = named.iter().map(|p| p.confidence).sum::<f64>() / n_agree;
    let conf = (mean * (n_agree / n_run).sqrt()).clamp(0.0, 1.0);
    (
        first.fault,
        conf,
        format!("{} of {} paths agree", named.len(), paths.len()),
    )
}

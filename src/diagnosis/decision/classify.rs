//! The verdict of one processing path: the best detected family, if it wins by the margin.

use super::{FamilyVerdict, Fault};
use crate::diagnosis::families::{FaultFamily, LineKind};
use serde::Serialize;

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

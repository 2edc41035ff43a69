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
    /// A ball named with a decisive fundamental ([`FamilyVerdict::decisive`]): the path
    /// may name it alone (see [`super::combine_paths`]).
    pub decisive_ball: bool,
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

/// A damaged ball's own pattern on top of a cage-rate comb: a 2 x BSF harmonic and one
/// of its +-FTF sidebands, both significant and claimed by no stronger family. A ball
/// defect strikes the races once per spin turn (2 x BSF) and is carried in and out of
/// the load zone once per cage turn, which modulates every impact at FTF: the FTF comb
/// and the 2 x BSF +- FTF lines together. A cage fault alone gives the comb without
/// the 2 x BSF lines; a cage comb with a lone ball line stays `none`.
fn ball_signature(ball: &FamilyVerdict) -> bool {
    let counts = |l: &&crate::diagnosis::search::LineResult| l.significant && l.weight > 0.0;
    let lines: Vec<_> = ball.fit.lines.iter().filter(counts).collect();
    let harmonic = lines
        .iter()
        .any(|l| matches!(l.kind, LineKind::Harmonic { .. }));
    let sideband = lines
        .iter()
        .any(|l| matches!(l.kind, LineKind::Sideband { .. }));
    harmonic && sideband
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
            decisive_ball: false,
            reason: "no family passes its harmonic-consistency rule".into(),
        };
    };
    let mut family = best.fit.family;
    let mut best = best;
    // the cage comb that is part of a ball fault's pattern: its score joins the ball's
    let mut cage_partner = 0.0;
    if family == FaultFamily::Cage {
        let ball = verdicts.iter().find(|v| v.fit.family == FaultFamily::Ball);
        let ball_lines = ball
            .iter()
            .flat_map(|v| v.fit.lines.iter())
            .filter(|l| l.significant && l.weight > 0.0)
            .count();
        let race_detected = verdicts.iter().any(|v| {
            v.detected
                && matches!(
                    v.fit.family,
                    FaultFamily::InnerRace | FaultFamily::OuterRace
                )
        });
        match ball {
            Some(ball) if ball_signature(ball) && !race_detected => {
                family = FaultFamily::Ball;
                cage_partner = best.score;
                best = ball;
            }
            _ if ball_lines > 0 => {
                return PathVerdict {
                    fault: Fault::None,
                    confidence: 0.0,
                    score_ratio: 0.0,
                    decisive_ball: false,
                    reason: format!(
                        "cage-rate modulation with {ball_lines} rolling-element line(s): a damaged \
                         ball (its impacts vary once per cage turn) or the cage, not named"
                    ),
                };
            }
            _ => {}
        }
    }
    let partner = |f: FaultFamily| cage_partner > 0.0 && f == FaultFamily::Cage;
    let score = best.score + cage_partner;
    // cage-rate lines below the cage's own detection are part of a ball's pattern (the
    // cage carries the damaged ball round), not a rival explanation of its lines
    let ball_modulation = |v: &FamilyVerdict| {
        family == FaultFamily::Ball && v.fit.family == FaultFamily::Cage && !v.detected
    };
    let second = verdicts
        .iter()
        .filter(|v| v.fit.family != family && !partner(v.fit.family) && !ball_modulation(v))
        .map(|v| v.score)
        .fold(0.0, f64::max);
    let others: Vec<&str> = verdicts
        .iter()
        .filter(|v| v.detected && v.fit.family != family && !partner(v.fit.family))
        .map(|v| v.fit.family.name())
        .collect();
    let others_detected = !others.is_empty();
    let ratio = if score > 0.0 { second / score } else { 1.0 };
    let demanding = matches!(family, FaultFamily::Ball | FaultFamily::Cage);
    let limit = if demanding {
        0.5 * max_score_ratio
    } else {
        max_score_ratio
    };
    if ratio >= limit || (demanding && others_detected) {
        return PathVerdict {
            fault: Fault::None,
            confidence: 0.5 * (1.0 - strength(score)),
            score_ratio: ratio,
            decisive_ball: false,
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
    let harmonics = count_lines(best, true);
    let supporting = count_lines(best, false);
    let decisive_ball = family == FaultFamily::Ball && best.decisive;
    let how = if cage_partner > 0.0 {
        " (with its cage-rate comb)".to_string()
    } else if family == FaultFamily::Ball && harmonics < 2 && supporting == 0 {
        format!(
            " (the fundamental alone past the whole search's threshold{}, and its 2nd \
             harmonic at twice its frequency)",
            if decisive_ball { ", decisive" } else { "" }
        )
    } else {
        String::new()
    };
    PathVerdict {
        fault: family.into(),
        confidence: strength(score) * (1.0 - ratio),
        score_ratio: ratio,
        decisive_ball,
        reason: format!(
            "{} detected: {harmonics} harmonics and {supporting} sidebands or supporting lines \
             significant, score {score:.0}{how}",
            family.name(),
        ),
    }
}

//! From family fits to a verdict: shared lines and harmonic consistency (here), the
//! choice among families on one path (`classify`), the combination of paths (`paths`).

use super::families::{FaultFamily, LineKind};
use super::search::{kind_weight, line_evidence, FamilyFit, Thresholds};
use serde::Serialize;

mod classify;
mod paths;
#[cfg(test)]
mod tests;

pub use classify::{classify_path, strength, PathVerdict, STRENGTH_SCALE};
pub use paths::{
    combine_paths, PathSignal, PathSummary, MIN_LEAN_SCORE, RAW_ALONE_CONFIDENCE,
    SINGLE_PATH_CONFIDENCE,
};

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
    /// The fault of a wire name ([`Fault::name`]); `None` for any other text.
    pub fn from_name(name: &str) -> Option<Fault> {
        [
            Fault::InnerRace,
            Fault::OuterRace,
            Fault::Ball,
            Fault::Cage,
            Fault::None,
        ]
        .into_iter()
        .find(|f| f.name() == name)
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
    /// Detected, with its fundamental (claimed by no other family) past the single-line
    /// threshold by [`DECISIVE_MARGIN`]: alone, a false alarm of the whole search with
    /// under 1/100 of its probability. A ball named so needs no second path.
    pub decisive: bool,
}

/// Nats past the single-line threshold for a fundamental to be decisive: ln 100.
pub const DECISIVE_MARGIN: f64 = 4.605_170_185_988_091;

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

/// The 2nd harmonic of `fit`, claimed by no other family, past the conditional level.
fn second_harmonic_follows(fit: &FamilyFit, thresholds: &Thresholds) -> bool {
    fit.lines.iter().any(|l| {
        matches!(l.kind, LineKind::Harmonic { h: 2 })
            && l.weight >= 1.0
            && l.ratio >= thresholds.conditional
    })
}

/// Evidence and the harmonic-consistency rule of one family:
/// - inner race: >= 2 harmonics, or the fundamental past the single-line threshold
///   plus >= 1 shaft sideband;
/// - outer race: >= 2 harmonics;
/// - ball: >= 3 harmonics, or >= 2 harmonics plus >= 1 FTF sideband / odd-BSF line, or
///   the fundamental past the single-line threshold with its 2nd harmonic past the
///   conditional one ([`Thresholds::conditional`]): a ball's impacts are weak and
///   irregular (the ball's spin axis wanders, the defect enters and leaves the contact
///   zone), so its harmonics smear and fade faster than a race fault's;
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
    let mut decisive_fundamental = false;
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
                    decisive_fundamental = l.ratio >= thresholds.single + DECISIVE_MARGIN;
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
                harmonics_found >= 3.0
                    || (harmonics_found >= 2.0 && sidebands_found >= 1.0)
                    || (strong_fundamental && second_harmonic_follows(&fit, thresholds))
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
        decisive: detected && decisive_fundamental,
    }
}

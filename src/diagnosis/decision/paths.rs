//! Combining the processing paths (M1 raw, M2 pre-whitened, M3 band) into one verdict.

use super::{Fault, PathVerdict};
use crate::diagnosis::families::FaultFamily;
use serde::Serialize;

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

/// Least summed score of the pre-whitened paths for them to lean to a family: one
/// harmonic at its threshold scores 1 ([`crate::diagnosis::search::line_evidence`]); a
/// lone sideband's half-weight scrap does not point anywhere (measured: on fan-end
/// OR007@3 1 HP, the monitor's first 2 s had a raw inner-race comb and a 0.26 inner-race
/// scrap at the slip range's edge after pre-whitening, and named inner race; with the
/// whole record, the pre-whitened paths lean to outer race).
pub const MIN_LEAN_SCORE: f64 = 1.0;

/// The family with the largest score summed over the pre-whitened paths, if one
/// scores at least [`MIN_LEAN_SCORE`].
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
        .filter(|(_, total)| *total >= MIN_LEAN_SCORE)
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
///   confidence >= [`SINGLE_PATH_CONFIDENCE`]) and a ball named with a decisive
///   fundamental ([`PathVerdict::decisive_ball`]: a ball's harmonics fade, so its
///   strength is one line's, which the log-scaled score does not show); a cage fault
///   needs all paths;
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
    let strong_single = (matches!(first.fault, Fault::InnerRace | Fault::OuterRace)
        && named.iter().any(|p| p.confidence >= SINGLE_PATH_CONFIDENCE))
        || named.iter().any(|p| p.decisive_ball);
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

//! The prognosis scoreboard, pure: one bearing's trend over a whole run to failure
//! (the last point is the end of life) -> lead times of the alarm stages before the end,
//! alarms in the first half of the life, and the IEEE PHM 2012 challenge's accuracy of
//! the remaining useful life estimated at cuts of the life.
//!
//! The engine is causal, so the estimate a record cut at point k would get is the one
//! the whole record's run made at k: the cuts need no second run.

use crate::trend::{AlarmStage, TrendPoint};
use serde::Serialize;

/// Where each life is cut, as fractions of its length: the challenge cut its test
/// bearings anywhere from early to late in their lives.
pub const CUT_FRACTIONS: [f64; 6] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.95];

/// The challenge's accuracy of one estimate: Er = 100 (true - estimated) / true,
/// A = exp(-ln(0.5) Er / 5) for Er <= 0 (late), exp(+ln(0.5) Er / 20) for Er > 0 (early).
/// An estimate that is unknown scores 0.
pub fn challenge_accuracy(true_rul_s: f64, estimated_rul_s: Option<f64>) -> f64 {
    estimated_rul_s.map_or(0.0, |est| {
        crate::trend::life::challenge_accuracy(true_rul_s, est)
    })
}

/// One cut: where, the truth, the estimate and its accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CutScore {
    pub fraction: f64,
    pub t_s: f64,
    pub true_rul_s: f64,
    pub rul_s: Option<f64>,
    pub rul_low_s: Option<f64>,
    pub rul_high_s: Option<f64>,
    pub accuracy: f64,
}

/// The figures of one life.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LifeScore {
    pub name: String,
    pub points: usize,
    pub end_s: f64,
    pub first_alert_s: Option<f64>,
    pub first_danger_s: Option<f64>,
    /// end - first alert [s].
    pub alert_lead_s: Option<f64>,
    /// end - first danger [s].
    pub danger_lead_s: Option<f64>,
    /// An alert (or danger) raised in the first half of the life.
    pub alert_in_first_half: bool,
    pub danger_in_first_half: bool,
    pub cuts: Vec<CutScore>,
    /// Mean accuracy over the cuts.
    pub mean_cut_accuracy: f64,
}

/// Scores one whole life (points in time order, the last one the end of life).
pub fn score_life(name: &str, points: &[TrendPoint]) -> LifeScore {
    let end_s = points.last().map_or(0.0, |p| p.t_s);
    let first = |stage: AlarmStage| points.iter().find(|p| p.alarm >= stage).map(|p| p.t_s);
    let first_alert_s = first(AlarmStage::Alert);
    let first_danger_s = first(AlarmStage::Danger);
    let half = 0.5 * end_s;
    let cuts: Vec<CutScore> = CUT_FRACTIONS
        .iter()
        .filter_map(|&fraction| {
            let k = ((fraction * points.len() as f64).round() as usize).clamp(1, points.len()) - 1;
            let p = points.get(k)?;
            let true_rul_s = end_s - p.t_s;
            (true_rul_s > 0.0).then(|| CutScore {
                fraction,
                t_s: p.t_s,
                true_rul_s,
                rul_s: p.rul.rul_s,
                rul_low_s: p.rul.low_s,
                rul_high_s: p.rul.high_s,
                accuracy: challenge_accuracy(true_rul_s, p.rul.rul_s),
            })
        })
        .collect();
    let mean_cut_accuracy = if cuts.is_empty() {
        0.0
    } else {
        cuts.iter().map(|c| c.accuracy).sum::<f64>() / cuts.len() as f64
    };
    LifeScore {
        name: name.to_string(),
        points: points.len(),
        end_s,
        first_alert_s,
        first_danger_s,
        alert_lead_s: first_alert_s.map(|t| end_s - t),
        danger_lead_s: first_danger_s.map(|t| end_s - t),
        alert_in_first_half: first_alert_s.is_some_and(|t| t < half),
        danger_in_first_half: first_danger_s.is_some_and(|t| t < half),
        cuts,
        mean_cut_accuracy,
    }
}

/// The figures over several lives.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrognosisFigures {
    pub lives: usize,
    pub danger_before_end: usize,
    /// Danger at least 10 minutes before the end.
    pub danger_10_min_before_end: usize,
    pub danger_in_first_half: usize,
    pub alert_in_first_half: usize,
    /// Mean of every cut's accuracy over every life.
    pub mean_cut_accuracy: f64,
}

/// Ten minutes [s]: the lead the goals ask of `danger`.
pub const DANGER_LEAD_GOAL_S: f64 = 600.0;

pub fn figures(lives: &[LifeScore]) -> PrognosisFigures {
    let accuracies: Vec<f64> = lives
        .iter()
        .flat_map(|l| l.cuts.iter().map(|c| c.accuracy))
        .collect();
    PrognosisFigures {
        lives: lives.len(),
        danger_before_end: lives
            .iter()
            .filter(|l| l.danger_lead_s.is_some_and(|s| s > 0.0))
            .count(),
        danger_10_min_before_end: lives
            .iter()
            .filter(|l| l.danger_lead_s.is_some_and(|s| s >= DANGER_LEAD_GOAL_S))
            .count(),
        danger_in_first_half: lives.iter().filter(|l| l.danger_in_first_half).count(),
        alert_in_first_half: lives.iter().filter(|l| l.alert_in_first_half).count(),
        mean_cut_accuracy: if accuracies.is_empty() {
            0.0
        } else {
            accuracies.iter().sum::<f64>() / accuracies.len() as f64
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_challenge_accuracy_halves_at_5_percent_late_and_20_percent_early() {
        assert!((challenge_accuracy(1000.0, Some(1000.0)) - 1.0).abs() < 1e-12);
        assert!((challenge_accuracy(1000.0, Some(1050.0)) - 0.5).abs() < 1e-12);
        assert!((challenge_accuracy(1000.0, Some(800.0)) - 0.5).abs() < 1e-12);
        assert!(challenge_accuracy(1000.0, Some(1100.0)) < challenge_accuracy(1000.0, Some(900.0)));
        assert_eq!(challenge_accuracy(1000.0, None), 0.0);
        assert_eq!(challenge_accuracy(0.0, Some(1.0)), 0.0);
    }
}

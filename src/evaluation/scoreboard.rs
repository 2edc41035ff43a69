//! Scores of a set of diagnosed cases: confusion matrix, recall, wrong families,
//! healthy checks.

use super::{Case, CaseKind, Part};
use crate::diagnosis::Fault;
use serde::Serialize;

/// One diagnosed case.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    #[serde(flatten)]
    pub case: Case,
    /// The verdict, or `None` when the diagnosis failed (`error` says why).
    pub verdict: Option<Fault>,
    pub confidence: f64,
    /// Margin of the truth over the best other family [nats of score], best path;
    /// for healthy cases minus the best detected family score (negative = a family
    /// was detected).
    pub margin: f64,
    pub reason: String,
    /// Per path: name and verdict.
    pub paths: Vec<(String, Fault)>,
    pub error: Option<String>,
    /// What the shell measured beside the verdict (investigated cases: where the lines
    /// are strongest).
    pub note: Option<String>,
}

impl CaseResult {
    /// Named the truth (a failed diagnosis is never right).
    pub fn right(&self) -> bool {
        self.verdict == Some(self.case.truth)
    }

    /// Named a fault family other than the truth.
    pub fn wrong_family(&self) -> bool {
        matches!(self.verdict, Some(v) if v != Fault::None && v != self.case.truth)
    }
}

/// Verdict columns of the confusion matrix.
pub const VERDICT_COLUMNS: [Fault; 5] = [
    Fault::InnerRace,
    Fault::OuterRace,
    Fault::Ball,
    Fault::Cage,
    Fault::None,
];

/// Truth rows of the confusion matrix.
pub const TRUTH_ROWS: [Fault; 3] = [Fault::InnerRace, Fault::OuterRace, Fault::Ball];

/// Right / total of one family.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Recall {
    pub family: Fault,
    pub right: usize,
    pub total: usize,
}

/// The figures of one set of fault cases and healthy checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    pub fault_records: usize,
    pub right: usize,
    pub wrong_family: usize,
    pub none: usize,
    pub failed: usize,
    pub recall: Vec<Recall>,
    pub healthy_checks: usize,
    pub healthy_none: usize,
}

impl Figures {
    /// `inner_race 20/20, outer_race 22/28, ball 0/13` (families with records only).
    pub fn recall_text(&self) -> String {
        let parts: Vec<String> = self
            .recall
            .iter()
            .filter(|r| r.total > 0)
            .map(|r| format!("{} {}/{}", r.family.name(), r.right, r.total))
            .collect();
        parts.join(", ")
    }
}

/// The whole scoreboard.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scoreboard {
    /// rows: [`TRUTH_ROWS`]; columns: [`VERDICT_COLUMNS`] then `failed`.
    pub confusion: Vec<Vec<usize>>,
    pub all: Figures,
    /// The same per part of the dev set (tuning part and checking parts).
    pub parts: Vec<(Part, Figures)>,
    pub results: Vec<CaseResult>,
}

fn figures<'a>(results: impl Iterator<Item = &'a CaseResult> + Clone) -> Figures {
    let faults = results.clone().filter(|r| r.case.kind == CaseKind::Fault);
    let healthy = results.filter(|r| r.case.kind == CaseKind::Healthy);
    let count = |p: &dyn Fn(&CaseResult) -> bool| faults.clone().filter(|r| p(r)).count();
    Figures {
        fault_records: faults.clone().count(),
        right: count(&|r| r.right()),
        wrong_family: count(&|r| r.wrong_family()),
        none: count(&|r| r.verdict == Some(Fault::None)),
        failed: count(&|r| r.verdict.is_none()),
        recall: TRUTH_ROWS
            .iter()
            .map(|&family| Recall {
                family,
                right: count(&|r| r.case.truth == family && r.right()),
                total: count(&|r| r.case.truth == family),
            })
            .collect(),
        healthy_checks: healthy.clone().count(),
        healthy_none: healthy.filter(|r| r.verdict == Some(Fault::None)).count(),
    }
}

/// `figures` of the results of each part of the dev set present, in the parts' order.
pub fn per_part<R, F>(
    results: &[R],
    part: impl Fn(&R) -> Part,
    figures: impl Fn(Vec<&R>) -> F,
) -> Vec<(Part, F)> {
    let mut parts: Vec<Part> = results.iter().map(&part).collect();
    parts.sort();
    parts.dedup();
    parts
        .into_iter()
        .map(|p| {
            (
                p,
                figures(results.iter().filter(|r| part(r) == p).collect()),
            )
        })
        .collect()
}

impl Scoreboard {
    pub fn new(results: Vec<CaseResult>) -> Scoreboard {
        let mut confusion = vec![vec![0usize; VERDICT_COLUMNS.len() + 1]; TRUTH_ROWS.len()];
        for r in results.iter().filter(|r| r.case.kind == CaseKind::Fault) {
            let Some(row) = TRUTH_ROWS.iter().position(|&t| t == r.case.truth) else {
                continue;
            };
            let col = r
                .verdict
                .and_then(|v| VERDICT_COLUMNS.iter().position(|&c| c == v))
                .unwrap_or(VERDICT_COLUMNS.len());
            confusion[row][col] += 1;
        }
        let parts = per_part(&results, |r| r.case.part, |rs| figures(rs.into_iter()));
        Scoreboard {
            confusion,
            all: figures(results.iter()),
            parts,
            results,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(truth: Fault, kind: CaseKind, part: Part, verdict: Option<Fault>) -> CaseResult {
        CaseResult {
            case: Case {
                path: "p".into(),
                channel: "DE",
                bearing: "SKF-6205",
                truth,
                kind,
                part,
                label: String::new(),
                rpm: 1797.0,
                sha256: String::new(),
            },
            verdict,
            confidence: 0.5,
            margin: 0.0,
            reason: String::new(),
            paths: Vec::new(),
            error: None,
            note: None,
        }
    }

    #[test]
    fn confusion_recall_wrong_family_and_healthy_checks_are_counted() {
        use Fault::{Ball, Cage, InnerRace, None as NoFault, OuterRace};
        let (fault, healthy, investigate) =
            (CaseKind::Fault, CaseKind::Healthy, CaseKind::Investigate);
        let fe = Part::CwruFanEnd;
        let board = Scoreboard::new(vec![
            result(InnerRace, fault, fe, Some(InnerRace)),
            result(InnerRace, fault, fe, Some(NoFault)),
            result(OuterRace, fault, Part::Mfpt, Some(InnerRace)),
            result(Ball, fault, fe, Option::None),
            result(NoFault, healthy, fe, Some(NoFault)),
            result(NoFault, healthy, fe, Some(Cage)),
            result(NoFault, investigate, fe, Some(InnerRace)),
        ]);
        assert_eq!(board.confusion[0], vec![1, 0, 0, 0, 1, 0]);
        assert_eq!(board.confusion[1], vec![1, 0, 0, 0, 0, 0]);
        assert_eq!(board.confusion[2], vec![0, 0, 0, 0, 0, 1]);
        let a = &board.all;
        assert_eq!((a.fault_records, a.right, a.wrong_family), (4, 1, 1));
        assert_eq!((a.none, a.failed), (1, 1));
        assert_eq!((a.healthy_checks, a.healthy_none), (2, 1));
        assert_eq!(a.recall[0].right, 1);
        assert_eq!(a.recall[0].total, 2);
        assert_eq!(board.parts.len(), 2);
        let mfpt = &board
            .parts
            .iter()
            .find(|(p, _)| *p == Part::Mfpt)
            .unwrap()
            .1;
        assert_eq!((mfpt.fault_records, mfpt.wrong_family), (1, 1));
    }
}

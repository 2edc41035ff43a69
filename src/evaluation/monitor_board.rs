//! The monitor's scoreboard: every case of the dev set played twice in a row through the
//! monitor (the live node's logic), scored hop by hop against the truth and against
//! `bearing diagnose`'s verdict on the whole record. The second pass is what a plant sees
//! once the monitor has heard the signal: there its verdict should be the diagnosis's.

use super::{Case, CaseKind, Part};
use crate::diagnosis::Fault;
use serde::Serialize;

use super::scoreboard::{per_part, TRUTH_ROWS, VERDICT_COLUMNS};

/// A record "holds" a verdict when at least this fraction of its second pass names it.
pub const HOLD_FRACTION: f64 = 0.9;

/// One case played twice through the monitor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorCaseResult {
    #[serde(flatten)]
    pub case: Case,
    /// `bearing diagnose` on the whole record (`None`: it failed).
    pub diagnosis: Option<Fault>,
    /// Every hop: its time from the start of the play [s] and the monitor's fault.
    pub hops: Vec<(f64, Fault)>,
    /// Where the second pass starts [s] (the record's length).
    pub second_pass_from_s: f64,
    /// The last hop's /diagnostics message (the verdict and the evidence's reason).
    pub reason: String,
    pub error: Option<String>,
}

impl MonitorCaseResult {
    /// The faults of the second pass's hops.
    pub fn second_pass(&self) -> impl Iterator<Item = Fault> + '_ {
        self.hops
            .iter()
            .filter(|(t, _)| *t > self.second_pass_from_s)
            .map(|(_, f)| *f)
    }

    /// Second-pass hops naming `fault`, and all of them.
    pub fn share(&self, fault: Fault) -> (usize, usize) {
        let n = self.second_pass().count();
        (self.second_pass().filter(|f| *f == fault).count(), n)
    }

    /// The monitor names `fault` on >= [`HOLD_FRACTION`] of the second pass.
    pub fn holds(&self, fault: Fault) -> bool {
        let (k, n) = self.share(fault);
        n > 0 && k as f64 >= HOLD_FRACTION * n as f64
    }

    /// `bearing diagnose` names the truth.
    pub fn diagnosis_right(&self) -> bool {
        self.diagnosis == Some(self.case.truth)
    }

    /// The monitor names the diagnosis's verdict on >= [`HOLD_FRACTION`] of the second pass.
    pub fn holds_diagnosis(&self) -> bool {
        self.diagnosis.is_some_and(|d| self.holds(d))
    }

    /// Hops (both passes) naming a fault family that is not the truth.
    pub fn wrong_family_hops(&self) -> usize {
        let truth = self.case.truth;
        self.hops
            .iter()
            .filter(|(_, f)| *f != Fault::None && *f != truth)
            .count()
    }

    /// The first hop naming the truth [s from the start of the play].
    pub fn first_right_s(&self) -> Option<f64> {
        let truth = self.case.truth;
        self.hops.iter().find(|(_, f)| *f == truth).map(|h| h.0)
    }
}

/// The figures of one set of cases.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorFigures {
    pub fault_records: usize,
    /// Fault records where `bearing diagnose` names the truth ...
    pub diagnosis_right: usize,
    /// ... and of those, where the monitor names it on >= 90 % of the second pass.
    pub held: usize,
    /// Records (fault and healthy) whose second pass does not hold diagnose's verdict.
    pub disagree: usize,
    /// Second-pass hops of the fault records, and those naming the truth.
    pub hops: usize,
    pub hops_right: usize,
    /// Hops of either pass naming a wrong family (healthy checks: any fault), and on how
    /// many records.
    pub wrong_family_hops: usize,
    pub wrong_family_records: usize,
    pub healthy_checks: usize,
    /// Healthy checks with `none` on every hop of both passes.
    pub healthy_all_none: usize,
    pub failed: usize,
}

/// The whole monitor scoreboard.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonitorBoard {
    /// Second-pass hops of the fault records; rows [`TRUTH_ROWS`], columns [`VERDICT_COLUMNS`].
    pub confusion: Vec<Vec<usize>>,
    pub all: MonitorFigures,
    pub parts: Vec<(Part, MonitorFigures)>,
    pub results: Vec<MonitorCaseResult>,
}

fn figures<'a>(results: impl Iterator<Item = &'a MonitorCaseResult> + Clone) -> MonitorFigures {
    let counted = results.filter(|r| r.case.kind != CaseKind::Investigate);
    let faults = counted.clone().filter(|r| r.case.kind == CaseKind::Fault);
    let healthy = counted.clone().filter(|r| r.case.kind == CaseKind::Healthy);
    let count =
        |it: &mut dyn Iterator<Item = &'a MonitorCaseResult>,
         p: &dyn Fn(&MonitorCaseResult) -> bool| it.filter(|r| p(r)).count();
    MonitorFigures {
        fault_records: faults.clone().count(),
        diagnosis_right: count(&mut faults.clone(), &|r| r.diagnosis_right()),
        held: count(&mut faults.clone(), &|r| {
            r.diagnosis_right() && r.holds(r.case.truth)
        }),
        disagree: count(&mut counted.clone(), &|r| !r.holds_diagnosis()),
        hops: faults.clone().map(|r| r.second_pass().count()).sum(),
        hops_right: faults.clone().map(|r| r.share(r.case.truth).0).sum(),
        wrong_family_hops: counted.clone().map(|r| r.wrong_family_hops()).sum(),
        wrong_family_records: count(&mut counted.clone(), &|r| r.wrong_family_hops() > 0),
        healthy_checks: healthy.clone().count(),
        healthy_all_none: count(&mut healthy.clone(), &|r| {
            !r.hops.is_empty() && r.hops.iter().all(|(_, f)| *f == Fault::None)
        }),
        failed: count(&mut counted.clone(), &|r| r.error.is_some()),
    }
}

impl MonitorBoard {
    pub fn new(results: Vec<MonitorCaseResult>) -> MonitorBoard {
        let mut confusion = vec![vec![0usize; VERDICT_COLUMNS.len()]; TRUTH_ROWS.len()];
        for r in results.iter().filter(|r| r.case.kind == CaseKind::Fault) {
            let Some(row) = TRUTH_ROWS.iter().position(|&t| t == r.case.truth) else {
                continue;
            };
            for f in r.second_pass() {
                if let Some(col) = VERDICT_COLUMNS.iter().position(|&c| c == f) {
                    confusion[row][col] += 1;
                }
            }
        }
        let parts = per_part(&results, |r| r.case.part, |rs| figures(rs.into_iter()));
        MonitorBoard {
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

    fn result(truth: Fault, kind: CaseKind, diagnosis: Fault, hops: &[Fault]) -> MonitorCaseResult {
        MonitorCaseResult {
            case: Case {
                path: "p".into(),
                channel: "DE",
                bearing: "SKF-6205",
                truth,
                kind,
                part: Part::CwruDriveEnd,
                label: String::new(),
                rpm: 1797.0,
                sha256: String::new(),
            },
            diagnosis: Some(diagnosis),
            hops: hops
                .iter()
                .enumerate()
                .map(|(k, f)| (1.0 + k as f64, *f))
                .collect(),
            second_pass_from_s: 10.0,
            reason: String::new(),
            error: None,
        }
    }

    #[test]
    fn hops_are_scored_against_the_truth_and_the_diagnosis() {
        use Fault::{InnerRace as Ir, None as No, OuterRace as Or};
        let fault = CaseKind::Fault;
        // hops at 1..=20 s, the second pass from 10 s: hops 11..=20 (10 hops)
        let mut held = vec![No; 10];
        held.extend([Or; 10]);
        let mut partly = vec![Or; 10];
        partly.extend([Or, Or, Or, Or, Or, Or, Or, Or, No, No]);
        let mut wrong = vec![Ir; 2];
        wrong.extend([No; 18]);
        let board = MonitorBoard::new(vec![
            result(Or, fault, Or, &held),
            result(Or, fault, Or, &partly),
            result(Or, fault, No, &wrong),
            result(No, CaseKind::Healthy, No, &[No; 20]),
            result(No, CaseKind::Healthy, No, &[Ir; 20]),
        ]);
        let a = &board.all;
        assert_eq!((a.fault_records, a.diagnosis_right, a.held), (3, 2, 1));
        // `partly` holds 8 of 10 (< 90 %); the second healthy check names a fault
        assert_eq!(a.disagree, 2);
        assert_eq!((a.hops, a.hops_right), (30, 18));
        assert_eq!((a.wrong_family_hops, a.wrong_family_records), (22, 2));
        assert_eq!((a.healthy_checks, a.healthy_all_none), (2, 1));
        // outer-race row: 18 outer race, 12 none
        assert_eq!(board.confusion[1], vec![0, 18, 0, 0, 12]);
        let r = &board.results[1];
        assert_eq!(r.first_right_s(), Some(1.0));
        assert_eq!(board.results[2].first_right_s(), None);
    }
}

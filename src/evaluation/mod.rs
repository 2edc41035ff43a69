//! The team's scoreboard: which diagnosis each labelled recording should get, and how
//! far the diagnosis is from it (confusion matrix, recall per family, wrong families,
//! healthy checks).
//!
//! Pure: the plan is made from manifest rows ([`manifest`]), the scores from verdicts.
//! Reading the files and running the diagnosis is the shell's (`bearing evaluate`).
//!
//! What each row asks (from its `dataset` and `fault_type`):
//! - CWRU drive-end fault records: channel `DE`, bearing SKF-6205, truth = the label.
//! - CWRU fan-end fault records: channel `FE`, bearing SKF-6203, truth = the label; and
//!   their `DE` channel diagnosed as SKF-6205 (the drive-end bearing, no seeded fault):
//!   a healthy check (`none`) for the outer-race and ball series. For the inner-race
//!   series the drive-end bearing shows a real inner-race signature (see
//!   [`DRIVE_END_DURING_FAN_END_IR`]): reported, not counted.
//! - CWRU normal baseline: channel `DE`, SKF-6205, a healthy check.
//! - MFPT: channel `gs`, bearing MFPT, truth = the label.

pub mod manifest;
pub mod monitor_board;
pub mod prognosis;
pub mod scoreboard;

use crate::diagnosis::Fault;
pub use manifest::{parse_manifest, ManifestError, ManifestRow};
pub use scoreboard::{CaseResult, Scoreboard};
use serde::Serialize;

/// What a case is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaseKind {
    /// A seeded-fault record, diagnosed on the faulty bearing's channel.
    Fault,
    /// A channel whose bearing has no seeded fault: must say `none`.
    Healthy,
    /// Reported with a conclusion, counted neither way.
    Investigate,
}

/// Which part of the dev set a case belongs to (tune on one, check on the other).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Part {
    /// CWRU fan-end records (the tuning part).
    CwruFanEnd,
    /// CWRU drive-end records and the normal baseline (checking part).
    CwruDriveEnd,
    /// MFPT records (checking part).
    Mfpt,
}

impl Part {
    pub fn name(self) -> &'static str {
        match self {
            Part::CwruFanEnd => "cwru-fe",
            Part::CwruDriveEnd => "cwru-de",
            Part::Mfpt => "mfpt",
        }
    }
}

/// One diagnosis to run and what it should say.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Case {
    /// Recording path relative to the manifest's folder.
    pub path: String,
    /// Channel to read: `DE`, `FE`, `gs`.
    pub channel: &'static str,
    /// Catalog bearing id to diagnose it as.
    pub bearing: &'static str,
    /// The expected verdict (`none` for healthy checks).
    pub truth: Fault,
    pub kind: CaseKind,
    pub part: Part,
    /// Label details for the table: fault type as written, size, load.
    pub label: String,
    pub rpm: f64,
    pub sha256: String,
}

/// Why the drive-end channel of the fan-end inner-race records is not a healthy check.
///
/// Measured with `bearing evaluate` (docs/diagnosis-evaluation.md): in the IR014 files
/// the DE channel carries the 6205's BPFI with +-f_r sidebands, 14-20 dB stronger on the
/// DE accelerometer than on the FE one, while the 6203's BPFI is strongest on FE. A line
/// transmitted from the fan end would sit at the 6203's BPFI (4.947 f_r), not at
/// 5.415 f_r, and be weaker at DE: the drive-end bearing installed during that series
/// was itself damaged at the inner race.
pub const DRIVE_END_DURING_FAN_END_IR: &str =
    "drive-end bearing during the fan-end inner-race series: a second, real inner-race \
     source (6205 BPFI with shaft sidebands, stronger at DE than at FE); not a healthy check";

/// The truth of a manifest `fault_type`, or `None` for an unknown label.
pub fn truth_of(fault_type: &str) -> Option<Fault> {
    let t = fault_type.trim();
    if t.starts_with("inner_race") {
        Some(Fault::InnerRace)
    } else if t.starts_with("outer_race") {
        Some(Fault::OuterRace)
    } else if t.starts_with("ball") {
        Some(Fault::Ball)
    } else if t.starts_with("normal") {
        Some(Fault::None)
    } else {
        None
    }
}

/// The cases a manifest row asks for (none for rows of an unknown data set or label).
pub fn cases_of(row: &ManifestRow) -> Vec<Case> {
    let Some(truth) = truth_of(&row.fault_type) else {
        return Vec::new();
    };
    let d = row.dataset.to_ascii_lowercase();
    let label = format!("{} {} {}", row.fault_type, row.fault_size, row.load);
    let case = |channel, bearing, truth, kind, part| Case {
        path: row.path.clone(),
        channel,
        bearing,
        truth,
        kind,
        part,
        label: label.clone(),
        rpm: row.rpm_in_file,
        sha256: row.sha256.clone(),
    };
    if d.starts_with("mfpt") {
        return vec![case("gs", "MFPT", truth, CaseKind::Fault, Part::Mfpt)];
    }
    if !d.starts_with("cwru") {
        return Vec::new();
    }
    if d.contains("fan-end") {
        let de_kind = if truth == Fault::InnerRace {
            CaseKind::Investigate
        } else {
            CaseKind::Healthy
        };
        return vec![
            case("FE", "SKF-6203", truth, CaseKind::Fault, Part::CwruFanEnd),
            case("DE", "SKF-6205", Fault::None, de_kind, Part::CwruFanEnd),
        ];
    }
    let kind = if truth == Fault::None {
        CaseKind::Healthy
    } else {
        CaseKind::Fault
    };
    vec![case("DE", "SKF-6205", truth, kind, Part::CwruDriveEnd)]
}

/// Every case of a manifest, in manifest order.
pub fn plan(rows: &[ManifestRow]) -> Vec<Case> {
    rows.iter().flat_map(cases_of).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(path: &str, dataset: &str, fault: &str) -> ManifestRow {
        ManifestRow {
            path: path.into(),
            dataset: dataset.into(),
            fault_type: fault.into(),
            fault_size: "0.007 in".into(),
            load: "0 HP".into(),
            sample_rate_hz: 12000.0,
            rpm_in_file: 1797.0,
            n_samples: 1000,
            sha256: "x".into(),
        }
    }

    #[test]
    fn each_data_set_gets_its_channel_bearing_and_checks() {
        let fe = row("cwru-fe/a.mat", "CWRU 12k fan-end fault (...)", "ball");
        let cases = cases_of(&fe);
        assert_eq!(cases.len(), 2);
        assert_eq!((cases[0].channel, cases[0].bearing), ("FE", "SKF-6203"));
        assert_eq!(cases[0].truth, Fault::Ball);
        assert_eq!((cases[1].channel, cases[1].bearing), ("DE", "SKF-6205"));
        assert_eq!(
            (cases[1].truth, cases[1].kind),
            (Fault::None, CaseKind::Healthy)
        );

        let fe_ir = row("cwru-fe/b.mat", "CWRU 12k fan-end fault", "inner_race");
        assert_eq!(cases_of(&fe_ir)[1].kind, CaseKind::Investigate);

        let de = row(
            "cwru/c.mat",
            "CWRU 12k drive-end fault",
            "outer_race (centred 6 o'clock)",
        );
        let c = &cases_of(&de)[0];
        assert_eq!(
            (c.channel, c.bearing, c.truth),
            ("DE", "SKF-6205", Fault::OuterRace)
        );

        let normal = row("cwru/n.mat", "CWRU normal baseline", "normal");
        assert_eq!(cases_of(&normal)[0].kind, CaseKind::Healthy);

        let mfpt = row(
            "mfpt/m.mat",
            "MFPT (via MathWorks repackaging)",
            "inner_race",
        );
        let m = &cases_of(&mfpt)[0];
        assert_eq!((m.channel, m.bearing, m.part), ("gs", "MFPT", Part::Mfpt));

        assert!(cases_of(&row("x", "other", "ball")).is_empty());
        assert!(cases_of(&row("x", "CWRU", "misalignment")).is_empty());
    }
}

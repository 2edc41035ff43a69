//! MANIFEST.tsv of a recordings folder: one row per file, with its label, rate and speed.
//!
//! Parsing is pure (text in, rows out); reading the file is the caller's business.

use thiserror::Error;

/// One row of a manifest.
#[derive(Debug, Clone, PartialEq)]
pub struct ManifestRow {
    /// Path relative to the manifest's folder, e.g. `cwru-fe/12k_Fan_End_B007_0_282.mat`.
    pub path: String,
    /// Data set description, e.g. `CWRU 12k fan-end fault (fault on the fan-end bearing SKF 6203)`.
    pub dataset: String,
    /// `ball`, `inner_race`, `outer_race (centred 6 o'clock)`, `outer_race`, `normal`.
    pub fault_type: String,
    /// Fault size as written (`0.007 in`, `n/a ...`, `-`).
    pub fault_size: String,
    /// Load as written (`0 HP`, `load 25 lbs`).
    pub load: String,
    pub sample_rate_hz: f64,
    /// Speed stored in the file [r/min] (MFPT: shaft rate x 60).
    pub rpm_in_file: f64,
    /// Length of the primary signal (CWRU drive end, MFPT `gs`).
    pub n_samples: usize,
    pub sha256: String,
}

/// Why a manifest could not be parsed.
#[derive(Debug, Error, PartialEq)]
pub enum ManifestError {
    #[error("manifest has no column {0:?}")]
    MissingColumn(&'static str),
    #[error("manifest line {line}: too few fields ({found}, need {need})")]
    ShortRow {
        line: usize,
        found: usize,
        need: usize,
    },
    #[error("manifest line {line}: {column} {text:?} is not a number")]
    NotANumber {
        line: usize,
        column: &'static str,
        text: String,
    },
}

const COLUMNS: [&str; 9] = [
    "path",
    "dataset",
    "fault_type",
    "fault_size",
    "load",
    "sample_rate_hz",
    "rpm_in_file",
    "n_samples_DE_or_gs",
    "sha256",
];

/// Parse the tab-separated text of a manifest (header line first; blank lines skipped).
pub fn parse_manifest(text: &str) -> Result<Vec<ManifestRow>, ManifestError> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split('\t').collect();
    let mut index = [0usize; COLUMNS.len()];
    for (slot, name) in index.iter_mut().zip(COLUMNS) {
        *slot = header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or(ManifestError::MissingColumn(name))?;
    }
    let need = index.iter().max().map_or(0, |m| m + 1);
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let line_no = i + 2;
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split('\t').collect();
        if fields.len() < need {
            return Err(ManifestError::ShortRow {
                line: line_no,
                found: fields.len(),
                need,
            });
        }
        let text = |c: usize| fields[index[c]].trim().to_string();
        // "1500 (shaft 25 Hz)" -> 1500
        let number = |c: usize| -> Result<f64, ManifestError> {
            let raw = fields[index[c]];
            raw.split_whitespace()
                .next()
                .and_then(|w| w.parse::<f64>().ok())
                .filter(|v| v.is_finite())
                .ok_or_else(|| ManifestError::NotANumber {
                    line: line_no,
                    column: COLUMNS[c],
                    text: raw.to_string(),
                })
        };
        rows.push(ManifestRow {
            path: text(0),
            dataset: text(1),
            fault_type: text(2),
            fault_size: text(3),
            load: text(4),
            sample_rate_hz: number(5)?,
            rpm_in_file: number(6)?,
            n_samples: number(7)? as usize,
            sha256: text(8),
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEADER: &str = "path\tsource_repo\tsource_path\tsource_commit\tdataset\tfault_type\t\
        fault_size\tsensor_location\tsample_rate_hz\trpm_in_file\tload\tn_samples_DE_or_gs\tsha256";

    #[test]
    fn rows_parse_with_numbers_taken_from_their_first_word() {
        let text = format!(
            "{HEADER}\nmfpt/a.mat\tr\tp\tc\tMFPT\touter_race\tn/a\tgs\t48828\t1500 (shaft 25 Hz)\t\
             load 25 lbs\t146484\tabc\n\n"
        );
        let rows = parse_manifest(&text).unwrap();
        assert_eq!(rows.len(), 1);
        let r = &rows[0];
        assert_eq!(r.path, "mfpt/a.mat");
        assert_eq!(r.rpm_in_file, 1500.0);
        assert_eq!(r.sample_rate_hz, 48828.0);
        assert_eq!(r.n_samples, 146484);
        assert_eq!(r.load, "load 25 lbs");
    }

    #[test]
    fn missing_columns_short_rows_and_bad_numbers_are_errors() {
        assert_eq!(
            parse_manifest("path\tdataset\n"),
            Err(ManifestError::MissingColumn("fault_type"))
        );
        let short = format!("{HEADER}\nx\ty\n");
        assert!(matches!(
            parse_manifest(&short),
            Err(ManifestError::ShortRow { line: 2, .. })
        ));
        let bad = format!("{HEADER}\nx\tr\tp\tc\tD\tball\t-\tDE\tfast\t1797\t0 HP\t10\ts\n");
        assert!(matches!(
            parse_manifest(&bad),
            Err(ManifestError::NotANumber {
                column: "sample_rate_hz",
                ..
            })
        ));
    }
}

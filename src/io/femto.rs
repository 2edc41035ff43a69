//! FEMTO / PRONOSTIA run-to-failure folders (IEEE PHM 2012 Prognostic Challenge), as
//! users have them: one `acc_NNNNN.csv` per vibration snapshot, rows of
//! `hour,minute,second,microsecond,horizontal,vertical` (acceleration in g, 25.6 kHz,
//! 2560 rows = 0.1 s), one snapshot every 10 s.
//!
//! What the files do not promise, and what this reader does about it:
//! - the separator is `,` in some copies and `;` in others: both are taken, per line;
//! - numbers may carry exponents like `1.9691e+005`: any Rust float syntax is taken;
//! - the clock columns are sometimes wrong (a snapshot stamped out of order or hours
//!   off): the time of snapshot k is the nominal `k x` [`FEMTO_SNAPSHOT_SPACING_S`] in
//!   file-number order; the clock is only checked, and the snapshots whose clock step
//!   disagrees with the nominal spacing by more than [`CLOCK_TOLERANCE_S`] are counted in
//!   [`clock_disagreements`];
//! - files are sorted by their number, not by name (`acc_9.csv` before `acc_10.csv`);
//!   missing numbers are reported ([`FemtoFolder::missing_numbers`]) and the nominal
//!   time follows the numbers, so a lost file leaves its 10 s hole.
//!
//! Every malformed file is an error naming the file and the line; nothing panics.

use std::path::{Path, PathBuf};

use super::error::ReadError;
use super::recording::MAX_FILE_BYTES;

/// Sample rate of a PRONOSTIA accelerometer [Hz].
pub const FEMTO_SAMPLE_RATE_HZ: f64 = 25_600.0;
/// Nominal time between snapshots [s].
pub const FEMTO_SNAPSHOT_SPACING_S: f64 = 10.0;
/// A clock step farther than this from the nominal spacing counts as a disagreement [s].
pub const CLOCK_TOLERANCE_S: f64 = 2.0;
/// Standard gravity: g to m/s^2 (the rig's files are in g).
pub use crate::diagnosis::config::STANDARD_GRAVITY_M_S2;

/// One snapshot file: the file number, its clock (seconds of the day of its first row,
/// `None` if the clock columns do not parse as a time) and both axes [g].
#[derive(Debug, Clone, PartialEq)]
pub struct FemtoSnapshot {
    pub number: u64,
    pub path: PathBuf,
    pub clock_s: Option<f64>,
    pub horizontal_g: Vec<f64>,
    pub vertical_g: Vec<f64>,
}

/// A folder of snapshots, in file-number order.
#[derive(Debug, Clone)]
pub struct FemtoFolder {
    pub dir: PathBuf,
    /// `(number, path)` of every `acc_NNNNN.csv`, sorted by number.
    pub files: Vec<(u64, PathBuf)>,
}

impl FemtoFolder {
    /// Lists the `acc_NNNNN.csv` files of `dir` (other files are ignored). An error when
    /// the folder cannot be read or holds no snapshot.
    pub fn open(dir: &Path) -> Result<FemtoFolder, ReadError> {
        let io = |source| ReadError::Io {
            path: dir.to_path_buf(),
            source,
        };
        let mut files = Vec::new();
        for entry in std::fs::read_dir(dir).map_err(io)? {
            let path = entry.map_err(io)?.path();
            if let Some(number) = snapshot_number(&path) {
                files.push((number, path));
            }
        }
        if files.is_empty() {
            return Err(ReadError::NoSignal {
                path: dir.to_path_buf(),
                reason: "no acc_NNNNN.csv snapshot in the folder".into(),
            });
        }
        files.sort();
        if let Some(w) = files.windows(2).find(|w| w[0].0 == w[1].0) {
            return Err(ReadError::NoSignal {
                path: w[1].1.clone(),
                reason: format!("snapshot number {} appears twice", w[1].0),
            });
        }
        Ok(FemtoFolder {
            dir: dir.to_path_buf(),
            files,
        })
    }

    /// Nominal time of the k-th file from the first [s]: its number's distance from the
    /// first number x the nominal spacing.
    pub fn nominal_t_s(&self, k: usize) -> f64 {
        let first = self.files.first().map_or(0, |f| f.0);
        self.files.get(k).map_or(f64::NAN, |f| {
            (f.0 - first) as f64 * FEMTO_SNAPSHOT_SPACING_S
        })
    }

    /// Numbers missing between the first and the last file.
    pub fn missing_numbers(&self) -> u64 {
        match (self.files.first(), self.files.last()) {
            (Some(a), Some(b)) => b.0 - a.0 + 1 - self.files.len() as u64,
            _ => 0,
        }
    }

    /// Reads the k-th snapshot.
    pub fn read(&self, k: usize) -> Result<FemtoSnapshot, ReadError> {
        let (number, path) = self.files.get(k).ok_or_else(|| ReadError::NoSignal {
            path: self.dir.clone(),
            reason: format!("no snapshot {k} (the folder has {})", self.files.len()),
        })?;
        read_snapshot(path, *number)
    }
}

/// Of `(number, clock)` pairs of consecutive snapshots in file order, how many clock
/// steps disagree with the nominal spacing by more than [`CLOCK_TOLERANCE_S`] (a step
/// with either clock unknown is not counted; a step over midnight wraps).
pub fn clock_disagreements(clocks: &[(u64, Option<f64>)]) -> usize {
    clocks
        .windows(2)
        .filter(|w| match (w[0].1, w[1].1) {
            (Some(a), Some(b)) => {
                let nominal = w[1].0.saturating_sub(w[0].0) as f64 * FEMTO_SNAPSHOT_SPACING_S;
                let step = (b - a).rem_euclid(86_400.0);
                (step - nominal).abs() > CLOCK_TOLERANCE_S
            }
            _ => false,
        })
        .count()
}

/// The number of `acc_NNNNN.csv` (any case of the extension), else `None`.
pub fn snapshot_number(path: &Path) -> Option<u64> {
    let name = path.file_name()?.to_str()?;
    let stem = name.strip_prefix("acc_")?;
    let (digits, ext) = stem.split_once('.')?;
    if !ext.eq_ignore_ascii_case("csv") || digits.is_empty() {
        return None;
    }
    if !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// Reads one snapshot file (see the module notes for what is accepted).
pub fn read_snapshot(path: &Path, number: u64) -> Result<FemtoSnapshot, ReadError> {
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size,
            limit: MAX_FILE_BYTES,
        });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    parse_snapshot(&bytes, path, number)
}

/// Parses the bytes of one snapshot file; `path` names it in errors.
pub fn parse_snapshot(bytes: &[u8], path: &Path, number: u64) -> Result<FemtoSnapshot, ReadError> {
    let fail = |line: usize, reason: String| ReadError::Csv {
        path: path.to_path_buf(),
        line: line as u64,
        reason,
    };
    let text = std::str::from_utf8(bytes).map_err(|e| fail(0, format!("not text: {e}")))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut horizontal_g = Vec::with_capacity(2560);
    let mut vertical_g = Vec::with_capacity(2560);
    let mut clock_s = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        let sep = if line.contains(';') { ';' } else { ',' };
        let mut fields = [0.0f64; 6];
        let mut count = 0;
        for field in line.split(sep) {
            if count == 6 {
                return Err(fail(i + 1, "more than 6 fields".into()));
            }
            let field = field.trim();
            fields[count] = field.parse::<f64>().map_err(|_| {
                fail(
                    i + 1,
                    format!("field {} is not a number: {field:?}", count + 1),
                )
            })?;
            count += 1;
        }
        if count != 6 {
            return Err(fail(
                i + 1,
                format!("{count} fields, expected 6 (hour, minute, second, microsecond, horizontal, vertical)"),
            ));
        }
        if !(fields[4].is_finite() && fields[5].is_finite()) {
            return Err(fail(i + 1, "acceleration is not finite".into()));
        }
        if clock_s.is_none() && horizontal_g.is_empty() {
            let [h, m, s, us, ..] = fields;
            let plausible = (0.0..24.0).contains(&h)
                && (0.0..60.0).contains(&m)
                && (0.0..61.0).contains(&s)
                && (0.0..1e6).contains(&us);
            clock_s = plausible.then_some(h * 3600.0 + m * 60.0 + s + us * 1e-6);
        }
        horizontal_g.push(fields[4]);
        vertical_g.push(fields[5]);
    }
    if horizontal_g.len() < 4 {
        return Err(fail(
            0,
            format!("{} samples, need at least 4", horizontal_g.len()),
        ));
    }
    Ok(FemtoSnapshot {
        number,
        path: path.to_path_buf(),
        clock_s,
        horizontal_g,
        vertical_g,
    })
}

/// The engine's settings for a folder: one point per snapshot, failure at
/// `failure_peak_g`, the population's median life `reference_life_s` (a life at
/// PRONOSTIA's condition 1) carried to the folder's condition by the rating life
/// ([`pronostia_prior_life_s`]); a folder of no known condition keeps `reference_life_s`.
pub fn folder_settings(
    dir: &Path,
    failure_peak_g: f64,
    reference_life_s: f64,
) -> Result<crate::trend::TrendSettings, crate::trend::TrendError> {
    if !(failure_peak_g.is_finite() && failure_peak_g > 0.0) {
        return Err(crate::trend::TrendError::BadSettings(format!(
            "the failure peak must be > 0 g, got {failure_peak_g}"
        )));
    }
    Ok(crate::trend::TrendSettings {
        prior_life_s: pronostia_prior_life_s(dir, reference_life_s).unwrap_or(reference_life_s),
        ..crate::trend::TrendSettings::new(
            FEMTO_SNAPSHOT_SPACING_S,
            failure_peak_g * STANDARD_GRAVITY_M_S2,
        )
    })
}

/// The speed of a PRONOSTIA folder named `BearingC_k` (condition C = 1, 2, 3).
pub fn pronostia_rpm(dir: &Path) -> Option<f64> {
    pronostia_condition(dir).map(|(rpm, _)| rpm)
}

/// Speed [r/min] and radial load [N] of a PRONOSTIA folder named `BearingC_k`.
pub fn pronostia_condition(dir: &Path) -> Option<(f64, f64)> {
    let name = dir.file_name()?.to_str()?;
    let condition = name.strip_prefix("Bearing")?.split('_').next()?;
    match condition {
        "1" => Some((1800.0, 4000.0)),
        "2" => Some((1650.0, 4200.0)),
        "3" => Some((1500.0, 5000.0)),
        _ => None,
    }
}

/// The PRONOSTIA bearing's dynamic load rating [N] (challenge document, appendix A.1).
pub const PRONOSTIA_DYNAMIC_RATING_N: f64 = 4000.0;
/// The population's median life at PRONOSTIA's condition 1 (1800 r/min, 4000 N) [s]:
/// the geometric mean of the three shared lives carried to condition 1 by the rating
/// life (Bearing1_2 8700, Bearing2_2 7960 / 0.942 = 8450, Bearing3_1 5140 / 0.614 =
/// 8370 s); docs/trends.md has the leave-one-out values.
pub const PRONOSTIA_REFERENCE_LIFE_S: f64 = 8500.0;

/// The median life at a PRONOSTIA folder's condition: `reference_life_s` (at condition
/// 1) times the ratio of the rating lives, (C / P)^3 / n.
pub fn pronostia_prior_life_s(dir: &Path, reference_life_s: f64) -> Option<f64> {
    let (rpm, load) = pronostia_condition(dir)?;
    let factor = |rpm: f64, load: f64| {
        crate::trend::life::rating_life_factor(PRONOSTIA_DYNAMIC_RATING_N, load, rpm)
    };
    Some(reference_life_s * factor(rpm, load) / factor(1800.0, 4000.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_separators_exponents_and_a_bom_parse() {
        let comma = b"8,47,5,1.9691e+05,0.05,-0.253\n8,47,5,1.9695e+05,0.165,-0.14\n8,47,5,1.97e+05,1,2\n8,47,5,1.98e+05,3,4\n";
        let semi = "\u{feff}8;47;5;1.9691e+005;0.05;-0.253\r\n8;47;5;1.9695e+005;0.165;-0.14\r\n8;47;5;1.97e+005;1;2\r\n8;47;5;1.98e+005;3;4\r\n";
        let a = parse_snapshot(comma, Path::new("a"), 1).unwrap();
        let b = parse_snapshot(semi.as_bytes(), Path::new("b"), 1).unwrap();
        assert_eq!(a.horizontal_g, b.horizontal_g);
        assert_eq!(a.vertical_g, vec![-0.253, -0.14, 2.0, 4.0]);
        assert!((a.clock_s.unwrap() - (8.0 * 3600.0 + 47.0 * 60.0 + 5.19691)).abs() < 1e-9);
        assert_eq!(a.clock_s, b.clock_s);
    }

    #[test]
    fn malformed_lines_name_the_line() {
        let bad = b"8,47,5,1,0.1,0.2\n8,47,5,1,0.1\n";
        let e = parse_snapshot(bad, Path::new("x.csv"), 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("5 fields"), "{e}");
        let nan = b"8,47,5,1,0.1,abc\n";
        let e = parse_snapshot(nan, Path::new("x.csv"), 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 1") && e.contains("abc"), "{e}");
        assert!(parse_snapshot(b"", Path::new("x.csv"), 1).is_err());
        assert!(parse_snapshot(&[0xff, 0xfe, 0x00], Path::new("x.csv"), 1).is_err());
        assert!(parse_snapshot(b"1,2,3,4,inf,0\n", Path::new("x.csv"), 1).is_err());
    }

    #[test]
    fn clock_steps_off_the_nominal_spacing_are_counted() {
        let t0 = 8.0 * 3600.0;
        let good = [(1, Some(t0)), (2, Some(t0 + 10.0)), (4, Some(t0 + 30.0))];
        assert_eq!(clock_disagreements(&good), 0);
        let wrong = [
            (1, Some(t0)),
            (2, Some(t0 + 3600.0)),
            (3, Some(t0 + 20.0)),
            (4, None),
        ];
        assert_eq!(clock_disagreements(&wrong), 2);
        let midnight = [(1, Some(86_395.0)), (2, Some(5.0))];
        assert_eq!(clock_disagreements(&midnight), 0);
    }

    #[test]
    fn snapshot_numbers_from_names() {
        assert_eq!(snapshot_number(Path::new("d/acc_00012.csv")), Some(12));
        assert_eq!(snapshot_number(Path::new("acc_7.CSV")), Some(7));
        assert_eq!(snapshot_number(Path::new("temp_00012.csv")), None);
        assert_eq!(snapshot_number(Path::new("acc_00012.txt")), None);
        assert_eq!(snapshot_number(Path::new("acc_1a.csv")), None);
        assert_eq!(snapshot_number(Path::new("acc_.csv")), None);
    }
}

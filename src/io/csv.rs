//! CSV recordings: a header row of channel names, one row per sample.
//!
//! - An optional time column named `t`, `time` or `time_s` (any case) gives the sample
//!   rate: 1 / mean spacing, after checking that every step is within
//!   [`UNIFORM_SPACING_TOLERANCE`] of the median step plus the column's rounding (times
//!   written with 6 decimals: a step may be off by 1 us), so that a
//!   missing or repeated row is an error naming its line. A rate given by the caller
//!   ([`read_csv_bytes_at`]) replaces the column's.
//! - A unit in brackets after a name sets the channel unit: `accel [g]`, `a_x (m/s^2)`.
//! - A UTF-8 byte-order mark (spreadsheet exports) is ignored. The delimiter is `,`.
//! - Lines starting with `#` are comments; fields are trimmed; every value must parse as
//!   a number, and an error names the line and the column.

use std::path::Path;

use ::csv::{ReaderBuilder, StringRecord, Trim};

use super::error::ReadError;
use super::recording::{Channel, Recording, SampleRateSource, Unit};

/// Largest relative deviation of one time step from the median step.
pub const UNIFORM_SPACING_TOLERANCE: f64 = 0.01;

const TIME_COLUMNS: [&str; 4] = ["t", "t_s", "time", "time_s"];

/// Reads a CSV file held in memory; `source` names it in errors and the result.
pub fn read_csv_bytes(bytes: &[u8], source: &Path) -> Result<Recording, ReadError> {
    read_csv_bytes_at(bytes, source, None)
}

/// [`read_csv_bytes`] at a known sample rate `fs_hz` (the user's `--fs`): the time
/// column, if any, is then left out and not checked.
pub fn read_csv_bytes_at(
    bytes: &[u8],
    source: &Path,
    fs_hz: Option<f64>,
) -> Result<Recording, ReadError> {
    let fail = |line: u64, reason: String| ReadError::Csv {
        path: source.to_path_buf(),
        line,
        reason,
    };
    let mut reader = ReaderBuilder::new()
        .has_headers(true)
        .trim(Trim::All)
        .comment(Some(b'#'))
        .from_reader(bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes));
    let header = reader
        .headers()
        .map_err(|e| fail(error_line(&e), format!("header: {e}")))?
        .clone();
    let columns: Vec<(String, Option<Unit>)> = header.iter().map(split_unit).collect();
    let time_column = columns
        .iter()
        .position(|(name, _)| TIME_COLUMNS.iter().any(|t| name.eq_ignore_ascii_case(t)));
    if columns.len() <= usize::from(time_column.is_some()) || header.iter().all(str::is_empty) {
        return Err(fail(1, "header names no signal column".to_string()));
    }

    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut lines: Vec<u64> = Vec::new();
    let mut time_decimals: i32 = 0;
    let mut record = StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => return Err(fail(error_line(&e), e.to_string())),
        }
        let line = record.position().map_or(0, |p| p.line());
        if let Some(field) = time_column.and_then(|k| record.get(k)) {
            time_decimals = time_decimals.max(decimals(field));
        }
        for ((field, column), (name, _)) in record.iter().zip(values.iter_mut()).zip(&columns) {
            let v: f64 = field
                .parse()
                .map_err(|_| fail(line, format!("column {name:?}: {field:?} is not a number")))?;
            column.push(v);
        }
        lines.push(line);
    }
    if lines.is_empty() {
        return Err(fail(1, "no data rows after the header".to_string()));
    }

    let resolution_s = 10f64.powi(-time_decimals.clamp(-20, 20));
    let sample_rate_hz = match (fs_hz, time_column.and_then(|k| values.get(k))) {
        (Some(fs), _) => Some(fs),
        (None, Some(times)) => {
            Some(rate_from_times(times, &lines, resolution_s).map_err(|(line, r)| fail(line, r))?)
        }
        (None, None) => None,
    };
    let channels = columns
        .into_iter()
        .zip(values)
        .enumerate()
        .filter(|(k, _)| Some(*k) != time_column)
        .map(|(_, ((name, unit), samples))| Channel {
            name,
            samples,
            unit,
        })
        .collect();
    Ok(Recording {
        source: source.to_path_buf(),
        channels,
        sample_rate_hz,
        sample_rate_source: match fs_hz {
            Some(_) => Some(SampleRateSource::Caller),
            None => sample_rate_hz.map(|_| SampleRateSource::File),
        },
        rpm: None,
        scalars: Vec::new(),
        comments: comment_lines(bytes),
    })
}

/// The text of the `#` lines (at most 16, 500 characters each).
fn comment_lines(bytes: &[u8]) -> Vec<String> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    bytes
        .split(|&b| b == b'\n')
        .filter_map(|l| l.strip_prefix(b"#"))
        .map(|l| {
            String::from_utf8_lossy(l)
                .trim()
                .chars()
                .take(500)
                .collect()
        })
        .take(16)
        .collect()
}

/// Decimal places a number is written with (`0.000083` 6, `8.3e-5` 5, `12` 0).
fn decimals(field: &str) -> i32 {
    let (mantissa, exponent) = match field.find(['e', 'E']) {
        Some(i) => (&field[..i], field[i + 1..].parse::<i32>().unwrap_or(0)),
        None => (field, 0),
    };
    let places = mantissa
        .split_once('.')
        .map_or(0, |(_, f)| f.len().min(40) as i32);
    places - exponent.clamp(-40, 40)
}

fn error_line(e: &::csv::Error) -> u64 {
    e.position().map_or(0, |p| p.line())
}

/// `"accel [g]"` -> (`"accel"`, G); a unit suffix in the name (`sensor_accel_m_s2`,
/// `accel_g`, as `bearing simulate --csv` writes) is read too and the name kept whole;
/// a name without a known unit keeps it all.
fn split_unit(header: &str) -> (String, Option<Unit>) {
    let header = header.trim();
    if header.ends_with("_m_s2") {
        return (header.to_string(), Some(Unit::MetersPerSecondSquared));
    }
    if header.ends_with("_g") {
        return (header.to_string(), Some(Unit::G));
    }
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(inner) = header.strip_suffix(close) {
            if let Some((name, unit)) = inner.rsplit_once(open) {
                return (name.trim().to_string(), Unit::parse(unit));
            }
        }
    }
    (header.to_string(), None)
}

/// Sample rate from a time column written to `resolution_s`; errors carry the line of
/// the offending row.
///
/// Each step is compared with the median step (robust to the very rows it must find):
/// allowed are [`UNIFORM_SPACING_TOLERANCE`] of it plus the resolution (a step between
/// two rounded times, like the median, is within the resolution of the true step, and
/// rounding makes only the two neighbouring values); the rate is 1 / mean step.
fn rate_from_times(times: &[f64], lines: &[u64], resolution_s: f64) -> Result<f64, (u64, String)> {
    let line_of = |i: usize| lines.get(i).copied().unwrap_or(0);
    if let Some(i) = times.iter().position(|t| !t.is_finite()) {
        return Err((line_of(i), "time is not finite".to_string()));
    }
    let steps: Vec<f64> = times
        .windows(2)
        .filter_map(|w| match w {
            [a, b] => Some(b - a),
            _ => None,
        })
        .collect();
    if steps.is_empty() {
        return Err((
            line_of(0),
            "one row is too few to derive a sample rate".to_string(),
        ));
    }
    let mut sorted = steps.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
    if !median.is_finite() || median <= 0.0 {
        return Err((line_of(1), "time does not increase".to_string()));
    }
    let allowed = UNIFORM_SPACING_TOLERANCE * median + resolution_s;
    for (i, step) in steps.iter().enumerate() {
        if (step - median).abs() > allowed {
            return Err((
                line_of(i + 1),
                format!(
                    "time step {step} s differs from the median step {median} s by {:.1} % \
                     (more than 1 % plus the column's rounding to {resolution_s} s: \
                     non-uniform sampling, or a missing/repeated row; --fs overrides the column)",
                    (step - median).abs() / median * 100.0
                ),
            ));
        }
    }
    let span = times.last().copied().unwrap_or(0.0) - times.first().copied().unwrap_or(0.0);
    let rate = steps.len() as f64 / span;
    if rate.is_finite() && rate > 0.0 {
        Ok(rate)
    } else {
        Err((
            line_of(times.len() - 1),
            format!("time span {span} s gives no sample rate"),
        ))
    }
}

/// Writes a recording as CSV that [`read_csv_bytes`] reads back: a `time_s` column when
/// the sample rate is known, then one column per channel, its unit in brackets
/// (`accel [g]`). Values are written with full f64 precision.
pub fn write_csv<W: std::io::Write>(out: W, recording: &Recording) -> std::io::Result<()> {
    let len = recording.channels.first().map_or(0, |c| c.samples.len());
    if recording.channels.iter().any(|c| c.samples.len() != len) {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "channels of different lengths cannot share one CSV time axis",
        ));
    }
    let mut writer = ::csv::Writer::from_writer(out);
    let mut header: Vec<String> = Vec::new();
    if recording.sample_rate_hz.is_some() {
        header.push("time_s".to_string());
    }
    header.extend(recording.channels.iter().map(|c| match c.unit {
        Some(unit) => format!("{} [{}]", c.name, unit.symbol()),
        None => c.name.clone(),
    }));
    writer.write_record(&header)?;
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for i in 0..len {
        row.clear();
        if let Some(fs) = recording.sample_rate_hz {
            row.push((i as f64 / fs).to_string());
        }
        row.extend(
            recording
                .channels
                .iter()
                .filter_map(|c| c.samples.get(i))
                .map(f64::to_string),
        );
        writer.write_record(&row)?;
    }
    writer.flush()
}

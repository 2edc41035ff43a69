//! How a MATLAB v5 file becomes a [`Recording`]: every real numeric vector (top-level or
//! in structs) is a channel, every real scalar (or numeric text) a metadata value; the CWRU and MFPT
//! conventions give the speed, the sample rate and the unit.
//!
//! - CWRU: `X<nnn>_DE_time`, `X<nnn>_FE_time`, `X<nnn>_BA_time` (g), `X<nnn>RPM` (r/min).
//!   The files do not store the sample rate: `12k_*` files are 12 000 Hz, `48k_*` and
//!   `normal_*` files 48 000 Hz; that is inferred from the name and reported as
//!   [`SampleRateSource::FileName`].
//! - MFPT (MathWorks repackaging): struct `bearing` with `gs` (g), `sr` (Hz), `rate`
//!   (shaft Hz), `load`.
//! - Other files: a scalar named `rpm`, or `sr`/`fs`/`sample_rate_hz`, is used likewise.

use std::path::Path;

use super::error::ReadError;
use super::mat5::{self, MatValue, NumericArray};
use super::recording::{Channel, Recording, SampleRateSource, Unit};

/// Matrices with more columns than this are not split into channels.
const MAX_MATRIX_CHANNELS: usize = 64;

/// Reads a MATLAB v5 file held in memory; `source` names it in errors and the result.
pub fn read_mat_bytes(bytes: &[u8], source: &Path) -> Result<Recording, ReadError> {
    let file = mat5::parse(bytes).map_err(|e| ReadError::Mat {
        path: source.to_path_buf(),
        source: e,
    })?;
    let names: Vec<String> = file.variables.iter().map(|v| v.name.clone()).collect();
    let mut found = Found::default();
    for var in file.variables {
        collect(&var.name, var.value, &mut found);
    }
    if found.channels.is_empty() {
        return Err(ReadError::NoSignal {
            path: source.to_path_buf(),
            reason: format!(
                "no real numeric vector among the variables [{}]",
                names.join(", ")
            ),
        });
    }
    let rpm = speed_rpm(&found);
    let (sample_rate_hz, sample_rate_source) = match stated_sample_rate(&found) {
        Some(fs) => (Some(fs), Some(SampleRateSource::File)),
        None => match cwru_rate_from_name(source, &found.channels) {
            Some(fs) => (Some(fs), Some(SampleRateSource::FileName)),
            None => (None, None),
        },
    };
    Ok(Recording {
        source: source.to_path_buf(),
        channels: found.channels,
        sample_rate_hz,
        sample_rate_source,
        rpm,
        scalars: found.scalars,
        comments: Vec::new(),
    })
}

#[derive(Default)]
struct Found {
    channels: Vec<Channel>,
    scalars: Vec<(String, f64)>,
}

/// Moves the signals and scalars of `value` (named `path`) into `found`.
fn collect(path: &str, value: MatValue, found: &mut Found) {
    match value {
        MatValue::Numeric(n) if !n.is_complex && !n.is_logical => collect_numeric(path, n, found),
        MatValue::Struct(s) => {
            let single = s.len() == 1;
            let mut values = s.values.into_iter();
            for index in 0..s.dims.iter().product::<usize>() {
                for field in &s.field_names {
                    let Some(v) = values.next() else { return };
                    let element = if single {
                        path.to_string()
                    } else {
                        format!("{path}({})", index + 1)
                    };
                    collect(&format!("{element}.{field}"), v, found);
                }
            }
        }
        // MFPT stores `bearing.load` as the text "25": numeric text counts as a scalar.
        MatValue::Char(c) => {
            if let Ok(v) = c.text.trim().parse::<f64>() {
                found.scalars.push((path.to_string(), v));
            }
        }
        // Cells, complex, logical and unsupported classes carry no signal.
        _ => {}
    }
}

fn collect_numeric(path: &str, n: NumericArray, found: &mut Found) {
    if let Some(v) = n.scalar() {
        found.scalars.push((path.to_string(), v));
    } else if n.len() >= 2 && n.is_vector() {
        found.channels.push(Channel {
            name: path.to_string(),
            samples: n.real,
            unit: unit_of(path),
        });
    } else if let Some((rows, cols)) = n.rows_cols() {
        // A 2-D matrix: the longer dimension is time, one channel per shorter index.
        let (len, count, by_column) = if rows >= cols {
            (rows, cols, true)
        } else {
            (cols, rows, false)
        };
        if count > MAX_MATRIX_CHANNELS {
            return;
        }
        for k in 0..count {
            let samples: Vec<f64> = (0..len)
                .filter_map(|i| {
                    let at = if by_column {
                        k * rows + i
                    } else {
                        i * rows + k
                    };
                    n.real.get(at).copied()
                })
                .collect();
            found.channels.push(Channel {
                name: format!("{path}[{k}]"),
                samples,
                unit: unit_of(path),
            });
        }
    }
}

/// CWRU accelerometer variables and MFPT's `gs` field are in g.
fn unit_of(path: &str) -> Option<Unit> {
    if cwru_channel_number(path).is_some() || last_component(path) == "gs" {
        Some(Unit::G)
    } else {
        None
    }
}

fn last_component(path: &str) -> &str {
    path.rsplit('.').next().unwrap_or(path)
}

/// `nnn` of a CWRU signal variable `X<nnn>_DE_time` / `_FE_time` / `_BA_time`.
fn cwru_channel_number(name: &str) -> Option<&str> {
    let rest = name.strip_prefix('X')?;
    let (number, location) = rest.split_once('_')?;
    let digits = !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit());
    (digits && matches!(location, "DE_time" | "FE_time" | "BA_time")).then_some(number)
}

/// `nnn` of a CWRU speed variable `X<nnn>RPM`.
fn cwru_rpm_number(name: &str) -> Option<&str> {
    let number = name.strip_prefix('X')?.strip_suffix("RPM")?;
    (!number.is_empty() && number.bytes().all(|b| b.is_ascii_digit())).then_some(number)
}

fn positive(v: f64) -> Option<f64> {
    (v.is_finite() && v > 0.0).then_some(v)
}

/// Shaft speed in r/min: CWRU `X<nnn>RPM` (the one matching the first signal's record
/// number if several), else a scalar `rpm`, else MFPT-style `rate` (shaft Hz) x 60.
fn speed_rpm(found: &Found) -> Option<f64> {
    let record = found
        .channels
        .iter()
        .find_map(|c| cwru_channel_number(&c.name));
    let cwru: Vec<(&str, f64)> = found
        .scalars
        .iter()
        .filter_map(|(name, v)| cwru_rpm_number(name).map(|n| (n, *v)))
        .collect();
    let matching = cwru
        .iter()
        .find(|(n, _)| Some(*n) == record)
        .or(cwru.first());
    if let Some((_, v)) = matching {
        return positive(*v);
    }
    let by_name = |wanted: &str| {
        found
            .scalars
            .iter()
            .find(|(name, _)| last_component(name).eq_ignore_ascii_case(wanted))
            .and_then(|(_, v)| positive(*v))
    };
    by_name("rpm").or_else(|| by_name("rate").map(|hz| hz * 60.0))
}

/// Sample rate stated by a scalar `sr`, `fs` or `sample_rate_hz` (MFPT `bearing.sr`).
fn stated_sample_rate(found: &Found) -> Option<f64> {
    found
        .scalars
        .iter()
        .find(|(name, _)| {
            let last = last_component(name);
            ["sr", "fs", "sample_rate_hz"]
                .iter()
                .any(|w| last.eq_ignore_ascii_case(w))
        })
        .and_then(|(_, v)| positive(*v))
}

/// The CWRU rate implied by a file name, for files holding CWRU signal variables.
fn cwru_rate_from_name(source: &Path, channels: &[Channel]) -> Option<f64> {
    if !channels
        .iter()
        .any(|c| cwru_channel_number(&c.name).is_some())
    {
        return None;
    }
    let name = source.file_name()?.to_string_lossy().to_ascii_lowercase();
    if name.starts_with("12k_") {
        Some(12_000.0)
    } else if name.starts_with("48k_") || name.starts_with("normal_") {
        Some(48_000.0)
    } else {
        None
    }
}

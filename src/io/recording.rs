//! A vibration recording read from a file: named channels, sample rate and shaft speed
//! when the file states them, and the channel choice the command line offers.

use std::path::{Path, PathBuf};

use super::error::{ChannelError, ReadError};

/// Largest file [`read_recording`] loads (it reads the whole file into memory).
pub const MAX_FILE_BYTES: u64 = 2 << 30;

pub use crate::diagnosis::Unit;

/// One signal of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Variable or column name: `X105_DE_time`, `bearing.gs`, `ch0`, `accel_x`.
    pub name: String,
    pub samples: Vec<f64>,
    /// Unit of the samples; `None` when the file does not say (WAV, CSV without a
    /// unit in the header).
    pub unit: Option<Unit>,
}

/// Where a recording's sample rate came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SampleRateSource {
    /// Stated in the file (WAV header, MFPT `bearing.sr`, CSV time column).
    File,
    /// Inferred from a CWRU file name (`12k_*` 12 kHz, `48k_*` and `normal_*` 48 kHz):
    /// CWRU .mat files do not store their rate, so a caller should let `--fs` override it.
    FileName,
    /// Given by the caller (`--fs`), replacing what the file says.
    Caller,
}

/// A recording: every signal found in the file plus the metadata the file carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// The file it was read from.
    pub source: PathBuf,
    pub channels: Vec<Channel>,
    /// Sample rate, when the file states it or its name implies it (see `sample_rate_source`).
    pub sample_rate_hz: Option<f64>,
    pub sample_rate_source: Option<SampleRateSource>,
    /// Shaft speed in r/min, when the file states it (CWRU `X<nnn>RPM`, MFPT `bearing.rate`).
    pub rpm: Option<f64>,
    /// Every numeric scalar (or numeric text) of a .mat file by dotted path
    /// (`X105RPM`, `bearing.sr`, `bearing.load`).
    pub scalars: Vec<(String, f64)>,
    /// The file's comment lines without the marker (CSV `#` lines), e.g. the note of
    /// `bearing simulate --csv` that its columns are noise-free model output.
    pub comments: Vec<String>,
}

impl Recording {
    /// Names of all channels, in file order.
    pub fn channel_names(&self) -> Vec<String> {
        self.channels.iter().map(|c| c.name.clone()).collect()
    }

    /// A scalar of the file by dotted path.
    pub fn scalar(&self, path: &str) -> Option<f64> {
        self.scalars
            .iter()
            .find(|(name, _)| name == path)
            .map(|(_, v)| *v)
    }

    /// Picks a channel.
    ///
    /// `Some(name)`: the channel called exactly `name`; otherwise the one that `name`
    /// abbreviates, case-insensitively: `DE`, `FE`, `BA` pick the CWRU variable ending
    /// in `_DE_time` etc.; `gs` picks a struct field such as MFPT `bearing.gs`.
    /// `None`: the only channel, if there is exactly one.
    /// Errors list the channels that exist (or that match, when several do).
    pub fn channel(&self, name: Option<&str>) -> Result<&Channel, ChannelError> {
        let source_name = self.source.display().to_string();
        let Some(name) = name else {
            return match self.channels.as_slice() {
                [only] => Ok(only),
                _ => Err(ChannelError::NoDefault {
                    source_name,
                    available: self.channel_names(),
                }),
            };
        };
        if let Some(exact) = self.channels.iter().find(|c| c.name == name) {
            return Ok(exact);
        }
        let matches: Vec<&Channel> = self
            .channels
            .iter()
            .filter(|c| abbreviates(name, &c.name))
            .collect();
        match matches.as_slice() {
            [one] => Ok(one),
            [] => Err(ChannelError::NotFound {
                source_name,
                requested: name.to_string(),
                available: self.channel_names(),
            }),
            several => Err(ChannelError::Ambiguous {
                source_name,
                requested: name.to_string(),
                matches: several.iter().map(|c| c.name.clone()).collect(),
            }),
        }
    }
}

/// True when `short` names `full`: equal ignoring case, the CWRU `_<short>_time` suffix,
/// or the last component of a dotted struct path.
fn abbreviates(short: &str, full: &str) -> bool {
    let short = short.to_ascii_lowercase();
    let full = full.to_ascii_lowercase();
    full == short
        || full.ends_with(&format!("_{short}_time"))
        || full.rsplit('.').next() == Some(short.as_str())
}

/// Reads a recording, choosing the reader by extension: `.mat` (MATLAB v5), `.wav`, `.csv`.
pub fn read_recording(path: impl AsRef<Path>) -> Result<Recording, ReadError> {
    read_recording_at(path, None)
}

/// [`read_recording`] at a sample rate the caller knows (`--fs`): it replaces the
/// file's, and a CSV time column is then not read for a rate (nor checked).
pub fn read_recording_at(
    path: impl AsRef<Path>,
    fs_hz: Option<f64>,
) -> Result<Recording, ReadError> {
    let path = path.as_ref();
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let reader: fn(&[u8], &Path) -> Result<Recording, ReadError> = match extension.as_str() {
        "mat" => super::mat_recording::read_mat_bytes,
        "wav" => super::wav::read_wav_bytes,
        "csv" => super::csv::read_csv_bytes,
        _ => {
            return Err(ReadError::UnsupportedFormat {
                path: path.to_path_buf(),
                extension,
            })
        }
    };
    let io_error = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let size = std::fs::metadata(path).map_err(io_error)?.len();
    if size > MAX_FILE_BYTES {
        return Err(ReadError::TooLarge {
            path: path.to_path_buf(),
            size,
            limit: MAX_FILE_BYTES,
        });
    }
    let bytes = std::fs::read(path).map_err(io_error)?;
    if extension == "csv" {
        return super::csv::read_csv_bytes_at(&bytes, path, fs_hz);
    }
    let mut recording = reader(&bytes, path)?;
    if let Some(fs) = fs_hz {
        recording.sample_rate_hz = Some(fs);
        recording.sample_rate_source = Some(SampleRateSource::Caller);
    }
    Ok(recording)
}

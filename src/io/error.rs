//! The one error type of the recording readers.

use std::path::PathBuf;
use thiserror::Error;

use super::mat5::MatError;

/// Why a recording could not be read. Every variant names the file and the part of it.
#[derive(Debug, Error)]
pub enum ReadError {
    #[error("{path}: cannot read the file: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: file is {size} bytes, larger than the {limit} bytes a recording may have")]
    TooLarge {
        path: PathBuf,
        size: u64,
        limit: u64,
    },
    #[error("{path}: unknown recording format {extension:?} (expected .mat, .wav or .csv)")]
    UnsupportedFormat { path: PathBuf, extension: String },
    #[error("{path}: MATLAB file: {source}")]
    Mat {
        path: PathBuf,
        #[source]
        source: MatError,
    },
    #[error("{path}: WAV file: {reason}")]
    Wav { path: PathBuf, reason: String },
    #[error("{path}: CSV line {line}: {reason}")]
    Csv {
        path: PathBuf,
        line: u64,
        reason: String,
    },
    #[error("{path}: no signal found ({reason})")]
    NoSignal { path: PathBuf, reason: String },
}

/// Why a channel could not be picked from a recording.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ChannelError {
    #[error("{source_name}: no channel {requested:?}; available: {}", available.join(", "))]
    NotFound {
        source_name: String,
        requested: String,
        available: Vec<String>,
    },
    #[error("{source_name}: channel {requested:?} is ambiguous; it matches: {}", matches.join(", "))]
    Ambiguous {
        source_name: String,
        requested: String,
        matches: Vec<String>,
    },
    #[error("{source_name}: several channels, name one of: {}", available.join(", "))]
    NoDefault {
        source_name: String,
        available: Vec<String>,
    },
}

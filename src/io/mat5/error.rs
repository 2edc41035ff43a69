//! Typed errors of the MATLAB v5 reader: every error names the part of the file and the
//! byte offset where reading stopped.

use std::fmt;
use thiserror::Error;

/// Where in the input an error was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// Byte offset in the file itself.
    File { offset: usize },
    /// Byte offset inside the decompressed payload of the miCOMPRESSED element whose
    /// tag starts at `element_offset` in the file.
    Compressed {
        element_offset: usize,
        offset: usize,
    },
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::File { offset } => write!(f, "byte {offset}"),
            Location::Compressed {
                element_offset,
                offset,
            } => write!(
                f,
                "byte {offset} of the decompressed element at file byte {element_offset}"
            ),
        }
    }
}

/// Why a MATLAB v5 .mat byte buffer could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MatError {
    /// The input ends before a part that its own lengths announce.
    #[error("{part} at {at}: truncated, needs {needed} bytes but only {available} remain")]
    Truncated {
        part: &'static str,
        at: Location,
        needed: u64,
        available: usize,
    },
    /// A part is present but its content breaks the format.
    #[error("{part} at {at}: {reason}")]
    Invalid {
        part: &'static str,
        at: Location,
        reason: String,
    },
    /// Well-formed but not something this reader handles (v7.3/HDF5, v4, ...).
    #[error("{part} at {at}: unsupported: {reason}")]
    Unsupported {
        part: &'static str,
        at: Location,
        reason: String,
    },
    /// A resource limit (decompressed size, nesting depth) was hit.
    #[error("{part} at {at}: limit exceeded: {reason}")]
    LimitExceeded {
        part: &'static str,
        at: Location,
        reason: String,
    },
}

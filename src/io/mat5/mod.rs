//! Reader for MATLAB Level 5 MAT-files (the format of `save -v6` / `-v7`).
//!
//! Handles the 128-byte header with either byte order, every numeric data type
//! (miINT8..miUINT64, miSINGLE, miDOUBLE), the small data element format, miCOMPRESSED
//! (zlib) elements, and arrays of class double, single, int/uint 8..64, logical, char
//! (UTF-8/16/32), struct (nested to any depth up to [`Limits::max_depth`]) and cell.
//! Complex arrays keep their real part (flagged). Sparse, object, function-handle and
//! opaque arrays are skipped and reported as [`MatValue::Unsupported`]. v7.3 files (HDF5)
//! and v4 files are refused with [`MatError::Unsupported`].
//!
//! Robustness: every length read from the file is checked against the bytes that remain
//! before anything is allocated, so a truncated or hostile buffer gives a [`MatError`]
//! naming the part of the file and the byte offset, never a panic. Decompressed output is
//! bounded by [`Limits::max_decompressed_bytes`].

mod array;
mod error;
mod reader;
mod value;

use std::io::Read;

pub use error::{Location, MatError};
pub use reader::Endian;
pub use value::{
    ArrayClass, CellArray, CharArray, MatValue, MatVariable, NumericArray, StructArray,
};

use array::{parse_matrix, Budget};
use reader::{data_type as dt, Cursor, Origin};

/// Length of the descriptive text at the start of the header.
const HEADER_TEXT_BYTES: usize = 116;
/// Length of the whole header.
const HEADER_BYTES: usize = 128;

/// Resource bounds for reading one file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Total bytes all miCOMPRESSED elements of one file may inflate to.
    pub max_decompressed_bytes: usize,
    /// Deepest nesting of structs and cells.
    pub max_depth: usize,
    /// Total numeric values one file may decode (each becomes an 8-byte f64, so a file
    /// of 1-byte integers cannot make the reader allocate 8x its size unchecked).
    pub max_values: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_decompressed_bytes: 1 << 30,
            max_depth: 32,
            max_values: 1 << 28,
        }
    }
}

/// A parsed MAT-file: the header text and the top-level variables in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct MatFile {
    /// The header's descriptive text, e.g. "MATLAB 5.0 MAT-file, Platform: PCWIN, ...".
    pub description: String,
    pub endian: Endian,
    pub variables: Vec<MatVariable>,
}

impl MatFile {
    /// The top-level variable `name`.
    pub fn variable(&self, name: &str) -> Option<&MatValue> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .map(|v| &v.value)
    }

    /// A value by dotted path through scalar structs: `"bearing.gs"`, `"X097RPM"`.
    pub fn lookup(&self, path: &str) -> Option<&MatValue> {
        let mut parts = path.split('.');
        let mut value = self.variable(parts.next()?)?;
        for field in parts {
            value = value.as_struct()?.field(field)?;
        }
        Some(value)
    }
}

/// Parses a whole MAT-file held in memory, with the default [`Limits`].
pub fn parse(bytes: &[u8]) -> Result<MatFile, MatError> {
    parse_with_limits(bytes, &Limits::default())
}

/// Parses a whole MAT-file held in memory.
pub fn parse_with_limits(bytes: &[u8], limits: &Limits) -> Result<MatFile, MatError> {
    let (description, endian) = parse_header(bytes)?;
    let body = bytes.get(HEADER_BYTES..).unwrap_or_default();
    let file = Cursor::new(body, endian, Origin::File);
    let mut cur = file.sub(body, HEADER_BYTES);
    let mut inflate_budget = limits.max_decompressed_bytes;
    let mut budget = Budget {
        max_depth: limits.max_depth,
        values_left: limits.max_values,
    };
    let mut variables = Vec::new();
    while !cur.is_empty() {
        let el = cur.element("top-level data element")?;
        match el.data_type {
            dt::MATRIX => {
                let mut inner = cur.sub(el.data, el.offset.saturating_add(8));
                variables.push(to_variable(parse_matrix(&mut inner, 0, &mut budget)?));
            }
            dt::COMPRESSED => {
                let at = cur.location_of(el.offset);
                let inflated = inflate(el.data, &mut inflate_budget, at)?;
                let mut inner = Cursor::new(
                    &inflated,
                    endian,
                    Origin::Compressed {
                        element_offset: el.offset,
                    },
                );
                while !inner.is_empty() {
                    let m = inner.element_of(&[dt::MATRIX], "compressed array")?;
                    let mut payload = inner.sub(m.data, m.offset.saturating_add(8));
                    variables.push(to_variable(parse_matrix(&mut payload, 0, &mut budget)?));
                }
            }
            other => {
                return Err(cur.invalid(
                    "top-level data element",
                    el.offset,
                    format!(
                        "{} where miMATRIX or miCOMPRESSED was expected",
                        reader::type_name(other)
                    ),
                ))
            }
        }
    }
    Ok(MatFile {
        description,
        endian,
        variables,
    })
}

fn to_variable(parsed: array::ParsedArray) -> MatVariable {
    MatVariable {
        name: parsed.name,
        value: parsed.value,
        is_global: parsed.is_global,
    }
}

/// Checks the 128-byte header; returns its text and the byte order.
fn parse_header(bytes: &[u8]) -> Result<(String, Endian), MatError> {
    let header = bytes.get(..HEADER_BYTES).ok_or(MatError::Truncated {
        part: "header",
        at: Location::File { offset: 0 },
        needed: HEADER_BYTES as u64,
        available: bytes.len(),
    })?;
    let text_raw = header.get(..HEADER_TEXT_BYTES).unwrap_or_default();
    let text = String::from_utf8_lossy(text_raw)
        .trim_end_matches(['\0', ' '])
        .to_string();
    if text.starts_with("MATLAB 7.3") {
        return Err(MatError::Unsupported {
            part: "header",
            at: Location::File { offset: 0 },
            reason: "MATLAB v7.3 files are HDF5; re-save with `save -v7`".to_string(),
        });
    }
    if header.iter().take(4).any(|&b| b == 0) {
        return Err(MatError::Unsupported {
            part: "header",
            at: Location::File { offset: 0 },
            reason: "no Level 5 header text (a MATLAB v4 file, or not a MAT-file)".to_string(),
        });
    }
    let endian = match header.get(126..128) {
        Some(b"IM") => Endian::Little,
        Some(b"MI") => Endian::Big,
        other => {
            return Err(MatError::Invalid {
                part: "header endian indicator",
                at: Location::File { offset: 126 },
                reason: format!("{other:?} is neither \"IM\" nor \"MI\" (not a MAT-file?)"),
            })
        }
    };
    let version_raw = header.get(124..126).unwrap_or_default();
    let version = reader::decode_u32(version_raw, endian);
    let version = match endian {
        Endian::Little => version,
        Endian::Big => version >> 16,
    };
    if version != 0x0100 {
        return Err(MatError::Unsupported {
            part: "header version",
            at: Location::File { offset: 124 },
            reason: format!("version 0x{version:04x}, expected 0x0100"),
        });
    }
    Ok((text, endian))
}

/// Inflates one miCOMPRESSED payload, charging its output to `budget`.
fn inflate(data: &[u8], budget: &mut usize, at: Location) -> Result<Vec<u8>, MatError> {
    let limit = *budget;
    let mut out = Vec::new();
    flate2::read::ZlibDecoder::new(data)
        .take((limit as u64).saturating_add(1))
        .read_to_end(&mut out)
        .map_err(|e| MatError::Invalid {
            part: "compressed data",
            at,
            reason: format!("corrupt zlib stream: {e}"),
        })?;
    if out.len() > limit {
        return Err(MatError::LimitExceeded {
            part: "compressed data",
            at,
            reason: format!("inflates past the {} byte budget of the file", limit),
        });
    }
    *budget = limit - out.len();
    Ok(out)
}

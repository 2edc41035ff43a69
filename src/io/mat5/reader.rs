//! Bounds-checked byte cursor and data-element tags of the MATLAB v5 format
//! (MathWorks, "MAT-File Format", section "MAT-File Level 5 Data Elements").

use super::error::{Location, MatError};

/// Byte order of the file, from the endian indicator at bytes 126..128 of the header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endian {
    Little,
    Big,
}

/// Data types of the element tags (MAT-file format, table 1-1).
pub mod data_type {
    pub const INT8: u32 = 1;
    pub const UINT8: u32 = 2;
    pub const INT16: u32 = 3;
    pub const UINT16: u32 = 4;
    pub const INT32: u32 = 5;
    pub const UINT32: u32 = 6;
    pub const SINGLE: u32 = 7;
    pub const DOUBLE: u32 = 9;
    pub const INT64: u32 = 12;
    pub const UINT64: u32 = 13;
    pub const MATRIX: u32 = 14;
    pub const COMPRESSED: u32 = 15;
    pub const UTF8: u32 = 16;
    pub const UTF16: u32 = 17;
    pub const UTF32: u32 = 18;
}

/// Where a buffer being read comes from (for error locations).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    File,
    Compressed { element_offset: usize },
}

/// A bounds-checked reader over one buffer (the file, or one decompressed element).
#[derive(Debug, Clone)]
pub struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Offset of `bytes[0]` in the buffer that `origin` names.
    base: usize,
    endian: Endian,
    origin: Origin,
}

/// One data element: its type, its payload (padding removed) and where its tag starts.
#[derive(Debug, Clone, Copy)]
pub struct Element<'a> {
    pub data_type: u32,
    pub data: &'a [u8],
    pub offset: usize,
}

impl<'a> Cursor<'a> {
    pub fn new(bytes: &'a [u8], endian: Endian, origin: Origin) -> Self {
        Cursor {
            bytes,
            pos: 0,
            base: 0,
            endian,
            origin,
        }
    }

    /// A cursor over `bytes`, which start at `self`'s buffer offset `base`.
    pub fn sub(&self, bytes: &'a [u8], base: usize) -> Self {
        Cursor {
            bytes,
            pos: 0,
            base,
            endian: self.endian,
            origin: self.origin,
        }
    }

    pub fn endian(&self) -> Endian {
        self.endian
    }

    /// Offset of the next byte in the origin buffer.
    pub fn offset(&self) -> usize {
        self.base.saturating_add(self.pos)
    }

    pub fn remaining(&self) -> usize {
        self.bytes.len().saturating_sub(self.pos)
    }

    pub fn is_empty(&self) -> bool {
        self.remaining() == 0
    }

    /// The location of byte `offset` of the origin buffer.
    pub fn location_of(&self, offset: usize) -> Location {
        match self.origin {
            Origin::File => Location::File { offset },
            Origin::Compressed { element_offset } => Location::Compressed {
                element_offset,
                offset,
            },
        }
    }

    pub fn location(&self) -> Location {
        self.location_of(self.offset())
    }

    pub fn invalid(&self, part: &'static str, offset: usize, reason: String) -> MatError {
        MatError::Invalid {
            part,
            at: self.location_of(offset),
            reason,
        }
    }

    /// Takes the next `n` bytes, or a `Truncated` error naming `part`.
    pub fn take(&mut self, n: u64, part: &'static str) -> Result<&'a [u8], MatError> {
        let start = self.pos;
        let slice = usize::try_from(n)
            .ok()
            .and_then(|n| start.checked_add(n))
            .and_then(|end| self.bytes.get(start..end).map(|s| (s, end)));
        match slice {
            Some((s, end)) => {
                self.pos = end;
                Ok(s)
            }
            None => Err(MatError::Truncated {
                part,
                at: self.location(),
                needed: n,
                available: self.remaining(),
            }),
        }
    }

    /// Skips up to `n` bytes (padding at the very end of a buffer may be missing).
    pub fn skip_padding(&mut self, n: usize) {
        self.pos = self.pos.saturating_add(n.min(self.remaining()));
    }

    pub fn u32(&mut self, part: &'static str) -> Result<u32, MatError> {
        let b = self.take(4, part)?;
        Ok(decode_u32(b, self.endian))
    }

    /// Reads one data element (long or small format) and skips its padding to 8 bytes.
    pub fn element(&mut self, part: &'static str) -> Result<Element<'a>, MatError> {
        let offset = self.offset();
        let first = self.u32(part)?;
        let small_size = first >> 16;
        if small_size != 0 {
            // Small data element: type and size packed in 4 bytes, data in the next 4.
            if small_size > 4 {
                return Err(self.invalid(
                    part,
                    offset,
                    format!("small data element claims {small_size} bytes (at most 4)"),
                ));
            }
            let word = self.take(4, part)?;
            let data = word.get(..small_size as usize).unwrap_or(word);
            return Ok(Element {
                data_type: first & 0xFFFF,
                data,
                offset,
            });
        }
        let size = self.u32(part)?;
        let data = self.take(u64::from(size), part)?;
        if first != data_type::COMPRESSED {
            // miCOMPRESSED payloads are not padded; everything else is padded to 8 bytes.
            self.skip_padding(padding_to_8(data.len()));
        }
        Ok(Element {
            data_type: first,
            data,
            offset,
        })
    }

    /// Reads an element that must have type `expected` (or one of the integer types that
    /// MATLAB uses interchangeably for small values when `expected` is an integer type).
    pub fn element_of(
        &mut self,
        expected: &[u32],
        part: &'static str,
    ) -> Result<Element<'a>, MatError> {
        let element = self.element(part)?;
        if expected.contains(&element.data_type) {
            Ok(element)
        } else {
            Err(self.invalid(
                part,
                element.offset,
                format!(
                    "data type {} where {} was expected",
                    type_name(element.data_type),
                    expected
                        .iter()
                        .map(|&t| type_name(t))
                        .collect::<Vec<_>>()
                        .join(" or ")
                ),
            ))
        }
    }
}

/// Bytes of padding after a payload of `len` bytes to reach an 8-byte boundary.
pub fn padding_to_8(len: usize) -> usize {
    (8 - len % 8) % 8
}

pub fn decode_u32(b: &[u8], endian: Endian) -> u32 {
    let mut word = [0u8; 4];
    for (dst, src) in word.iter_mut().zip(b) {
        *dst = *src;
    }
    match endian {
        Endian::Little => u32::from_le_bytes(word),
        Endian::Big => u32::from_be_bytes(word),
    }
}

/// Size in bytes of one value of a numeric data type, `None` for non-numeric types.
pub fn numeric_size(data_type: u32) -> Option<usize> {
    use data_type::*;
    match data_type {
        INT8 | UINT8 => Some(1),
        INT16 | UINT16 => Some(2),
        INT32 | UINT32 | SINGLE => Some(4),
        DOUBLE | INT64 | UINT64 => Some(8),
        _ => None,
    }
}

/// Decodes a numeric payload of any numeric data type into f64 values.
///
/// Returns `None` if the type is not numeric or the payload is not a whole number of
/// values. 64-bit integers beyond 2^53 lose precision (as in MATLAB's `double()`).
pub fn decode_numeric(data_type: u32, data: &[u8], endian: Endian) -> Option<Vec<f64>> {
    use data_type::*;
    let size = numeric_size(data_type)?;
    if data.len() % size != 0 {
        return None;
    }
    let chunks = data.chunks_exact(size);
    macro_rules! decode {
        ($t:ty) => {
            chunks
                .map(|c| {
                    let mut raw = [0u8; std::mem::size_of::<$t>()];
                    raw.copy_from_slice(c);
                    let v = match endian {
                        Endian::Little => <$t>::from_le_bytes(raw),
                        Endian::Big => <$t>::from_be_bytes(raw),
                    };
                    v as f64
                })
                .collect()
        };
    }
    Some(match data_type {
        INT8 => decode!(i8),
        UINT8 => decode!(u8),
        INT16 => decode!(i16),
        UINT16 => decode!(u16),
        INT32 => decode!(i32),
        UINT32 => decode!(u32),
        SINGLE => decode!(f32),
        DOUBLE => decode!(f64),
        INT64 => decode!(i64),
        UINT64 => decode!(u64),
        _ => return None,
    })
}

/// The format's name of a data type, for error messages.
pub fn type_name(data_type: u32) -> String {
    use data_type::*;
    let name = match data_type {
        INT8 => "miINT8",
        UINT8 => "miUINT8",
        INT16 => "miINT16",
        UINT16 => "miUINT16",
        INT32 => "miINT32",
        UINT32 => "miUINT32",
        SINGLE => "miSINGLE",
        DOUBLE => "miDOUBLE",
        INT64 => "miINT64",
        UINT64 => "miUINT64",
        MATRIX => "miMATRIX",
        COMPRESSED => "miCOMPRESSED",
        UTF8 => "miUTF8",
        UTF16 => "miUTF16",
        UTF32 => "miUTF32",
        other => return format!("unknown type {other}"),
    };
    name.to_string()
}

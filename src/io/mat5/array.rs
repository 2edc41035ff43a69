//! Parsing of one miMATRIX element: array flags, dimensions, name and the class-specific
//! payload (numeric, logical, char, struct, cell; other classes are skipped).

use super::error::MatError;
use super::reader::{data_type as dt, decode_numeric, decode_u32, numeric_size, Cursor, Endian};
use super::value::{ArrayClass, CellArray, CharArray, MatValue, NumericArray, StructArray};

const FLAG_COMPLEX: u32 = 0x0800;
const FLAG_GLOBAL: u32 = 0x0400;
const FLAG_LOGICAL: u32 = 0x0200;

/// Smallest possible encoding of one nested miMATRIX element (an empty tag).
const MIN_ELEMENT_BYTES: usize = 8;

/// What one file may still cost: nesting depth and decoded numeric values.
pub struct Budget {
    pub max_depth: usize,
    pub values_left: usize,
}

impl Budget {
    /// Charges `count` decoded values, or fails naming `part`.
    fn charge(
        &mut self,
        count: usize,
        cur: &Cursor<'_>,
        part: &'static str,
    ) -> Result<(), MatError> {
        match self.values_left.checked_sub(count) {
            Some(left) => {
                self.values_left = left;
                Ok(())
            }
            None => Err(MatError::LimitExceeded {
                part,
                at: cur.location(),
                reason: format!(
                    "{count} more values exceed what is left of the file's value budget ({})",
                    self.values_left
                ),
            }),
        }
    }
}

/// A parsed miMATRIX element.
pub struct ParsedArray {
    pub name: String,
    pub value: MatValue,
    pub is_global: bool,
}

/// Parses the payload of a miMATRIX element held by `cur` (the whole cursor is the
/// payload). `depth` counts the structs and cells around it; `budget` bounds it and the
/// number of values decoded.
pub fn parse_matrix(
    cur: &mut Cursor<'_>,
    depth: usize,
    budget: &mut Budget,
) -> Result<ParsedArray, MatError> {
    if depth > budget.max_depth {
        return Err(MatError::LimitExceeded {
            part: "nested array",
            at: cur.location(),
            reason: format!(
                "structs/cells nested deeper than {} levels",
                budget.max_depth
            ),
        });
    }
    if cur.is_empty() {
        // An empty miMATRIX (size 0) is how MATLAB stores `[]` inside structs and cells.
        return Ok(ParsedArray {
            name: String::new(),
            value: MatValue::Numeric(NumericArray {
                class: ArrayClass::Double,
                dims: vec![0, 0],
                real: Vec::new(),
                is_complex: false,
                is_logical: false,
            }),
            is_global: false,
        });
    }
    let flags_el = cur.element_of(&[dt::UINT32], "array flags")?;
    if flags_el.data.len() < 4 {
        return Err(cur.invalid(
            "array flags",
            flags_el.offset,
            format!("{} bytes, expected 8", flags_el.data.len()),
        ));
    }
    let flags = decode_u32(flags_el.data, cur.endian());
    let class = ArrayClass::from_code((flags & 0xFF) as u8);
    let is_complex = flags & FLAG_COMPLEX != 0;
    let is_logical = flags & FLAG_LOGICAL != 0;
    let is_global = flags & FLAG_GLOBAL != 0;

    let dims = parse_dims(cur)?;
    let name_el = cur.element_of(&[dt::INT8, dt::UINT8, dt::UTF8], "array name")?;
    let name = String::from_utf8_lossy(name_el.data)
        .trim_end_matches('\0')
        .to_string();
    let count = element_count(cur, &dims)?;

    let value = match class {
        c if c.is_numeric() => MatValue::Numeric(parse_numeric(
            cur,
            (class, dims, count),
            is_complex,
            is_logical,
            budget,
        )?),
        ArrayClass::Char => MatValue::Char(parse_char(cur, dims, count)?),
        ArrayClass::Struct => MatValue::Struct(parse_struct(cur, dims, count, depth, budget)?),
        ArrayClass::Cell => MatValue::Cell(parse_cell(cur, dims, count, depth, budget)?),
        // Sparse, object, function handle, opaque, unknown: the payload is bounded by
        // the element's own size, so it is skipped by not reading it.
        other => MatValue::Unsupported { class: other, dims },
    };
    Ok(ParsedArray {
        name,
        value,
        is_global,
    })
}

fn parse_dims(cur: &mut Cursor<'_>) -> Result<Vec<usize>, MatError> {
    let el = cur.element_of(&[dt::INT32], "array dimensions")?;
    if el.data.is_empty() || el.data.len() % 4 != 0 {
        return Err(cur.invalid(
            "array dimensions",
            el.offset,
            format!(
                "{} bytes is not a whole, non-zero number of int32",
                el.data.len()
            ),
        ));
    }
    el.data
        .chunks_exact(4)
        .map(|c| {
            let d = decode_u32(c, cur.endian()) as i32;
            usize::try_from(d).map_err(|_| {
                cur.invalid(
                    "array dimensions",
                    el.offset,
                    format!("negative dimension {d}"),
                )
            })
        })
        .collect()
}

/// Product of the dimensions, rejecting products that overflow.
fn element_count(cur: &Cursor<'_>, dims: &[usize]) -> Result<usize, MatError> {
    dims.iter()
        .try_fold(1usize, |acc, &d| acc.checked_mul(d))
        .ok_or_else(|| MatError::LimitExceeded {
            part: "array dimensions",
            at: cur.location(),
            reason: format!("{dims:?} has more elements than memory can address"),
        })
}

fn parse_numeric(
    cur: &mut Cursor<'_>,
    (class, dims, count): (ArrayClass, Vec<usize>, usize),
    is_complex: bool,
    is_logical: bool,
    budget: &mut Budget,
) -> Result<NumericArray, MatError> {
    let real = numeric_part(cur, count, "real part", budget)?;
    if is_complex {
        // Decoded to validate it, then dropped.
        numeric_part(cur, count, "imaginary part", budget)?;
    }
    Ok(NumericArray {
        class,
        dims,
        real,
        is_complex,
        is_logical,
    })
}

/// Reads one numeric data element that must hold exactly `count` values. The element
/// type may differ from the array class (MATLAB stores small doubles as miUINT8 etc.).
fn numeric_part(
    cur: &mut Cursor<'_>,
    count: usize,
    part: &'static str,
    budget: &mut Budget,
) -> Result<Vec<f64>, MatError> {
    let el = cur.element(part)?;
    let size = numeric_size(el.data_type).ok_or_else(|| {
        cur.invalid(
            part,
            el.offset,
            format!(
                "non-numeric data type {}",
                super::reader::type_name(el.data_type)
            ),
        )
    })?;
    if el.data.len() % size != 0 || el.data.len() / size != count {
        return Err(cur.invalid(
            part,
            el.offset,
            format!(
                "{} bytes of {} do not hold the {count} values the dimensions announce",
                el.data.len(),
                super::reader::type_name(el.data_type)
            ),
        ));
    }
    budget.charge(count, cur, part)?;
    decode_numeric(el.data_type, el.data, cur.endian())
        .ok_or_else(|| cur.invalid(part, el.offset, "undecodable numeric data".to_string()))
}

fn parse_char(cur: &mut Cursor<'_>, dims: Vec<usize>, count: usize) -> Result<CharArray, MatError> {
    let el = cur.element("char data")?;
    let chars: Vec<char> = match el.data_type {
        dt::UINT16 | dt::UTF16 => {
            let units: Vec<u16> = el
                .data
                .chunks_exact(2)
                .map(|c| match cur.endian() {
                    Endian::Little => u16::from_le_bytes([c[0], c[1]]),
                    Endian::Big => u16::from_be_bytes([c[0], c[1]]),
                })
                .collect();
            char::decode_utf16(units)
                .map(|r| r.unwrap_or(char::REPLACEMENT_CHARACTER))
                .collect()
        }
        dt::UINT8 | dt::INT8 | dt::UTF8 => String::from_utf8_lossy(el.data).chars().collect(),
        dt::UINT32 | dt::INT32 | dt::UTF32 => el
            .data
            .chunks_exact(4)
            .map(|c| char::from_u32(decode_u32(c, cur.endian())).unwrap_or('\u{FFFD}'))
            .collect(),
        other => {
            return Err(cur.invalid(
                "char data",
                el.offset,
                format!(
                    "data type {} cannot hold text",
                    super::reader::type_name(other)
                ),
            ))
        }
    };
    let text = match dims.as_slice() {
        [rows, cols] if *rows > 1 && chars.len() == count => (0..*rows)
            .map(|r| {
                (0..*cols)
                    .filter_map(|c| chars.get(r + c * rows))
                    .collect::<String>()
            })
            .collect::<Vec<_>>()
            .join("\n"),
        _ => chars.into_iter().collect(),
    };
    Ok(CharArray { dims, text })
}

fn parse_struct(
    cur: &mut Cursor<'_>,
    dims: Vec<usize>,
    count: usize,
    depth: usize,
    budget: &mut Budget,
) -> Result<StructArray, MatError> {
    let len_el = cur.element_of(&[dt::INT32], "struct field name length")?;
    let name_len = decode_u32(len_el.data, cur.endian()) as usize;
    let names_el = cur.element_of(&[dt::INT8, dt::UINT8], "struct field names")?;
    let field_names: Vec<String> = if names_el.data.is_empty() {
        Vec::new()
    } else if name_len == 0 || names_el.data.len() % name_len != 0 {
        return Err(cur.invalid(
            "struct field names",
            names_el.offset,
            format!(
                "{} bytes are not a whole number of {name_len}-byte names",
                names_el.data.len()
            ),
        ));
    } else {
        names_el
            .data
            .chunks_exact(name_len)
            .map(|raw| {
                let end = raw.iter().position(|&b| b == 0).unwrap_or(raw.len());
                String::from_utf8_lossy(raw.get(..end).unwrap_or(raw)).into_owned()
            })
            .collect()
    };
    let total = count.saturating_mul(field_names.len());
    let values = nested_arrays(cur, total, "struct field", depth, budget)?;
    Ok(StructArray {
        dims,
        field_names,
        values,
    })
}

fn parse_cell(
    cur: &mut Cursor<'_>,
    dims: Vec<usize>,
    count: usize,
    depth: usize,
    budget: &mut Budget,
) -> Result<CellArray, MatError> {
    let cells = nested_arrays(cur, count, "cell", depth, budget)?;
    Ok(CellArray { dims, cells })
}

/// Reads `n` nested miMATRIX elements, after checking that the input can hold them.
fn nested_arrays(
    cur: &mut Cursor<'_>,
    n: usize,
    part: &'static str,
    depth: usize,
    budget: &mut Budget,
) -> Result<Vec<MatValue>, MatError> {
    let available = cur.remaining();
    if n > available / MIN_ELEMENT_BYTES {
        return Err(MatError::Truncated {
            part,
            at: cur.location(),
            needed: (n as u64).saturating_mul(MIN_ELEMENT_BYTES as u64),
            available,
        });
    }
    let mut values = Vec::with_capacity(n);
    for _ in 0..n {
        let el = cur.element_of(&[dt::MATRIX], part)?;
        let mut inner = cur.sub(el.data, el.offset.saturating_add(8));
        values.push(parse_matrix(&mut inner, depth + 1, budget)?.value);
    }
    Ok(values)
}

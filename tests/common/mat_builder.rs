//! Builds small MATLAB v5 files byte by byte for the reader's tests, following the
//! MAT-file format document (not the reader's code), in either byte order.

use std::io::Write;

pub const MI_INT8: u32 = 1;
pub const MI_UINT8: u32 = 2;
pub const MI_INT16: u32 = 3;
pub const MI_UINT16: u32 = 4;
pub const MI_INT32: u32 = 5;
pub const MI_UINT32: u32 = 6;
pub const MI_SINGLE: u32 = 7;
pub const MI_DOUBLE: u32 = 9;
pub const MI_INT64: u32 = 12;
pub const MI_UINT64: u32 = 13;
pub const MI_MATRIX: u32 = 14;
pub const MI_COMPRESSED: u32 = 15;
pub const MI_UTF8: u32 = 16;

pub const MX_CELL: u8 = 1;
pub const MX_STRUCT: u8 = 2;
pub const MX_CHAR: u8 = 4;
pub const MX_SPARSE: u8 = 5;
pub const MX_DOUBLE: u8 = 6;
pub const MX_SINGLE: u8 = 7;
pub const MX_INT8: u8 = 8;
pub const MX_UINT8: u8 = 9;
pub const MX_INT16: u8 = 10;
pub const MX_UINT16: u8 = 11;
pub const MX_INT32: u8 = 12;
pub const MX_UINT32: u8 = 13;
pub const MX_INT64: u8 = 14;
pub const MX_UINT64: u8 = 15;

/// Byte order of the built file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    Little,
    Big,
}

/// A value to encode.
#[derive(Debug, Clone)]
pub enum Value {
    /// Numeric array of `class`, its data stored as data type `storage`.
    Numeric {
        class: u8,
        storage: u32,
        dims: Vec<i32>,
        real: Vec<f64>,
        imag: Option<Vec<f64>>,
        logical: bool,
    },
    /// Char array stored as miUINT16 (1 x n).
    Text(String),
    /// 1x1 struct.
    Struct(Vec<(String, Value)>),
    /// 1 x n cell.
    Cell(Vec<Value>),
    /// An element with explicit class, dims and raw payload elements after the name.
    Raw {
        class: u8,
        dims: Vec<i32>,
        payload: Vec<u8>,
    },
}

impl Value {
    /// A double column vector stored as miDOUBLE.
    pub fn column(values: &[f64]) -> Value {
        Value::Numeric {
            class: MX_DOUBLE,
            storage: MI_DOUBLE,
            dims: vec![values.len() as i32, 1],
            real: values.to_vec(),
            imag: None,
            logical: false,
        }
    }

    /// A 1x1 double.
    pub fn scalar(v: f64) -> Value {
        Value::Numeric {
            class: MX_DOUBLE,
            storage: MI_DOUBLE,
            dims: vec![1, 1],
            real: vec![v],
            imag: None,
            logical: false,
        }
    }
}

/// Encodes numbers as data type `storage`.
pub fn encode_numbers(storage: u32, values: &[f64], order: Order) -> Vec<u8> {
    let mut out = Vec::new();
    macro_rules! put {
        ($t:ty, $v:expr) => {{
            let x = $v as $t;
            out.extend_from_slice(&match order {
                Order::Little => x.to_le_bytes(),
                Order::Big => x.to_be_bytes(),
            });
        }};
    }
    for &v in values {
        match storage {
            MI_INT8 => put!(i8, v),
            MI_UINT8 => put!(u8, v),
            MI_INT16 => put!(i16, v),
            MI_UINT16 => put!(u16, v),
            MI_INT32 => put!(i32, v),
            MI_UINT32 => put!(u32, v),
            MI_SINGLE => put!(f32, v),
            MI_DOUBLE => put!(f64, v),
            MI_INT64 => put!(i64, v),
            MI_UINT64 => put!(u64, v),
            other => panic!("not a numeric data type: {other}"),
        }
    }
    out
}

fn u32_bytes(v: u32, order: Order) -> [u8; 4] {
    match order {
        Order::Little => v.to_le_bytes(),
        Order::Big => v.to_be_bytes(),
    }
}

/// One data element, long format, padded to 8 bytes.
pub fn element(data_type: u32, payload: &[u8], order: Order) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend_from_slice(&u32_bytes(data_type, order));
    out.extend_from_slice(&u32_bytes(payload.len() as u32, order));
    out.extend_from_slice(payload);
    while out.len() % 8 != 0 {
        out.push(0);
    }
    out
}

/// One data element in the small format (payload of at most 4 bytes).
pub fn small_element(data_type: u32, payload: &[u8], order: Order) -> Vec<u8> {
    assert!(payload.len() <= 4);
    let tag = ((payload.len() as u32) << 16) | data_type;
    let mut out = u32_bytes(tag, order).to_vec();
    out.extend_from_slice(payload);
    out.resize(8, 0);
    out
}

/// The payload elements of a miMATRIX: flags, dims, name, then the class data.
pub fn matrix_payload(name: &str, value: &Value, order: Order) -> Vec<u8> {
    let int32s =
        |v: &[i32]| -> Vec<u8> { v.iter().flat_map(|&d| u32_bytes(d as u32, order)).collect() };
    let flags = |class: u8, complex: bool, logical: bool| -> Vec<u8> {
        let mut f = u32::from(class);
        if complex {
            f |= 0x0800;
        }
        if logical {
            f |= 0x0200;
        }
        let mut p = u32_bytes(f, order).to_vec();
        p.extend_from_slice(&u32_bytes(0, order));
        element(MI_UINT32, &p, order)
    };
    let name_el = if name.len() <= 4 && !name.is_empty() {
        small_element(MI_INT8, name.as_bytes(), order)
    } else {
        element(MI_INT8, name.as_bytes(), order)
    };
    let mut out = Vec::new();
    match value {
        Value::Numeric {
            class,
            storage,
            dims,
            real,
            imag,
            logical,
        } => {
            out.extend(flags(*class, imag.is_some(), *logical));
            out.extend(element(MI_INT32, &int32s(dims), order));
            out.extend(name_el);
            out.extend(element(
                *storage,
                &encode_numbers(*storage, real, order),
                order,
            ));
            if let Some(im) = imag {
                out.extend(element(
                    *storage,
                    &encode_numbers(*storage, im, order),
                    order,
                ));
            }
        }
        Value::Text(text) => {
            let units: Vec<f64> = text.encode_utf16().map(f64::from).collect();
            out.extend(flags(MX_CHAR, false, false));
            out.extend(element(MI_INT32, &int32s(&[1, units.len() as i32]), order));
            out.extend(name_el);
            out.extend(element(
                MI_UINT16,
                &encode_numbers(MI_UINT16, &units, order),
                order,
            ));
        }
        Value::Struct(fields) => {
            const NAME_LEN: usize = 32;
            out.extend(flags(MX_STRUCT, false, false));
            out.extend(element(MI_INT32, &int32s(&[1, 1]), order));
            out.extend(name_el);
            out.extend(small_element(
                MI_INT32,
                &u32_bytes(NAME_LEN as u32, order),
                order,
            ));
            let mut names = Vec::new();
            for (field, _) in fields {
                let mut raw = field.as_bytes().to_vec();
                raw.resize(NAME_LEN, 0);
                names.extend(raw);
            }
            out.extend(element(MI_INT8, &names, order));
            for (_, v) in fields {
                out.extend(element(MI_MATRIX, &matrix_payload("", v, order), order));
            }
        }
        Value::Cell(cells) => {
            out.extend(flags(MX_CELL, false, false));
            out.extend(element(MI_INT32, &int32s(&[1, cells.len() as i32]), order));
            out.extend(name_el);
            for v in cells {
                out.extend(element(MI_MATRIX, &matrix_payload("", v, order), order));
            }
        }
        Value::Raw {
            class,
            dims,
            payload,
        } => {
            out.extend(flags(*class, false, false));
            out.extend(element(MI_INT32, &int32s(dims), order));
            out.extend(name_el);
            out.extend_from_slice(payload);
        }
    }
    out
}

/// A MAT-file under construction.
pub struct MatBuilder {
    order: Order,
    bytes: Vec<u8>,
    /// File offsets where each top-level element ends.
    boundaries: Vec<usize>,
}

impl MatBuilder {
    pub fn new(order: Order) -> Self {
        let mut bytes = Vec::with_capacity(128);
        let mut text = b"MATLAB 5.0 MAT-file, Platform: test, Created by: mat_builder".to_vec();
        text.resize(116, b' ');
        bytes.extend(text);
        bytes.extend([0u8; 8]); // subsystem data offset
        match order {
            Order::Little => bytes.extend([0x00, 0x01, b'I', b'M']),
            Order::Big => bytes.extend([0x01, 0x00, b'M', b'I']),
        }
        MatBuilder {
            order,
            boundaries: vec![bytes.len()],
            bytes,
        }
    }

    /// Adds an uncompressed top-level variable.
    pub fn variable(mut self, name: &str, value: &Value) -> Self {
        let el = element(
            MI_MATRIX,
            &matrix_payload(name, value, self.order),
            self.order,
        );
        self.push(&el);
        self
    }

    /// Adds a top-level variable inside a miCOMPRESSED (zlib) element.
    pub fn compressed_variable(mut self, name: &str, value: &Value) -> Self {
        let inner = element(
            MI_MATRIX,
            &matrix_payload(name, value, self.order),
            self.order,
        );
        let compressed = zlib(&inner);
        let mut el = u32_bytes(MI_COMPRESSED, self.order).to_vec();
        el.extend_from_slice(&u32_bytes(compressed.len() as u32, self.order));
        el.extend(compressed);
        self.push(&el);
        self
    }

    /// Adds raw bytes as one top-level element.
    pub fn raw(mut self, bytes: &[u8]) -> Self {
        self.push(bytes);
        self
    }

    fn push(&mut self, el: &[u8]) {
        self.bytes.extend_from_slice(el);
        self.boundaries.push(self.bytes.len());
    }

    pub fn order(&self) -> Order {
        self.order
    }

    /// File offsets at which a prefix of the file is a complete, shorter file.
    pub fn boundaries(&self) -> &[usize] {
        &self.boundaries
    }

    pub fn bytes(&self) -> &[u8] {
        &self.bytes
    }

    pub fn build(self) -> Vec<u8> {
        self.bytes
    }
}

/// zlib-compresses `data`.
pub fn zlib(data: &[u8]) -> Vec<u8> {
    let mut enc = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    enc.write_all(data).expect("writing to a Vec cannot fail");
    enc.finish().expect("writing to a Vec cannot fail")
}

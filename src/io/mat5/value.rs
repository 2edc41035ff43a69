//! The values a MATLAB v5 file holds, as read: numeric arrays as f64, text, structs, cells.

/// MATLAB array class (mxClassID in the MAT-file format, table 1-3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArrayClass {
    Cell,
    Struct,
    Object,
    Char,
    Sparse,
    Double,
    Single,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    Int64,
    UInt64,
    Function,
    Opaque,
    /// A class number this reader does not know.
    Other(u8),
}

impl ArrayClass {
    /// The class of the low byte of the array flags.
    pub fn from_code(code: u8) -> Self {
        use ArrayClass::*;
        match code {
            1 => Cell,
            2 => Struct,
            3 => Object,
            4 => Char,
            5 => Sparse,
            6 => Double,
            7 => Single,
            8 => Int8,
            9 => UInt8,
            10 => Int16,
            11 => UInt16,
            12 => Int32,
            13 => UInt32,
            14 => Int64,
            15 => UInt64,
            16 => Function,
            17 => Opaque,
            other => Other(other),
        }
    }

    /// True for the classes whose data are plain numbers (double, single, integers).
    pub fn is_numeric(self) -> bool {
        use ArrayClass::*;
        matches!(
            self,
            Double | Single | Int8 | UInt8 | Int16 | UInt16 | Int32 | UInt32 | Int64 | UInt64
        )
    }
}

/// A dense numeric (or logical) array, values converted to f64 in column-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericArray {
    pub class: ArrayClass,
    pub dims: Vec<usize>,
    /// Real part, column-major (MATLAB order), `dims.iter().product()` values.
    pub real: Vec<f64>,
    /// The file also held an imaginary part; it was validated and dropped.
    pub is_complex: bool,
    /// The array is a MATLAB `logical` (stored as uint8 0/1).
    pub is_logical: bool,
}

impl NumericArray {
    /// Number of values.
    pub fn len(&self) -> usize {
        self.real.len()
    }

    pub fn is_empty(&self) -> bool {
        self.real.is_empty()
    }

    /// The value of a 1x1 real array.
    pub fn scalar(&self) -> Option<f64> {
        match self.real.as_slice() {
            [v] if !self.is_complex => Some(*v),
            _ => None,
        }
    }

    /// True when at most one dimension is larger than 1 (a row or column vector).
    pub fn is_vector(&self) -> bool {
        self.dims.iter().filter(|&&d| d > 1).count() <= 1
    }

    /// Number of rows and columns of a 2-D array (`None` for 3-D and up).
    pub fn rows_cols(&self) -> Option<(usize, usize)> {
        match self.dims.as_slice() {
            [rows, cols] => Some((*rows, *cols)),
            _ => None,
        }
    }
}

/// A char array, decoded to text. Rows of a 2-D char matrix are joined by `'\n'`.
#[derive(Debug, Clone, PartialEq)]
pub struct CharArray {
    pub dims: Vec<usize>,
    pub text: String,
}

/// A struct array: `len()` elements, each with the same fields.
#[derive(Debug, Clone, PartialEq)]
pub struct StructArray {
    pub dims: Vec<usize>,
    pub field_names: Vec<String>,
    /// Element-major: element `i`, field `j` is `values[i * field_names.len() + j]`.
    pub values: Vec<MatValue>,
}

impl StructArray {
    /// Number of struct elements (1 for a scalar struct).
    pub fn len(&self) -> usize {
        self.dims.iter().product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Field `name` of element `index` (column-major element order).
    pub fn element_field(&self, index: usize, name: &str) -> Option<&MatValue> {
        let field = self.field_names.iter().position(|f| f == name)?;
        let at = index
            .checked_mul(self.field_names.len())?
            .checked_add(field)?;
        self.values.get(at)
    }

    /// Field `name` of the first element (the usual case: a 1x1 struct).
    pub fn field(&self, name: &str) -> Option<&MatValue> {
        self.element_field(0, name)
    }
}

/// A cell array, cells in column-major order.
#[derive(Debug, Clone, PartialEq)]
pub struct CellArray {
    pub dims: Vec<usize>,
    pub cells: Vec<MatValue>,
}

/// One MATLAB value.
#[derive(Debug, Clone, PartialEq)]
pub enum MatValue {
    Numeric(NumericArray),
    Char(CharArray),
    Struct(StructArray),
    Cell(CellArray),
    /// A class this reader skips (sparse, object, function handle, opaque): the element
    /// was bounds-checked and passed over.
    Unsupported {
        class: ArrayClass,
        dims: Vec<usize>,
    },
}

impl MatValue {
    /// The numeric array, if this is one.
    pub fn as_numeric(&self) -> Option<&NumericArray> {
        match self {
            MatValue::Numeric(n) => Some(n),
            _ => None,
        }
    }

    /// The struct, if this is one.
    pub fn as_struct(&self) -> Option<&StructArray> {
        match self {
            MatValue::Struct(s) => Some(s),
            _ => None,
        }
    }

    /// The text, if this is a char array.
    pub fn as_text(&self) -> Option<&str> {
        match self {
            MatValue::Char(c) => Some(&c.text),
            _ => None,
        }
    }

    /// The value of a real 1x1 numeric array.
    pub fn scalar(&self) -> Option<f64> {
        self.as_numeric().and_then(NumericArray::scalar)
    }
}

/// A top-level variable of a .mat file.
#[derive(Debug, Clone, PartialEq)]
pub struct MatVariable {
    pub name: String,
    pub value: MatValue,
    /// The array carried MATLAB's `global` flag.
    pub is_global: bool,
}

//! The ROS 2 `.msg` interface language: a parser and a Rust (serde) code generator.
//!
//! `build.rs` includes this file to turn `msg/*.msg` (and the vendored standard messages
//! under `ros/vendor_msgs/`) into the structs of [`crate::ros::messages`], so that a
//! message layout is written in one place only. Serde serializes struct fields in
//! declaration order, which is the CDR layout ROS 2 expects.
//!
//! Supported: the primitive types, bounded and unbounded strings, nested messages
//! (`pkg/Type` or a bare `Type` of the same package), fixed (`T[N]`, N <= 32, serde's
//! limit), bounded (`T[<=N]`) and unbounded (`T[]`) arrays, constants and scalar
//! defaults. Not supported (a typed error, never a panic): `wstring`, array defaults.

mod parse;
mod rust_gen;

pub use parse::parse_message;
pub use rust_gen::rust_module;

/// Why a `.msg` text could not be parsed or turned into Rust.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MsgError {
    /// A line does not follow the `TYPE NAME [DEFAULT]` / `TYPE NAME=VALUE` grammar.
    #[error("{message}.msg line {line}: {reason}")]
    Syntax {
        /// Message (file stem) the line belongs to.
        message: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A construct this generator does not handle.
    #[error("{message}.msg line {line}: unsupported: {reason}")]
    Unsupported {
        /// Message (file stem) the line belongs to.
        message: String,
        /// 1-based line number.
        line: usize,
        /// What is not supported.
        reason: String,
    },
}

/// A primitive field type of the interface language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Primitive {
    /// `bool`
    Bool,
    /// `byte` (an octet)
    Byte,
    /// `char` (an unsigned 8-bit integer in ROS 2)
    Char,
    /// `float32`
    Float32,
    /// `float64`
    Float64,
    /// `int8`
    Int8,
    /// `uint8`
    UInt8,
    /// `int16`
    Int16,
    /// `uint16`
    UInt16,
    /// `int32`
    Int32,
    /// `uint32`
    UInt32,
    /// `int64`
    Int64,
    /// `uint64`
    UInt64,
}

impl Primitive {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "bool" => Self::Bool,
            "byte" => Self::Byte,
            "char" => Self::Char,
            "float32" => Self::Float32,
            "float64" => Self::Float64,
            "int8" => Self::Int8,
            "uint8" => Self::UInt8,
            "int16" => Self::Int16,
            "uint16" => Self::UInt16,
            "int32" => Self::Int32,
            "uint32" => Self::UInt32,
            "int64" => Self::Int64,
            "uint64" => Self::UInt64,
            _ => return None,
        })
    }

    /// The Rust type this primitive maps to.
    pub fn rust_type(self) -> &'static str {
        match self {
            Self::Bool => "bool",
            Self::Byte | Self::Char | Self::UInt8 => "u8",
            Self::Float32 => "f32",
            Self::Float64 => "f64",
            Self::Int8 => "i8",
            Self::Int16 => "i16",
            Self::UInt16 => "u16",
            Self::Int32 => "i32",
            Self::UInt32 => "u32",
            Self::Int64 => "i64",
            Self::UInt64 => "u64",
        }
    }

    /// Inclusive integer range, `None` for bool and floats.
    fn integer_range(self) -> Option<(i128, i128)> {
        Some(match self {
            Self::Byte | Self::Char | Self::UInt8 => (0, u8::MAX.into()),
            Self::Int8 => (i8::MIN.into(), i8::MAX.into()),
            Self::Int16 => (i16::MIN.into(), i16::MAX.into()),
            Self::UInt16 => (0, u16::MAX.into()),
            Self::Int32 => (i32::MIN.into(), i32::MAX.into()),
            Self::UInt32 => (0, u32::MAX.into()),
            Self::Int64 => (i64::MIN.into(), i64::MAX.into()),
            Self::UInt64 => (0, u64::MAX.into()),
            Self::Bool | Self::Float32 | Self::Float64 => return None,
        })
    }
}

/// The element type of a field, before any array suffix.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum BaseType {
    /// A primitive number or bool.
    Primitive(Primitive),
    /// `string` or `string<=N`.
    String {
        /// Upper bound on the length, if any.
        max_len: Option<usize>,
    },
    /// Another message: `pkg/Type`, or `Type` of the same package (`package` is `None`).
    Message {
        /// Package of the message, `None` for the package being parsed.
        package: Option<String>,
        /// Message name.
        name: String,
    },
}

/// Array-ness of a field.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arity {
    /// A single value.
    Single,
    /// `T[N]`
    Fixed(usize),
    /// `T[<=N]`
    Bounded(usize),
    /// `T[]`
    Unbounded,
}

/// The full type of a field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldType {
    /// Element type.
    pub base: BaseType,
    /// Array-ness.
    pub arity: Arity,
}

/// One field of a message, in declaration (= wire) order.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Field name.
    pub name: String,
    /// Field type.
    pub ty: FieldType,
    /// Default value as written, for scalars.
    pub default: Option<String>,
    /// 1-based line of the definition in the .msg file.
    pub line: usize,
    /// Comment lines above the field and its trailing comment.
    pub doc: Vec<String>,
}

/// A constant (`TYPE NAME=VALUE`).
#[derive(Debug, Clone, PartialEq)]
pub struct Constant {
    /// Constant name (upper case).
    pub name: String,
    /// Primitive or string type.
    pub ty: BaseType,
    /// Value as written.
    pub value: String,
    /// 1-based line of the definition in the .msg file.
    pub line: usize,
    /// Comment lines above the constant and its trailing comment.
    pub doc: Vec<String>,
}

/// A parsed `.msg` file.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageDefinition {
    /// ROS package, e.g. `bearing_monitor_msgs`.
    pub package: String,
    /// Message name (the file stem), e.g. `VibrationBatch`.
    pub name: String,
    /// The file's first comment block.
    pub doc: Vec<String>,
    /// Fields in declaration order.
    pub fields: Vec<Field>,
    /// Constants in declaration order.
    pub constants: Vec<Constant>,
}

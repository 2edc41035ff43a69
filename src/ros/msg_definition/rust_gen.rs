//! Rust (serde) code generation from parsed messages.

use std::fmt::Write as _;

use super::{Arity, BaseType, FieldType, MessageDefinition, MsgError, Primitive};

const RUST_KEYWORDS: &[&str] = &[
    "as", "async", "await", "box", "break", "const", "continue", "crate", "dyn", "else", "enum",
    "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match", "mod",
    "move", "mut", "pub", "ref", "return", "static", "struct", "trait", "true", "type", "unsafe",
    "use", "where", "while", "yield", "abstract", "become", "do", "final", "macro", "override",
    "priv", "try", "typeof", "unsized", "virtual",
];

fn rust_ident(name: &str) -> String {
    if RUST_KEYWORDS.contains(&name) {
        format!("r#{name}")
    } else {
        name.to_string()
    }
}

fn rust_base_type(base: &BaseType) -> String {
    match base {
        BaseType::Primitive(p) => p.rust_type().to_string(),
        BaseType::String { .. } => "String".to_string(),
        BaseType::Message {
            package: Some(pkg),
            name,
        } => format!("super::{pkg}::{name}"),
        BaseType::Message {
            package: None,
            name,
        } => name.clone(),
    }
}

/// The Rust type of a field.
fn rust_field_type(
    def: &MessageDefinition,
    line: usize,
    ty: &FieldType,
) -> Result<String, MsgError> {
    let base = rust_base_type(&ty.base);
    match ty.arity {
        Arity::Single => Ok(base),
        Arity::Fixed(n) if n <= 32 => Ok(format!("[{base}; {n}]")),
        Arity::Fixed(n) => Err(MsgError::Unsupported {
            message: def.name.clone(),
            line,
            reason: format!("fixed array of {n} > 32 elements"),
        }),
        Arity::Bounded(_) | Arity::Unbounded => Ok(format!("Vec<{base}>")),
    }
}

/// A Rust literal of `value` for a scalar of type `base`.
fn rust_literal(
    def: &MessageDefinition,
    line: usize,
    base: &BaseType,
    value: &str,
) -> Result<String, MsgError> {
    let bad = |reason: String| MsgError::Syntax {
        message: def.name.clone(),
        line,
        reason,
    };
    match base {
        BaseType::String { .. } => {
            let unquoted = value
                .strip_prefix('"')
                .and_then(|v| v.strip_suffix('"'))
                .or_else(|| value.strip_prefix('\'').and_then(|v| v.strip_suffix('\'')))
                .unwrap_or(value);
            Ok(format!("{unquoted:?}"))
        }
        BaseType::Primitive(Primitive::Bool) => match value {
            "true" | "True" | "1" => Ok("true".to_string()),
            "false" | "False" | "0" => Ok("false".to_string()),
            _ => Err(bad(format!("`{value}` is not a bool"))),
        },
        BaseType::Primitive(Primitive::Float32 | Primitive::Float64) => value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .map(|v| format!("{v:?}"))
            .ok_or_else(|| bad(format!("`{value}` is not a finite number"))),
        BaseType::Primitive(p) => {
            let (lo, hi) = p.integer_range().unwrap_or((0, 0));
            value
                .parse::<i128>()
                .ok()
                .filter(|v| (lo..=hi).contains(v))
                .map(|v| v.to_string())
                .ok_or_else(|| bad(format!("`{value}` is not a {}", p.rust_type())))
        }
        BaseType::Message { .. } => Err(bad("a message cannot have a literal value".to_string())),
    }
}

fn write_doc(out: &mut String, indent: &str, doc: &[String]) {
    for line in doc {
        // `[` would start an intra-doc link in rustdoc.
        let text = format!(" {}", line.replace('[', "\\[").replace(']', "\\]"));
        let _ = writeln!(out, "{indent}#[doc = {:?}]", text.trim_end());
    }
}

/// Generates the Rust module body for the messages of one package: a serde struct per
/// message (fields in wire order), its constants as associated consts, `Default`
/// (honouring scalar defaults), and `impl super::RosMessage` naming its ROS type.
/// Nested `pkg/Type` fields refer to `super::pkg::Type`.
pub fn rust_module(defs: &[MessageDefinition]) -> Result<String, MsgError> {
    let mut out = String::new();
    for def in defs {
        write_doc(&mut out, "", &def.doc);
        let derive_default =
            !def.fields.is_empty() && def.fields.iter().all(|f| f.default.is_none());
        let _ = writeln!(
            out,
            "#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize{})]",
            if derive_default { ", Default" } else { "" }
        );
        let _ = writeln!(out, "pub struct {} {{", def.name);
        let mut defaults = String::new();
        for field in &def.fields {
            let ty = rust_field_type(def, field.line, &field.ty)?;
            write_doc(&mut out, "    ", &field.doc);
            let ident = rust_ident(&field.name);
            let _ = writeln!(out, "    pub {ident}: {ty},");
            let value = match (&field.default, field.ty.arity) {
                (None, _) => "Default::default()".to_string(),
                (Some(v), Arity::Single) => {
                    let lit = rust_literal(def, field.line, &field.ty.base, v)?;
                    if matches!(field.ty.base, BaseType::String { .. }) {
                        format!("{lit}.to_string()")
                    } else {
                        lit
                    }
                }
                (Some(_), _) => {
                    return Err(MsgError::Unsupported {
                        message: def.name.clone(),
                        line: field.line,
                        reason: format!("default value of array field `{}`", field.name),
                    })
                }
            };
            let _ = writeln!(defaults, "            {ident}: {value},");
        }
        if def.fields.is_empty() {
            // CDR cannot encode an empty struct; rosidl adds this member.
            let _ = writeln!(out, "    pub structure_needs_at_least_one_member: u8,");
            let _ = writeln!(
                defaults,
                "            structure_needs_at_least_one_member: 0,"
            );
        }
        let _ = writeln!(out, "}}\n");
        if !derive_default {
            let _ = writeln!(
                out,
                "impl Default for {} {{\n    fn default() -> Self {{\n        Self {{\n{defaults}        }}\n    }}\n}}\n",
                def.name
            );
        }
        if !def.constants.is_empty() {
            let _ = writeln!(out, "impl {} {{", def.name);
            for c in &def.constants {
                let (ty, lit) = match &c.ty {
                    BaseType::String { .. } => (
                        "&'static str".to_string(),
                        rust_literal(def, c.line, &c.ty, &c.value)?,
                    ),
                    other => (
                        rust_base_type(other),
                        rust_literal(def, c.line, other, &c.value)?,
                    ),
                };
                write_doc(&mut out, "    ", &c.doc);
                let _ = writeln!(out, "    pub const {}: {ty} = {lit};", c.name);
            }
            let _ = writeln!(out, "}}\n");
        }
        let _ = writeln!(
            out,
            "impl super::RosMessage for {} {{\n    const PACKAGE: &'static str = {:?};\n    const NAME: &'static str = {:?};\n}}\n",
            def.name, def.package, def.name
        );
        let _ = writeln!(out, "impl ros2_client::Message for {} {{}}\n", def.name);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::msg_definition::parse_message;

    #[test]
    fn generates_rust_with_defaults_constants_and_paths() {
        let def = parse_message(
            "pkg",
            "Demo",
            "uint8 OK=0\nfloat64 F=1\nstd_msgs/Header header\nfloat64 w 1\nfloat64[9] cov\n",
        )
        .unwrap();
        let code = rust_module(&[def]).unwrap();
        assert!(
            code.contains("pub header: super::std_msgs::Header,"),
            "{code}"
        );
        assert!(code.contains("pub cov: [f64; 9],"), "{code}");
        assert!(code.contains("pub const OK: u8 = 0;"), "{code}");
        assert!(code.contains("pub const F: f64 = 1.0;"), "{code}");
        assert!(code.contains("w: 1.0,"), "{code}");
        assert!(
            code.contains("const PACKAGE: &'static str = \"pkg\";"),
            "{code}"
        );
    }

    #[test]
    fn empty_message_gets_the_rosidl_dummy_member() {
        let def = parse_message("pkg", "Empty", "# nothing\n").unwrap();
        let code = rust_module(&[def]).unwrap();
        assert!(
            code.contains("structure_needs_at_least_one_member: u8"),
            "{code}"
        );
    }
}

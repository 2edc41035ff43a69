//! Parser of the `.msg` text.

use super::{Arity, BaseType, Constant, Field, FieldType, MessageDefinition, MsgError, Primitive};

/// Parses the text of `<package>/msg/<name>.msg`.
pub fn parse_message(package: &str, name: &str, text: &str) -> Result<MessageDefinition, MsgError> {
    let mut def = MessageDefinition {
        package: package.to_string(),
        name: name.to_string(),
        doc: Vec::new(),
        fields: Vec::new(),
        constants: Vec::new(),
    };
    let mut pending: Vec<String> = Vec::new();
    let mut at_top = true;
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let syntax = |reason: String| MsgError::Syntax {
            message: name.to_string(),
            line: line_no,
            reason,
        };
        let line = raw.trim();
        if let Some(comment) = line.strip_prefix('#') {
            pending.push(
                comment
                    .strip_prefix(' ')
                    .unwrap_or(comment)
                    .trim_end()
                    .to_string(),
            );
            continue;
        }
        if line.is_empty() {
            if at_top && !pending.is_empty() {
                def.doc = std::mem::take(&mut pending);
                at_top = false;
            }
            pending.clear();
            continue;
        }
        if at_top {
            def.doc = std::mem::take(&mut pending);
            at_top = false;
        }
        let (body, trailing) = split_comment(line);
        let mut doc = std::mem::take(&mut pending);
        if let Some(t) = trailing {
            doc.push(t);
        }
        let (type_token, rest) = body
            .split_once(char::is_whitespace)
            .ok_or_else(|| syntax(format!("expected `TYPE NAME`, got `{body}`")))?;
        let rest = rest.trim();
        let ident_len = rest
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len());
        let (ident, after) = rest.split_at(ident_len);
        let after = after.trim();
        let ty = parse_type(type_token).map_err(&syntax)?;
        if let Some(value) = after.strip_prefix('=') {
            if !is_constant_name(ident) {
                return Err(syntax(format!(
                    "constant name `{ident}` must be UPPER_CASE"
                )));
            }
            if ty.arity != Arity::Single || matches!(ty.base, BaseType::Message { .. }) {
                return Err(syntax(format!(
                    "constant `{ident}` must be a primitive or string"
                )));
            }
            def.constants.push(Constant {
                name: ident.to_string(),
                ty: ty.base,
                value: value.trim().to_string(),
                line: line_no,
                doc,
            });
        } else {
            if !is_field_name(ident) {
                return Err(syntax(format!("invalid field name `{ident}`")));
            }
            def.fields.push(Field {
                name: ident.to_string(),
                ty,
                default: (!after.is_empty()).then(|| after.to_string()),
                line: line_no,
                doc,
            });
        }
    }
    if at_top {
        def.doc = pending;
    }
    Ok(def)
}

/// Splits `body # comment` at the first `#` outside quotes.
fn split_comment(line: &str) -> (&str, Option<String>) {
    let mut quote: Option<char> = None;
    for (i, c) in line.char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, '#') => {
                let comment = line[i + 1..].trim().to_string();
                return (
                    line[..i].trim_end(),
                    Some(comment).filter(|s| !s.is_empty()),
                );
            }
            _ => {}
        }
    }
    (line, None)
}

fn is_field_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

fn is_constant_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_uppercase())
        && chars.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

fn parse_type(token: &str) -> Result<FieldType, String> {
    let (base, arity) = match token.split_once('[') {
        None => (token, Arity::Single),
        Some((base, suffix)) => {
            let inner = suffix
                .strip_suffix(']')
                .ok_or_else(|| format!("unterminated array in `{token}`"))?;
            let arity = if inner.is_empty() {
                Arity::Unbounded
            } else if let Some(bound) = inner.strip_prefix("<=") {
                Arity::Bounded(parse_size(bound, token)?)
            } else {
                Arity::Fixed(parse_size(inner, token)?)
            };
            (base, arity)
        }
    };
    let base = if let Some(p) = Primitive::from_name(base) {
        BaseType::Primitive(p)
    } else if base == "string" {
        BaseType::String { max_len: None }
    } else if let Some(bound) = base.strip_prefix("string<=") {
        BaseType::String {
            max_len: Some(parse_size(bound, token)?),
        }
    } else if base == "wstring" || base.starts_with("wstring<=") {
        return Err(format!("`{base}` (wstring) is not supported"));
    } else {
        let (package, name) = match base.split_once('/') {
            Some((pkg, name)) => (Some(pkg.to_string()), name),
            None => (None, base),
        };
        let valid = name.chars().next().is_some_and(|c| c.is_ascii_uppercase())
            && name.chars().all(|c| c.is_ascii_alphanumeric());
        if !valid {
            return Err(format!("unknown type `{base}`"));
        }
        BaseType::Message {
            package,
            name: name.to_string(),
        }
    };
    Ok(FieldType { base, arity })
}

fn parse_size(s: &str, token: &str) -> Result<usize, String> {
    s.parse::<usize>()
        .map_err(|_| format!("bad size `{s}` in `{token}`"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::msg_definition::rust_module;

    #[test]
    fn parses_fields_constants_docs_and_defaults() {
        let text = "# Top doc.\n#\n# More.\n\n# Level.\nuint8 OK=0\nuint8 WARN = 1 # warn\n\
                    std_msgs/Header header\n# the rate [Hz]\nfloat64 rate 2.5\nfloat32[] samples\n\
                    float64[9] cov # row major\nstring<=8[<=4] names\nKeyValue[] values\n\
                    string S=\"a # b\"\n";
        let def = parse_message("pkg", "Demo", text).unwrap();
        assert_eq!(def.doc, vec!["Top doc.", "", "More."]);
        let names: Vec<&str> = def.fields.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            ["header", "rate", "samples", "cov", "names", "values"]
        );
        assert_eq!(def.fields[1].default.as_deref(), Some("2.5"));
        assert_eq!(def.fields[1].doc, vec!["the rate [Hz]"]);
        assert_eq!(def.fields[2].ty.arity, Arity::Unbounded);
        assert_eq!(def.fields[3].ty.arity, Arity::Fixed(9));
        assert_eq!(def.fields[3].doc, vec!["row major"]);
        assert_eq!(
            def.fields[4].ty,
            FieldType {
                base: BaseType::String { max_len: Some(8) },
                arity: Arity::Bounded(4)
            }
        );
        assert_eq!(
            def.fields[0].ty.base,
            BaseType::Message {
                package: Some("std_msgs".into()),
                name: "Header".into()
            }
        );
        let consts: Vec<(&str, &str)> = def
            .constants
            .iter()
            .map(|c| (c.name.as_str(), c.value.as_str()))
            .collect();
        assert_eq!(consts, [("OK", "0"), ("WARN", "1"), ("S", "\"a # b\"")]);
        assert_eq!(def.constants[0].doc, vec!["Level."]);
    }

    #[test]
    fn malformed_lines_are_typed_errors() {
        for bad in [
            "float64",
            "float64[ x",
            "float64[abc] x",
            "foo/bar x",
            "wstring w",
            "float64 Bad",
            "uint8 lower=1",
            "pkg/Msg M=1",
            "string[] A=1",
        ] {
            let result = parse_message("pkg", "Bad", bad);
            assert!(
                matches!(result, Err(MsgError::Syntax { line: 1, .. })),
                "`{bad}` gave {result:?}"
            );
        }
        let overflow = parse_message("pkg", "Bad", "# doc\n\nuint8 X=300\n").unwrap();
        assert!(matches!(
            rust_module(&[overflow]),
            Err(MsgError::Syntax { line: 3, .. })
        ));
        let too_long = parse_message("pkg", "Bad", "float64[33] x\n").unwrap();
        assert!(matches!(
            rust_module(&[too_long]),
            Err(MsgError::Unsupported { .. })
        ));
    }
}

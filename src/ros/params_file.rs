//! The standard ROS 2 parameter file (`--params-file`), read the way rcl reads it.
//!
//! ```yaml
//! /**:                         # every node
//!   ros__parameters:
//!     use_sim_time: false
//! /line1/pump3/bearing_monitor: # one node by its fully qualified name
//!   ros__parameters:
//!     bearing: SKF-6205
//!     thresholds: {warn: 0.3, error: 0.7}   # flattened to thresholds.warn, thresholds.error
//! line2:                        # namespaces may also be nested keys
//!   bearing_monitor:
//!     ros__parameters: {...}
//! ```
//!
//! Node keys are fully qualified node names (a missing leading `/` is added); `*` matches
//! one name token and `**` any number of tokens. Blocks apply in file order, so a later
//! block overrides an earlier one.

use std::path::Path;

use ros2_client::ParameterValue;
use serde_norway::Value;

/// Why a parameter file or value was refused.
#[derive(Debug, thiserror::Error)]
pub enum ParamsFileError {
    /// The file could not be read.
    #[error("cannot read parameter file {path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not YAML.
    #[error("parameter file is not valid YAML: {0}")]
    Yaml(#[from] serde_norway::Error),
    /// The structure is not `node: ros__parameters: {...}`.
    #[error("parameter file: {0}")]
    Structure(String),
    /// A value that no ROS parameter type can hold.
    #[error("parameter `{name}`: {reason}")]
    Value {
        /// Parameter name (dotted).
        name: String,
        /// What is wrong.
        reason: String,
    },
}

const PARAMETERS_KEY: &str = "ros__parameters";

/// Reads `path` and returns the parameters for the node `node_fqn` (e.g.
/// `/line1/pump3/bearing_monitor`) in file order.
pub fn load_params_file(
    path: &Path,
    node_fqn: &str,
) -> Result<Vec<(String, ParameterValue)>, ParamsFileError> {
    let text = std::fs::read_to_string(path).map_err(|source| ParamsFileError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_params_yaml(&text, node_fqn)
}

/// Parses parameter-file text and returns the parameters for `node_fqn` in file order.
/// The whole file is validated, including blocks for other nodes.
pub fn parse_params_yaml(
    text: &str,
    node_fqn: &str,
) -> Result<Vec<(String, ParameterValue)>, ParamsFileError> {
    let root: Value = serde_norway::from_str(text)?;
    let mut blocks = Vec::new();
    collect_node_blocks(&root, "", &mut blocks)?;
    let mut out = Vec::new();
    for (pattern, params) in blocks {
        let mut flat = Vec::new();
        flatten_parameters(params, "", &mut flat)?;
        if node_pattern_matches(&pattern, node_fqn) {
            out.extend(flat);
        }
    }
    Ok(out)
}

fn key_str(key: &Value) -> Result<String, ParamsFileError> {
    match key {
        Value::String(s) => Ok(s.clone()),
        Value::Number(n) => Ok(n.to_string()),
        Value::Bool(b) => Ok(b.to_string()),
        other => Err(ParamsFileError::Structure(format!(
            "unsupported key {other:?}"
        ))),
    }
}

/// Walks namespace/node keys down to each `ros__parameters` mapping.
fn collect_node_blocks<'a>(
    value: &'a Value,
    prefix: &str,
    blocks: &mut Vec<(String, &'a Value)>,
) -> Result<(), ParamsFileError> {
    let mapping = value.as_mapping().ok_or_else(|| {
        ParamsFileError::Structure(format!(
            "expected a mapping of node names{}, found {}",
            if prefix.is_empty() {
                String::new()
            } else {
                format!(" under `{prefix}`")
            },
            kind(value)
        ))
    })?;
    for (key, child) in mapping {
        let key = key_str(key)?;
        if key == PARAMETERS_KEY {
            if prefix.is_empty() {
                return Err(ParamsFileError::Structure(
                    "`ros__parameters` must be under a node name".to_string(),
                ));
            }
            if !child.is_mapping() {
                return Err(ParamsFileError::Structure(format!(
                    "`{prefix}: ros__parameters` must be a mapping, found {}",
                    kind(child)
                )));
            }
            blocks.push((prefix.to_string(), child));
        } else {
            let segment = key.trim_matches('/');
            if segment.is_empty() {
                return Err(ParamsFileError::Structure(format!(
                    "empty node key `{key}`"
                )));
            }
            collect_node_blocks(child, &format!("{prefix}/{segment}"), blocks)?;
        }
    }
    Ok(())
}

/// Flattens nested mappings into dotted names.
fn flatten_parameters(
    value: &Value,
    prefix: &str,
    out: &mut Vec<(String, ParameterValue)>,
) -> Result<(), ParamsFileError> {
    let Some(mapping) = value.as_mapping() else {
        out.push((
            prefix.to_string(),
            parameter_value_from_yaml(prefix, value)?,
        ));
        return Ok(());
    };
    if mapping.is_empty() && !prefix.is_empty() {
        return Err(ParamsFileError::Value {
            name: prefix.to_string(),
            reason: "empty mapping".to_string(),
        });
    }
    for (key, child) in mapping {
        let key = key_str(key)?;
        let name = if prefix.is_empty() {
            key
        } else {
            format!("{prefix}.{key}")
        };
        flatten_parameters(child, &name, out)?;
    }
    Ok(())
}

fn kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a bool",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Sequence(_) => "a list",
        Value::Mapping(_) => "a mapping",
        Value::Tagged(_) => "a tagged value",
    }
}

/// Converts one YAML value to a ROS parameter value: bool, integer (i64), double, string,
/// or a non-empty list of one of these (integers in a list of doubles are promoted).
pub fn parameter_value_from_yaml(
    name: &str,
    value: &Value,
) -> Result<ParameterValue, ParamsFileError> {
    let err = |reason: String| ParamsFileError::Value {
        name: name.to_string(),
        reason,
    };
    match value {
        Value::Bool(b) => Ok(ParameterValue::Boolean(*b)),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                Ok(ParameterValue::Integer(i))
            } else if n.is_f64() {
                n.as_f64()
                    .map(ParameterValue::Double)
                    .ok_or_else(|| err(format!("bad number {n}")))
            } else {
                Err(err(format!("integer {n} does not fit in int64")))
            }
        }
        Value::String(s) => Ok(ParameterValue::String(s.clone())),
        Value::Sequence(items) => sequence_value(items).map_err(err),
        other => Err(err(format!("{} is not a parameter value", kind(other)))),
    }
}

fn sequence_value(items: &[Value]) -> Result<ParameterValue, String> {
    let Some(first) = items.first() else {
        return Err("an empty list has no parameter type".to_string());
    };
    let mixed = || "a list must hold one type (bool, integer, double or string)".to_string();
    match first {
        Value::Bool(_) => items
            .iter()
            .map(|v| v.as_bool().ok_or_else(mixed))
            .collect::<Result<_, _>>()
            .map(ParameterValue::BooleanArray),
        Value::String(_) => items
            .iter()
            .map(|v| v.as_str().map(str::to_string).ok_or_else(mixed))
            .collect::<Result<_, _>>()
            .map(ParameterValue::StringArray),
        Value::Number(_) if items.iter().all(Value::is_i64) => items
            .iter()
            .map(|v| v.as_i64().ok_or_else(mixed))
            .collect::<Result<_, _>>()
            .map(ParameterValue::IntegerArray),
        Value::Number(_) => items
            .iter()
            .map(|v| v.as_f64().ok_or_else(mixed))
            .collect::<Result<_, _>>()
            .map(ParameterValue::DoubleArray),
        _ => Err(mixed()),
    }
}

/// True when the node key `pattern` (e.g. `/**`, `/line1/*/bearing_monitor`) matches the
/// fully qualified node name `fqn`.
pub fn node_pattern_matches(pattern: &str, fqn: &str) -> bool {
    let pattern: Vec<&str> = pattern.split('/').filter(|s| !s.is_empty()).collect();
    let name: Vec<&str> = fqn.split('/').filter(|s| !s.is_empty()).collect();
    tokens_match(&pattern, &name)
}

fn tokens_match(pattern: &[&str], name: &[&str]) -> bool {
    match pattern.split_first() {
        None => name.is_empty(),
        Some((&"**", rest)) => {
            (0..=name.len()).any(|skip| tokens_match(rest, name.get(skip..).unwrap_or(&[])))
        }
        Some((first, rest)) => match name.split_first() {
            Some((n, name_rest)) => (*first == "*" || first == n) && tokens_match(rest, name_rest),
            None => false,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "
/**:
  ros__parameters:
    use_sim_time: false
    bearing: generic
/line1/pump3/bearing_monitor:
  ros__parameters:
    bearing: SKF-6205
    thresholds: {warn: 0.3, error: 1}
    bands_hz: [10, 1000.5]
    channels: [de, fe]
line2:
  bearing_monitor:
    ros__parameters:
      bearing: SKF-6203
/**/bearing_sim:
  ros__parameters:
    rpm: 1797
";

    fn get<'a>(params: &'a [(String, ParameterValue)], name: &str) -> Option<&'a ParameterValue> {
        params.iter().rev().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    #[test]
    fn a_node_gets_the_wildcard_and_its_own_block_in_order() {
        let p = parse_params_yaml(FILE, "/line1/pump3/bearing_monitor").unwrap();
        assert_eq!(
            get(&p, "bearing"),
            Some(&ParameterValue::String("SKF-6205".into()))
        );
        assert_eq!(
            get(&p, "use_sim_time"),
            Some(&ParameterValue::Boolean(false))
        );
        assert_eq!(
            get(&p, "thresholds.warn"),
            Some(&ParameterValue::Double(0.3))
        );
        assert_eq!(
            get(&p, "thresholds.error"),
            Some(&ParameterValue::Integer(1))
        );
        assert_eq!(
            get(&p, "bands_hz"),
            Some(&ParameterValue::DoubleArray(vec![10.0, 1000.5]))
        );
        assert_eq!(
            get(&p, "channels"),
            Some(&ParameterValue::StringArray(vec!["de".into(), "fe".into()]))
        );
        assert_eq!(get(&p, "rpm"), None);
    }

    #[test]
    fn nested_namespace_keys_and_double_star() {
        let p = parse_params_yaml(FILE, "/line2/bearing_monitor").unwrap();
        assert_eq!(
            get(&p, "bearing"),
            Some(&ParameterValue::String("SKF-6203".into()))
        );
        let sim = parse_params_yaml(FILE, "/a/b/bearing_sim").unwrap();
        assert_eq!(get(&sim, "rpm"), Some(&ParameterValue::Integer(1797)));
        let root_sim = parse_params_yaml(FILE, "/bearing_sim").unwrap();
        assert_eq!(get(&root_sim, "rpm"), Some(&ParameterValue::Integer(1797)));
        let other = parse_params_yaml(FILE, "/line1/bearing_monitor").unwrap();
        assert_eq!(
            get(&other, "bearing"),
            Some(&ParameterValue::String("generic".into()))
        );
    }

    #[test]
    fn patterns() {
        assert!(node_pattern_matches("/**", "/a/b/c"));
        assert!(node_pattern_matches("/*/c", "/b/c"));
        assert!(!node_pattern_matches("/*/c", "/a/b/c"));
        assert!(node_pattern_matches("node", "/node"));
        assert!(!node_pattern_matches("node", "/ns/node"));
        assert!(node_pattern_matches("/a/**/c", "/a/c"));
        assert!(!node_pattern_matches("/a/**/c", "/a/b/d"));
    }

    #[test]
    fn malformed_files_are_typed_errors() {
        type Expect = fn(&ParamsFileError) -> bool;
        let cases: &[(&str, Expect)] = &[
            ("node: [unclosed", |e| matches!(e, ParamsFileError::Yaml(_))),
            ("- a\n- b\n", |e| matches!(e, ParamsFileError::Structure(_))),
            ("ros__parameters: {a: 1}\n", |e| {
                matches!(e, ParamsFileError::Structure(_))
            }),
            ("n:\n  ros__parameters: 5\n", |e| {
                matches!(e, ParamsFileError::Structure(_))
            }),
            ("n:\n  other: 5\n", |e| {
                matches!(e, ParamsFileError::Structure(_))
            }),
            ("n:\n  ros__parameters: {a: []}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
            ("n:\n  ros__parameters: {a: [1, x]}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
            ("n:\n  ros__parameters: {a: null}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
            ("n:\n  ros__parameters: {a: [[1]]}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
            ("n:\n  ros__parameters: {a: 10000000000000000000}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
            ("n:\n  ros__parameters: {a: {}}\n", |e| {
                matches!(e, ParamsFileError::Value { .. })
            }),
        ];
        for (text, expected) in cases {
            // errors surface even for a node the bad block is not meant for
            match parse_params_yaml(text, "/elsewhere") {
                Err(e) => assert!(expected(&e), "{text:?} gave {e:?}"),
                Ok(p) => panic!("{text:?} was accepted: {p:?}"),
            }
        }
        let missing = load_params_file(Path::new("/nonexistent/params.yaml"), "/n");
        assert!(matches!(missing, Err(ParamsFileError::Io { .. })));
    }
}

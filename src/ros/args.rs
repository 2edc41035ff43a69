//! The standard ROS 2 command-line arguments, parsed the way rcl does (ros2-client never
//! reads argv).
//!
//! Everything between `--ros-args` and a following `--` (or the end) is a ROS argument;
//! there may be several such sections. The rest are the program's own arguments,
//! returned in [`ParsedArgs::program`]. Supported inside a section:
//!
//! - `-p`/`--param NAME:=VALUE` (VALUE is YAML: `10` integer, `1.5` double, `true`, `[1, 2]`,
//!   anything else a string),
//! - `--params-file FILE`,
//! - `-r`/`--remap [NODE:]FROM:=TO`, with the special names `__ns` and `__node` (`__name`),
//! - `--log-level [LOGGER:=]LEVEL`, `--enable-rosout-logs`/`--disable-rosout-logs`,
//!   `--enable-stdout-logs`/`--disable-stdout-logs` (accepted; levels recorded).
//!
//! Any other argument inside a section is an [`RosArgsError::Unknown`].

use std::path::PathBuf;

use ros2_client::ParameterValue;

use super::params_file::{parameter_value_from_yaml, ParamsFileError};

/// Why the ROS arguments could not be parsed.
#[derive(Debug, thiserror::Error)]
pub enum RosArgsError {
    /// An argument inside `--ros-args` that rcl does not define.
    #[error("unknown ROS argument `{0}` (expected -p, --params-file, -r, --log-level, or `--`)")]
    Unknown(String),
    /// A flag that needs a value came last.
    #[error("ROS argument `{0}` needs a value")]
    MissingValue(String),
    /// A `-p` or `-r` value without `:=`.
    #[error("`{flag} {value}`: expected NAME:=VALUE")]
    NoAssignment {
        /// The flag (`-p`, `-r`).
        flag: String,
        /// Its value as given.
        value: String,
    },
    /// A `-p` value that is not a valid parameter value.
    #[error("`-p {name}:=...`: {source}")]
    BadParameter {
        /// Parameter name.
        name: String,
        /// What is wrong with the value.
        source: ParamsFileError,
    },
    /// A name that is not a valid ROS name.
    #[error("invalid {what} `{name}`")]
    BadName {
        /// Which name (namespace, node name, remap source, ...).
        what: &'static str,
        /// The name as given.
        name: String,
    },
}

/// A name remapping `FROM:=TO`, optionally restricted to one node (`NODE:FROM:=TO`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Remap {
    /// Node name the rule applies to, `None` for every node.
    pub node: Option<String>,
    /// Name to replace (relative, absolute or `~/...`).
    pub from: String,
    /// Replacement.
    pub to: String,
}

/// The ROS arguments of one command line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RosArgs {
    /// `-p` overrides in command-line order (a later one wins).
    pub parameters: Vec<(String, ParameterValue)>,
    /// `--params-file` files in command-line order (`-p` overrides them all).
    pub params_files: Vec<PathBuf>,
    /// Topic/service remappings in command-line order (the first match wins).
    pub remaps: Vec<Remap>,
    /// `-r __ns:=/ns`: the node's namespace (absolute).
    pub namespace: Option<String>,
    /// `-r __node:=name`: the node's name.
    pub node_name: Option<String>,
    /// `--log-level` values as given (`LEVEL` or `LOGGER:=LEVEL`).
    pub log_levels: Vec<String>,
}

/// The command line split into the program's own arguments and the ROS arguments.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParsedArgs {
    /// Arguments outside any `--ros-args` section, in order (without argv\[0\]).
    pub program: Vec<String>,
    /// The ROS arguments.
    pub ros: RosArgs,
}

/// Parses a command line without the program name (e.g. `std::env::args().skip(1)`).
pub fn parse_ros_args<I, S>(args: I) -> Result<ParsedArgs, RosArgsError>
where
    I: IntoIterator<Item = S>,
    S: Into<String>,
{
    let mut parsed = ParsedArgs::default();
    let mut iter = args.into_iter().map(Into::into);
    let mut in_ros = false;
    while let Some(arg) = iter.next() {
        if !in_ros {
            if arg == "--ros-args" {
                in_ros = true;
            } else {
                parsed.program.push(arg);
            }
            continue;
        }
        let mut value_of = |flag: &str| {
            iter.next()
                .ok_or_else(|| RosArgsError::MissingValue(flag.to_string()))
        };
        match arg.as_str() {
            "--" => in_ros = false,
            "--ros-args" => {}
            "-p" | "--param" => {
                let value = value_of(&arg)?;
                let (name, text) = split_assignment(&arg, &value)?;
                let yaml: serde_norway::Value = serde_norway::from_str(text)
                    .unwrap_or_else(|_| serde_norway::Value::String(text.to_string()));
                let value = parameter_value_from_yaml(name, &yaml).map_err(|source| {
                    RosArgsError::BadParameter {
                        name: name.to_string(),
                        source,
                    }
                })?;
                parsed.ros.parameters.push((name.to_string(), value));
            }
            "--params-file" => parsed.ros.params_files.push(PathBuf::from(value_of(&arg)?)),
            "-r" | "--remap" => {
                let value = value_of(&arg)?;
                apply_remap(&mut parsed.ros, &arg, &value)?;
            }
            "--log-level" => parsed.ros.log_levels.push(value_of(&arg)?),
            "--enable-rosout-logs"
            | "--disable-rosout-logs"
            | "--enable-stdout-logs"
            | "--disable-stdout-logs"
            | "--enable-external-lib-logs"
            | "--disable-external-lib-logs" => {}
            _ => return Err(RosArgsError::Unknown(arg)),
        }
    }
    Ok(parsed)
}

fn split_assignment<'a>(flag: &str, value: &'a str) -> Result<(&'a str, &'a str), RosArgsError> {
    value
        .split_once(":=")
        // An empty NAME (`-p :=1`) is no assignment either (rcl refuses it too).
        .filter(|(name, _)| !name.is_empty())
        .ok_or_else(|| RosArgsError::NoAssignment {
            flag: flag.to_string(),
            value: value.to_string(),
        })
}

fn apply_remap(ros: &mut RosArgs, flag: &str, value: &str) -> Result<(), RosArgsError> {
    let (lhs, to) = split_assignment(flag, value)?;
    // `node:from` restricts the rule to one node; `~/x` and `/x` never contain ':'.
    let (node, from) = match lhs.split_once(':') {
        Some((node, from)) => (Some(node.to_string()), from),
        None => (None, lhs),
    };
    match from {
        "__ns" => {
            let ns = if to.starts_with('/') {
                to.to_string()
            } else {
                format!("/{to}")
            };
            if !is_valid_name(&ns, true) {
                return Err(RosArgsError::BadName {
                    what: "namespace",
                    name: to.to_string(),
                });
            }
            ros.namespace = Some(ns);
        }
        "__node" | "__name" => {
            if !is_valid_name(to, false) || to.contains('/') {
                return Err(RosArgsError::BadName {
                    what: "node name",
                    name: to.to_string(),
                });
            }
            ros.node_name = Some(to.to_string());
        }
        _ => {
            let check = |what, name: &str| {
                let bare = name.strip_prefix("~/").unwrap_or(name);
                if is_valid_name(bare, true) {
                    Ok(())
                } else {
                    Err(RosArgsError::BadName {
                        what,
                        name: name.to_string(),
                    })
                }
            };
            check("remap source", from)?;
            check("remap target", to)?;
            ros.remaps.push(Remap {
                node,
                from: from.to_string(),
                to: to.to_string(),
            });
        }
    }
    Ok(())
}

/// True for a ROS name: tokens of `[A-Za-z0-9_]` (not starting with a digit) separated by
/// single `/`; a leading `/` only when `allow_absolute`.
fn is_valid_name(name: &str, allow_absolute: bool) -> bool {
    let body = match name.strip_prefix('/') {
        Some(rest) if allow_absolute => {
            if rest.is_empty() {
                return true; // the root namespace
            }
            rest
        }
        Some(_) => return false,
        None => name,
    };
    !body.is_empty()
        && body.split('/').all(|token| {
            token.chars().next().is_some_and(|c| !c.is_ascii_digit())
                && token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
}

/// Expands `name` to a fully qualified name for a node `node_name` in `namespace`:
/// `/abs` stays, `~/x` becomes `<ns>/<node>/x`, `rel` becomes `<ns>/rel`.
pub fn resolve_name(namespace: &str, node_name: &str, name: &str) -> String {
    let ns = namespace.trim_end_matches('/');
    if name.starts_with('/') {
        name.to_string()
    } else if let Some(private) = name.strip_prefix("~/") {
        format!("{ns}/{node_name}/{private}")
    } else if name == "~" {
        format!("{ns}/{node_name}")
    } else {
        format!("{ns}/{name}")
    }
}

impl RosArgs {
    /// The fully qualified name `name` resolves to for this node after the remap rules:
    /// the first rule (for all nodes or for `node_name`) whose resolved source equals the
    /// resolved `name` replaces it by its resolved target.
    pub fn remap(&self, namespace: &str, node_name: &str, name: &str) -> String {
        let resolved = resolve_name(namespace, node_name, name);
        self.remaps
            .iter()
            .filter(|r| r.node.as_deref().is_none_or(|n| n == node_name))
            .find(|r| resolve_name(namespace, node_name, &r.from) == resolved)
            .map(|r| resolve_name(namespace, node_name, &r.to))
            .unwrap_or(resolved)
    }
}

#[cfg(test)]
mod tests;

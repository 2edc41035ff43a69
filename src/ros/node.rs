//! Creating a ROS 2 node the way rclcpp/rclpy users expect: ROS_DOMAIN_ID, the node's
//! name and namespace from `-r __node:=` / `-r __ns:=`, declared parameters overridden by
//! `--params-file` files and then `-p` (type-checked), a validator that can refuse a set
//! with a reason, parameter services, and topic names after remapping.
//!
//! The node's spinner must then run (e.g. `executor.spawn(node.spinner()?.spin())`): without
//! it there are no parameter services and no graph events.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use ros2_client::{Context, ContextOptions, Name, Node, NodeName, NodeOptions, ParameterValue};

use super::args::RosArgs;
use super::params_file::{load_params_file, ParamsFileError};

/// Why a node could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum NodeSetupError {
    /// ROS_DOMAIN_ID is not an integer in 0..=232.
    #[error("ROS_DOMAIN_ID={0:?} is not a domain id (an integer 0..=232)")]
    DomainId(String),
    /// The process is not in a private network namespace and the user did not opt out.
    #[error(
        "refusing to open a DDS participant outside a private network namespace: run it through \
         launch-scripts/netns-run.sh [--name NAME] (loopback only), or set BEARING_NO_NETNS=1 to \
         use the machine's network (the ROS launch files in launch-scripts/ set it)"
    )]
    NotIsolated,
    /// A parameter file could not be used.
    #[error(transparent)]
    ParamsFile(#[from] ParamsFileError),
    /// An override has another type than the declared default.
    #[error("parameter `{name}`: declared as {declared:?}, override is {given:?}")]
    ParameterType {
        /// Parameter name.
        name: String,
        /// The declared default.
        declared: ParameterValue,
        /// The override.
        given: ParameterValue,
    },
    /// The validator refused a value at start-up.
    #[error("parameter `{name}` = {value:?} refused: {reason}")]
    ParameterRefused {
        /// Parameter name.
        name: String,
        /// The refused value.
        value: ParameterValue,
        /// The validator's reason.
        reason: String,
    },
    /// A node or topic name is not valid.
    #[error("invalid ROS name `{0}`")]
    Name(String),
    /// ros2-client refused to create the context or node.
    #[error("cannot create the DDS participant or node: {0}")]
    Create(String),
}

/// Environment variable that opts out of the private-namespace check (a user's own machine).
pub const NO_NETNS_ENV: &str = "BEARING_NO_NETNS";
/// Environment variable set by `launch-scripts/netns-run.sh` inside the namespace.
pub const IN_NETNS_ENV: &str = "BEARING_IN_NETNS";

/// Ok when DDS traffic is confined: inside `netns-run.sh` (BEARING_IN_NETNS=1), or when the
/// user opted out with BEARING_NO_NETNS=1.
pub fn check_network_isolation() -> Result<(), NodeSetupError> {
    let set = |var: &str| std::env::var(var).is_ok_and(|v| v == "1");
    if set(IN_NETNS_ENV) || set(NO_NETNS_ENV) {
        Ok(())
    } else {
        Err(NodeSetupError::NotIsolated)
    }
}

/// The DDS domain from the value of ROS_DOMAIN_ID (unset or empty: 0, as in rcl).
pub fn domain_id_from(value: Option<&str>) -> Result<u16, NodeSetupError> {
    match value.map(str::trim) {
        None | Some("") => Ok(0),
        Some(text) => text
            .parse::<u16>()
            .ok()
            .filter(|id| *id <= 232)
            .ok_or_else(|| NodeSetupError::DomainId(text.to_string())),
    }
}

/// A validator: `Err(reason)` refuses the value (the set service returns the reason).
pub type ParameterValidator = dyn Fn(&str, &ParameterValue) -> Result<(), String> + Send + Sync;

/// The typed settings of a node, filled from its parameters.
pub trait NodeSettings: Default + Send + 'static {
    /// Applies an accepted value (unknown names and types are ignored).
    fn apply(&mut self, name: &str, value: &ParameterValue);
}

/// The `on_set` of [`NodeSetup::create_node`] that applies each accepted value to the
/// settings the node shares with its parameter services.
pub fn apply_to_shared<S: NodeSettings>(shared: &Arc<Mutex<S>>) -> Box<ParameterValidator> {
    let shared = Arc::clone(shared);
    Box::new(move |name: &str, value: &ParameterValue| {
        if let Ok(mut s) = shared.lock() {
            s.apply(name, value);
        }
        Ok(())
    })
}

/// Everything needed to create the node, resolved from the command line and environment.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeSetup {
    /// Absolute namespace, `/` for the root.
    pub namespace: String,
    /// Node name.
    pub name: String,
    /// DDS domain.
    pub domain_id: u16,
    /// Declared parameters with their start values (defaults, then files, then `-p`).
    pub parameters: BTreeMap<String, ParameterValue>,
    /// Overrides for parameters the node does not declare (ignored, as rclcpp does).
    pub ignored_overrides: Vec<String>,
}

impl NodeSetup {
    /// The start settings: the defaults with every start parameter applied.
    pub fn start_settings<S: NodeSettings>(&self) -> S {
        let mut settings = S::default();
        for (name, value) in &self.parameters {
            settings.apply(name, value);
        }
        settings
    }

    /// Prints one warning line per ignored override (stderr), naming the node.
    pub fn warn_ignored_overrides(&self) {
        for name in &self.ignored_overrides {
            eprintln!(
                "warning: parameter override `{name}` ignored: not declared by {}",
                self.name
            );
        }
    }

    /// Resolves the node: `default_name` unless `-r __node:=`, root namespace unless
    /// `-r __ns:=`, `domain_id` (see [`domain_id_from`]), and the start value of each
    /// `declared` parameter. Every start value is checked by `validator`.
    pub fn resolve(
        default_name: &str,
        args: &RosArgs,
        domain_id: u16,
        declared: &[(&str, ParameterValue)],
        validator: &ParameterValidator,
    ) -> Result<Self, NodeSetupError> {
        let name = args
            .node_name
            .clone()
            .unwrap_or_else(|| default_name.to_string());
        let namespace = args.namespace.clone().unwrap_or_else(|| "/".to_string());
        let mut setup = NodeSetup {
            namespace,
            name,
            domain_id,
            parameters: declared
                .iter()
                .map(|(n, v)| (n.to_string(), v.clone()))
                .collect(),
            ignored_overrides: Vec::new(),
        };
        let fqn = setup.fully_qualified_name();
        let mut overrides = Vec::new();
        for file in &args.params_files {
            overrides.extend(load_params_file(file, &fqn)?);
        }
        overrides.extend(args.parameters.iter().cloned());
        for (name, value) in overrides {
            match setup.parameters.get_mut(&name) {
                // built into every ros2-client node
                None if name == "use_sim_time" => {
                    setup.parameters.insert(name, value);
                }
                None => setup.ignored_overrides.push(name),
                Some(current) => {
                    let value = coerce(current, value);
                    if std::mem::discriminant(current) != std::mem::discriminant(&value) {
                        return Err(NodeSetupError::ParameterType {
                            name,
                            declared: current.clone(),
                            given: value,
                        });
                    }
                    *current = value;
                }
            }
        }
        for (name, value) in &setup.parameters {
            validator(name, value).map_err(|reason| NodeSetupError::ParameterRefused {
                name: name.clone(),
                value: value.clone(),
                reason,
            })?;
        }
        Ok(setup)
    }

    /// `/<namespace>/<name>`.
    pub fn fully_qualified_name(&self) -> String {
        format!("{}/{}", self.namespace.trim_end_matches('/'), self.name)
    }

    /// The topic or service `name` (relative, absolute or `~/private`) after `args`' remap
    /// rules, as a ros2-client [`Name`].
    pub fn topic_name(&self, args: &RosArgs, name: &str) -> Result<Name, NodeSetupError> {
        let resolved = args.remap(&self.namespace, &self.name, name);
        Name::parse(&resolved).map_err(|_| NodeSetupError::Name(resolved))
    }

    /// Creates the DDS context on `domain_id` and the node with its declared parameters,
    /// parameter services and /rosout. `validator` refuses sets with a reason;
    /// `on_set` runs for every accepted value (at start-up and on each set).
    pub fn create_node(
        &self,
        validator: Box<ParameterValidator>,
        on_set: Box<ParameterValidator>,
    ) -> Result<(Context, Node), NodeSetupError> {
        check_network_isolation()?;
        let context = Context::with_options(ContextOptions::new().domain_id(self.domain_id))
            .map_err(|e| NodeSetupError::Create(format!("{e:?}")))?;
        let node_name = NodeName::new(&self.namespace, &self.name)
            .map_err(|_| NodeSetupError::Name(self.fully_qualified_name()))?;
        let mut options = NodeOptions::new()
            .enable_rosout(true)
            .start_parameter_services(true)
            .parameter_validator(validator)
            .parameter_set_action(on_set);
        for (name, value) in &self.parameters {
            options = options.declare_parameter(name, value.clone());
        }
        let node = context
            .new_node(node_name, options)
            .map_err(|e| NodeSetupError::Create(format!("{e:?}")))?;
        Ok((context, node))
    }
}

/// An integer override of a double parameter is taken as that double (`-p rate:=10`).
fn coerce(declared: &ParameterValue, value: ParameterValue) -> ParameterValue {
    match (declared, value) {
        (ParameterValue::Double(_), ParameterValue::Integer(i)) => ParameterValue::Double(i as f64),
        (ParameterValue::DoubleArray(_), ParameterValue::IntegerArray(v)) => {
            ParameterValue::DoubleArray(v.into_iter().map(|i| i as f64).collect())
        }
        (_, value) => value,
    }
}

/// The shared `main` of the ROS executables: split `--ros-args` from the program's own
/// options (clap type `C`, shown as `name`), read ROS_DOMAIN_ID, run, and turn an error
/// into one line on stderr and exit code 1.
pub fn run_executable<C: clap::Parser>(
    name: &str,
    run: impl FnOnce(&RosArgs, u16, C) -> anyhow::Result<()>,
) -> std::process::ExitCode {
    use anyhow::Context as _;
    let result = super::args::parse_ros_args(std::env::args().skip(1))
        .context("bad ROS arguments")
        .and_then(|parsed| {
            let cli = match C::try_parse_from(
                std::iter::once(name.to_string()).chain(parsed.program.iter().cloned()),
            ) {
                Ok(cli) => cli,
                // --help / --version: print and succeed.
                Err(e) if !e.use_stderr() => {
                    let _ = e.print();
                    return Ok(());
                }
                Err(e) => {
                    let text = e.to_string();
                    let first = text.lines().next().unwrap_or_default();
                    anyhow::bail!(
                        "{} (ROS parameters go after --ros-args: -p name:=value; see --help)",
                        first.trim_start_matches("error: ")
                    )
                }
            };
            let domain = domain_id_from(std::env::var("ROS_DOMAIN_ID").ok().as_deref())?;
            run(&parsed.ros, domain, cli)
        });
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", crate::cli::error_line::error_line(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

/// Parameter check shared by the nodes' validators: `0 < v <= max`.
pub fn positive(name: &str, v: f64, max: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 && v <= max {
        Ok(())
    } else {
        Err(format!("{name} must be > 0 and <= {max}, got {v}"))
    }
}

/// Parameter check shared by the nodes' validators: `lo <= v <= hi`.
pub fn range(name: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(format!("{name} must be in {lo}..={hi}, got {v}"))
    }
}

/// Parameter check shared by the nodes' validators: `bearing` names a catalog entry.
pub fn catalog_bearing(id: &str) -> Result<(), String> {
    crate::bearing::Catalog::builtin()
        .get(id)
        .map(|_| ())
        .map_err(|e| format!("bearing: {e}"))
}

#[cfg(test)]
mod tests;

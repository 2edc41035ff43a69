//! The full `ros2msg` definition of a type, as rosbag2 stores it in a bag's schema: the
//! type's own `.msg` text, then each dependency (depth first, each once, in name order
//! per message) after a line of 80 `=` and a line `MSG: pkg/Name`.

use std::collections::BTreeSet;

use super::BagError;
use crate::ros::messages::MSG_DEFINITIONS;
use crate::ros::msg_definition::{parse_message, BaseType};

/// Most nesting levels followed (rosbag2 stops at 50 as well).
const MAX_DEPTH: usize = 50;

/// The full definition text of `type_name` (`pkg/msg/Name` or `pkg/Name`) from the
/// `.msg` files compiled in (msg/ and ros/vendor_msgs/).
pub fn full_definition(type_name: &str) -> Result<String, BagError> {
    let mut seen = BTreeSet::new();
    append(type_name, &mut seen, MAX_DEPTH)
}

fn split(type_name: &str) -> Result<(&str, &str), BagError> {
    let unknown = || BagError::UnknownType(type_name.to_string());
    let mut parts = type_name.split('/');
    match (parts.next(), parts.next(), parts.next(), parts.next()) {
        (Some(p), Some(n), None, None) | (Some(p), Some("msg"), Some(n), None) => Ok((p, n)),
        _ => Err(unknown()),
    }
}

fn append(type_name: &str, seen: &mut BTreeSet<String>, depth: usize) -> Result<String, BagError> {
    let unknown = || BagError::UnknownType(type_name.to_string());
    if depth == 0 {
        return Err(unknown());
    }
    let (package, name) = split(type_name)?;
    let text = MSG_DEFINITIONS
        .iter()
        .find(|(p, n, _)| *p == package && *n == name)
        .map(|(_, _, text)| *text)
        .ok_or_else(unknown)?;
    let def = parse_message(package, name, text).map_err(|_| unknown())?;
    let dependencies: BTreeSet<String> = def
        .fields
        .iter()
        .filter_map(|f| match &f.ty.base {
            BaseType::Message { package: p, name } => {
                Some(format!("{}/{name}", p.as_deref().unwrap_or(package)))
            }
            _ => None,
        })
        .collect();
    let mut out = text.to_string();
    for dep in dependencies {
        if seen.insert(dep.clone()) {
            out.push('\n');
            out.push_str(&"=".repeat(80));
            out.push_str("\nMSG: ");
            out.push_str(&dep);
            out.push('\n');
            out.push_str(&append(&dep, seen, depth - 1)?);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dependencies_follow_once_in_order() {
        let d = full_definition("diagnostic_msgs/msg/DiagnosticArray").unwrap();
        let sections: Vec<&str> = d.lines().filter_map(|l| l.strip_prefix("MSG: ")).collect();
        // Header (-> Time) before DiagnosticStatus (-> KeyValue), each once
        assert_eq!(
            sections,
            [
                "diagnostic_msgs/DiagnosticStatus",
                "diagnostic_msgs/KeyValue",
                "std_msgs/Header",
                "builtin_interfaces/Time"
            ]
        );
        assert!(d.lines().any(|l| l == "=".repeat(80)));
        let v = full_definition("bearing_monitor_msgs/msg/VibrationBatch").unwrap();
        assert!(v.starts_with(
            crate::ros::messages::MSG_DEFINITIONS
                .iter()
                .find(|x| x.1 == "VibrationBatch")
                .unwrap()
                .2
        ));
        assert!(matches!(
            full_definition("nope_msgs/msg/X"),
            Err(BagError::UnknownType(_))
        ));
        assert!(full_definition("garbage").is_err());
    }
}

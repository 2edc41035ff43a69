use super::*;
use crate::ros::args::parse_ros_args;

#[test]
fn the_refusal_names_both_ways_out() {
    let text = NodeSetupError::NotIsolated.to_string();
    assert!(text.contains("launch-scripts/netns-run.sh"), "{text}");
    assert!(text.contains(&format!("{NO_NETNS_ENV}=1")), "{text}");
    assert!(text.contains("launch files"), "{text}");
}

fn positive_rate(name: &str, value: &ParameterValue) -> Result<(), String> {
    match (name, value) {
        ("rate_hz", ParameterValue::Double(r)) if *r <= 0.0 => {
            Err(format!("rate_hz must be > 0, got {r}"))
        }
        _ => Ok(()),
    }
}

const DECLARED: &[(&str, ParameterValue)] = &[
    ("rate_hz", ParameterValue::Double(10.0)),
    ("channel", ParameterValue::String(String::new())),
];

fn resolve(line: &str) -> Result<NodeSetup, NodeSetupError> {
    let args = parse_ros_args(line.split_whitespace()).unwrap().ros;
    NodeSetup::resolve("probe", &args, 0, DECLARED, &positive_rate)
}

#[test]
fn name_namespace_and_overrides() {
    let s = resolve(
        "--ros-args -r __ns:=/line1 -r __node:=p2 -p rate_hz:=25 -p channel:=de -p other:=1",
    )
    .unwrap();
    assert_eq!(s.fully_qualified_name(), "/line1/p2");
    assert_eq!(s.parameters["rate_hz"], ParameterValue::Double(25.0));
    assert_eq!(s.parameters["channel"], ParameterValue::String("de".into()));
    assert_eq!(s.ignored_overrides, ["other"]);
    let args = parse_ros_args(["--ros-args", "-r", "vibration:=/raw/accel"])
        .unwrap()
        .ros;
    assert_eq!(
        s.topic_name(&args, "vibration").unwrap().to_string(),
        "/raw/accel"
    );
    assert_eq!(
        s.topic_name(&args, "speed").unwrap().to_string(),
        "/line1/speed"
    );
    assert_eq!(resolve("").unwrap().fully_qualified_name(), "/probe");
}

#[test]
fn wrong_type_and_refused_values_fail_with_a_reason() {
    assert!(matches!(
        resolve("--ros-args -p channel:=3"),
        Err(NodeSetupError::ParameterType { .. })
    ));
    match resolve("--ros-args -p rate_hz:=-1.0") {
        Err(NodeSetupError::ParameterRefused { reason, .. }) => {
            assert!(reason.contains("> 0"), "{reason}")
        }
        other => panic!("accepted: {other:?}"),
    }
    assert!(matches!(
        resolve("--ros-args --params-file /nonexistent.yaml"),
        Err(NodeSetupError::ParamsFile(_))
    ));
}

#[test]
fn domain_id_parsing() {
    assert_eq!(domain_id_from(None).unwrap(), 0);
    assert_eq!(domain_id_from(Some("")).unwrap(), 0);
    assert_eq!(domain_id_from(Some(" 42 ")).unwrap(), 42);
    assert!(domain_id_from(Some("233")).is_err());
    assert!(domain_id_from(Some("x")).is_err());
    assert!(domain_id_from(Some("-1")).is_err());
}

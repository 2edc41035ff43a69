use super::*;

fn parse(line: &str) -> Result<ParsedArgs, RosArgsError> {
    parse_ros_args(line.split_whitespace())
}

#[test]
fn splits_program_and_ros_arguments() {
    let p = parse("--rate 5 --ros-args -p a:=1 -- --verbose --ros-args -r __ns:=/line1").unwrap();
    assert_eq!(p.program, ["--rate", "5", "--verbose"]);
    assert_eq!(p.ros.namespace.as_deref(), Some("/line1"));
    assert_eq!(
        p.ros.parameters,
        [("a".to_string(), ParameterValue::Integer(1))]
    );
}

#[test]
fn parameter_values_are_yaml_typed() {
    let p = parse(
        "--ros-args -p i:=10 -p d:=1.5 -p b:=true -p s:=SKF-6205 -p q:='7' -p l:=[1,2] -p ds:=[0.5,2.0] \
         --param names:=[a,b]",
    )
    .unwrap();
    let v: Vec<ParameterValue> = p.ros.parameters.into_iter().map(|(_, v)| v).collect();
    assert_eq!(
        v,
        [
            ParameterValue::Integer(10),
            ParameterValue::Double(1.5),
            ParameterValue::Boolean(true),
            ParameterValue::String("SKF-6205".into()),
            ParameterValue::String("7".into()),
            ParameterValue::IntegerArray(vec![1, 2]),
            ParameterValue::DoubleArray(vec![0.5, 2.0]),
            ParameterValue::StringArray(vec!["a".into(), "b".into()]),
        ]
    );
}

#[test]
fn multiple_files_remaps_and_node_rename() {
    let p = parse(
        "--ros-args --params-file a.yaml --params-file /b.yaml -r vibration:=/pump3/accel \
         -r bearing_monitor:~/out:=diag -r __node:=monitor2 --log-level debug",
    )
    .unwrap();
    assert_eq!(
        p.ros.params_files,
        [PathBuf::from("a.yaml"), PathBuf::from("/b.yaml")]
    );
    assert_eq!(p.ros.node_name.as_deref(), Some("monitor2"));
    assert_eq!(p.ros.log_levels, ["debug"]);
    assert_eq!(p.ros.remaps.len(), 2);
    assert_eq!(p.ros.remaps[1].node.as_deref(), Some("bearing_monitor"));
    assert_eq!(p.ros.remap("/line1", "x", "vibration"), "/pump3/accel");
    assert_eq!(
        p.ros.remap("/line1", "x", "/line1/vibration"),
        "/pump3/accel"
    );
    assert_eq!(p.ros.remap("/line1", "x", "speed"), "/line1/speed");
    assert_eq!(p.ros.remap("/", "bearing_monitor", "~/out"), "/diag");
    assert_eq!(p.ros.remap("/", "other", "~/out"), "/other/out");
}

#[test]
fn relative_namespace_is_made_absolute() {
    assert_eq!(
        parse("--ros-args -r __ns:=line1")
            .unwrap()
            .ros
            .namespace
            .as_deref(),
        Some("/line1")
    );
}

#[test]
fn bad_arguments_are_typed_errors() {
    assert!(matches!(parse("--ros-args --bogus"), Err(RosArgsError::Unknown(a)) if a == "--bogus"));
    assert!(matches!(
        parse("--ros-args stray"),
        Err(RosArgsError::Unknown(_))
    ));
    assert!(matches!(
        parse("--ros-args -p"),
        Err(RosArgsError::MissingValue(_))
    ));
    assert!(matches!(
        parse("--ros-args --params-file"),
        Err(RosArgsError::MissingValue(_))
    ));
    assert!(matches!(
        parse("--ros-args -p a=1"),
        Err(RosArgsError::NoAssignment { .. })
    ));
    assert!(matches!(
        parse("--ros-args -r a"),
        Err(RosArgsError::NoAssignment { .. })
    ));
    assert!(matches!(
        parse("--ros-args -r __ns:=/a//b"),
        Err(RosArgsError::BadName { .. })
    ));
    assert!(matches!(
        parse("--ros-args -r __node:=a/b"),
        Err(RosArgsError::BadName { .. })
    ));
    assert!(matches!(
        parse("--ros-args -r 9x:=y"),
        Err(RosArgsError::BadName { .. })
    ));
    assert!(matches!(
        parse("--ros-args -p :=1"),
        Err(RosArgsError::NoAssignment { .. })
    ));
    assert!(matches!(
        parse("--ros-args -p a:=[1,x]"),
        Err(RosArgsError::BadParameter { .. })
    ));
    assert!(matches!(
        parse("--ros-args -p a:={b:1}"),
        Err(RosArgsError::BadParameter { .. })
    ));
}

#[test]
fn arguments_outside_ros_sections_are_never_errors() {
    let p = parse("--bogus -p x -- --ros-args --").unwrap();
    assert_eq!(p.program, ["--bogus", "-p", "x", "--"]);
    assert_eq!(p.ros, RosArgs::default());
}

#!/usr/bin/env python3
"""rclpy (Fast DDS) peer of the Rust `ros_probe` node: proves interoperability.

Checks, against a running ros_probe (started by launch-scripts/test-ros.sh):
  - the graph shows the node under its remapped name and its topics with the right types;
  - VibrationBatch (our custom type, from the built bearing_monitor_msgs package) arrives
    with the layout and parameter values the node was started with;
  - /diagnostics (diagnostic_msgs/DiagnosticArray) arrives;
  - ShaftSpeed published here reaches the Rust node (it echoes the rpm in /diagnostics);
  - parameter services: list, get, describe, set (accepted and applied), and invalid sets
    (out of range, wrong type) refused with a reason.
Prints one line per check, a JSON summary with the measured discovery latencies, and
'N passed, N failed'; exits 1 when any check failed.
"""

import argparse
import json
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, qos_profile_sensor_data

from bearing_monitor_msgs.msg import DiagnosticSpectrum, FaultSeverity, ShaftSpeed, VibrationBatch
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import DescribeParameters, GetParameters, ListParameters, SetParameters


class Checks:
    def __init__(self):
        self.results = []

    def check(self, name, ok, detail=""):
        self.results.append((name, bool(ok), detail))
        print(f"{'ok  ' if ok else 'FAIL'} {name}{': ' + str(detail) if detail else ''}", flush=True)
        return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", default="/line1/probe", help="fully qualified name of the Rust node")
    ap.add_argument("--batch-size", type=int, default=2048, help="batch_size the node was started with (-p)")
    ap.add_argument("--channel", default="de_accel")
    ap.add_argument("--rpm", type=float, default=1797.0)
    ap.add_argument("--timeout", type=float, default=20.0)
    args = ap.parse_args()

    namespace, _, node_name = args.node.rpartition("/")
    namespace = namespace or "/"
    checks = Checks()
    t0 = time.monotonic()
    rclpy.init()
    node = Node("interop_peer")
    t_node = time.monotonic()
    print(f"peer ready after {t_node - t0:.3f} s", flush=True)

    state = {"batches": [], "diag": [], "first_batch": None, "first_diag": None, "echo": None,
             "severity": [], "spectrum": []}

    def on_batch(msg):
        if state["first_batch"] is None:
            state["first_batch"] = time.monotonic()
        state["batches"].append(msg)

    def on_diag(msg):
        if state["first_diag"] is None:
            state["first_diag"] = time.monotonic()
        state["diag"].append(msg)
        for status in msg.status:
            for kv in status.values:
                if kv.key == "shaft_rpm" and kv.value not in ("", "none") and state["echo"] is None:
                    state["echo"] = (time.monotonic(), kv.value)

    ns = namespace.rstrip("/")
    node.create_subscription(VibrationBatch, f"{ns}/vibration", on_batch, qos_profile_sensor_data)
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, QoSProfile(depth=10))
    node.create_subscription(FaultSeverity, f"{ns}/fault_severity", state["severity"].append, QoSProfile(depth=10))
    node.create_subscription(DiagnosticSpectrum, f"{ns}/diagnostic_spectrum", state["spectrum"].append,
                             QoSProfile(depth=10))
    speed_pub = node.create_publisher(ShaftSpeed, f"{ns}/shaft_speed", qos_profile_sensor_data)

    def publish_speed():
        msg = ShaftSpeed()
        msg.header.stamp = node.get_clock().now().to_msg()
        msg.header.frame_id = "shaft"
        msg.rpm = args.rpm
        speed_pub.publish(msg)

    node.create_timer(0.1, publish_speed)

    def spin_until(predicate, timeout):
        deadline = time.monotonic() + timeout
        while not predicate() and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        return predicate()

    # --- data in both directions
    spin_until(lambda: state["batches"] and state["diag"] and state["echo"] and state["severity"]
               and any(sm.line_names for sm in state["spectrum"]), args.timeout)
    if checks.check("VibrationBatch received", state["batches"]):
        b = state["batches"][0]
        checks.check(
            "VibrationBatch layout",
            b.unit == "m/s^2" and b.sample_rate == 12000.0 and b.header.frame_id == args.channel,
            f"unit={b.unit!r} rate={b.sample_rate} frame={b.header.frame_id!r}",
        )
        checks.check("batch_size from -p", len(b.samples) == args.batch_size, f"{len(b.samples)} samples")
        checks.check("samples are the tone (|x| <= 1, not all 0)",
                     max(abs(x) for x in b.samples) <= 1.0 and any(x != 0.0 for x in b.samples))
    checks.check("/diagnostics received", state["diag"])
    if checks.check("ShaftSpeed reached Rust (rpm echoed in /diagnostics)", state["echo"]):
        checks.check("echoed rpm value", float(state["echo"][1]) == args.rpm, state["echo"][1])

    # --- the two report messages (every field type of the interface package)
    if checks.check("FaultSeverity received", state["severity"]):
        f = state["severity"][-1]
        order = f.bpfi_hz / (f.shaft_rpm / 60.0) if f.shaft_rpm else 0.0
        checks.check("FaultSeverity kinematics (SKF-6205 BPFI = 5.415 x shaft rate)",
                     f.bearing_id == "SKF-6205" and f.shaft_rpm == args.rpm and abs(order - 5.4152) < 0.03
                     and f.bpfi_hz > f.bpfo_hz > f.bsf_hz > f.ftf_hz > 0,
                     f"id={f.bearing_id} rpm={f.shaft_rpm} bpfi={f.bpfi_hz:.3f} bpfo={f.bpfo_hz:.3f} "
                     f"bsf={f.bsf_hz:.3f} ftf={f.ftf_hz:.3f}")
        checks.check("FaultSeverity lines and flags",
                     list(f.expected_line_names) == ["BPFI", "2xBPFI", "3xBPFI"]
                     and len(f.expected_line_hz) == len(f.expected_line_amplitude) == len(f.measured_line_amplitude) == 3
                     and abs(f.expected_line_hz[1] - 2 * f.bpfi_hz) < 1e-9
                     and f.fault == "none" and f.level == FaultSeverity.OK and f.calibrated is False
                     and f.header.frame_id == args.channel,
                     f"names={list(f.expected_line_names)} fault={f.fault!r} level={f.level} calibrated={f.calibrated}")
    if checks.check("DiagnosticSpectrum received", state["spectrum"]):
        sp = state["spectrum"][0]
        peak = max(range(len(sp.magnitudes)), key=lambda k: sp.magnitudes[k])
        peak_hz = sp.start_hz + peak * sp.step_hz
        checks.check("DiagnosticSpectrum: RAW, axis, tone peak at 162 Hz",
                     sp.kind == DiagnosticSpectrum.RAW and sp.start_hz == 0.0
                     and abs(sp.step_hz - 12000.0 / len(state["batches"][0].samples)) < 1e-9
                     and abs(peak_hz - 162.0) <= sp.step_hz and 0.5 < sp.magnitudes[peak] <= 1.01,
                     f"kind={sp.kind} step={sp.step_hz:.3f} peak={peak_hz:.1f} Hz amp={sp.magnitudes[peak]:.3f}")
        marked = [sm for sm in state["spectrum"] if sm.line_names]
        checks.check("DiagnosticSpectrum marks FR and BPFI once the speed is known",
                     marked and list(marked[-1].line_names) == ["FR", "BPFI", "2xBPFI", "3xBPFI"]
                     and abs(marked[-1].line_hz[0] - args.rpm / 60.0) < 1e-9,
                     marked and list(marked[-1].line_names))

    # --- graph
    names = node.get_node_names_and_namespaces()
    checks.check("graph: node visible", (node_name, namespace) in names, names)
    topics = dict(node.get_topic_names_and_types())
    checks.check("graph: vibration type", topics.get(f"{ns}/vibration") == ["bearing_monitor_msgs/msg/VibrationBatch"],
                 topics.get(f"{ns}/vibration"))
    checks.check("graph: /diagnostics type", topics.get("/diagnostics") == ["diagnostic_msgs/msg/DiagnosticArray"],
                 topics.get("/diagnostics"))

    # --- parameter services
    def call(srv_type, service, request):
        client = node.create_client(srv_type, f"{args.node}/{service}")
        if not client.wait_for_service(timeout_sec=args.timeout):
            return None
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=args.timeout)
        return future.result()

    t_srv = time.monotonic()
    listed = call(ListParameters, "list_parameters", ListParameters.Request())
    t_srv_done = time.monotonic()
    expected = {"channel", "unit", "sample_rate_hz", "batch_size", "tone_hz", "use_sim_time"}
    if checks.check("list_parameters answered", listed is not None):
        checks.check("list_parameters names", expected <= set(listed.result.names), sorted(listed.result.names))

    got = call(GetParameters, "get_parameters", GetParameters.Request(names=["batch_size", "channel"]))
    if checks.check("get_parameters answered", got is not None):
        v = got.values
        checks.check("get batch_size", v[0].type == ParameterType.PARAMETER_INTEGER and v[0].integer_value == args.batch_size,
                     f"type={v[0].type} value={v[0].integer_value}")
        checks.check("get channel", v[1].type == ParameterType.PARAMETER_STRING and v[1].string_value == args.channel)

    described = call(DescribeParameters, "describe_parameters", DescribeParameters.Request(names=["sample_rate_hz"]))
    if checks.check("describe_parameters answered", described is not None):
        d = described.descriptors[0]
        checks.check("describe sample_rate_hz", d.name == "sample_rate_hz" and d.type == ParameterType.PARAMETER_DOUBLE,
                     f"name={d.name} type={d.type}")

    def set_param(name, value):
        req = SetParameters.Request(parameters=[Parameter(name=name, value=value)])
        res = call(SetParameters, "set_parameters", req)
        return None if res is None else res.results[0]

    good = set_param("batch_size", ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=512))
    if checks.check("set batch_size=512 accepted", good is not None and good.successful, good and good.reason):
        state["batches"].clear()
        spin_until(lambda: any(len(b.samples) == 512 for b in state["batches"]), args.timeout)
        checks.check("set value applied (512-sample batches)", any(len(b.samples) == 512 for b in state["batches"]))
    bad = set_param("batch_size", ParameterValue(type=ParameterType.PARAMETER_INTEGER, integer_value=0))
    checks.check("set batch_size=0 refused with a reason",
                 bad is not None and not bad.successful and "16..=16384" in bad.reason, bad and bad.reason)
    wrong = set_param("batch_size", ParameterValue(type=ParameterType.PARAMETER_STRING, string_value="many"))
    checks.check("set batch_size to a string refused", wrong is not None and not wrong.successful, wrong and wrong.reason)
    after = call(GetParameters, "get_parameters", GetParameters.Request(names=["batch_size"]))
    checks.check("refused sets left the value", after is not None and after.values[0].integer_value == 512)

    summary = {
        "python_start_to_node_s": round(t_node - t0, 3),
        "discovery_first_vibration_s": state["first_batch"] and round(state["first_batch"] - t_node, 3),
        "discovery_first_diagnostics_s": state["first_diag"] and round(state["first_diag"] - t_node, 3),
        "speed_echo_s": state["echo"] and round(state["echo"][0] - t_node, 3),
        "first_service_call_s": round(t_srv_done - t_srv, 3),
    }
    print("summary " + json.dumps(summary), flush=True)
    passed = sum(1 for _, ok, _ in checks.results if ok)
    failed = len(checks.results) - passed
    print(f"{passed} passed, {failed} failed", flush=True)
    node.destroy_node()
    rclpy.shutdown()
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

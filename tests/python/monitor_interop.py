#!/usr/bin/env python3
"""rclpy (Fast DDS) peer of the real nodes: bearing_sim + bearing_monitor under --ns.

Checks: FaultSeverity and DiagnosticSpectrum (raw and envelope, bins bounded) reach rclpy;
/diagnostics carries the REP-107 status `bearing_monitor: <namespace>/<channel>` with the keys; the
monitor's parameters can be listed and read; setting hop_s over the parameter service
changes the report rate; an invalid value (hop_s = 0) is refused with the reason; the
simulator's rpm set over its parameter service moves the monitor's expected BPFI.
Prints one line per check and 'N passed, N failed'; exit 1 when any failed.
"""

import argparse
import sys
import time

import rclpy
from rclpy.node import Node

from bearing_monitor_msgs.msg import DiagnosticSpectrum, FaultSeverity
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
from checklist import Checklist  # tests/python/checklist.py


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", default="/test")
    ap.add_argument("--timeout", type=float, default=30.0)
    args = ap.parse_args()
    check = Checklist()

    rclpy.init()
    node = Node("monitor_peer")
    state = {"sev": [], "spec": [], "diag": []}
    node.create_subscription(FaultSeverity, f"{args.ns}/fault_severity",
                             lambda m: state["sev"].append((time.monotonic(), m)), 10)
    node.create_subscription(DiagnosticSpectrum, f"{args.ns}/spectrum", lambda m: state["spec"].append(m), 10)
    node.create_subscription(DiagnosticArray, "/diagnostics", lambda m: state["diag"].append(m), 10)

    def spin_until(pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not pred():
            rclpy.spin_once(node, timeout_sec=0.05)
        return pred()

    check("FaultSeverity arrives", spin_until(lambda: len(state["sev"]) >= 2, args.timeout))
    check("DiagnosticSpectrum raw and envelope arrive",
          spin_until(lambda: {s.kind for s in state["spec"]} >= {0, 1}, args.timeout))
    if state["spec"]:
        s = state["spec"][-1]
        check("spectrum bins bounded (<= 4096) with lines", len(s.magnitudes) <= 4096 and "BPFI" in s.line_names,
              f"bins={len(s.magnitudes)} lines={list(s.line_names)[:4]}")

    def monitor_status():
        for a in reversed(state["diag"]):
            for st in a.status:
                if st.name.startswith("bearing_monitor: "):
                    return st
        return None

    spin_until(lambda: monitor_status() is not None, args.timeout)
    st = monitor_status()
    if check("/diagnostics status from the monitor", st is not None):
        keys = {kv.key for kv in st.values}
        check("status keys", {"fault", "confidence", "severity", "shaft_rpm", "expected_bpfi_hz"} <= keys, sorted(keys))
        check("hardware_id is the sensor frame", st.hardware_id == "de_accel", st.hardware_id)

    def call(srv_type, target, service, request):
        client = node.create_client(srv_type, f"{args.ns}/{target}/{service}")
        if not client.wait_for_service(timeout_sec=args.timeout):
            return None
        future = client.call_async(request)
        rclpy.spin_until_future_complete(node, future, timeout_sec=args.timeout)
        return future.result()

    listed = call(ListParameters, "bearing_monitor", "list_parameters", ListParameters.Request())
    check("monitor parameters listed", listed is not None and {"window_s", "hop_s", "bearing"} <= set(listed.result.names),
          listed and sorted(listed.result.names))
    got = call(GetParameters, "bearing_monitor", "get_parameters", GetParameters.Request(names=["hop_s"]))
    check("get hop_s = 0.5", got is not None and got.values[0].double_value == 0.5, got and got.values[0].double_value)

    def set_param(target, name, value):
        res = call(SetParameters, target, "set_parameters",
                   SetParameters.Request(parameters=[Parameter(name=name, value=value)]))
        return None if res is None else res.results[0]

    def double(v):
        return ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=v)

    def rate(seconds):
        state["sev"].clear()
        spin_until(lambda: False, seconds)
        return len(state["sev"]) / seconds

    before = rate(5.0)
    res = set_param("bearing_monitor", "hop_s", double(0.25))
    check("set hop_s = 0.25 accepted", res is not None and res.successful, res and res.reason)
    spin_until(lambda: False, 1.5)
    after = rate(5.0)
    check("hop_s set doubles the report rate", after > 1.5 * before, f"{before:.2f}/s -> {after:.2f}/s")
    bad = set_param("bearing_monitor", "hop_s", double(0.0))
    check("hop_s = 0 refused with the reason", bad is not None and not bad.successful and "hop_s" in bad.reason,
          bad and bad.reason)

    res = set_param("bearing_sim", "rpm", double(900.0))
    check("sim rpm = 900 accepted", res is not None and res.successful, res and res.reason)
    moved = spin_until(lambda: any(abs(m.bpfi_hz - 5.4152 * 15.0) < 0.5 for _, m in state["sev"][-3:]), args.timeout)
    check("expected BPFI follows the new speed", moved, state["sev"] and state["sev"][-1][1].bpfi_hz)
    fixed = set_param("bearing_sim", "sample_rate", double(12000.0))
    check("sim sample_rate (start-up only) refused", fixed is not None and not fixed.successful, fixed and fixed.reason)

    node.destroy_node()
    rclpy.shutdown()
    return check.summary("monitor_interop")


if __name__ == "__main__":
    sys.exit(main())

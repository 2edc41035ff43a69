#!/usr/bin/env python3
"""Prints the bearing monitor's fault severities and /diagnostics as they arrive.

A starting point for a plant engineer: a plain rclpy node (ROS 2 Jazzy) that subscribes to
the `bearing_monitor` node's `fault_severity` (bearing_monitor_msgs/FaultSeverity) and to
`/diagnostics` (diagnostic_msgs/DiagnosticArray) and prints one line per message:

    fault_severity stamp=12.500000000 frame=de_accel bearing=SKF-6205 rpm=1797.0 fault=inner_race ...
    diagnostics stamp=... [WARN] bearing_monitor: /line1/de_accel (de_accel) fault=inner_race confidence=0.912 ...

QoS as the monitor publishes: reliable, keep last 10, volatile (rclpy's default profile),
for both topics. Stops on Ctrl-C (exit 0), after --count messages of each kind, or after
--timeout seconds (exit 1 when not every --count arrived).

    python3 examples/rclpy/print_diagnostics.py --ns /line1
"""

import argparse
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from bearing_monitor_msgs.msg import FaultSeverity
from diagnostic_msgs.msg import DiagnosticArray

# The monitor's output profile (src/ros/qos.rs: reliable(10)); /diagnostics uses the same.
MONITOR_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

LEVELS = {FaultSeverity.OK: "OK", FaultSeverity.WARN: "WARN", FaultSeverity.ERROR: "ERROR"}
# DiagnosticStatus.level is a `byte`: rclpy gives it (and the constants) as bytes.
STATUS_LEVELS = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}


def level_int(level):
    return level[0] if isinstance(level, (bytes, bytearray)) else int(level)


def stamp_text(stamp):
    """A builtin_interfaces/Time as seconds with nanosecond digits (exact, no float)."""
    return f"{stamp.sec}.{stamp.nanosec:09d}"


def severity_line(m):
    """One line for a FaultSeverity."""
    return (
        f"fault_severity stamp={stamp_text(m.header.stamp)} frame={m.header.frame_id} "
        f"bearing={m.bearing_id} rpm={m.shaft_rpm:.1f} fault={m.fault} confidence={m.confidence:.3f} "
        f"level={LEVELS.get(m.level, m.level)} severity={m.severity_index:.3f} "
        f"bpfi_hz={m.bpfi_hz:.3f} bpfo_hz={m.bpfo_hz:.3f} velocity_rms_mm_s={m.velocity_rms_mm_s:.3f} "
        f"iso_zone={m.iso_zone}"
    )


def status_lines(array, name_prefix):
    """One line per status of a DiagnosticArray whose name starts with name_prefix."""
    for st in array.status:
        if not st.name.startswith(name_prefix):
            continue
        values = " ".join(f"{kv.key}={kv.value}" for kv in st.values)
        yield (
            f"diagnostics stamp={stamp_text(array.header.stamp)} [{STATUS_LEVELS.get(level_int(st.level), st.level)}] "
            f"{st.name} ({st.hardware_id}) {values} message={st.message!r}"
        )


class DiagnosticsPrinter(Node):
    """Subscribes to the monitor's outputs and prints them."""

    def __init__(self, args):
        super().__init__("bearing_diagnostics_printer")
        self.args = args
        self.counts = {"fault_severity": 0, "diagnostics": 0}
        topic = f"{args.ns.rstrip('/')}/{args.severity_topic}" if not args.severity_topic.startswith("/") \
            else args.severity_topic
        self.create_subscription(FaultSeverity, topic, self.on_severity, MONITOR_QOS)
        self.create_subscription(DiagnosticArray, args.diagnostics_topic, self.on_diagnostics, MONITOR_QOS)
        print(f"listening on {topic} and {args.diagnostics_topic}", file=sys.stderr, flush=True)

    def on_severity(self, m):
        self.counts["fault_severity"] += 1
        print(severity_line(m), flush=True)

    def on_diagnostics(self, array):
        lines = list(status_lines(array, self.args.status_prefix))
        if lines:
            self.counts["diagnostics"] += 1
        for line in lines:
            print(line, flush=True)

    def done(self):
        return self.args.count > 0 and min(self.counts.values()) >= self.args.count


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ns", default="/", help="namespace of the monitor node (its -r __ns:=), default /")
    ap.add_argument("--severity-topic", default="fault_severity",
                    help="FaultSeverity topic, relative to --ns unless it starts with / (default fault_severity)")
    ap.add_argument("--diagnostics-topic", default="/diagnostics", help="DiagnosticArray topic (default /diagnostics)")
    ap.add_argument("--status-prefix", default="bearing_monitor",
                    help="print only statuses whose name starts with this (default bearing_monitor; '' = all)")
    ap.add_argument("--count", type=int, default=0,
                    help="exit 0 after this many FaultSeverity and this many /diagnostics messages (0 = run until Ctrl-C)")
    ap.add_argument("--timeout", type=float, default=0.0,
                    help="give up after this many seconds (exit 1 unless --count was reached; 0 = never)")
    return ap.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    rclpy.init()
    node = DiagnosticsPrinter(args)
    end = time.monotonic() + args.timeout if args.timeout > 0 else None
    status = 0
    try:
        while rclpy.ok() and not node.done():
            if end is not None and time.monotonic() > end:
                status = 0 if args.count == 0 else 1
                print(f"timeout after {args.timeout} s: received {node.counts}", file=sys.stderr)
                break
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())

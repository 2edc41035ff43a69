#!/usr/bin/env python3
"""Prints one table of every bearing monitor in the graph: machine, channel, fault, level, age.

Each machine runs its monitor in its own namespace; the monitor names each channel's
/diagnostics status `bearing_monitor: <namespace>/<channel>` (e.g.
`bearing_monitor: /plant/m1/ch03`), so one subscription to /diagnostics sees the fleet:

    machine     channel  fault       level  confidence  age_s
    /plant/m1   ch00     inner_race  ERROR  0.61        0.4
    /plant/m3   ch05     outer_race  WARN   0.52        0.9

`age_s` is the time since that channel's status last arrived. QoS as the monitor
publishes /diagnostics: reliable, keep last 10, volatile (rclpy's default).
Prints the table every --period seconds (Ctrl-C stops, exit 0), or once with --once after
--expect channels were seen or --timeout passed (exit 1 when fewer than --expect); --json
prints the rows as one JSON list instead.

    python3 examples/rclpy/fleet_table.py --once --expect 32
"""

import argparse
import json
import sys
import time

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from diagnostic_msgs.msg import DiagnosticArray

MONITOR_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
STATUS_LEVELS = {0: "OK", 1: "WARN", 2: "ERROR", 3: "STALE"}


def level_int(level):
    return level[0] if isinstance(level, (bytes, bytearray)) else int(level)


def machine_and_channel(name, node_name):
    """(`/plant/m1`, `ch03`) from `bearing_monitor: /plant/m1/ch03`; None for other statuses."""
    prefix = f"{node_name}: /"
    if not name.startswith(prefix):
        return None
    path = name[len(prefix) - 1:]
    machine, _, channel = path.rpartition("/")
    return (machine or "/", channel) if channel else None


class FleetTable(Node):
    """Keeps the latest status of every (machine, channel)."""

    def __init__(self, node_name):
        super().__init__("bearing_fleet_table")
        self.node_name = node_name
        self.latest = {}
        self.create_subscription(DiagnosticArray, "/diagnostics", self.on_diagnostics, MONITOR_QOS)

    def on_diagnostics(self, array):
        now = time.monotonic()
        for st in array.status:
            key = machine_and_channel(st.name, self.node_name)
            if key:
                values = {kv.key: kv.value for kv in st.values}
                self.latest[key] = (now, level_int(st.level), values)

    def rows(self):
        now = time.monotonic()
        for (machine, channel), (t, level, values) in sorted(self.latest.items()):
            yield {
                "machine": machine,
                "channel": channel,
                "fault": values.get("fault", "?"),
                "level": STATUS_LEVELS.get(level, str(level)),
                "confidence": values.get("confidence", "?"),
                "age_s": round(now - t, 1),
            }


def table(rows):
    head = ("machine", "channel", "fault", "level", "confidence", "age_s")
    lines = [[str(r[h]) for h in head] for r in rows]
    widths = [max([len(h)] + [len(ln[i]) for ln in lines]) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join([fmt.format(*head)] + [fmt.format(*ln) for ln in lines])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--node-name", default="bearing_monitor", help="the monitors' node name")
    ap.add_argument("--period", type=float, default=2.0, help="seconds between tables")
    ap.add_argument("--once", action="store_true", help="print one table and exit")
    ap.add_argument("--expect", type=int, default=0, help="with --once: wait for this many channels")
    ap.add_argument("--timeout", type=float, default=30.0, help="with --once: give up after this many seconds")
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    args = ap.parse_args()

    rclpy.init()
    node = FleetTable(args.node_name)
    show = (lambda rows: print(json.dumps(rows), flush=True)) if args.json else \
        (lambda rows: print(table(rows) + "\n", flush=True))
    status = 0
    try:
        if args.once:
            end = time.monotonic() + args.timeout
            # one more second after the last new channel: every monitor's array has arrived
            while time.monotonic() < end and (len(node.latest) < max(args.expect, 1)):
                rclpy.spin_once(node, timeout_sec=0.1)
            settle = time.monotonic() + 1.0
            while time.monotonic() < settle:
                rclpy.spin_once(node, timeout_sec=0.1)
            show(list(node.rows()))
            status = 0 if len(node.latest) >= args.expect else 1
        else:
            next_print = time.monotonic() + args.period
            while True:
                rclpy.spin_once(node, timeout_sec=0.1)
                if time.monotonic() >= next_print:
                    next_print += args.period
                    show(list(node.rows()))
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())

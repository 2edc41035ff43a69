#!/usr/bin/env python3
"""Publishes a real CWRU recording to the bearing monitor from rclpy, paced at real time.

Reads a CWRU 12 kHz .mat file (scipy.io.loadmat): the drive-end channel `X<nnn>_DE_time`
(in g) and the motor speed `X<nnn>RPM`. Publishes, under --ns,
  - `vibration`: bearing_monitor_msgs/VibrationBatch, --batch samples each (default 1200 =
    0.1 s), unit "g", sample_rate 12000, frame_id de_accel, header.stamp = start + k / fs of
    the batch's first sample (start = this node's clock when publishing begins);
  - `shaft_speed`: ShaftSpeed with the file's rpm, once per batch, stamped like it;
with REP-2003 sensor-data QoS (what the monitor subscribes with by default), each batch
released at its real time (a monotonic schedule, no drift), after the monitor's
subscriptions are matched. --loops plays the file several times, stamps continuing.

With --expect FAULT it also subscribes to the monitor's `fault_severity` and, 2 s after the
last batch, asserts (exit 1 otherwise):
  - at least --min-reports reports arrived;
  - no report names a fault family other than FAULT ("none" is allowed);
  - more than half of the reports that name a fault (the non-none ones) name FAULT, and
    they are at least --min-named of all reports (a fraction, default 0.5).

    python3 tests/python/publish_recording.py --mat 12k_Drive_End_IR007_0_105.mat --ns /rec --expect inner_race
"""

import argparse
import array
import sys
import time

import numpy as np
import rclpy
import scipy.io
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from bearing_monitor_msgs.msg import FaultSeverity, ShaftSpeed, VibrationBatch

MONITOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                         reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
FAULTS = {"none", "inner_race", "outer_race", "ball", "cage"}


def load_cwru(path):
    """(drive-end samples in g as float32, rpm) of a CWRU .mat file."""
    mat = scipy.io.loadmat(path)
    de = [k for k in mat if k.endswith("_DE_time")]
    rpm = [k for k in mat if k.endswith("RPM")]
    if len(de) != 1:
        raise ValueError(f"{path}: expected one *_DE_time variable, found {de}")
    if len(rpm) != 1:
        raise ValueError(f"{path}: expected one *RPM variable, found {rpm}")
    samples = np.asarray(mat[de[0]], dtype=np.float64).ravel()
    if samples.size == 0 or not np.all(np.isfinite(samples)):
        raise ValueError(f"{path}: {de[0]} is empty or not finite")
    return samples.astype(np.float32), float(np.asarray(mat[rpm[0]]).ravel()[0])


def stamp_at(t_ns):
    from builtin_interfaces.msg import Time
    return Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mat", required=True, help="CWRU 12 kHz .mat file")
    ap.add_argument("--ns", default="/", help="namespace of the monitor (default /)")
    ap.add_argument("--sample-rate", type=float, default=12000.0, help="rate of the file [Hz] (CWRU 12k: 12000)")
    ap.add_argument("--batch", type=int, default=1200, help="samples per VibrationBatch (default 1200 = 0.1 s)")
    ap.add_argument("--frame-id", default="de_accel")
    ap.add_argument("--loops", type=int, default=1, help="times to play the file (default 1)")
    ap.add_argument("--expect", choices=sorted(FAULTS - {"none"}), help="assert the monitor reports this family")
    ap.add_argument("--min-reports", type=int, default=10)
    ap.add_argument("--min-named", type=float, default=0.5,
                    help="least fraction of all reports that must name --expect (default 0.5)")
    ap.add_argument("--match-timeout", type=float, default=15.0, help="seconds to wait for the monitor's subscriptions")
    args = ap.parse_args()
    if args.batch < 1:
        ap.error("--batch must be >= 1")

    try:
        samples, rpm = load_cwru(args.mat)
    except (OSError, ValueError, NotImplementedError) as e:
        print(f"FAIL cannot read the recording {args.mat}: {e} "
              "(the recordings are in ../shared/data; set BEARING_DATA_DIR)", file=sys.stderr)
        return 2
    fs = args.sample_rate
    ns = args.ns.rstrip("/")
    rclpy.init()
    node = Node("recording_publisher")
    vib = node.create_publisher(VibrationBatch, f"{ns}/vibration", qos_profile_sensor_data)
    speed = node.create_publisher(ShaftSpeed, f"{ns}/shaft_speed", qos_profile_sensor_data)
    reports = []
    if args.expect:
        node.create_subscription(FaultSeverity, f"{ns}/fault_severity", reports.append, MONITOR_QOS)

    end = time.monotonic() + args.match_timeout
    while (vib.get_subscription_count() < 1 or speed.get_subscription_count() < 1) and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.05)
    if vib.get_subscription_count() < 1 or speed.get_subscription_count() < 1:
        print(f"FAIL no subscriber on {ns}/vibration and {ns}/shaft_speed after {args.match_timeout} s", flush=True)
        return 1
    time.sleep(0.5)  # let the reader side finish matching too

    n_batches = samples.size // args.batch
    print(f"publishing {args.mat}: {samples.size} samples at {fs:g} Hz ({samples.size / fs:.2f} s) x {args.loops}, "
          f"rpm {rpm:g}, {n_batches} batches of {args.batch}", flush=True)
    t0_ns = node.get_clock().now().nanoseconds
    start = time.monotonic()
    late_ms = 0.0
    k_total = 0
    for _ in range(args.loops):
        for k in range(n_batches):
            offset_s = k_total * args.batch / fs
            release = start + offset_s
            while True:
                wait = release - time.monotonic()
                if wait <= 0:
                    break
                rclpy.spin_once(node, timeout_sec=min(wait, 0.02))
            late_ms = max(late_ms, (time.monotonic() - release) * 1e3)
            stamp = stamp_at(t0_ns + int(round(offset_s * 1e9)))
            s = ShaftSpeed()
            s.header.stamp, s.header.frame_id, s.rpm = stamp, "shaft", rpm
            speed.publish(s)
            m = VibrationBatch()
            m.header.stamp, m.header.frame_id = stamp, args.frame_id
            m.sample_rate, m.unit = fs, "g"
            block = array.array("f")
            block.frombytes(samples[k * args.batch:(k + 1) * args.batch].tobytes())
            m.samples = block
            vib.publish(m)
            k_total += 1
    wall = time.monotonic() - start
    data_s = k_total * args.batch / fs
    print(f"published {k_total} batches ({data_s:.2f} s of data) in {wall:.2f} s wall, "
          f"latest release {late_ms:.1f} ms behind schedule", flush=True)

    status = 0
    if args.expect:
        end = time.monotonic() + 2.0
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)
        named = [r.fault for r in reports if r.fault != "none"]
        counts = {f: named.count(f) for f in sorted(set(named))}
        right = named.count(args.expect)
        wrong = [f for f in named if f != args.expect]
        print(f"reports: {len(reports)}, none: {len(reports) - len(named)}, named: {counts}; "
              f"confidence of {args.expect}: "
              + ", ".join(f"{r.confidence:.2f}" for r in reports if r.fault == args.expect), flush=True)
        checks = [
            (f"at least {args.min_reports} reports", len(reports) >= args.min_reports),
            ("no report names a wrong family", not wrong),
            (f"the majority of named reports name {args.expect}", right > len(named) / 2),
            (f"at least {args.min_named:.0%} of all reports name {args.expect}",
             reports and right >= args.min_named * len(reports)),
        ]
        for name, ok in checks:
            print(f"{'ok  ' if ok else 'FAIL'} {name}", flush=True)
        status = 0 if all(ok for _, ok in checks) else 1
    node.destroy_node()
    rclpy.shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())

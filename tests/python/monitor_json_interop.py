#!/usr/bin/env python3
"""rclpy (Fast DDS) against the live bearing_monitor's own JSON output, field by field.

test-ros.sh starts `bearing_monitor --json` (stdout to --json-file) fed by bearing_sim
(fixed seed, params/sim.yaml). This peer subscribes to `fault_severity`, `spectrum` and
/diagnostics for --duration seconds, then reads the JSON lines and checks:
  - every FaultSeverity received equals the JSON line with the same header stamp in every
    field (floats exactly: DDS and serde_json both carry the f64 unchanged);
  - no report of the monitor between the first and last received one is missing, and
    consecutive stamps are hop_s apart;
  - every DiagnosticSpectrum equals its JSON summary (same stamp and kind: bins, axis,
    peak, line names and frequencies), both RAW and ENVELOPE exist per report, and the
    marked lines are the severity's kinematics (FR = rpm/60, BPFI = bpfi_hz, 2xBPFI ...);
  - each /diagnostics status of the monitor agrees with the JSON report its `hops` count
    names (fault, level, confidence, shaft_rpm, expected_bpfi_hz as formatted);
  - every ConditionTrend received (test-ros.sh sets trend_interval_s: 1) equals its JSON
    line (`{"condition_trend": ...}`, same stamp) in every field, arrays included, and
    /diagnostics carries the trend keys (trend_stage, trend_rul_s, trend_db, ...).
Prints one line per check and 'N passed, N failed'; exit 1 when any failed.
"""

import argparse
import json
import math
import sys
import time

import rclpy
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from bearing_monitor_msgs.msg import ConditionTrend, DiagnosticSpectrum, FaultSeverity
from diagnostic_msgs.msg import DiagnosticArray
from checklist import Checklist  # tests/python/checklist.py

MONITOR_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10,
                         reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)

SCALAR_FIELDS = ["bearing_id", "shaft_rpm", "bpfi_hz", "bpfo_hz", "bsf_hz", "ftf_hz", "fault", "confidence",
                 "severity_index", "level", "equivalent_defect_um", "calibrated", "velocity_rms_mm_s", "iso_zone"]
ARRAY_FIELDS = ["expected_line_names", "expected_line_hz", "expected_line_amplitude", "measured_line_amplitude"]
TREND_SCALARS = ["bearing_id", "shaft_rpm", "peak_m_s2", "baseline_frozen", "health_index", "alarm_stage",
                 "rul_s", "rul_low_s", "rul_high_s", "failure_peak_m_s2"]
TREND_ARRAYS = ["indicator_names", "indicator_values", "baseline_level", "baseline_log_scatter"]


def key_of(stamp):
    """(sec, nanosec) from a message stamp or a JSON stamp object."""
    if isinstance(stamp, dict):
        return (stamp["sec"], stamp["nanosec"])
    return (stamp.sec, stamp.nanosec)


def status_level(st):
    """DiagnosticStatus.level as an int (rclpy gives the `byte` field as bytes)."""
    return st.level[0] if isinstance(st.level, (bytes, bytearray)) else int(st.level)


def read_json(path, trends=None):
    severities, spectra = [], {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if not line.startswith("{"):
                continue
            obj = json.loads(line)
            if "condition_trend" in obj:
                if trends is not None:
                    t = obj["condition_trend"]
                    trends[key_of(t["header"]["stamp"])] = t
            elif "spectrum_summary" in obj:
                s = obj["spectrum_summary"]
                spectra[(key_of(s["header"]["stamp"]), s["kind"])] = s
            else:
                severities.append(obj)
    return severities, spectra


def severity_differences(msg, js):
    """Names (with both values) of the fields where the message and the JSON line differ."""
    diff = []
    if msg.header.frame_id != js["header"]["frame_id"]:
        diff.append(("header.frame_id", msg.header.frame_id, js["header"]["frame_id"]))
    for f in SCALAR_FIELDS:
        a, b = getattr(msg, f), js[f]
        if f == "calibrated":
            a = bool(a)
        if isinstance(a, float) and math.isnan(a):
            a = None  # NaN (not known, e.g. equivalent_defect_um without a fault) is `null` in JSON
        if a != b:
            diff.append((f, a, b))
    for f in ARRAY_FIELDS:
        # NaN (a line the model has not predicted yet) is `null` in JSON
        a = [None if isinstance(x, float) and math.isnan(x) else x for x in getattr(msg, f)]
        b = js[f]
        if a != b:
            diff.append((f, a, b))
    return diff


def nan_none(x):
    """NaN (not known) is `null` in JSON; bools as bools; rclpy's byte/uint8 as int."""
    if isinstance(x, float) and math.isnan(x):
        return None
    if isinstance(x, (bytes, bytearray)):
        return x[0]
    return x


def trend_differences(msg, js):
    """Names (with both values) of the fields where a ConditionTrend and its JSON line differ."""
    diff = []
    if msg.header.frame_id != js["header"]["frame_id"]:
        diff.append(("header.frame_id", msg.header.frame_id, js["header"]["frame_id"]))
    for f in TREND_SCALARS:
        a, b = nan_none(getattr(msg, f)), js[f]
        if f == "baseline_frozen":
            a = bool(a)
        if a != b:
            diff.append((f, a, b))
    for f in TREND_ARRAYS:
        a, b = [nan_none(x) for x in getattr(msg, f)], js[f]
        if a != b:
            diff.append((f, a, b))
    return diff


def match_json(check, what, received, by_stamp, differences):
    """Every received message has a JSON line with its stamp, and equals it field by field."""
    unmatched = [key_of(m.header.stamp) for m in received if key_of(m.header.stamp) not in by_stamp]
    check(f"every received {what} has a JSON line with its stamp", received and not unmatched, unmatched[:3])
    diffs = [(key_of(m.header.stamp), d) for m in received if key_of(m.header.stamp) in by_stamp
             for d in [differences(m, by_stamp[key_of(m.header.stamp)])] if d]
    check(f"received {what} messages equal the JSON lines field by field", received and not diffs, diffs[:2])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ns", default="/json")
    ap.add_argument("--json-file", required=True, help="the monitor's --json stdout")
    ap.add_argument("--duration", type=float, default=8.0, help="seconds of receiving after the first report")
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--hop-s", type=float, default=0.5)
    args = ap.parse_args()
    check = Checklist()

    rclpy.init()
    node = Node("monitor_json_peer")
    got = {"sev": [], "spec": [], "diag": [], "trend": []}
    node.create_subscription(ConditionTrend, f"{args.ns}/condition_trend", got["trend"].append, MONITOR_QOS)
    node.create_subscription(FaultSeverity, f"{args.ns}/fault_severity", got["sev"].append, MONITOR_QOS)
    node.create_subscription(DiagnosticSpectrum, f"{args.ns}/spectrum", got["spec"].append, MONITOR_QOS)
    node.create_subscription(DiagnosticArray, "/diagnostics", got["diag"].append, MONITOR_QOS)

    def spin_until(pred, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not pred():
            rclpy.spin_once(node, timeout_sec=0.05)
        return pred()

    check("first FaultSeverity arrives", spin_until(lambda: got["sev"], args.timeout))
    spin_until(lambda: False, args.duration)
    # let the spectra and /diagnostics of the last report arrive, then stop listening
    last = key_of(got["sev"][-1].header.stamp) if got["sev"] else None
    spin_until(lambda: sum(key_of(s.header.stamp) == last for s in got["spec"]) >= 2, 2.0)
    node.destroy_node()
    rclpy.shutdown()

    js_trend = {}
    js_sev, js_spec = read_json(args.json_file, js_trend)
    by_stamp = {key_of(j["header"]["stamp"]): j for j in js_sev}
    check("JSON lines have distinct stamps", len(by_stamp) == len(js_sev), f"{len(js_sev)} lines")

    sev = got["sev"]
    check("at least 10 reports received", len(sev) >= 10, len(sev))
    match_json(check, "report", sev, by_stamp, severity_differences)
    faults = sorted({m.fault for m in sev})
    check("the fields compared carry information (rpm, bpfi, velocity > 0)",
          sev and all(m.shaft_rpm > 0 and m.bpfi_hz > 0 and m.velocity_rms_mm_s > 0 for m in sev),
          f"faults seen {faults}")

    if sev:
        first, lastk = key_of(sev[0].header.stamp), key_of(sev[-1].header.stamp)
        expected = [k for k in sorted(by_stamp) if first <= k <= lastk]
        received = sorted(key_of(m.header.stamp) for m in sev)
        check("no report lost between the first and the last received", received == expected,
              f"{len(received)} received, {len(expected)} in JSON")
        steps = {round((b[0] - a[0]) + (b[1] - a[1]) * 1e-9, 9) for a, b in zip(received, received[1:])}
        check("consecutive stamps are hop_s apart", steps == {args.hop_s}, sorted(steps))

    spec = got["spec"]
    spec_diffs, line_errors, by_report = [], [], {}
    for s in spec:
        k = key_of(s.header.stamp)
        by_report.setdefault(k, set()).add(s.kind)
        js = js_spec.get((k, s.kind))
        if js is None:
            spec_diffs.append((k, s.kind, "no JSON summary"))
            continue
        mags = list(s.magnitudes)
        peak_k = max(range(len(mags)), key=lambda i: (mags[i], -i)) if mags else 0
        mine = {"bins": len(mags), "start_hz": s.start_hz, "step_hz": s.step_hz,
                "peak": max(mags) if mags else 0.0, "peak_hz": s.start_hz + peak_k * s.step_hz,
                "line_names": list(s.line_names), "line_hz": list(s.line_hz)}
        d = {f: (v, js[f]) for f, v in mine.items() if v != js[f]}
        if d:
            spec_diffs.append((k, s.kind, d))
        rep = by_stamp.get(k)
        if rep is not None:
            want = {"FR": rep["shaft_rpm"] / 60.0, "BPFI": rep["bpfi_hz"], "2xBPFI": 2 * rep["bpfi_hz"],
                    "BPFO": rep["bpfo_hz"], "BSF": rep["bsf_hz"], "FTF": rep["ftf_hz"]}
            lines = dict(zip(s.line_names, s.line_hz))
            bad = {n: (lines.get(n), hz) for n, hz in want.items() if lines.get(n) is None or abs(lines[n] - hz) > 1e-9}
            if bad:
                line_errors.append((k, s.kind, bad))
    check("at least 10 spectra received", len(spec) >= 10, len(spec))
    check("every spectrum equals its JSON summary (bins, axis, peak, lines)", spec and not spec_diffs, spec_diffs[:2])
    check("spectra lines are the report's kinematics (FR, BPFI, 2xBPFI, BPFO, BSF, FTF)",
          spec and not line_errors, line_errors[:2])
    reports_received = {key_of(m.header.stamp) for m in sev}
    incomplete = [k for k in reports_received if by_report.get(k) != {DiagnosticSpectrum.RAW, DiagnosticSpectrum.ENVELOPE}]
    check("each received report came with a RAW and an ENVELOPE spectrum", sev and not incomplete, incomplete[:3])

    statuses = [st for a in got["diag"] for st in a.status if st.name.startswith("bearing_monitor: ")]
    checked, status_errors = 0, []
    for st in statuses:
        v = {kv.key: kv.value for kv in st.values}
        hops = int(v.get("hops", "0"))
        if hops < 1 or hops > len(js_sev) or status_level(st) == 3:  # no report yet, or STALE
            continue
        rep = js_sev[hops - 1]
        want = {"fault": rep["fault"], "confidence": f"{rep['confidence']:.3f}",
                "shaft_rpm": f"{rep['shaft_rpm']:.1f}", "expected_bpfi_hz": f"{rep['bpfi_hz']:.3f}"}
        bad = {f: (v.get(f), w) for f, w in want.items() if v.get(f) != w}
        if status_level(st) != rep["level"]:
            bad["level"] = (status_level(st), rep["level"])
        if st.hardware_id != rep["header"]["frame_id"]:
            bad["hardware_id"] = (st.hardware_id, rep["header"]["frame_id"])
        if bad:
            status_errors.append((hops, bad))
        checked += 1
    check("at least 5 /diagnostics statuses of the monitor compared", checked >= 5, checked)
    check("/diagnostics agrees with the JSON report of its hop (fault, level, confidence, rpm, bpfi)",
          checked and not status_errors, status_errors[:2])

    trends = got["trend"]
    check("at least 3 ConditionTrend received", len(trends) >= 3, len(trends))
    match_json(check, "ConditionTrend", trends, js_trend, trend_differences)
    check("ConditionTrend carries the 7 indicators (> 0) and the 20 g threshold",
          trends and all(len(m.indicator_values) == 7 and min(m.indicator_values) > 0
                         and abs(m.failure_peak_m_s2 - 196.133) < 1e-9 for m in trends))
    keyed = [{kv.key: kv.value for kv in st.values} for st in statuses]
    with_trend = [v for v in keyed if "trend_stage" in v]
    check("/diagnostics carries the trend keys (stage, RUL and bounds, baseline, store)",
          with_trend and all(k in with_trend[-1] for k in
                             ["trend_stage", "trend_rul_s", "trend_rul_low_s", "trend_rul_high_s",
                              "trend_health_index", "trend_baseline", "trend_db", "trend_points_stored"]),
          with_trend[-1] if with_trend else keyed[-1:])

    return check.summary("monitor_json_interop")


if __name__ == "__main__":
    sys.exit(main())

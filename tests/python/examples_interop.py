#!/usr/bin/env python3
"""The rclpy examples (examples/rclpy/) against the live monitor and its --json output.

test-ros.sh runs this beside `bearing_monitor --json` + bearing_sim. Checks:
  - print_diagnostics.py --count 2 prints FaultSeverity lines and /diagnostics lines of the
    monitor, exits 0, and the stamp, fault, confidence and rpm of each printed report are
    those of the monitor's JSON line with that stamp;
  - print_diagnostics.py without --count stops cleanly on SIGINT (Ctrl-C): exit 0, no
    traceback;
  - plot_spectrum.py writes a non-empty PNG whose embedded record of what was drawn (the
    `bearing_monitor` text chunk) names the lines and frequencies of the monitor's JSON
    spectrum summary for that stamp, with the bearing, rpm, fault and confidence of its
    JSON report; --help of both exits 0.
Prints one line per check and 'N passed, N failed'; exit 1 when any failed.
"""

import argparse
import json
import os
import re
import select
import signal
import subprocess
import sys
import time

from PIL import Image
from checklist import Checklist  # tests/python/checklist.py

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "..", "examples", "rclpy")


def read_json(path):
    severities, spectra = {}, {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("{"):
                obj = json.loads(line)
                if "condition_trend" in obj:
                    continue  # trend points: checked by monitor_json_interop.py
                if "spectrum_summary" in obj:
                    s = obj["spectrum_summary"]
                    st = s["header"]["stamp"]
                    spectra[(f"{st['sec']}.{st['nanosec']:09d}", s["kind"])] = s
                else:
                    st = obj["header"]["stamp"]
                    severities[f"{st['sec']}.{st['nanosec']:09d}"] = obj
    return severities, spectra


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ns", default="/json")
    ap.add_argument("--json-file", required=True)
    ap.add_argument("--png", required=True, help="where the plotter writes")
    ap.add_argument("--timeout", type=float, default=30.0)
    args = ap.parse_args()
    check = Checklist()

    py = sys.executable
    printer = [py, os.path.join(EXAMPLES, "print_diagnostics.py"), "--ns", args.ns]
    plotter = [py, os.path.join(EXAMPLES, "plot_spectrum.py"), "--ns", args.ns]

    for name, cmd in (("print_diagnostics", printer), ("plot_spectrum", plotter)):
        h = subprocess.run(cmd + ["--help"], capture_output=True, text=True, timeout=60)
        check(f"{name}.py --help exits 0", h.returncode == 0 and "--ns" in h.stdout, h.stderr[-200:])

    run = subprocess.run(printer + ["--count", "2", "--timeout", str(args.timeout)],
                         capture_output=True, text=True, timeout=args.timeout + 30)
    out = run.stdout.splitlines()
    sev_lines = [ln for ln in out if ln.startswith("fault_severity ")]
    diag_lines = [ln for ln in out if ln.startswith("diagnostics ")]
    check("printer exits 0 after --count 2", run.returncode == 0, run.stderr[-300:])
    check("printer prints FaultSeverity lines", len(sev_lines) >= 2, sev_lines[:1])
    check("printer prints /diagnostics lines of the monitor",
          diag_lines and all(f"bearing_monitor: {args.ns}/" in ln and "bearing=SKF-6205" in ln and "fault=" in ln for ln in diag_lines), diag_lines[:1])
    severities, spectra = read_json(args.json_file)
    wrong = []
    for ln in sev_lines:
        f = dict(kv.split("=", 1) for kv in ln.split()[1:] if "=" in kv)
        js = severities.get(f.get("stamp"))
        want = js and {"fault": js["fault"], "confidence": f"{js['confidence']:.3f}",
                       "rpm": f"{js['shaft_rpm']:.1f}", "bearing": js["bearing_id"]}
        if not js or any(f.get(k) != v for k, v in want.items()):
            wrong.append((ln[:120], want))
    check("printed reports are the monitor's JSON reports of their stamps", sev_lines and not wrong, wrong[:1])

    # Ctrl-C once it runs (its "listening on" line; on a busy machine its imports alone
    # can take longer than a fixed wait), and a second later, with reports flowing
    proc = subprocess.Popen(printer, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    se_head = ""
    deadline = time.monotonic() + 30.0
    while proc.poll() is None and select.select([proc.stderr], [], [], max(0.0, deadline - time.monotonic()))[0]:
        line = proc.stderr.readline()
        se_head += line
        if not line or line.startswith("listening on"):
            break
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    try:
        so, se = proc.communicate(timeout=15)
        se = se_head + se
        rc = proc.returncode
    except subprocess.TimeoutExpired:
        proc.kill()
        so, se = proc.communicate()
        rc = "hung"
    check("printer stops cleanly on Ctrl-C (exit 0, no traceback)", rc == 0 and "Traceback" not in se,
          f"rc={rc} printed {so.count(chr(10))} lines; {se[-200:]}")

    if os.path.exists(args.png):
        os.remove(args.png)
    run = subprocess.run(plotter + ["--out", args.png, "--timeout", str(args.timeout)],
                         capture_output=True, text=True, timeout=args.timeout + 60)
    check("plotter exits 0", run.returncode == 0, (run.stdout + run.stderr)[-300:])
    size = os.path.getsize(args.png) if os.path.exists(args.png) else 0
    check("plotter wrote a non-empty PNG", size > 10_000, f"{size} bytes")
    if size:
        img = Image.open(args.png)
        meta = json.loads(img.text.get("bearing_monitor", "{}"))
        check("PNG is a plot of a few hundred pixels or more", img.size[0] >= 800 and img.size[1] >= 600, img.size)
        severities, spectra = read_json(args.json_file)
        stamp = meta.get("stamp")
        summary = spectra.get((stamp, 1))
        rep = severities.get(stamp)
        drawn = [(ln["name"], ln["hz"]) for ln in meta.get("lines", [])]
        check("PNG names the stamp of a monitor report", summary is not None and rep is not None, stamp)
        if summary and rep:
            want = list(zip(summary["line_names"], summary["line_hz"]))
            check("marked lines of the PNG are the message's (names and Hz)", drawn == want and len(want) >= 5,
                  f"{drawn[:3]} vs {want[:3]}")
            bpfi = dict(drawn).get("BPFI")
            check("the PNG's BPFI line is the report's bpfi_hz", bpfi == rep["bpfi_hz"], f"{bpfi} vs {rep['bpfi_hz']}")
            title = {"bearing": rep["bearing_id"], "rpm": rep["shaft_rpm"], "fault": rep["fault"],
                     "confidence": rep["confidence"]}
            check("PNG title values are the report's (bearing, rpm, fault, confidence)",
                  all(meta.get(k) == v for k, v in title.items()), {k: meta.get(k) for k in title})
            check("PNG bins are the spectra's", meta.get("envelope_bins") == summary["bins"]
                  and meta.get("raw_bins") == spectra.get((stamp, 0), {}).get("bins"),
                  (meta.get("raw_bins"), meta.get("envelope_bins")))
        printed = re.findall(r"wrote .*", run.stdout)
        print(f"     {printed[0] if printed else ''}", flush=True)

    return check.summary("examples_interop")


if __name__ == "__main__":
    sys.exit(main())

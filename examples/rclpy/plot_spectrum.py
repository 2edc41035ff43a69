#!/usr/bin/env python3
"""Plots the bearing monitor's latest diagnostic spectra, with the expected lines, to a PNG.

A plain rclpy node (ROS 2 Jazzy): subscribes to the `bearing_monitor` node's `spectrum`
(bearing_monitor_msgs/DiagnosticSpectrum) and `fault_severity` (FaultSeverity), waits for
a RAW and an ENVELOPE spectrum of the same analysis window (same header.stamp, plus the
FaultSeverity of that window when it arrives) and writes one PNG (matplotlib, Agg): the raw
spectrum on top, the envelope spectrum below, every marked line (FR, BPFI, 2xBPFI, BPFO, ...
as the message names them) drawn and named, the diagnosed family's lines in red, and a title
with bearing, shaft speed, fault and confidence.

The PNG carries what was drawn as a text chunk `bearing_monitor` (JSON: stamp, bearing,
rpm, fault, confidence, lines [{name, hz}]), so a script can check it. With --every the
plotter keeps running and rewrites the PNG for each new window (a live view); Ctrl-C stops.

    python3 examples/rclpy/plot_spectrum.py --ns /line1 --out spectrum.png
"""

import argparse
import json
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rclpy  # noqa: E402
from rclpy.executors import ExternalShutdownException  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402

from bearing_monitor_msgs.msg import DiagnosticSpectrum, FaultSeverity  # noqa: E402

# The monitor's output profile (src/ros/qos.rs: reliable(10)).
MONITOR_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=10,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)

# Fault family -> the name of its line in the spectrum messages.
FAMILY_LINE = {"inner_race": "BPFI", "outer_race": "BPFO", "ball": "BSF", "cage": "FTF"}


def stamp_key(header):
    return (header.stamp.sec, header.stamp.nanosec)


def line_family(name):
    """'2xBPFI' -> 'BPFI', 'FR' -> 'FR'."""
    return name.split("x", 1)[1] if "x" in name and name.split("x", 1)[0].isdigit() else name


def plot(raw, env, severity, out_path):
    """Writes the PNG of the raw and envelope spectra; returns the metadata written."""
    fault = severity.fault if severity else "unknown"
    diagnosed = FAMILY_LINE.get(fault)
    lines = [{"name": n, "hz": float(h)} for n, h in zip(env.line_names, env.line_hz)]
    fig, axes = plt.subplots(2, 1, figsize=(11, 7.5), constrained_layout=True)
    for ax, spec, title in ((axes[0], raw, "raw acceleration spectrum"),
                            (axes[1], env, "envelope spectrum")):
        mags = np.asarray(spec.magnitudes, dtype=float)
        freqs = spec.start_hz + spec.step_hz * np.arange(mags.size)
        if spec is env:
            top = max([ln["hz"] for ln in lines] + [0.0]) * 1.25
            keep = freqs <= max(top, 10 * spec.step_hz)
            freqs, mags = freqs[keep], mags[keep]
        ax.plot(freqs, mags, lw=0.8, color="tab:blue")
        ax.set_xlim(freqs[0] if freqs.size else 0.0, freqs[-1] if freqs.size else 1.0)
        ymax = float(mags.max()) if mags.size else 1.0
        ax.set_ylim(0.0, ymax * 1.25 if ymax > 0 else 1.0)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("amplitude [m/s²]")
        ax.set_title(f"{title} ({mags.size} bins, {spec.step_hz:.3g} Hz/bin)", fontsize=10)
        ax.grid(alpha=0.3)
        span = (freqs[-1] - freqs[0]) if freqs.size > 1 else 1.0
        shown = [ln for ln in sorted(lines, key=lambda ln: ln["hz"])
                 if not (spec is raw and ln["hz"] < 0.02 * span)]  # low lines pile up on the raw axis
        level, prev_hz = 0, None
        for ln in shown:
            # stagger the labels of lines closer than 6 % of the axis
            level = level + 1 if prev_hz is not None and ln["hz"] - prev_hz < 0.06 * span else 0
            prev_hz = ln["hz"]
            mine = diagnosed is not None and line_family(ln["name"]) == diagnosed
            color = "tab:red" if mine else "0.55"
            ax.axvline(ln["hz"], color=color, ls="--", lw=1.1 if mine else 0.7)
            ax.text(ln["hz"], ymax * (1.2 - 0.09 * (level % 5)), f" {ln['name']}\n {ln['hz']:.1f} Hz",
                    color=color, fontsize=7, va="top", ha="left")
    rpm = severity.shaft_rpm if severity else float("nan")
    conf = severity.confidence if severity else float("nan")
    bearing = severity.bearing_id if severity else "?"
    stamp = f"{env.header.stamp.sec}.{env.header.stamp.nanosec:09d}"
    fig.suptitle(f"bearing {bearing} at {rpm:.1f} rpm: fault {fault}, confidence {conf:.2f}"
                 f"   (frame {env.header.frame_id}, stamp {stamp} s)", fontsize=12)
    meta = {"stamp": stamp, "bearing": bearing, "rpm": rpm, "fault": fault, "confidence": conf,
            "frame_id": env.header.frame_id, "lines": lines,
            "raw_bins": len(raw.magnitudes), "envelope_bins": len(env.magnitudes)}
    fig.savefig(out_path, dpi=110, metadata={"bearing_monitor": json.dumps(meta)})
    plt.close(fig)
    return meta


class SpectrumPlotter(Node):
    """Collects spectra and severities by header stamp and plots complete windows."""

    def __init__(self, args):
        super().__init__("bearing_spectrum_plotter")
        self.args = args
        self.spectra = {}  # stamp -> {kind: msg}
        self.severities = {}  # stamp -> msg
        self.plotted = 0
        ns = args.ns.rstrip("/")
        self.create_subscription(DiagnosticSpectrum, f"{ns}/{args.spectrum_topic}", self.on_spectrum, MONITOR_QOS)
        self.create_subscription(FaultSeverity, f"{ns}/{args.severity_topic}", self.on_severity, MONITOR_QOS)

    def on_spectrum(self, m):
        self.spectra.setdefault(stamp_key(m.header), {})[m.kind] = m
        self._trim()

    def on_severity(self, m):
        self.severities[stamp_key(m.header)] = m
        self._trim()

    def _trim(self):
        for d in (self.spectra, self.severities):
            for k in sorted(d)[:-8]:
                del d[k]

    def ready_window(self):
        """The newest stamp with raw, envelope and its FaultSeverity."""
        for k in sorted(self.spectra, reverse=True):
            kinds = self.spectra[k]
            if DiagnosticSpectrum.RAW in kinds and DiagnosticSpectrum.ENVELOPE in kinds and k in self.severities:
                return k
        return None

    def plot_ready(self):
        k = self.ready_window()
        if k is None:
            return False
        kinds = self.spectra.pop(k)
        meta = plot(kinds[DiagnosticSpectrum.RAW], kinds[DiagnosticSpectrum.ENVELOPE],
                    self.severities.get(k), self.args.out)
        for old in [s for s in self.spectra if s < k]:
            del self.spectra[old]
        self.plotted += 1
        print(f"wrote {self.args.out}: stamp={meta['stamp']} fault={meta['fault']} "
              f"confidence={meta['confidence']:.3f} lines="
              + ",".join(f"{ln['name']}@{ln['hz']:.3f}" for ln in meta["lines"]), flush=True)
        return True


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ns", default="/", help="namespace of the monitor node (its -r __ns:=), default /")
    ap.add_argument("--spectrum-topic", default="spectrum", help="DiagnosticSpectrum topic under --ns (default spectrum)")
    ap.add_argument("--severity-topic", default="fault_severity",
                    help="FaultSeverity topic under --ns (default fault_severity)")
    ap.add_argument("--out", default="spectrum.png", help="PNG to write (default spectrum.png)")
    ap.add_argument("--every", action="store_true",
                    help="keep running and rewrite the PNG for every new window (until Ctrl-C)")
    ap.add_argument("--timeout", type=float, default=30.0,
                    help="give up after this many seconds without a complete window (exit 1; 0 = never)")
    return ap.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    rclpy.init()
    node = SpectrumPlotter(args)
    status = 0
    last = time.monotonic()
    try:
        while rclpy.ok():
            rclpy.spin_once(node, timeout_sec=0.1)
            if node.plot_ready():
                last = time.monotonic()
                if not args.every:
                    break
            elif args.timeout > 0 and time.monotonic() - last > args.timeout:
                print(f"timeout: no complete window (raw + envelope + fault_severity) in {args.timeout} s",
                      file=sys.stderr)
                status = 1
                break
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return status


if __name__ == "__main__":
    sys.exit(main())

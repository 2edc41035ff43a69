"""rosbag2 interop with the `rosbags` library (no DDS):

1. rosbags writes a bag from CWRU 209 (scipy.io.loadmat, DE channel, unit "g", our types
   registered from msg/*.msg); `bearing replay --json` on it must name inner_race;
2. `bearing bag write` of CWRU 105; rosbags reads it back (types from the bag's own
   definitions) and the samples equal scipy's, narrowed to float32, exactly;
3. `bearing replay --record` writes an output bag that rosbags reads back.

Usage: python bag_interop.py BEARING_EXE DATA_DIR WORK_DIR   (exit 0 when all pass)
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import scipy.io
from rosbags.highlevel import AnyReader
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

ROOT = Path(__file__).resolve().parents[2]
INFINITE = QosTime(9223372036, 854775807)
SENSOR_DATA = Qos(QosHistory.KEEP_LAST, 5, QosReliability.BEST_EFFORT, QosDurability.VOLATILE,
                  INFINITE, INFINITE, QosLiveliness.AUTOMATIC, INFINITE, False)
FAILURES = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        FAILURES.append(what)


def typestore_with_ours():
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for f in sorted((ROOT / "msg").glob("*.msg")):
        types.update(get_types_from_msg(f.read_text(), f"bearing_monitor_msgs/msg/{f.stem}"))
    store.register(types)
    return store


def cwru(path):
    mat = scipy.io.loadmat(path)
    de = next(k for k in mat if k.endswith("_DE_time"))
    rpm_keys = [k for k in mat if k.endswith("RPM")]
    rpm = float(np.ravel(mat[rpm_keys[0]])[0]) if rpm_keys else 1797.0
    return np.ravel(mat[de]).astype(np.float64), rpm


def write_with_rosbags(out, samples, rpm, fs=12000.0, batch=1024, t0_ns=1_700_000_000_000_000_000):
    store = typestore_with_ours()
    VB = store.types["bearing_monitor_msgs/msg/VibrationBatch"]
    SS = store.types["bearing_monitor_msgs/msg/ShaftSpeed"]
    Header = store.types["std_msgs/msg/Header"]
    Time = store.types["builtin_interfaces/msg/Time"]

    def header(ns, frame):
        return Header(stamp=Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), frame_id=frame)

    with Writer(out, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        vib = w.add_connection("/vibration", VB.__msgtype__, typestore=store, offered_qos_profiles=[SENSOR_DATA])
        spd = w.add_connection("/shaft_speed", SS.__msgtype__, typestore=store, offered_qos_profiles=[SENSOR_DATA])
        speed_ns = t0_ns
        for k in range(0, len(samples), batch):
            ns = t0_ns + round(k / fs * 1e9)
            while speed_ns <= ns:
                msg = SS(header=header(speed_ns, "shaft"), rpm=rpm)
                w.write(spd, speed_ns, store.serialize_cdr(msg, SS.__msgtype__))
                speed_ns += 100_000_000
            block = samples[k:k + batch].astype(np.float32)
            msg = VB(header=header(ns, "DE"), sample_rate=fs, unit="g", samples=block)
            w.write(vib, ns, store.serialize_cdr(msg, VB.__msgtype__))


def replay(bearing, bag, *extra):
    run = subprocess.run([bearing, "replay", str(bag), "--json", *extra],
                         capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        print(run.stderr, file=sys.stderr)
    return run.returncode, [json.loads(l) for l in run.stdout.splitlines() if l.startswith("{")]


def main():
    bearing, data, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])

    # 1. rosbags -> bearing replay
    samples, rpm = cwru(data / "cwru/12k_Drive_End_IR021_0_209.mat")
    b209 = work / "rosbags_209"
    write_with_rosbags(b209, samples, rpm)
    code, reports = replay(bearing, b209, "--params-file", str(ROOT / "params/monitor.yaml"))
    faults = [r["fault"] for r in reports]
    inner = faults.count("inner_race")
    print(f"209 via rosbags: {len(faults)} reports, {inner} inner_race, rpm {rpm}")
    check(code == 0 and len(faults) >= 10, "bearing replay reads the rosbags bag of 209")
    check(inner >= 0.8 * len(faults), f"replay of 209 says inner_race ({inner}/{len(faults)})")
    check(all(r["header"]["frame_id"] == "DE" for r in reports), "reports keep the frame_id")

    # 2. bearing bag write -> rosbags
    b105 = work / "ours_105"
    run = subprocess.run([bearing, "bag", "write", "--recording", str(data / "cwru/12k_Drive_End_IR007_0_105.mat"),
                          "--bearing", "SKF-6205", "--channel", "DE", "--out", str(b105), "--batch", "1000",
                          "--start-s", "1700000000"], capture_output=True, text=True, timeout=300)
    check(run.returncode == 0, "bearing bag write of 105: " + run.stderr.strip()[-200:])
    want, rpm105 = cwru(data / "cwru/12k_Drive_End_IR007_0_105.mat")
    got, units, rates, stamps, logtimes, speeds, qos = [], set(), set(), [], [], [], []
    with AnyReader([b105], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for c in reader.connections:
            qos.append((c.topic, c.msgtype, c.ext.offered_qos_profiles))
        for conn, t, raw in reader.messages():
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == "/vibration":
                got.append(np.asarray(msg.samples))
                units.add(msg.unit)
                rates.add(msg.sample_rate)
                stamps.append(msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec)
                logtimes.append(t)
            elif conn.topic == "/shaft_speed":
                speeds.append(msg.rpm)
    got = np.concatenate(got) if got else np.zeros(0, np.float32)
    check(got.dtype == np.float32 and got.shape == want.shape, f"105: {got.size} samples of {want.size}")
    check(got.shape == want.shape and np.array_equal(got, want.astype(np.float32)),
          "105: rosbags reads the samples scipy reads (as float32), identical")
    check(units == {"g"} and rates == {12000.0}, f"105: unit {units}, rate {rates}")
    check(stamps == logtimes and all(b > a for a, b in zip(stamps, stamps[1:])),
          "105: log time = header stamp, increasing")
    check(bool(speeds) and all(abs(s - rpm105) < 1e-9 for s in speeds), f"105: shaft speed {rpm105} r/min")
    vib_qos = [q for (topic, _, q) in qos if topic == "/vibration"]
    check(bool(vib_qos) and vib_qos[0] and vib_qos[0][0].reliability == QosReliability.BEST_EFFORT
          and vib_qos[0][0].depth == 5, f"105: offered QoS read by rosbags {vib_qos}")

    # 3. bearing replay --record -> rosbags
    out = work / "outputs_105"
    code, reports = replay(bearing, b105, "--record", str(out))
    check(code == 0 and reports, "bearing replay --record of 105")
    counts = {}
    severities = []
    with AnyReader([out], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for conn, _, raw in reader.messages():
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
            if conn.topic == "/fault_severity":
                severities.append(reader.deserialize(raw, conn.msgtype))
    check(counts.get("/fault_severity") == len(reports), f"recorded reports {counts}")
    check(counts.get("/spectrum", 0) >= len(reports) and counts.get("/diagnostics", 0) >= 1,
          f"recorded spectra and /diagnostics {counts}")
    check([s.fault for s in severities] == [r["fault"] for r in reports]
          and [s.confidence for s in severities] == [r["confidence"] for r in reports],
          "the recorded FaultSeverity equal the --json lines")

    print("bag interop: " + ("all passed" if not FAILURES else f"{len(FAILURES)} FAILED"))
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())

"""Checks the ROS 2 launch files without a ROS install: they parse (Python ast, XML), and
every executable and parameter file they name is a cargo binary of Cargo.toml or a file
that exists. Exit 0 when all checks pass.

    python3 tests/python/check_launch_files.py
"""

import ast
import os
import re
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def cargo_bins():
    text = open(os.path.join(ROOT, "Cargo.toml"), encoding="utf-8").read()
    return set(re.findall(r'\[\[bin\]\]\s*name\s*=\s*"([^"]+)"', text))


def opt_out_variable():
    """The variable the nodes' refusal checks (src/ros/node.rs NO_NETNS_ENV)."""
    text = open(os.path.join(ROOT, "src", "ros", "node.rs"), encoding="utf-8").read()
    found = re.search(r'NO_NETNS_ENV: &str = "([^"]+)"', text)
    return found.group(1) if found else "NO_NETNS_ENV not found in src/ros/node.rs"


def launch_py_envs(tree):
    """The additional_env of every ExecuteProcess, resolved through module-level dicts."""
    names = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Dict):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    names[target.id] = node.value
    envs = []
    for call in ast.walk(tree):
        if isinstance(call, ast.Call) and getattr(call.func, "id", "") == "ExecuteProcess":
            env = next((k.value for k in call.keywords if k.arg == "additional_env"), None)
            if isinstance(env, ast.Name):
                env = names.get(env.id)
            envs.append(ast.literal_eval(env) if isinstance(env, ast.Dict) else {})
    return envs


def main():
    failures = []
    bins = cargo_bins()
    opt_out = opt_out_variable()
    py_path = os.path.join(ROOT, "launch-scripts", "bearing_monitor.launch.py")
    tree = ast.parse(open(py_path, encoding="utf-8").read(), py_path)
    funcs = [n.name for n in ast.walk(tree) if isinstance(n, ast.FunctionDef)]
    if "generate_launch_description" not in funcs:
        failures.append("launch.py: no generate_launch_description()")
    strings = {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant) and isinstance(n.value, str)}
    for exe in ("bearing_sim", "bearing_monitor"):
        if exe not in strings or exe not in bins:
            failures.append(f"launch.py: executable {exe} not named or not a cargo bin")
    for params in ("sim.yaml", "monitor.yaml"):
        if params not in strings or not os.path.isfile(os.path.join(ROOT, "params", params)):
            failures.append(f"launch.py: params/{params} not named or missing")

    envs = launch_py_envs(tree)
    if len(envs) != 2 or any(e.get(opt_out) != "1" for e in envs):
        failures.append(f"launch.py: not every ExecuteProcess sets {opt_out}=1: {envs}")

    xml_path = os.path.join(ROOT, "launch-scripts", "bearing_monitor.launch.xml")
    root = ET.parse(xml_path).getroot()
    if root.tag != "launch":
        failures.append("launch.xml: root element is not <launch>")
    for e in root.iter("executable"):
        env = {v.get("name"): v.get("value") for v in e.iter("env")}
        if env.get(opt_out) != "1":
            failures.append(f"launch.xml: {e.get('cmd', '')[:40]}...: no <env name=\"{opt_out}\" value=\"1\"/>")
    cmds = [e.get("cmd", "") for e in root.iter("executable")]
    if len(cmds) != 2:
        failures.append(f"launch.xml: expected 2 executables, got {len(cmds)}")
    for cmd in cmds:
        words = cmd.split()
        exe = os.path.basename(words[0]) if words else ""
        if exe not in bins:
            failures.append(f"launch.xml: {exe!r} is not a cargo bin")
        if "--ros-args" not in words:
            failures.append(f"launch.xml: {exe}: no --ros-args")
        for i, w in enumerate(words):
            if w == "--params-file" and not os.path.isfile(os.path.join(ROOT, words[i + 1])):
                failures.append(f"launch.xml: {words[i + 1]} does not exist")
    for f in failures:
        print("FAIL", f)
    print(f"launch files: {'ok' if not failures else str(len(failures)) + ' failures'}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

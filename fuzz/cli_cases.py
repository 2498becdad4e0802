#!/usr/bin/env python3
"""Hostile command lines and files for the examples: each must end within
its time limit, print no panic, exit with the status expected (2 for bad
input), and create no output folder when its input is refused.

    cargo build --release --examples
    python3 fuzz/cli_cases.py
"""
import json
import os
import random
import subprocess
import sys
import tempfile
import time

PAPER = "target/release/examples/paper_reconfiguration"
ASSESS = "target/release/examples/assess"
ISLANDS = "target/release/examples/islands"
U64 = str(2**64 - 1)
work = tempfile.mkdtemp()


def file(name, text):
    path = os.path.join(work, name)
    with open(path, "wb") as f:
        f.write(text if isinstance(text, bytes) else text.encode())
    return path


fifo = os.path.join(work, "pipe.toml")
os.mkfifo(fifo)
os.symlink("/dev/zero", os.path.join(work, "zero.toml"))
SMALL = ["--preset", "tuned", "--iterations", "2", "--population", "8", "--algorithms", "PSO"]
UAVS = "centre = 1\n[[uav]]\nposition_km = [0, 0, 1]\nslot_km = [0, 0, 0]\n[[uav]]\nposition_km = {}\nslot_km = [-10, 10, 0]\n"
cases = [
    # (command, expected exit status)
    ([PAPER, "--iterations", "4611686018427387904", "--population", "4"], 2),
    ([PAPER, "--iterations", U64], 2),
    ([PAPER, "--population", "1000000000000"], 2),
    ([PAPER, "--population", "0"], 2),
    ([PAPER, "--seeds", "10000000000000"], 2),
    ([PAPER, "--seed", U64, "--seeds", "2"], 2),
    ([PAPER, "--seeds", "0"], 2),
    ([PAPER, "--preset", "fast"], 2),
    ([PAPER, "--ranking", "deb"], 2),
    ([PAPER, "--local", "bfgs"], 2),
    ([PAPER, "--local-share", "1.5"], 2),
    ([PAPER, "--local-share", "NaN"], 2),
    ([PAPER, "--algorithms", "SA"], 2),
    ([PAPER, "--algorithms", ""], 2),
    ([PAPER, "--checkpoint-every", "0"], 2),
    ([PAPER, "--iterations", "-1"], 2),
    ([PAPER, "--scenario", "/nonexistent.toml"], 2),
    ([PAPER, "--scenario", work], 2),
    ([PAPER, "--scenario", fifo], 2),
    ([PAPER, "--scenario", os.path.join(work, "zero.toml")], 2),
    ([PAPER, "--scenario", file("big.toml", "#" * (17 << 20))], 2),
    ([PAPER, "--scenario", file("bin.toml", b"\xff\xfe")], 2),
    ([PAPER, "--scenario", file("s1.toml", "substeps = 100000\n")], 2),
    ([PAPER, "--scenario", file("s2.toml", "intervals = 4611686018427387904\n")], 2),
    ([PAPER, "--scenario", file("s3.toml", "intervals = 1000\nsubsteps = 1000\n")], 2),
    ([PAPER, "--scenario", file("s4.toml", "centre = 0\n")], 2),
    ([PAPER, "--scenario", file("s5.toml", "[aircraft]\nmass_kg = nan\n")], 2),
    ([PAPER, "--scenario", file("s6.toml", "safety_distanc_km = 5\n")], 2),
    ([PAPER, "--scenario", file("s7.toml", "[[uav]]\nposition_km = [0, 0, 1]\nslot_km = [0, 0, 0]\n")], 2),
    ([PAPER, "--scenario", file("s8.toml", "interval_length_s = [5, 1]\n")], 2),
    ([PAPER, "--scenario", file("s9.toml", "slot_frame = \"body\"\n")], 2),
    ([PAPER, "--scenario", file("s10.toml", "name = [\n")], 2),
    ([PAPER, *SMALL, "--scenario", file("ok.toml", "intervals = 3\nsubsteps = 4\n")], 0),
    ([PAPER, *SMALL], 0),
    ([PAPER, *SMALL, "--seeds", "2"], 0),
    ([ASSESS], 2),
    ([ASSESS, "/nonexistent.json"], 2),
    ([ASSESS, fifo], 2),
    ([ASSESS, os.path.join(work, "zero.toml")], 2),
    ([ASSESS, file("a1.json", "[1, 2, 3]")], 2),
    ([ASSESS, file("a2.json", "[" + ",".join(["1e999"] * 151) + "]")], 2),
    ([ASSESS, file("a3.json", "{\"decision\": 5}")], 2),
    ([ASSESS, file("a4.json", "{")], 2),
    ([ASSESS, file("a5.json", "[" + ",".join(["0"] * 151) + "]")], 2),
    ([ASSESS, file("a6.json", "[" + ",".join(["0"] * 150) + ",-5]")], 2),
    # Flags that do not go together, and resumes of nothing.
    ([PAPER, *SMALL, "--seeds", "2", "--checkpoint-every", "1"], 2),
    ([PAPER, *SMALL, "--seeds", "2", "--resume"], 2),
    ([PAPER, *SMALL, "--resume"], 2),
    ([PAPER, *SMALL, "--resume"], 2, "dangling"),
    ([PAPER, *SMALL, "--resume"], 2, "folder"),
    # Arrays of the wrong length or type, and values too far to simulate.
    ([PAPER, "--scenario", file("t1.toml", UAVS.format("[-12, 10, 2, 999]"))], 2),
    ([PAPER, "--scenario", file("t2.toml", UAVS.format('[-12, "10", 2]'))], 2),
    ([PAPER, "--scenario", file("t3.toml", UAVS.format("[1e305, 10, 2]"))], 2),
    ([PAPER, "--scenario", file("t4.toml", "interval_length_s = [1, 2, 3]\n")], 2),
    ([PAPER, "--scenario", file("t5.toml", "communication_distance_km = 1e300\n")], 2),
    ([PAPER, "--scenario", file("t6.toml", "[aircraft]\nspeed_mps = [100, 350, 400]\n")], 2),
    # A planted manifest that lists a file through a link and a folder.
    ([PAPER, *SMALL], 0, "planted"),
    # Sizes refused before anything is built.
    ([ISLANDS, "--islands", "4294967296"], 2),
    ([ISLANDS, "--islands", "0"], 2),
]
# In-bounds random decisions: assessed (0 or 1), never refused as malformed.
random.seed(29)
W = 0.5 * 5000 * 9.80665
for k in range(20):
    x = []
    for _ in range(5 * 10):
        x += [random.uniform(0, W), random.uniform(0, 3), random.uniform(-1.047, 1.047)]
    x.append(random.uniform(1, 60))
    cases.append(([ASSESS, file(f"r{k}.json", json.dumps(x))], (0, 1)))


def prepare(out, setup):
    """Leaves `out` as a case needs it before the command runs."""
    if setup == "dangling":
        os.makedirs(os.path.join(out, "pso"))
        os.symlink("/nonexistent", os.path.join(out, "pso", "checkpoint.bin"))
    elif setup == "folder":
        os.makedirs(os.path.join(out, "pso", "checkpoint.bin"))
    elif setup == "planted":
        os.makedirs(os.path.join(out, "sub"))
        os.makedirs(os.path.join(work, "elsewhere"), exist_ok=True)
        with open(os.path.join(work, "elsewhere", "precious.txt"), "w") as f:
            f.write("mine")
        os.symlink(os.path.join(work, "elsewhere"), os.path.join(out, "lnk"))
        with open(os.path.join(out, "manifest.json"), "w") as f:
            json.dump({"complete": True, "files": [
                {"name": "lnk/precious.txt", "bytes": 4, "fnv1a": ""},
                {"name": "sub", "bytes": 0, "fnv1a": ""},
                {"name": "a\u0000b", "bytes": 0, "fnv1a": ""}]}, f)


def planted_survived():
    return open(os.path.join(work, "elsewhere", "precious.txt")).read() == "mine"

failures = []
for command, expected, *setup in cases:
    out = os.path.join(work, "out")
    if os.path.exists(out):
        subprocess.run(["rm", "-rf", out])
    setup = setup[0] if setup else None
    prepare(out, setup)
    writes = command[0] in (PAPER, ISLANDS)
    args = command + (["--out", out] if writes else [])
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=120, errors="replace")
    except subprocess.TimeoutExpired:
        failures.append((command, "hang"))
        continue
    problems = []
    allowed = expected if isinstance(expected, tuple) else (expected,)
    if r.returncode not in allowed:
        problems.append(f"exit {r.returncode}, expected {expected}")
    if "panicked" in r.stderr or r.returncode < 0 or r.returncode == 134:
        problems.append("panic or abort")
    if expected == 2 and writes and setup is None and os.path.exists(out):
        problems.append("--out created for refused input")
    if expected == 2 and not r.stderr.strip():
        problems.append("no message")
    if setup == "planted" and not planted_survived():
        problems.append("a file outside --out was removed")
    if problems:
        failures.append((command, "; ".join(problems) + ": " + r.stderr.strip()[-200:]))

# Two runs into one folder: the second is refused while the first runs.
out = os.path.join(work, "busy")
first = subprocess.Popen([PAPER, "--preset", "paper", "--out", out],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
for _ in range(100):
    if os.path.exists(os.path.join(out, ".hpsoga.lock")):
        break
    time.sleep(0.05)
time.sleep(0.3)
r = subprocess.run([PAPER, *SMALL, "--out", out], capture_output=True, text=True, timeout=120)
first.kill()
first.wait()
cases.append(("two runs", 2))
if r.returncode != 2 or "in use by process" not in r.stderr:
    failures.append((["second run into a busy folder"], f"exit {r.returncode}: {r.stderr[-200:]}"))
print(f"{len(cases)} cases, {len(failures)} failures")
for command, why in failures:
    print(" ", [c[-40:] for c in command[1:]], why)
sys.exit(1 if failures else 0)

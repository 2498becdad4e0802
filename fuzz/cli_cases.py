#!/usr/bin/env python3
"""Hostile command lines and files for the examples: each must end within
its time limit, print no panic, exit with the status expected (2 for bad
input), and create no output folder when its input is refused.

    cargo build --release --examples
    python3 fuzz/cli_cases.py
"""
import os
import subprocess
import sys
import tempfile

PAPER = "target/release/examples/paper_reconfiguration"
ASSESS = "target/release/examples/assess"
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
]
failures = []
for command, expected in cases:
    out = os.path.join(work, "out")
    if os.path.exists(out):
        subprocess.run(["rm", "-rf", out])
    args = command + (["--out", out] if command[0] == PAPER else [])
    try:
        r = subprocess.run(args, capture_output=True, text=True, timeout=120, errors="replace")
    except subprocess.TimeoutExpired:
        failures.append((command, "hang"))
        continue
    problems = []
    if r.returncode != expected:
        problems.append(f"exit {r.returncode}, expected {expected}")
    if "panicked" in r.stderr or r.returncode < 0 or r.returncode == 134:
        problems.append("panic or abort")
    if expected == 2 and command[0] == PAPER and os.path.exists(out):
        problems.append("--out created for refused input")
    if expected == 2 and not r.stderr.strip():
        problems.append("no message")
    if problems:
        failures.append((command, "; ".join(problems) + ": " + r.stderr.strip()[-200:]))
print(f"{len(cases)} cases, {len(failures)} failures")
for command, why in failures:
    print(" ", [c[-40:] for c in command[1:]], why)
sys.exit(1 if failures else 0)

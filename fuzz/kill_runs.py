#!/usr/bin/env python3
"""Kills the paper example at random moments while it writes over an older
result set, and checks what each kill leaves behind.

    cargo build --release --example paper_reconfiguration
    python3 fuzz/kill_runs.py [RUNS]

After each kill the folder must either hold a manifest that says complete
and whose every file matches its recorded length and FNV-1a hash, or one
that says incomplete; every JSON file present must
parse (no torn file); a link planted in the folder must keep its target.
A run after the kills must leave no temporary file of theirs (result
files and checkpoints alike). Prints the counts; exits 1 if any kill
broke a rule.
"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

EXAMPLE = "target/release/examples/paper_reconfiguration"
FLAGS = ["--preset", "tuned", "--iterations", "15", "--population", "16", "--algorithms", "HPSOGA,PSO,GA",
         "--checkpoint-every", "1"]


def fnv1a(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return f"{h:016x}"


def inspect(out, victim):
    """(complete, torn files, link followed)"""
    torn = 0
    for root, _, files in os.walk(out):
        for f in files:
            p = os.path.join(root, f)
            if f.endswith(".json") and not os.path.islink(p):
                try:
                    json.load(open(p))
                except ValueError:
                    torn += 1
    followed = open(victim).read() != "precious"
    manifest = os.path.join(out, "manifest.json")
    if not os.path.exists(manifest):
        return False, torn, followed
    listed = json.load(open(manifest))
    if not listed["complete"]:
        return False, torn, followed
    for f in listed["files"]:
        p = os.path.join(out, f["name"])
        if os.path.islink(p):
            continue  # the link this script planted over an older set's file
        data = open(p, "rb").read()
        if len(data) != f["bytes"] or fnv1a(data) != f["fnv1a"]:
            return None, torn, followed  # a manifest that lies
    return True, torn, followed


def temporaries(out):
    """Files named as the crate's atomic writes name their temporaries."""
    return sum(
        1
        for _, _, files in os.walk(out)
        for f in files
        if f.startswith(".") and f.endswith(".tmp")
    )


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 50
    work = tempfile.mkdtemp()
    out = os.path.join(work, "results")
    victim = os.path.join(work, "victim.txt")
    base = [EXAMPLE, *FLAGS, "--out", out]
    start = time.time()
    subprocess.run(base + ["--seed", "1"], check=True, capture_output=True)
    whole = time.time() - start
    counts = {"complete": 0, "incomplete": 0, "lying manifest": 0, "torn": 0, "link followed": 0, "bad exit": 0}
    rng = random.Random(2013)
    for i in range(runs):
        with open(victim, "w") as f:
            f.write("precious")
        link = os.path.join(out, "hpsoga", "solution.json")
        if os.path.exists(link) or os.path.islink(link):
            os.remove(link)
        os.symlink(victim, link)
        child = subprocess.Popen(base + ["--seed", str(2 + i)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # Most kills fall near the end, where the files are written.
        time.sleep(rng.uniform(0.7, 1.05) * whole)
        killed = child.poll() is None
        if killed:
            child.send_signal(signal.SIGKILL)
        code = child.wait()
        if not killed and code != 0:
            counts["bad exit"] += 1
        complete, torn, followed = inspect(out, victim)
        key = {True: "complete", False: "incomplete", None: "lying manifest"}[complete]
        counts[key] += 1
        counts["torn"] += torn
        counts["link followed"] += int(followed)
    left = temporaries(out)
    subprocess.run(base + ["--seed", "1"], check=True, capture_output=True)
    counts["temporaries before the last run"] = left
    counts["temporaries after it"] = temporaries(out)
    shutil.rmtree(work)
    print(f"{runs} runs killed at random over an older set (a whole run: {whole:.1f} s): {counts}")
    bad = counts["lying manifest"] + counts["torn"] + counts["link followed"] + counts["bad exit"]
    bad += counts["temporaries after it"]
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Regenerates docs/tuning/: the ten thesis scenarios tuned at 1 kHz with one sample of delay,
with an ideal sensor and with a 200 Hz second-order sensor and noise (docs/tuning.md), and
prints the table of docs/tuning.md. Run from the repository's root after
`cargo build --release` (or with DEBURR=path/to/deburr):

    python3 docs/tuning/regenerate.py [sim1 sim5 ...]

Each tune's tuned file and tune.md are copied here as simN-ideal.* / simN-sensor.* (sim1's
figures too); the table's rows go to stdout. Uses only the standard library.
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DEBURR = os.environ.get("DEBURR", str(HERE.parent.parent / "target" / "release" / "deburr"))
BASE = ["--sample-rate", "1000", "--delay", "1"]
IMPLEMENTATIONS = {
    "ideal": ("ideal sensor", BASE),
    "sensor": (
        "200 Hz sensor + noise",
        BASE
        + ["--sensor-cutoff", "200", "--sensor-order", "2", "--force-noise", "0.5",
           "--velocity-noise", "1e-4"],
    ),
}
# The P/F scenarios with force integrators are tuned with the anti-windup bleed.
EXTRA = {name: ["--anti-windup", "0.1"] for name in ("sim6", "sim7", "sim8")}
KGF = 9.80665


def sig(x, n=4):
    if x is None or x != x:
        return "—"
    return f"{x:.{n}g}"


def worst_radius(candidate):
    for c in candidate["evaluation"]["constraints"]:
        if c["name"] == "stability":
            met = "met" if c["margin"] >= 0 else "not met"
            return c["value"], met
    return float("nan"), "—"


def tidy(text):
    """A rejection's reason as `name = value > limit` (its description dropped), numbers to 6
    significant digits, pipes escaped for the table."""
    m = re.match(r"^(\w+): .*? = (-?[\d.e+-]+ > -?[\d.e+-]+)(.*)$", text)
    if m:
        text = f"{m.group(1)} = {m.group(2)}{m.group(3)}"
    text = re.sub(r"-?\d+\.\d{7,}(e-?\d+)?", lambda m: f"{float(m.group(0)):.6g}", text)
    return text.replace(" ()", "").replace("|", "\\|")


def first_failure(rejected, closest):
    if rejected:
        return tidy(rejected[0][1] if isinstance(rejected[0], list) else str(rejected[0]))
    if closest:
        for c in closest["constraints"]:
            if c["margin"] < 0:
                return c["name"]
    return "—"


def row(name, label, d, seconds):
    start = d["start"]
    r0, met0 = worst_radius(start)
    s0 = start["simulated"]
    cells = [
        name,
        label,
        f"{sig(r0)} ({met0})",
        sig(s0["rms_e_n_m"] * 1e6),
        f"{sig(s0['mean_f_n_n'] / KGF, 3)} / {sig(s0['peak_f_n_n'] / KGF, 3)}",
    ]
    res = d.get("result")
    if res:
        r1, _ = worst_radius(res)
        s1 = res["simulated"]
        pred = res["evaluation"].get("prediction") or {}
        moved = sorted(
            zip(d["space"]["variables"], res["values"]),
            key=lambda vv: -abs(math.log(vv[1] / vv[0]["start"])),
        )[:3]
        cells += [
            f"{r1:.6f}",
            f"{sig(s1['rms_e_n_m'] * 1e6)} ({sig(pred.get('rms_e_n_m', float('nan')) * 1e6)})",
            f"{sig(s1['mean_f_n_n'] / KGF, 3)} / {sig(s1['peak_f_n_n'] / KGF, 3)}",
            ", ".join(f"{v['name']} ×{sig(x / v['start'], 3)}" for v, x in moved),
        ]
    else:
        cells += ["**none found**", "—", "—",
                  "rejected: " + first_failure(d.get("rejected"), d.get("closest"))]
    cells.append(f"{seconds:.0f}")
    return "| " + " | ".join(cells) + " |"


def main():
    names = sys.argv[1:] or [f"sim{k}" for k in range(1, 11)]
    for name in names:
        for key, (label, flags) in IMPLEMENTATIONS.items():
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp) / "out"
                t = time.monotonic()
                subprocess.run(
                    [str(DEBURR), "tune", name, *flags, *EXTRA.get(name, []), "--out", str(out)],
                    check=True,
                    stdout=subprocess.DEVNULL,
                )
                seconds = time.monotonic() - t
                d = json.loads((out / "tune.json").read_text())
                md = (out / "tune.md").read_text().replace(str(out), "DIR")
                if name == "sim1" and key == "ideal":
                    md = md.replace("(tune_e_n.svg)", "(sim1-ideal_e_n.svg)")
                    md = md.replace("(tune_f_n.svg)", "(sim1-ideal_f_n.svg)")
                elif "## Figures" in md:
                    # Only sim1's figures are kept here.
                    a = md.index("## Figures")
                    b = md.find("## ", a + 3)
                    md = md[:a] + (md[b:] if b >= 0 else "")
                (HERE / f"{name}-{key}.md").write_text(md)
                tuned = out / f"{name}-tuned.toml"
                target = HERE / f"{name}-{key}.toml"
                if tuned.exists():
                    target.write_text(tuned.read_text().replace(str(out), "DIR"))
                elif target.exists():
                    target.unlink()
                if name == "sim1" and key == "ideal":
                    for fig in ("e_n", "f_n"):
                        src = out / f"tune_{fig}.svg"
                        if src.exists():
                            shutil.copy(src, HERE / f"sim1-ideal_{fig}.svg")
                print(row(name, label, d, seconds), flush=True)


if __name__ == "__main__":
    main()

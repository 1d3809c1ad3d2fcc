"""Time to read and fit a 1,000,000-row rig recording at full precision (issue 13: <= 3 s, whole process).

Writes a temporary CSV of 1,000,000 rows at full float64 precision (``%.17g``: t [ms], x [mm], F [N],
about 55 MB, above the page's 50 MB upload limit; 4 Hz, b = 28.5 kg, c = 1200 N*s/m, f_c = 35 N,
noise), then times

1. ``read_recording`` and ``fit_least_squares`` in this process (best of ``--repeat``), and
2. the whole process ``python -m core fit big.csv --json`` (best of ``--repeat``): interpreter
   start-up, imports, reading, fitting, printing. This is the figure the issue asks for.

Wall time on a shared machine depends on the load, so the CPU time of the process (user + system) and
the load average are printed too. Prints the figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from core.fitting import device_force, fit_least_squares  # noqa: E402
from core.recording import read_recording  # noqa: E402

TRUTH = {"b": 28.5, "c": 1200.0, "f_c": 35.0, "F0": 12.0}


def write_recording(path: Path, n: int, seed: int = 1) -> None:
    """A sinusoidal recording of ``n`` rows at 10 kHz with known b, c, f_c, at full precision."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 10_000.0
    w = 2 * math.pi * 4.0
    amp = 0.123 / w
    arg = w * t
    x, v, a = amp * np.sin(arg), amp * w * np.cos(arg), -amp * w * w * np.sin(arg)
    force = device_force(x, v, a, **TRUTH)
    data = np.column_stack((t * 1e3, (x + 0.0143 + rng.normal(0, 1e-5, n)) * 1e3, force + rng.normal(0, 3.0, n)))
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header="t [ms],x [mm],F [N]", comments="")


def whole_process(path: Path) -> tuple[float, float, dict]:
    """Wall and CPU time [s] of ``python -m core fit path --json``, and its document."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "core", "fit", str(path), "--json"], capture_output=True,
                          text=True, cwd=ROOT, check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, json.loads(proc.stdout)


def main() -> None:
    """Print in-process and whole-process times of the best run."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "big.csv"
        write_recording(path, args.rows)
        size = path.stat().st_size
        best = (math.inf, math.inf)
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            rec = read_recording(path)
            t1 = time.perf_counter()
            result = fit_least_squares(rec)
            t2 = time.perf_counter()
            if t2 - t0 < sum(best):
                best = (t1 - t0, t2 - t1)
        runs = [whole_process(path) for _ in range(args.repeat)]
    wall, cpu, doc = min(runs, key=lambda r: r[0])
    print(f"rows: {rec.n_samples}  file: {size / 1e6:.1f} MB (full precision, %.17g)  "
          f"load average: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print(f"in process:    read {best[0]:.3f} s  fit {best[1]:.3f} s  total {sum(best):.3f} s")
    print(f"whole process: python -m core fit big.csv --json  {wall:.3f} s wall, {cpu:.3f} s CPU  (goal <= 3 s)")
    print(f"b = {result.inertance:.3f} kg (28.5)  c = {result.damping:.1f} N*s/m (1200)  "
          f"f_c = {result.friction:.2f} N (35)  paper m_i = {result.paper.inertance:.2f} kg; "
          f"CLI b = {doc['inertance_kg']:.3f} kg")


if __name__ == "__main__":
    main()

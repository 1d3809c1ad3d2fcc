"""Time to load and fit a 1,000,000-row rig recording (issue 5 asks for <= 2 s).

Writes a temporary CSV (t [ms], x [mm], F [N]; 4 Hz, b = 28.5 kg, c = 1200 N*s/m, f_c = 35 N, noise),
then times ``read_recording`` and ``fit_recording`` separately and together, best of ``--repeat``.
Prints the figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from core.fitting import fit_recording  # noqa: E402
from core.recording import read_recording  # noqa: E402


def write_recording(path: Path, n: int, seed: int = 1) -> None:
    """A sinusoidal recording of ``n`` rows at 10 kHz with known b, c, f_c."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) / 10_000.0
    w = 2 * math.pi * 4.0
    amp = 0.123 / w
    x = amp * np.sin(w * t) + 0.0143
    v = amp * w * np.cos(w * t)
    force = 28.5 * (-amp * w * w * np.sin(w * t)) + 1200.0 * v + 35.0 * np.sign(v) + 12.0
    data = np.column_stack((t * 1e3, (x + rng.normal(0, 1e-5, n)) * 1e3, force + rng.normal(0, 3.0, n)))
    np.savetxt(path, data, fmt=("%.2f", "%.5f", "%.3f"), delimiter=",", header="t [ms],x [mm],F [N]",
               comments="")


def main() -> None:
    """Print load, fit and total time of the best run."""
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
            result = fit_recording(rec)
            t2 = time.perf_counter()
            if t2 - t0 < sum(best):
                best = (t1 - t0, t2 - t1)
    print(f"rows: {rec.n_samples}  file: {size / 1e6:.1f} MB")
    print(f"load: {best[0]:.3f} s  fit: {best[1]:.3f} s  total: {sum(best):.3f} s  (goal <= 2 s)")
    print(f"b = {result.inertance:.3f} kg (28.5)  c = {result.damping:.1f} N*s/m (1200)  "
          f"f_c = {result.friction:.2f} N (35)  paper m_i = {result.paper.inertance:.2f} kg")


if __name__ == "__main__":
    main()

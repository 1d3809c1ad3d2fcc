"""Speed of synthesis (issue 20): the exact PR test and a realisation.

Prints the median (and the best) of repeated runs beside each goal:

- the PR test of a degree-4 admittance, parsing and normalising included (``Admittance`` then
  ``pr_test``): goal <= 1 ms;
- the realisation of a degree-3 PR admittance (``realise``): goal <= 1 s; and with the search for
  a smaller catalogue strut (``--search``);
- the degree-2 ceiling for J1 (``ceiling(2)``), CPU seconds of this one process: goal <= 30 s;
- /synthesis's callbacks on the degree-3 case: the verdict and the strut (``show``), and the
  measures against S1 optimised for each (``show_measures``), median ms (no goal).

    python benchmarks/bench_synthesis.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from core.synthesis.admittance import Admittance  # noqa: E402
from core.synthesis.pr import pr_test  # noqa: E402

#: Degree 4, PR (checked below): c 2 || (k 3 -- b 1) || (k 5 -- (c 1 || b 0.5)).
PR_CASE = ("90,57,42,12,2", "30,6,13,2,1")
#: Degree 3, PR: the minimum function (4 + s + s^2)/(1 + s + s^2) in series with a spring of 5 N/m.
REALISE_CASE = ((20.0, 5.0, 5.0), (5.0, 9.0, 6.0, 1.0))


def timed(fn, n: int) -> list[float]:
    """Wall times [s] of ``n`` calls of ``fn`` after one warm-up call."""
    fn()
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def report(what: str, times: list[float], goal: float | None, unit: str = "ms") -> None:
    scale = {"ms": 1e3, "s": 1.0}[unit]
    med = statistics.median(times)
    verdict = "no goal" if goal is None else f"goal <= {goal:g} {unit}: {'met' if med * scale <= goal else 'NOT met'}"
    print(f"{what:<58} median {med * scale:8.3f} {unit}, best {min(times) * scale:8.3f} {unit}  ({verdict})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    n = 50 if args.quick else 500
    assert pr_test(Admittance.parse(*PR_CASE)).positive_real
    report("PR test, degree 4 (parse, normalise, decide)", timed(lambda: pr_test(Admittance.parse(*PR_CASE)), n), 1.0)
    try:
        from core.synthesis.realise import realise
    except ImportError:
        return
    y = Admittance(*REALISE_CASE)
    reps = 3 if args.quick else 10
    report(f"realisation, degree {y.degree} (Foster, Cauer, Bott-Duffin)", timed(lambda: realise(y), reps),
           1.0, "s")
    t0, c0 = time.perf_counter(), time.process_time()
    realise(y, search=True)
    print(f"{'the same and the search for a smaller strut (--search)':<58} {time.process_time() - c0:8.2f} s CPU, "
          f"{time.perf_counter() - t0:8.2f} s wall  (no goal)")
    from core.catalogue.optimise import Question
    from core.synthesis.ceiling import ceiling

    t0, c0 = time.perf_counter(), time.process_time()
    ceiling(2, Question(measure="J1"))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"{'degree-2 ceiling for J1, the paper car (CPU of this process)':<58} {cpu:8.2f} s CPU, {wall:8.2f} s wall  "
          f"(goal <= 30 s on one core: {'met' if cpu <= 30 else 'NOT met'})")
    page_callbacks(y, reps)


def page_callbacks(y: Admittance, reps: int) -> None:
    """/synthesis's two callbacks on ``y``, called directly as Dash calls them."""
    import app  # noqa: F401  (registers the pages)
    from pages import _catalogue_model as catalogue
    from pages import _synthesis_model as model
    from pages import synthesis
    from pages._ids import SynthesisIds as Ids

    state = catalogue.default_state()
    ids = [{"type": Ids.TEXT, "param": name} for name in catalogue.PARAMS]
    texts = [str(state[name]) for name in catalogue.PARAMS]
    num, den = model.coefficients_text(y.num), model.coefficients_text(y.den)
    report("/synthesis show (PR test, Re Y, realisation, drawings)",
           timed(lambda: synthesis.show(num, den, texts, ids, "kappa", "J1"), reps), None, "ms")
    report("/synthesis show_measures (5 measures, S1 optimised 5 times)",
           timed(lambda: synthesis.show_measures(num, den, texts, ids, "kappa", "J1", None), reps), None, "ms")


if __name__ == "__main__":
    main()

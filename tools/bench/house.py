"""What a developer waits for, every few minutes: the quick test run (``pytest -q``, target under
60 s on the 2-core box), the command line's start-up (``squeezeroll --help``), and the pipeline
on the bundled pentagon without simulation (``squeezeroll demo --no-simulate``).

    python tools/bench/house.py [--repeat 5] [--no-tests]

Each figure is the median of ``--repeat`` fresh processes (the quick test run: one).
"""
import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
QUICK_RUN_TARGET_S = 60.0


def wall(cmd, **kw):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode not in (0, 1):
        sys.exit(f"{' '.join(map(str, cmd))}: exit {p.returncode}\n{p.stderr[-2000:]}")
    return time.perf_counter() - t0, p


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--no-tests", action="store_true", help="leave out the quick test run")
    args = ap.parse_args()
    cli = [sys.executable, "-m", "squeezeroll.tools.cli"]
    start = statistics.median(wall(cli + ["--help"])[0] for _ in range(args.repeat))
    print(f"CLI start-up (squeezeroll --help): median {start:.2f} s of {args.repeat}")
    with tempfile.TemporaryDirectory() as tmp:
        demo = statistics.median(wall(cli + ["demo", "--no-simulate", "-q", "-o", f"{tmp}/d{k}"])[0]
                                 for k in range(args.repeat))
    print(f"pipeline and report of the bundled pentagon (demo --no-simulate): median {demo:.1f} s of {args.repeat}")
    if not args.no_tests:
        t, p = wall([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider"], cwd=ROOT)
        summary = p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "?"
        print(f"quick test run (pytest -q): {t:.1f} s wall ({summary}); target <= {QUICK_RUN_TARGET_S:.0f} s: "
              f"{'met' if t <= QUICK_RUN_TARGET_S else 'NOT met'}")


if __name__ == "__main__":
    main()

"""Run the command line and SIGKILL this process just before its N-th rename (os.replace or
os.rename: every file and folder lands by one), to test what a killed run leaves.

    python tests/kill_at_rename.py N squeezeroll-arguments...

N = 0 runs to the end and prints ``renames: K`` (how many it made) on stderr."""
import os
import signal
import sys

from squeezeroll.tools.cli import main


def counting(rename, state):
    def call(*args, **kw):
        state["n"] += 1
        if state["n"] == state["kill_at"]:
            os.kill(os.getpid(), signal.SIGKILL)
        return rename(*args, **kw)
    return call


if __name__ == "__main__":
    state = {"n": 0, "kill_at": int(sys.argv[1])}
    os.replace, os.rename = counting(os.replace, state), counting(os.rename, state)
    try:
        status = main(sys.argv[2:])
    finally:
        print(f"renames: {state['n']}", file=sys.stderr)
    sys.exit(status)

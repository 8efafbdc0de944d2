"""The process tests/test_fuzz_cli.py runs the command line in: under a memory limit, each
command line (a JSON list of argument lists on stdin) given to ``squeezeroll.tools.cli.main``
with a time limit, and one JSON line per command on stdout: its exit status, or the exception
that escaped (a traceback a user would see), or that it ran out of time.

    python tests/fuzz_worker.py EXTRA_MEMORY_BYTES SECONDS_EACH < argvs.json

The address space is limited to what the imports left mapped plus EXTRA_MEMORY_BYTES.
"""
import contextlib
import io
import json
import resource
import signal
import sys
import traceback


class OutOfTime(BaseException):
    """Raised by the alarm: the command ran longer than its limit."""


def _alarm(signum, frame):
    raise OutOfTime()


def run(argv, seconds):
    """{"argv", "status" | "escaped" | "out_of_time", "stderr"} of one command line."""
    from squeezeroll.tools.cli import main

    out, err = io.StringIO(), io.StringIO()
    result = {"argv": argv}
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                result["status"] = main(argv)
            except SystemExit as exc:  # argparse's usage errors and --help
                result["status"] = exc.code
    except OutOfTime:
        result["out_of_time"] = seconds
    except BaseException as exc:  # what reaches a user as a traceback (MemoryError included)
        result["escaped"] = "".join(traceback.format_exception_only(type(exc), exc)).strip()[-2000:]
        result["traceback"] = traceback.format_exc()[-4000:]
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    result["stderr"] = err.getvalue()[-2000:]
    return result


def main():
    extra, seconds = int(sys.argv[1]), float(sys.argv[2])
    import pydrake.all  # noqa: F401  (imported before the limit: its libraries map much address space)
    import squeezeroll.tools.cli  # noqa: F401
    with open("/proc/self/status") as fh:
        mapped_kB = int(fh.read().split("VmSize:")[1].split()[0])
    memory = mapped_kB * 1024 + extra
    resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    signal.signal(signal.SIGALRM, _alarm)
    for argv in json.loads(sys.stdin.read()):
        print(json.dumps(run(argv, seconds)), flush=True)


if __name__ == "__main__":
    main()

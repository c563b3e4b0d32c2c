"""Process handling shared by the benchmarks (the leading underscore keeps it out of ``make
bench``)."""

import subprocess
import sys


def stop_processes(procs, timeout_s=30.0):
    """SIGINT to every process, then wait for each; one still running after ``timeout_s`` is killed
    (and said so on stderr, since its figures may then be incomplete)."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(2)
    for p in procs:
        try:
            p.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            print(
                f"# {p.args[0]} did not stop within {timeout_s:g} s of SIGINT; killed",
                file=sys.stderr,
            )
            p.kill()
            p.wait()

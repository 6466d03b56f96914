#!/usr/bin/env python3
"""Times flightid commands as whole processes: from fork to exit, start-up, reading the
experiment's files and writing the output folder included (issue #20: `flightid fit` of the
ATTAS experiment <= 20 ms, `flightid check` <= 15 ms).

    bench/whole_commands.py build/apps/flightid [runs]

Each command runs `runs` times (default 21) after one warm-up run that is not counted; the
commands take turns (A B C A B C ...), so a drift of the machine's speed during the call moves
all of them alike. Prints a Markdown table of the median and the spread (min-max) of the wall
time and of the CPU time (user + system of the finished child, from wait4). The ATTAS
experiment reads ../shared/flight-data: without it its rows say so.
"""

import os
import statistics
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ATTAS_DATA = os.path.join(ROOT, "..", "shared", "flight-data", "attas-short-period",
                          "attas_elv1.csv")


def run_once(argv):
    """Wall and CPU seconds of one run of argv (stdout/stderr to /dev/null). posix_spawn
    (vfork, no copy of this interpreter's page tables) so that the start of the child costs
    what a shell's would."""
    null = [(os.POSIX_SPAWN_OPEN, 1, os.devnull, os.O_WRONLY, 0),
            (os.POSIX_SPAWN_OPEN, 2, os.devnull, os.O_WRONLY, 0)]
    start = time.perf_counter()
    pid = os.posix_spawn(argv[0], argv, os.environ, file_actions=null)
    _, status, usage = os.wait4(pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(" ".join(argv) + " exited with " +
                           str(os.waitstatus_to_exitcode(status)))
    return wall, usage.ru_utime + usage.ru_stime


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    flightid = os.path.abspath(sys.argv[1])
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 21
    out = tempfile.mkdtemp(prefix="flightid-whole-")
    experiments = os.path.join(ROOT, "datasets", "experiments")
    nt33a = os.path.join(experiments, "nt33a-longitudinal", "experiment.yaml")
    attas = os.path.join(experiments, "attas-short-period", "experiment.yaml")
    cases = [
        ("flightid help", [flightid, "help"]),
        ("flightid check, NT-33A longitudinal (bundled)", [flightid, "check", nt33a]),
        ("flightid fit --out, NT-33A longitudinal (bundled)",
         [flightid, "fit", nt33a, "--out=" + os.path.join(out, "nt33a")]),
    ]
    have_attas = os.path.exists(ATTAS_DATA)
    if have_attas:
        cases += [
            ("flightid check, ATTAS short period", [flightid, "check", attas]),
            ("flightid fit --out, ATTAS short period",
             [flightid, "fit", attas, "--out=" + os.path.join(out, "attas")]),
        ]
    os.chdir(ROOT)
    times = {name: [] for name, _ in cases}
    for name, argv in cases:
        run_once(argv)  # warm-up: page cache, first output folder
    for _ in range(runs):
        for name, argv in cases:
            times[name].append(run_once(argv))
    print(f"{runs} runs of each command, taking turns; output folders in a fresh "
          "temporary folder.")
    print()
    print("| command | wall (median) | wall (min-max) | CPU (median) |")
    print("|---|---:|---:|---:|")
    for name, _ in cases:
        wall = [w for w, _ in times[name]]
        cpu = [c for _, c in times[name]]
        print(f"| {name} | {1e3 * statistics.median(wall):.1f} ms | "
              f"{1e3 * min(wall):.1f}-{1e3 * max(wall):.1f} ms | "
              f"{1e3 * statistics.median(cpu):.1f} ms |")
    if not have_attas:
        print("| flightid fit/check, ATTAS short period | not run: no "
              "../shared/flight-data | | |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Instruction-count regression gate for the Cortex-M7 images.

Usage: icount_gate.py LOG BASELINE [--scale-baseline F]

LOG is the output of an image under QEMU -icount: the planner image (ctest
cortex_m7.planner_image.icount: fixed tasks and random-task summaries) or the self-test image
(cortex_m7.selftest.icount: the QP on random dense QPs). Under -icount the counts are
deterministic for one binary, so the committed BASELINE holds them exactly. The gate fails
(exit 1) when any instruction count grows by more than 2 %, when a solved count (random plans,
random QPs) falls, or when a baseline entry is missing from the log. --scale-baseline
multiplies the baseline's instruction counts (a test of the gate itself). Exit 2: unreadable or
malformed input, with the file and line.
"""
import re
import sys

GROWTH = 0.02
FIXED = re.compile(r"measure planner\.n4\.float/(plan|replan) \((?:cold|warm)\), task (\d+): (\d+) instructions")
RANDOM = re.compile(r"measure planner\.n4\.float/random tasks, (plan|replan) \((?:cold|warm)\)(?:, ([a-z ]+?))?"
                    r"(?: \([^)]*\))?(?: from [^:]*)?: (\d+) solves, median (\d+), p90 (\d+), max (\d+) instructions")

RANDOM_QP = re.compile(r"measure qp\.random\.(float|double)/n = (\d+), .*?: (\d+) of \d+ solved, median (\d+), "
                       r"p90 (\d+), max (\d+) instructions")


def fail_input(msg):
    print("icount_gate: " + msg, file=sys.stderr)
    sys.exit(2)


def parse_log(path):
    try:
        text = open(path, encoding="utf-8").read()
    except OSError as e:
        fail_input("%s: cannot read the log: %s" % (path, e.strerror))
    counts = {}
    for line in text.splitlines():
        m = FIXED.search(line)
        if m:
            counts["%s.task%s" % (m.group(1), m.group(2))] = int(m.group(3))
            continue
        m = RANDOM.search(line)
        if m:
            cls = (m.group(2) or "all").replace(" ", "_")
            key = "random.%s.%s" % (m.group(1), cls)
            counts[key + ".solves"] = int(m.group(3))
            for name, value in zip(("median", "p90", "max"), m.group(4, 5, 6)):
                counts["%s.%s" % (key, name)] = int(value)
            continue
        m = RANDOM_QP.search(line)
        if m:
            key = "qp.random.%s.n%s" % (m.group(1), m.group(2))
            counts[key + ".solves"] = int(m.group(3))
            for name, value in zip(("median", "p90", "max"), m.group(4, 5, 6)):
                counts["%s.%s" % (key, name)] = int(value)
    if not counts:
        fail_input("%s: no instruction counts in the log (was it an -icount run of an fmp image?)" % path)
    return counts


def parse_baseline(path):
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError as e:
        fail_input("%s: cannot read the baseline: %s" % (path, e.strerror))
    base = {}
    for no, line in enumerate(lines, 1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            fail_input("%s:%d: expected 'KEY COUNT', got %r" % (path, no, line))
        if parts[0] in base:
            fail_input("%s:%d: %s appears twice" % (path, no, parts[0]))
        base[parts[0]] = int(parts[1])
    if not base:
        fail_input("%s: no entries" % path)
    return base


def main(argv):
    args = argv[1:]
    scale = 1.0
    if "--scale-baseline" in args:
        i = args.index("--scale-baseline")
        try:
            scale = float(args[i + 1])
        except (IndexError, ValueError):
            fail_input("--scale-baseline needs a number")
        del args[i:i + 2]
    if len(args) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    now, base = parse_log(args[0]), parse_baseline(args[1])
    bad = []
    for key in sorted(base):
        b = base[key]
        if key not in now:
            bad.append("%s: in the baseline, not in the log" % key)
            continue
        n = now[key]
        if key.endswith(".solves"):
            verdict = ""
            if (key == "random.plan.solved.solves" or key.startswith("qp.")) and n < b:
                verdict = "FEWER SOLVED"
                bad.append("%s: %d solved plans, baseline %d" % (key, n, b))
            print("%-40s %10d  baseline %10d  %s" % (key, n, b, verdict))
            continue
        limit = b * scale * (1 + GROWTH)
        verdict = "OVER +2 %" if n > limit else ""
        if verdict:
            bad.append("%s: %d instructions, baseline %d (x%.2f) + 2 %%" % (key, n, b, scale))
        print("%-40s %10d  baseline %10d  %+7.2f %%  %s" % (key, n, b, 100.0 * (n / (b * scale) - 1), verdict))
    for key in sorted(set(now) - set(base)):
        print("%-40s %10d  (not in the baseline)" % (key, now[key]))
    if bad:
        print("icount gate: FAIL\n  " + "\n  ".join(bad))
        return 1
    print("icount gate: PASS (%d entries within +2 %% of the baseline)" % len(base))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

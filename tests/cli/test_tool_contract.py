#!/usr/bin/env python3
"""The command-line tools' contract (README, "Exit codes"), checked for one tool.

usage: test_tool_contract.py BIN_DIR VERSION SOURCE_DIR TOOL

Every tool: --help and --version exit 0 on stdout; an unknown option, a value given to a
flag, a repeated option and a stray argument exit 64 naming the culprit. Then the tool's own
rows of the table: success, a bad data row (after every earlier row has been written), an
unreadable or malformed input file (66), a failed job (2). Exit 70 (internal error) cannot be
provoked from outside; tests/cli/test_tool.cpp checks it on run_tool itself.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BIN, VERSION, SOURCE, TOOL = sys.argv[1:5]
del sys.argv[1:5]
EXIT_OK, EXIT_BAD_ROW, EXIT_FAILED, EXIT_USAGE, EXIT_BAD_INPUT = 0, 1, 2, 64, 66


def run(args, stdin=""):
    return subprocess.run([os.path.join(BIN, TOOL.split()[0])] + TOOL.split()[1:] + args, input=stdin,
                          capture_output=True, text=True, timeout=300)


# Per tool: an option that takes a value (and a valid value), a flag, arguments that succeed,
# and whether the tool takes positional arguments.
TOOLS = {
    "aslip step": dict(option=("--threads", "1"), flag=None, ok=[], positional=False),
    "aslip trajectory": dict(option=("--hops", "1"), flag=None,
                             ok=["--y", "1.05", "--xd", "0.3", "--alpha", "0.1", "--dL", "0.04"], positional=False),
    "plan": dict(option=("--horizon", "4"), flag=None, ok=[], positional=False),
    "feasibility": dict(option=("--horizon", "3"), flag="--no-planner-seeds", ok=[], positional=False),
    "predict": dict(option=("--precision", "float"), flag=None, ok=[], positional=False),
    "build_models": dict(option=("--seed", "1"), flag="--quiet", ok=None, positional=False),
    "evaluate": dict(option=("--tasks", "1"), flag="--quiet", ok=None, positional=False),
    "qp_solve": dict(option=None, flag=None, ok=None, positional=True),
    "candump_decode": dict(option=("--min-ok", "0"), flag="--print", ok=None, positional=True),
    "planner_node": dict(option=("--horizon", "4"), flag="--no-filter", ok=None, positional=False),
    "hil_plant": dict(option=("--steps", "1"), flag="--verbose", ok=None, positional=False),
}
SPEC = TOOLS[TOOL]
NAME = TOOL.split()[0]


class Common(unittest.TestCase):
    def test_help(self):
        r = run(["--help"])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertTrue(r.stdout.startswith("usage:"), r.stdout)

    def test_version(self):
        r = run(["--version"])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertEqual(r.stdout, f"{NAME} (fmp {VERSION})\n")

    def test_unknown_option(self):
        r = run(["--no-such-option", "1"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("--no-such-option", r.stderr)
        self.assertTrue(r.stderr.startswith(NAME + ": "), r.stderr)

    def test_single_dash_option(self):
        r = run(["-x"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("-x", r.stderr)

    def test_help_with_a_value(self):
        r = run(["--help=yes"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)

    def test_flag_with_a_value(self):
        if SPEC["flag"] is None:
            self.skipTest("the tool has no flag")
        r = run([SPEC["flag"] + "=1"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("takes no value", r.stderr)

    def test_option_given_twice(self):
        if SPEC["option"] is None:
            self.skipTest("the tool has no option")
        name, value = SPEC["option"]
        r = run([name, value, f"{name}={value}"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("twice", r.stderr)

    def test_option_without_its_value(self):
        if SPEC["option"] is None:
            self.skipTest("the tool has no option")
        r = run([SPEC["option"][0]])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("needs a value", r.stderr)

    def test_stray_argument(self):
        if SPEC["positional"]:
            self.skipTest("the tool takes positional arguments (tested below)")
        r = run(["stray"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("stray", r.stderr)


GOOD_ROW = "1.05,0.3,0.1,0.04\n"
BAD_ROW = "1.05,0.3,0.1,0.04\n1.05,x,0.1,0.04\n"


class Specific(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="fmp_contract_")
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def path(self, name, text=None):
        p = os.path.join(self.dir, name)
        if text is not None:
            with open(p, "w") as f:
                f.write(text)
        return p

    def check_csv_filter(self, good_rows, bad_rows):
        r = run([], good_rows)
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertEqual(len(r.stdout.splitlines()), 2)  # header + one row
        r = run([], bad_rows)
        self.assertEqual(r.returncode, EXIT_BAD_ROW, r.stderr)
        self.assertEqual(len(r.stdout.splitlines()), 2, "the good row before the bad one is written")
        self.assertIn("line 2", r.stderr)

    def test_tool_rows(self):
        getattr(self, "rows_" + TOOL.replace(" ", "_"))()

    def check_robot_option(self, base, stdin="", plans=False):
        """--robot FILE: the committed descriptions, a malformed and an unreadable one (66, naming
        the file and the field); a tool that plans with the build's models refuses another robot."""
        paper = os.path.join(SOURCE, "robots", "aslip-paper.json")
        small = os.path.join(SOURCE, "robots", "small-hopper.json")
        r = run(base + ["--robot", paper], stdin)
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        with open(paper) as f:
            desc = json.load(f)
        del desc["physical"]["mass_kg"]
        broken = self.path("broken.json", json.dumps(desc))
        r = run(base + ["--robot", broken], stdin)
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn(broken + ": field 'physical.mass_kg': missing", r.stderr)
        r = run(base + ["--robot", self.path("absent.json")], stdin)
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn("cannot be read", r.stderr)
        r = run(base + ["--robot", small], stdin)
        if plans:
            self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
            self.assertIn("this build's models were trained for aslip-paper", r.stderr)
        else:
            self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        return r

    def rows_aslip_step(self):
        self.check_csv_filter(GOOD_ROW, BAD_ROW)
        self.check_robot_option([], GOOD_ROW)
        # --si is the model-unit step of the same robot, scaled: L0 = 0.5 m, sqrt(g L0), sqrt(L0 / g).
        small = os.path.join(SOURCE, "robots", "small-hopper.json")
        L, V, T = 0.5, (9.81 * 0.5) ** 0.5, (0.5 / 9.81) ** 0.5
        model = run(["--robot", small], "1.05,0.3,0.1,0.04\n")
        si = run(["--robot", small, "--si"], "%r,%r,0.1,%r\n" % (1.05 * L, 0.3 * V, 0.04 * L))
        self.assertEqual((model.returncode, si.returncode), (EXIT_OK, EXIT_OK), model.stderr + si.stderr)
        m, s = model.stdout.splitlines()[1].split(","), si.stdout.splitlines()[1].split(",")
        self.assertEqual(m[0], "valid", model.stdout)
        self.assertEqual(s[0], m[0])
        for k, scale in zip(range(1, 7), (L, L, V, T, T, T)):
            self.assertAlmostEqual(float(s[k]), float(m[k]) * scale, delta=1e-9 * max(1.0, abs(float(s[k]))))
        # Another robot is another step.
        paper = run([], "1.05,0.3,0.1,0.04\n")
        self.assertNotEqual(paper.stdout, model.stdout)

    def rows_plan(self):
        self.check_csv_filter("1.05,0.3,1.08,0.6\n", "1.05,0.3,1.08,0.6\n1.05,0.3,nan,0.6\n")
        # A budget that no solve can meet: the row says time_limit (no cold solve converges
        # before its first iteration).
        r = run(["--time-budget-us", "1"], stdin="y0,xd0,yg,xdg\n1.05,0.3,1.08,0.6\n")
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        header, row = r.stdout.splitlines()[:2]
        cols = dict(zip(header.split(","), row.split(",")))
        self.assertEqual(cols["status"], "time_limit", r.stdout)
        self.assertIn(cols["a0_safe"], ("0", "1"), r.stdout)
        r = run(["--time-budget-us", "-5"], stdin="1.05,0.3,1.08,0.6\n")
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        # The Newton cold guess: the same task solved from another start, in fewer iterations.
        task = "y0,xd0,yg,xdg\n1.05,0.3,1.08,0.6\n"
        heuristic, newton = run([], stdin=task), run(["--newton-steps", "2"], stdin=task)
        self.assertEqual((heuristic.returncode, newton.returncode), (EXIT_OK, EXIT_OK), heuristic.stderr + newton.stderr)
        h = dict(zip(*[line.split(",") for line in heuristic.stdout.splitlines()[:2]]))
        n = dict(zip(*[line.split(",") for line in newton.stdout.splitlines()[:2]]))
        self.assertEqual((h["status"], n["status"]), ("solved", "solved"), heuristic.stdout + newton.stdout)
        self.assertLess(int(n["iterations"]), int(h["iterations"]), heuristic.stdout + newton.stdout)
        for bad in ("9", "-1", "two"):
            r = run(["--newton-steps", bad], stdin=task)
            self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
            self.assertIn("newton-steps", r.stderr)
        self.check_robot_option([], "1.05,0.3,1.08,0.6\n", plans=True)
        # The paper's robot has L0 = 1 m and g = 1 m/s^2: its SI plan is its model-unit plan.
        task = "1.05,0.3,1.08,0.6\n"
        def without_time(out):  # solve_us is wall-clock
            return [",".join(c for i, c in enumerate(line.split(",")) if i != 2) for line in out.splitlines()]
        self.assertEqual(without_time(run(["--si"], task).stdout), without_time(run([], task).stdout))
        # A goal just out of the exact planner's reach (Table I task 176, seed 1): infeasible
        # exactly, planned within the goal box with --goal-tolerance.
        task = "y0,xd0,yg,xdg\n1.1380457034814966,-0.3777317264463762,0.88765671538233659,-0.15170260918371481\n"
        base = ["--horizon", "3", "--objective", "none"]
        for extra, status, relaxed in (([], "infeasible", "0"), (["--goal-tolerance", "0.005,0.01"], "solved", "1")):
            r = run(base + extra, stdin=task)
            self.assertEqual(r.returncode, EXIT_OK, r.stderr)
            header, row = r.stdout.splitlines()[:2]
            cols = dict(zip(header.split(","), row.split(",")))
            self.assertEqual((cols["status"], cols["goal_relaxed"]), (status, relaxed), r.stdout)
            if relaxed == "1":
                self.assertLessEqual(abs(float(cols["s3_y"]) - 0.88765671538233659), 0.005 + 1e-9)
                self.assertLessEqual(abs(float(cols["s3_xd"]) + 0.15170260918371481), 0.01 + 1e-9)
        r = run(["--goal-tolerance", "0.005,0.01", "--precision", "float"], stdin=task)
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("double only", r.stderr)
        for bad in ("0.005", "0,0.01", "0.005,-1", "x,0.01", "0.005,2"):
            r = run(["--goal-tolerance", bad], stdin=task)
            self.assertEqual(r.returncode, EXIT_USAGE, (bad, r.stderr))
            self.assertIn("--goal-tolerance", r.stderr)

    def rows_feasibility(self):
        self.check_csv_filter("1.05,0.3,1.08,0.6\n", "1.05,0.3,1.08,0.6\n1.05,0.3,1.08,\n")
        r = run(["--horizon", "3"], "1.05,0.3,1.08,0.6\n")
        self.assertTrue(r.stdout.splitlines()[1].startswith("feasible,"), r.stdout)
        r = run(["--seeds", "-1"], "")
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.check_robot_option(["--horizon", "1"], "1.05,0.3,1.08,0.6\n", plans=True)
        # Without the planner's seeds the search needs no models: any robot.
        small = os.path.join(SOURCE, "robots", "small-hopper.json")
        r = run(["--horizon", "1", "--no-planner-seeds", "--robot", small], "1.0,0.2,1.0,0.2\n")
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)

    def rows_predict(self):
        self.check_csv_filter(GOOD_ROW, BAD_ROW)
        r = run(["--precision", "half"], GOOD_ROW)
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)

    def rows_aslip_trajectory(self):
        r = run(SPEC["ok"])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertTrue(r.stdout.startswith("t,phase,hop,"))
        r = run(["--y", "1.05", "--xd", "0.3", "--alpha", "0.1"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("--dL", r.stderr)
        r = run(["--y", "0.5", "--xd", "0", "--alpha", "0", "--dL", "0"])  # no touchdown: the hop fails
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        r = run(SPEC["ok"] + ["--out", "/proc/fmp_no_such_dir/t.csv"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        self.assertIn("cannot write", r.stderr)

    def rows_build_models(self):
        out = self.path("models")
        r = run(["--config", "tiny", "--samples", "1000", "--time-limit", "1", "--quiet", "--out", out])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "report.md")))
        r = run(["--config", "huge"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        self.assertIn("huge", r.stderr)
        for bad, named in ((["--aggregation-fraction", "1.5"], "--aggregation-fraction"),
                           (["--boundary-fraction", "-0.1"], "--boundary-fraction"),
                           (["--boundary-fraction", "0.6", "--aggregation-fraction", "0.5"], "below 1"),
                           (["--aggregation-epsilon", "2"], "--aggregation-epsilon"),
                           (["--config", "full", "--aggregation-rounds", "21"], "aggregation-rounds")):
            r = run(["--config", "default"] + bad if bad[0] != "--config" else bad)
            self.assertEqual(r.returncode, EXIT_USAGE, (bad, r.stderr))
            self.assertIn(named, r.stderr)
        r = run(["--config", "tiny", "--out", "/proc/fmp_no_such_dir"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        self.assertIn("--out", r.stderr)

    def rows_evaluate(self):
        out = self.path("eval")
        r = run(["--tasks", "1", "--plot", "off", "--quiet", "--threads", "1", "--out", out])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertTrue(os.path.exists(os.path.join(out, "table1.md")))
        r = run(["--solver", "cplex"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        r = run(["--tasks", "1", "--plot", "off", "--quiet", "--threads", "1", "--out", out,
                 "--goal-tolerance", "0.005,0.01"])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            self.assertEqual(json.load(f)["goal_tolerance"], [0.005, 0.01])
        r = run(["--goal-tolerance", "0.005,0.01", "--solver", "ipopt"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        r = run(["--goal-tolerance", "0.005"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        r = run(["--tasks", "1", "--quiet", "--out", "/proc/fmp_no_such_dir"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        self.check_robot_option(["--tasks", "1", "--plot", "off", "--quiet", "--threads", "1", "--closed-loop", "off",
                                 "--ground-truth", "off", "--out", out], plans=True)
        with open(os.path.join(out, "summary.json")) as f:
            self.assertEqual(json.load(f)["robot"]["name"], "aslip-paper")

    def rows_qp_solve(self):
        good = os.path.join(SOURCE, "tests", "data", "qp", "HS21.txt")
        r = run([good])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr)
        self.assertEqual(len(r.stdout.splitlines()), 2)
        self.assertIn(",solved,", r.stdout)
        r = run([])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        # An unreadable and a malformed file: each named on stderr, the good file still solved.
        bad = self.path("bad.txt", "this is not a QP\n")
        r = run([self.path("missing.txt"), good, bad])
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn("missing.txt", r.stderr)
        self.assertIn("bad.txt", r.stderr)
        self.assertIn(",solved,", r.stdout)

    def rows_candump_decode(self):
        empty = self.path("empty.log", "")
        r = run([empty, "--min-ok", "0"])
        self.assertEqual(r.returncode, EXIT_OK, r.stderr + r.stdout)
        r = run([empty])  # the check (>= 1 ApexState and PlannedAction) fails
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr + r.stdout)
        self.assertIn("FAIL", r.stdout)
        r = run([self.path("missing.log")])
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn("missing.log", r.stderr)
        r = run([self.path("garbage.log", "not a candump line\n"), "--min-ok", "0"])
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        r = run([])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        r = run([empty, empty])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        r = run([empty, "--min-ok", "0", "--json", "/proc/fmp_no_such_dir/s.json"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        # --si: the bus's model units times the robot's L0 = 0.5 m and sqrt(g L0) (frames of a
        # small-hopper HIL run).
        log = self.path("three.log", "(1797942531.266691) vcan0 110#DC000100192DA60E\n"
                                     "(1797942531.267915) vcan0 100#A20000009A290000\n"
                                     "(1797942531.282588) vcan0 101#4E000000FEFAEA14\n")
        model = run([log, "--print"]).stdout.splitlines()
        self.assertIn("ApexState Counter=0 Mode=0 ApexSeq=0 Y=1.0650 Xd=0.000000", model[1])
        small = os.path.join(SOURCE, "robots", "small-hopper.json")
        si = run([log, "--print", "--si", "--robot", small]).stdout.splitlines()
        self.assertIn("Y=0.5325 m Xd=0.000000 m/s", si[1])
        self.assertIn("YGoal=0.5773 m XdGoal=%.6f m/s" % (0.46875 * (9.81 * 0.5) ** 0.5), si[0])
        self.assertIn("DeltaL=0.02677 m", si[2])
        r = run([log, "--robot", small])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)

    def rows_planner_node(self):
        # No such interface (or no CAN in this kernel): the job cannot start.
        r = run(["--iface", "fmpnosuch0", "--duration-s", "0.1"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr)
        self.assertIn("fmpnosuch0", r.stderr)
        r = run(["--horizon", "5"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        # Another robot's description is refused before the bus is opened.
        r = run(["--iface", "fmpnosuch0", "--robot", os.path.join(SOURCE, "robots", "small-hopper.json")])
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn("this build's models were trained for aslip-paper", r.stderr)

    def rows_hil_plant(self):
        r = run(["--iface", "fmpnosuch0", "--steps", "1"])
        self.assertEqual(r.returncode, EXIT_FAILED, r.stderr + r.stdout)
        r = run(["--period-ms", "5", "--deadline-ms", "5"])
        self.assertEqual(r.returncode, EXIT_USAGE, r.stderr)
        # Outages and clock steps: each malformed or inconsistent request named.
        for args, word in ((["--node-restart", "10:2"], "--node-pid-file"),
                           (["--node-pid-file", "p"], "--node-pid-file"),
                           (["--clock-step", "10:0"], "--clock-step"),
                           (["--iface-down", "10:0"], "--iface-down"),
                           (["--iface-down", "10:3,12:1"], "overlap"),
                           (["--iface-down", "10:2", "--node-restart", "12:1", "--node-pid-file", "p"], "overlap"),
                           (["--clock", "realtime", "--clock-step", "10:5"], "lockstep"),
                           (["--y0", "1.3"], "state box"),
                           (["--robot", os.path.join(SOURCE, "robots", "small-hopper.json"), "--y0", "0.8"], "state box"),
                           (["--goal-box", "0.7,1.1,-0.5,0.5"], "state box")):
            r = run(args)
            self.assertEqual(r.returncode, EXIT_USAGE, args)
            self.assertIn(word, r.stderr, args)
        # The plant simulates any robot: a malformed description is refused by name.
        with open(os.path.join(SOURCE, "robots", "aslip-paper.json")) as f:
            desc = json.load(f)
        desc["physical"]["friction_coefficient"] = -0.5
        broken = self.path("broken.json", json.dumps(desc))
        r = run(["--robot", broken])
        self.assertEqual(r.returncode, EXIT_BAD_INPUT, r.stderr)
        self.assertIn("field 'physical.friction_coefficient': must be > 0", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

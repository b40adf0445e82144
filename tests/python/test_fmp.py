"""Tests of the Python module fmp (python/fmp_module.cpp): plan, step and predict.

Run by ctest (python_module) with PYTHONPATH set to the module's directory; plain unittest.
"""
import math
import unittest
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import fmp

START = (1.05, 0.3)
GOAL = (1.08, 0.6)
HORIZON = 4
PRECISIONS = ("double", "float")
OBJECTIVES = ("state", "none")
# The learned return map's error against the simulator along a plan (one step from a true
# apex). The largest seen on the plans below is printed by test_replay_through_the_simulator.
REPLAY_TOL = 0.02
# The same errors accumulated over the open-loop replay from s_0 (largest seen: 0.023 in xd).
OPEN_LOOP_TOL = 0.05
# The planner's margin threshold (fmp::PlannerSettings::epsilon); float plans satisfy it to
# about the float tolerance.
EPSILON = 0.01

PLAN_STATUSES = {"solved", "infeasible", "unbounded", "iteration_limit", "time_limit",
                 "bad_input", "bad_settings", "numerical_failure", "capacity_exceeded"}
STEP_STATUSES = {"valid", "no_touchdown", "unloaded_at_touchdown", "slip", "body_hits_ground",
                 "stance_timeout", "no_apex", "bad_input"}


def same_or_both_nan(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


class PlanTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.plans = {(p, o): fmp.plan(START, GOAL, horizon=HORIZON, objective=o, precision=p)
                     for p in PRECISIONS for o in OBJECTIVES}

    def for_each_plan(self, check):
        # A subtest per plan: one failing plan does not hide the others.
        for (precision, objective), plan in self.plans.items():
            with self.subTest(precision=precision, objective=objective):
                check(plan)

    def test_solved_with_the_documented_shapes(self):
        def check(plan):
            self.assertEqual(plan.status, "solved")
            self.assertEqual(plan.horizon, HORIZON)
            self.assertEqual(plan.actions.shape, (HORIZON, 2))
            self.assertEqual(plan.states.shape, (HORIZON + 1, 2))
            self.assertEqual(plan.margins.shape, (HORIZON,))
            self.assertEqual(plan.footsteps.shape, (HORIZON,))
            for a in (plan.actions, plan.states, plan.margins, plan.footsteps):
                self.assertEqual(a.dtype, np.float64)
                self.assertTrue(np.all(np.isfinite(a)))
            self.assertGreaterEqual(plan.iterations, 1)
            self.assertIsInstance(plan.solve_us, int)
            self.assertAlmostEqual(plan.min_margin, float(plan.margins.min()), places=12)
            self.assertLess(plan.max_violation, 1e-3)
            self.assertIn("status='solved'", repr(plan))
        self.for_each_plan(check)

    def test_precision_is_reported(self):
        for (precision, _), plan in self.plans.items():
            self.assertEqual(plan.precision, precision)

    def test_starts_at_s0_and_ends_at_the_goal(self):
        def check(plan):
            np.testing.assert_allclose(plan.states[0], START, atol=1e-6)
            np.testing.assert_allclose(plan.states[-1], GOAL, atol=1e-6)
        self.for_each_plan(check)

    def test_actions_stay_in_the_box_and_margins_hold(self):
        def check(plan):
            self.assertTrue(np.all(np.abs(plan.actions[:, 0]) <= 0.6 + 1e-9))
            self.assertTrue(np.all(plan.actions[:, 1] >= -0.05 - 1e-9))
            self.assertTrue(np.all(plan.actions[:, 1] <= 0.15 + 1e-9))
            self.assertTrue(np.all(plan.margins >= EPSILON - 1e-4), plan.margins)
        self.for_each_plan(check)

    def test_objective_none_reports_zero_objective(self):
        for precision in PRECISIONS:
            self.assertEqual(self.plans[(precision, "none")].objective, 0.0)
            self.assertGreater(self.plans[(precision, "state")].objective, 0.0)

    def test_replay_through_the_simulator(self):
        errors = []

        def check(plan):
            for n in range(HORIZON):
                # One true step from the planned apex: what the return map was trained on.
                y, xd = plan.states[n]
                alpha, dL = plan.actions[n]
                r = fmp.step(y, xd, alpha, dL)
                self.assertEqual(r["status"], "valid", f"step {n}")
                error = max(abs(r["y1"] - plan.states[n + 1][0]), abs(r["xd1"] - plan.states[n + 1][1]))
                errors.append(error)
                self.assertLess(error, REPLAY_TOL, f"step {n}")
            # Open loop from s_0: every step valid, the model errors add up but stay small.
            y, xd = plan.states[0]
            for n in range(HORIZON):
                r = fmp.step(y, xd, *plan.actions[n])
                self.assertEqual(r["status"], "valid", f"open-loop step {n}")
                y, xd = r["y1"], r["xd1"]
            self.assertLess(abs(y - GOAL[0]), OPEN_LOOP_TOL)
            self.assertLess(abs(xd - GOAL[1]), OPEN_LOOP_TOL)
            # The whole plan at once through the arrays.
            rows = fmp.step(plan.states[:-1, 0], plan.states[:-1, 1], plan.actions[:, 0], plan.actions[:, 1])
            self.assertTrue(np.all(rows["status"] == "valid"), rows["status"])

        self.for_each_plan(check)
        print(f"\n  largest one-step replay error: {max(errors):.2e} (tolerance {REPLAY_TOL})")

    def test_predicted_margins_are_positive_and_match_the_plan(self):
        for (precision, _), plan in self.plans.items():
            with self.subTest(precision=precision):
                p = fmp.predict(plan.states[:-1, 0], plan.states[:-1, 1], plan.actions[:, 0],
                                plan.actions[:, 1], precision=precision)
                self.assertTrue(np.all(p["margin"] > 0), p["margin"])
                np.testing.assert_allclose(p["margin"], plan.margins, atol=1e-5)
                # The dynamics rows hold: the return map carries s_n to s_{n+1}.
                np.testing.assert_allclose(p["y1"], plan.states[1:, 0], atol=1e-4)
                np.testing.assert_allclose(p["xd1"], plan.states[1:, 1], atol=1e-4)

    def test_every_horizon_returns_a_status_and_its_shapes(self):
        for horizon in range(1, fmp.MAX_HORIZON + 1):
            with self.subTest(horizon=horizon):
                plan = fmp.plan(START, GOAL, horizon=horizon)
                self.assertIn(plan.status, PLAN_STATUSES)
                self.assertEqual(plan.actions.shape, (horizon, 2))
                self.assertEqual(plan.states.shape, (horizon + 1, 2))
        self.assertEqual(fmp.plan(START, GOAL, horizon=6).status, "solved")

    def test_positional_and_numpy_arguments(self):
        plan = fmp.plan(np.array(START), [GOAL[0], GOAL[1]], np.int64(HORIZON), "state", "double")
        self.assertEqual(plan.status, "solved")
        np.testing.assert_allclose(plan.actions, self.plans[("double", "state")].actions, atol=1e-9)

    def test_a_start_with_no_valid_action_is_infeasible(self):
        # Below y = cos(atan(mu)) = 0.894 every action fails (docs/model.md §4).
        plan = fmp.plan((0.85, 0.0), GOAL)
        self.assertEqual(plan.status, "infeasible")
        self.assertLess(plan.min_margin, 0.0)

    def test_a_non_finite_state_is_a_status_not_an_error(self):
        self.assertEqual(fmp.plan((math.nan, 0.3), GOAL).status, "bad_input")
        self.assertEqual(fmp.plan(START, (1.08, math.inf)).status, "bad_input")

    def test_settings_are_applied(self):
        strict = fmp.plan(START, GOAL, epsilon=0.03)
        self.assertEqual(strict.status, "solved")
        self.assertGreaterEqual(strict.min_margin, 0.03 - 1e-6)
        free = fmp.plan(START, GOAL, margin=False)
        self.assertIn(free.status, PLAN_STATUSES)
        capped = fmp.plan(START, GOAL, max_iter=1, restart_on_infeasible=False)
        self.assertEqual(capped.status, "iteration_limit")
        # The cap holds for the first solve and for its restart after the cap, one iteration each.
        self.assertEqual(capped.iterations, 2)
        bfgs = fmp.plan(START, GOAL, hessian="bfgs", tol_opt=1e-6, tol_feas=1e-8, precheck_slack=-1,
                        time_budget_us=0)
        self.assertIn(bfgs.status, PLAN_STATUSES)

    def test_warm_replan_from_the_next_state(self):
        first = fmp.plan(START, GOAL, precision="double")
        self.assertEqual(first.status, "solved")
        again = fmp.plan(tuple(first.states[1]), GOAL, warm=True)
        self.assertEqual(again.status, "solved")
        np.testing.assert_allclose(again.states[-1], GOAL, atol=1e-6)

    def test_threads_plan_what_one_thread_plans(self):
        # plan() releases the GIL and each thread has its own planner (planning.cpp).
        tasks = [((1.0 + 0.01 * i, 0.1 * i), GOAL) for i in range(8)]
        serial = [fmp.plan(s0, goal) for s0, goal in tasks]
        with ThreadPoolExecutor(max_workers=4) as pool:
            parallel = list(pool.map(lambda task: fmp.plan(*task), tasks))
        for one, other in zip(serial, parallel):
            self.assertEqual(one.status, other.status)
            np.testing.assert_array_equal(one.actions, other.actions)

    def test_bad_arguments_name_the_argument(self):
        cases = [
            (ValueError, "horizon", dict(horizon=0)),
            (ValueError, "horizon", dict(horizon=7)),
            (TypeError, "horizon", dict(horizon="4")),
            (TypeError, "horizon", dict(horizon=4.0)),
            (ValueError, "objective", dict(objective="fast")),
            (TypeError, "objective", dict(objective=1)),
            (ValueError, "precision", dict(precision="half")),
            (ValueError, "epsilon", dict(epsilon=2.0)),
            (ValueError, "epsilon", dict(epsilon=math.nan)),
            (TypeError, "epsilon", dict(epsilon="0.01")),
            (ValueError, "max_iter", dict(max_iter=0)),
            (ValueError, "hessian", dict(hessian="newton")),
            (ValueError, "time_budget_us", dict(time_budget_us=-1)),
            (ValueError, "tol_opt", dict(tol_opt=0.0)),
            (ValueError, "tol_feas", dict(tol_feas=1e-60, precision="float")),
            (ValueError, "precheck_slack", dict(precheck_slack=math.nan)),
            (TypeError, "margin", dict(margin=1)),
            (TypeError, "warm", dict(warm="yes")),
        ]
        for error, name, kwargs in cases:
            with self.subTest(**{k: repr(v) for k, v in kwargs.items()}):
                with self.assertRaisesRegex(error, name):
                    fmp.plan(START, GOAL, **kwargs)
        for error, name, s0, goal in [
            (ValueError, "s0", (1.05,), GOAL),
            (ValueError, "s0", [[1.05, 0.3]], GOAL),
            (ValueError, "goal", START, (1.0, 0.2, 0.3)),
            (TypeError, "goal", START, "ab"),
            (TypeError, "s0", None, GOAL),
            (TypeError, "s0", ("a", "b"), GOAL),
        ]:
            with self.subTest(s0=repr(s0), goal=repr(goal)):
                with self.assertRaisesRegex(error, name):
                    fmp.plan(s0, goal)
        with self.assertRaises(TypeError):
            fmp.plan(START, GOAL, unknown_setting=1)


class StepTest(unittest.TestCase):
    def test_reference_steps_of_the_spec(self):
        # docs/model.md §5: the argument order is (y, xd, alpha, dL).
        r = fmp.step(1.1, 0.5, 0.15, 0.05)
        self.assertEqual(r["status"], "valid")
        self.assertIsInstance(r["dx"], float)
        self.assertFalse(r["outside_box"])
        self.assertAlmostEqual(r["dx"], 0.889034, delta=5e-7)
        self.assertAlmostEqual(r["y1"], 1.091178, delta=5e-7)
        self.assertAlmostEqual(r["xd1"], 0.573366, delta=5e-7)
        self.assertEqual(fmp.step(1.2, 1.0, -0.3, 0.0)["status"], "slip")

    def test_known_invalid_steps(self):
        # Below touchdown height: y <= cos(alpha) leaves no room to place the foot.
        r = fmp.step(0.5, 0.0, 0.0, 0.0)
        self.assertEqual(r["status"], "no_touchdown")
        self.assertTrue(r["outside_box"])
        for key in ("dx", "y1", "xd1"):
            self.assertTrue(math.isnan(r[key]), key)
        self.assertEqual(fmp.step(0.95, 0.0, 0.0, 0.15)["status"], "no_touchdown")
        self.assertEqual(fmp.step(math.nan, 0.0, 0.0, 0.0)["status"], "bad_input")

    def test_arrays_agree_with_scalars_row_by_row(self):
        rng = np.random.default_rng(7)
        n = 40
        y = rng.uniform(0.8, 1.2, n)
        xd = rng.uniform(-1.0, 1.0, n)
        alpha = rng.uniform(-0.6, 0.6, n)
        dL = rng.uniform(-0.05, 0.15, n)
        rows = fmp.step(y, xd, alpha, dL)
        self.assertEqual(list(rows), ["status", "dx", "y1", "xd1", "outside_box"])
        self.assertEqual(rows["status"].shape, (n,))
        self.assertEqual(rows["dx"].shape, (n,))
        self.assertEqual(rows["outside_box"].dtype, np.bool_)
        self.assertEqual(set(rows["status"]) - STEP_STATUSES, set())
        self.assertGreater(np.count_nonzero(rows["status"] == "valid"), 0)
        self.assertGreater(np.count_nonzero(rows["status"] != "valid"), 0)
        for i in range(n):
            one = fmp.step(float(y[i]), float(xd[i]), float(alpha[i]), float(dL[i]))
            self.assertEqual(one["status"], rows["status"][i], i)
            for key in ("dx", "y1", "xd1"):
                self.assertTrue(same_or_both_nan(one[key], float(rows[key][i])), (i, key))
        valid = rows["status"] == "valid"
        self.assertTrue(np.all(np.isnan(rows["y1"][~valid])))
        self.assertTrue(np.all(np.isfinite(rows["y1"][valid])))

    def test_scalars_broadcast_and_lists_are_arrays(self):
        alphas = [-0.1, 0.0, 0.1]
        rows = fmp.step(1.1, 0.0, alphas, 0.05)
        self.assertEqual(rows["y1"].shape, (3,))
        for i, a in enumerate(alphas):
            self.assertEqual(rows["y1"][i], fmp.step(1.1, 0.0, a, 0.05)["y1"])
        empty = fmp.step(np.array([]), 0.0, 0.0, 0.0)
        self.assertEqual(empty["status"].shape, (0,))
        self.assertEqual(fmp.step(1, 0, 0, 0)["status"], "no_touchdown")  # integers are numbers

    def test_bad_arguments_name_the_argument(self):
        for error, name, args in [
            (ValueError, "xd", (1.1, np.zeros((2, 2)), 0.0, 0.0)),
            (ValueError, "alpha has 2 rows but y has 3", ([1.0, 1.1, 1.2], 0.0, [0.0, 0.1], 0.0)),
            (TypeError, "dL", (1.1, 0.0, 0.0, "0.05")),
            (TypeError, "y", (None, 0.0, 0.0, 0.0)),
            (TypeError, "alpha", (1.1, 0.0, np.array([True, False]), 0.0)),
            (TypeError, "xd", (1.1, [0.0, "x"], 0.0, 0.0)),
        ]:
            with self.subTest(name=name):
                with self.assertRaisesRegex(error, name):
                    fmp.step(*args)
        with self.assertRaises(TypeError):
            fmp.step(1.1, 0.0, 0.0)


class PredictTest(unittest.TestCase):
    def test_arrays_agree_with_scalars_and_the_simulator(self):
        rng = np.random.default_rng(11)
        n = 30
        # Near the running fixed point (docs/model.md §5), where steps are valid.
        y = rng.uniform(1.0, 1.1, n)
        xd = rng.uniform(0.3, 0.6, n)
        alpha = rng.uniform(0.1, 0.25, n)
        dL = rng.uniform(0.0, 0.06, n)
        p = fmp.predict(y, xd, alpha, dL)
        self.assertEqual(list(p), ["dx", "y1", "xd1", "margin"])
        for key in p:
            self.assertEqual(p[key].shape, (n,))
        for i in range(n):
            one = fmp.predict(float(y[i]), float(xd[i]), float(alpha[i]), float(dL[i]))
            for key in p:
                self.assertEqual(one[key], p[key][i], (i, key))
        sim = fmp.step(y, xd, alpha, dL)
        valid = sim["status"] == "valid"
        self.assertGreater(np.count_nonzero(valid), n // 2)
        self.assertTrue(np.all(p["margin"][valid] > -0.05))
        for key in ("dx", "y1", "xd1"):
            self.assertLess(np.max(np.abs(p[key][valid] - sim[key][valid])), 0.05, key)

    def test_float_weights_are_close_to_double(self):
        d = fmp.predict([1.05, 1.1], [0.5, 0.0], [0.19, 0.0], [0.03, 0.03])
        f = fmp.predict([1.05, 1.1], [0.5, 0.0], [0.19, 0.0], [0.03, 0.03], precision="float")
        for key in d:
            np.testing.assert_allclose(f[key], d[key], atol=1e-4)

    def test_a_failing_pair_has_a_negative_margin(self):
        self.assertEqual(fmp.step(0.85, 0.0, 0.0, 0.0)["status"], "no_touchdown")
        self.assertLess(fmp.predict(0.85, 0.0, 0.0, 0.0)["margin"], 0.0)
        self.assertGreater(fmp.predict(1.05, 0.5, 0.189, 0.0335)["margin"], 0.0)

    def test_non_finite_input_gives_nan(self):
        p = fmp.predict([1.05, math.nan], 0.5, 0.19, 0.03)
        self.assertTrue(np.isfinite(p["margin"][0]))
        for key in p:
            self.assertTrue(math.isnan(p[key][1]), key)

    def test_bad_arguments_name_the_argument(self):
        with self.assertRaisesRegex(ValueError, "precision"):
            fmp.predict(1.05, 0.5, 0.19, 0.03, precision="double64")
        with self.assertRaisesRegex(ValueError, "dL has 3 rows but y has 2"):
            fmp.predict([1.0, 1.1], 0.5, 0.19, [0.0, 0.01, 0.02])
        with self.assertRaisesRegex(ValueError, "y must be a scalar or a 1-D array"):
            fmp.predict(np.ones((3, 1)), 0.5, 0.19, 0.03)
        with self.assertRaisesRegex(TypeError, "xd"):
            fmp.predict(1.05, {"xd": 0.5}, 0.19, 0.03)


class ModuleTest(unittest.TestCase):
    def test_documented(self):
        self.assertIn("plan", fmp.__doc__)
        for f in (fmp.plan, fmp.step, fmp.predict):
            self.assertTrue(f.__doc__.startswith(f.__name__ + "("), f.__doc__[:40])
        self.assertRegex(fmp.__version__, r"^\d+\.\d+\.\d+$")
        self.assertEqual(fmp.MAX_HORIZON, 6)


if __name__ == "__main__":
    unittest.main()

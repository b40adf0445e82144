#!/usr/bin/env python3
"""Judges a HIL run (the plant's JSON summary + the candump decode summary).
  hil_check.py NAME OUT_DIR [--max-misses N] [--max-miss-pct P] [--all-answered]
               [--max-fall-pct P] [--min-junk-fps F] [--min-rejected N] [--models DIR]
Falls: --max-fall-pct is asserted only when the learned models are trained ones; while the
committed models are the PLACEHOLDER headers (synthetic data, not the simulator; see
firmware/models/fmp/models/*.hpp), falls are reported with a warning and not asserted."""
import argparse, json, os, sys

ap = argparse.ArgumentParser()
ap.add_argument("name"); ap.add_argument("out")
ap.add_argument("--max-misses", type=int, default=None)
ap.add_argument("--max-miss-pct", type=float, default=None)
ap.add_argument("--all-answered", action="store_true")
ap.add_argument("--max-fall-pct", type=float, default=None)
ap.add_argument("--min-junk-fps", type=float, default=None)
ap.add_argument("--min-rejected", type=int, default=None)
ap.add_argument("--models", default=None)
# Share of the run's ApexState / PlannedAction frames the candump log must decode. candump in
# the guest drops frames when junk traffic saturates it, so the faults run asks for less.
ap.add_argument("--min-logged-share", type=float, default=0.85)
a = ap.parse_args()
p = os.path.join(a.out, a.name)
fails = []
try:
    s = json.load(open(p + ".json"))
    d = json.load(open(p + ".decode.json"))
except Exception as e:
    print(f"hil_check[{a.name}]: FAIL: cannot read the run summaries: {e}")
    sys.exit(1)
steps = s["steps"]
print(f"hil_check[{a.name}]: steps {steps} answered {s['answered']} misses {s['deadline_misses']} "
      f"falls {s['falls']} {s['falls_by_status']} fallbacks {s['fallbacks']} {s['fallbacks_by_source']} "
      f"latency {s['latency_us']} wall {s['wall_s']} s; bus {d['frames_per_s']:.0f} frames/s "
      f"({d['load_percent_500k']:.0f} % of 500 kbit/s), foreign {d['foreign']}")
if steps <= 0: fails.append("no steps")
if s["answered"] + s["deadline_misses"] != steps: fails.append("answered + misses != steps")
if a.all_answered and s["answered"] != steps: fails.append(f"{steps - s['answered']} apexes not answered")
if a.max_misses is not None and s["deadline_misses"] > a.max_misses:
    fails.append(f"deadline misses {s['deadline_misses']} > {a.max_misses}")
if a.max_miss_pct is not None and s["deadline_misses"] > a.max_miss_pct / 100.0 * steps:
    fails.append(f"deadline misses {s['deadline_misses']} > {a.max_miss_pct} % of {steps}")
if s["status_frames"] < 0.9 * s["answered"]: fails.append("PlannerStatus missing for > 10 % of answers")
if s["send_failures"]: fails.append(f"{s['send_failures']} plant send failures")
if d["messages"]["ApexState"]["ok"] < a.min_logged_share * steps or \
        d["messages"]["PlannedAction"]["ok"] < a.min_logged_share * steps:
    fails.append("the candump log does not decode to the run's ApexState/PlannedAction frames")
if a.min_junk_fps is not None:
    span = max(d["seconds"], 1e-9)
    if d["foreign"] / span < a.min_junk_fps:
        fails.append(f"junk rate {d['foreign'] / span:.0f} frames/s < {a.min_junk_fps}")
if a.min_rejected is not None:
    node = open(p + ".node.txt").read()
    if "rejected 0 (" in node.split("ApexState")[1].split("\n")[0] and a.min_rejected > 0:
        fails.append("the node rejected no ApexState frame although faults were injected")
placeholder = False
if a.models:
    for f in ("failure_margin.hpp", "return_map.hpp"):
        try:
            placeholder |= "PLACEHOLDER" in open(os.path.join(a.models, f)).read(4000)
        except OSError:
            pass
if a.max_fall_pct is not None:
    pct = 100.0 * s["falls"] / max(steps, 1)
    if placeholder:
        print(f"hil_check[{a.name}]: WARNING: falls {s['falls']} ({pct:.2f} %) not asserted: the committed "
              f"learned models are PLACEHOLDERS (not trained on the simulator)")
    elif pct > a.max_fall_pct:
        fails.append(f"falls {s['falls']} = {pct:.2f} % > {a.max_fall_pct} %")
for f in fails: print(f"hil_check[{a.name}]: FAIL: {f}")
print(f"hil_check[{a.name}]: {'FAIL' if fails else 'PASS'}")
sys.exit(1 if fails else 0)

#!/usr/bin/env python3
"""Judges a HIL run: the plant's JSON summary (NAME.json), the node's (NAME.node.json) and the
candump decode (NAME.decode.json).
  hil_check.py NAME OUT_DIR [--all-answered] [--max-misses N] [--max-miss-pct P]
               [--max-falls N] [--max-fall-pct P] [--exact-faults] [--exact-log]
               [--min-junk-fps F] [--min-rejected N] [--min-logged-share S] [--models DIR]
               [--max-handback N] [--max-outage-answer N] [--max-late N] [--clock-steps K]
               [--min-plan-pct P]

Lockstep runs (the plant owns the bus clock) are judged on what the run controls, exactly:
  --exact-faults  every fault the plant injected is seen by the node as that fault: corrupted
                  frames and junk on its identifiers rejected by CRC, duplicates as repeated,
                  every lost ApexState answered from the predicted state, no frame stale or out
                  of sequence, every answer followed by its PlannerStatus;
  --exact-log     the candump log decodes, and its frames plus the ones candump reported
                  dropped are exactly the frames both processes sent; with no candump drops,
                  every message's count matches what was sent.
  --max-handback  the run has silences (hil_plant --silence): every silenced step was answered
                  with a fallback, and after each silence a fresh plan came within N steps.
  --max-outage-answer  the run has outages (hil_plant --node-restart / --iface-down): every
                  step of one is a miss, and after each the node answered again within N steps.
  --max-late      answers that came after their step (after an outage the node answers the
                  apexes it missed from predictions, late): at most N (default 0).
  --clock-steps   the plant stepped the bus clock K times and the node counted K clock steps.
  --min-plan-pct  at least P % of the answers were plans (not fallbacks).
Wall-clock figures (latency, junk rate) are printed, and asserted only by the real-time
options (--min-junk-fps, --min-logged-share), which no default test uses.
Falls: --max-fall-pct / --max-falls are asserted only when the learned models are trained
ones; with PLACEHOLDER headers (see firmware/models/fmp/models/*.hpp) they are reported."""
import argparse, json, os, sys

ap = argparse.ArgumentParser()
ap.add_argument("name"); ap.add_argument("out")
ap.add_argument("--max-misses", type=int, default=None)
ap.add_argument("--max-miss-pct", type=float, default=None)
ap.add_argument("--all-answered", action="store_true")
ap.add_argument("--max-fall-pct", type=float, default=None)
ap.add_argument("--max-falls", type=int, default=None)
ap.add_argument("--exact-faults", action="store_true")
ap.add_argument("--exact-log", action="store_true")
ap.add_argument("--min-junk-fps", type=float, default=None)
ap.add_argument("--min-rejected", type=int, default=None)
ap.add_argument("--models", default=None)
ap.add_argument("--min-logged-share", type=float, default=None)
ap.add_argument("--max-handback", type=int, default=None)
ap.add_argument("--max-outage-answer", type=int, default=None)
ap.add_argument("--max-late", type=int, default=0)
ap.add_argument("--clock-steps", type=int, default=None)
ap.add_argument("--min-plan-pct", type=float, default=None)
ap.add_argument("--min-goal-box", type=int, default=None)  # node plans to the goal box at least
a = ap.parse_args()
p = os.path.join(a.out, a.name)
fails = []


def load(suffix):
    try:
        with open(p + suffix) as f:
            return json.load(f)
    except Exception as e:  # noqa: BLE001 - any unreadable summary fails the check
        print(f"hil_check[{a.name}]: FAIL: cannot read {p + suffix}: {e}")
        sys.exit(1)


s = load(".json")
d = load(".decode.json")
n = load(".node.json")


def expect(what, got, want):
    if got != want:
        fails.append(f"{what}: {got}, expected {want}")


steps = s["steps"]
print(f"hil_check[{a.name}]: {s['clock']} steps {steps} answered {s['answered']} misses {s['deadline_misses']} "
      f"falls {s['falls']} {s['falls_by_status']} fallbacks {s['fallbacks']} {s['fallbacks_by_source']} "
      f"latency (wall) {s['latency_us']} wall {s['wall_s']} s; bus {d['frames_per_s']:.0f} frames/s "
      f"({d['load_percent_500k']:.0f} % of 500 kbit/s), foreign {d['foreign']}, candump dropped "
      f"{d['candump_dropped']}")
if steps <= 0: fails.append("no steps")
if s["answered"] + s["deadline_misses"] != steps: fails.append("answered + misses != steps")
if a.all_answered and s["answered"] != steps: fails.append(f"{steps - s['answered']} apexes not answered")
if a.max_misses is not None and s["deadline_misses"] > a.max_misses:
    fails.append(f"deadline misses {s['deadline_misses']} > {a.max_misses}")
if a.max_miss_pct is not None and s["deadline_misses"] > a.max_miss_pct / 100.0 * steps:
    fails.append(f"deadline misses {s['deadline_misses']} > {a.max_miss_pct} % of {steps}")
if s["send_failures"]: fails.append(f"{s['send_failures']} plant send failures")
if n["send_failures"]: fails.append(f"{n['send_failures']} node send failures")
if n["outbox_overflow"]: fails.append(f"node outbox overflowed {n['outbox_overflow']} times")
lock = s["clock"] == "lockstep"
if lock:
    expect("acknowledgement timeouts", s["lockstep"]["ack_timeouts"], 0)
    expect("PlannerStatus frames", s["status_frames"], s["answered"] + s["late_answers"] + s["early_answers"])
    expect("early answers", s["early_answers"], 0)
    # Node frames are outside the fault model and junk never uses their identifiers, so the
    # plant rejects none of them, also across a node restart (E2E re-synchronised on booting).
    expect("node frames the plant rejected", s["rx_rejected"], 0)
    if s["late_answers"] > a.max_late: fails.append(f"late answers {s['late_answers']} > {a.max_late}")
elif s["status_frames"] < 0.9 * s["answered"]:
    fails.append("PlannerStatus missing for > 10 % of answers")

if a.min_plan_pct is not None and s["plans"] < a.min_plan_pct / 100.0 * max(1, s["answered"]):
    fails.append(f"plans {s['plans']} of {s['answered']} answers, below {a.min_plan_pct} %")
if a.min_goal_box is not None and n.get("goal_box", 0) < a.min_goal_box:
    fails.append(f"node plans to the goal box {n.get('goal_box', 0)}, expected at least {a.min_goal_box}")

fm = s["faults_by_message"]
junk = s["junk"]
A, G = fm["ApexState"], fm["GoalCommand"]
stop_frames = 3  # ApexState Mode = stopped at the end, outside the fault model
end_marker = 1   # hil_closed_loop.sh's frame 0x7FF after the run: candump has logged up to it
if a.exact_faults:
    if not lock: fails.append("--exact-faults needs a lockstep run")
    na, ng, nh = n["apex"], n["goal"], n["plant_heartbeat"]
    lost_apex = A["dropped"] + A["corrupted"]
    print(f"hil_check[{a.name}]: injected ApexState {A}, GoalCommand {G}, junk {junk}")
    print(f"hil_check[{a.name}]: node ApexState {na}, GoalCommand {ng}, PlantHeartbeat {nh}, "
          f"fallback reasons {n['fallback_reasons']}")
    expect("ApexStates sent", A["sent"], steps)
    expect("node ApexState CRC rejections (corrupted + junk)", na["crc"], A["corrupted"] + junk["ApexState"])
    expect("node ApexState repeated (duplicates)", na["repeated"], A["duplicated"])
    # The node reads exactly one stop frame: it exits on it.
    expect("node ApexState accepted (sent - lost + 1 stop)", na["accepted"], steps - lost_apex + 1)
    expect("node stop frames", n["stopped"], 1)
    expect("node GoalCommand CRC rejections (corrupted + junk)", ng["crc"], G["corrupted"] + junk["GoalCommand"])
    expect("node GoalCommand repeated (duplicates)", ng["repeated"], G["duplicated"])
    expect("node GoalCommand accepted", ng["accepted"], G["sent"] - G["dropped"] - G["corrupted"])
    expect("node PlantHeartbeat CRC rejections (junk)", nh["crc"], junk["PlantHeartbeat"])
    for name, c in (("ApexState", na), ("GoalCommand", ng), ("PlantHeartbeat", nh)):
        for k in ("wrong_length", "out_of_range", "wrong_sequence", "stale"):
            expect(f"node {name} {k}", c[k], 0)
    expect("node PlantHeartbeat repeated", nh["repeated"], 0)
    expect("node answers", n["answered"], steps)
    expect("answers from the predicted state (lost ApexStates)", n["fallback_reasons"]["missing_state"], lost_apex)
    expect("node foreign frames (kernel filter)", n["foreign"], 0)
    expect("node unexpected frames", n["unexpected"], 0)
    if A["sent"] and lost_apex == 0 and A["duplicated"] == 0 and A["delayed"] == 0:
        fails.append("--exact-faults on a run without ApexState faults")

if a.max_handback is not None:
    sil = s["silence"]
    print(f"hil_check[{a.name}]: silences {sil}")
    if sil["windows"] == 0 or sil["steps"] == 0: fails.append("--max-handback on a run without silences")
    expect("silenced steps answered with a fallback", sil["fallback_answers"], sil["steps"])
    if not 0 <= sil["handback_max_steps"] <= a.max_handback:
        fails.append(f"a fresh plan {sil['handback_max_steps']} steps after a silence > {a.max_handback}")

if a.max_outage_answer is not None:
    o = s["outage"]
    print(f"hil_check[{a.name}]: outages {o}; node clock steps {n.get('clock_steps')}, "
          f"interface down seen {n.get('interface_down')}")
    if o["windows"] == 0 or o["steps"] == 0: fails.append("--max-outage-answer on a run without outages")
    expect("outage steps that are misses", o["misses"], o["steps"])
    if not 0 <= o["answer_after_max_steps"] <= a.max_outage_answer:
        fails.append(f"answered again {o['answer_after_max_steps']} steps after an outage > {a.max_outage_answer}")
    if o["iface_downs"] > 0 and n.get("interface_down", 0) < 1:
        fails.append("the interface went down but the node never saw it")

if a.clock_steps is not None:
    expect("bus clock steps applied", s["clock_steps"], a.clock_steps)
    expect("node clock steps", n.get("clock_steps"), a.clock_steps)

if a.exact_log:
    logged = d["frames"]
    # Frames refused while the interface was down never reached the bus.
    sent = s["frames_sent"] + n["sent"] - n.get("sends_while_down", 0) + end_marker
    print(f"hil_check[{a.name}]: candump logged {logged} + dropped {d['candump_dropped']} frames; "
          f"sent: plant {s['frames_sent']} + node {n['sent']} + end marker = {sent}")
    expect("unparsable candump lines", d["unparsed"], 0)
    expect("logged + candump-dropped frames", logged + d["candump_dropped"], sent)
    m = d["messages"]
    refused = s["outage"]["sends_while_down"]
    if refused:
        print(f"hil_check[{a.name}]: {refused} plant sends refused while the interface was down: "
              "per-message log counts not compared")
    elif d["candump_dropped"] == 0:
        on_bus_apex = A["sent"] - A["dropped"] + A["duplicated"] + stop_frames
        expect("logged ApexState ok", m["ApexState"]["ok"], on_bus_apex - A["corrupted"])
        expect("logged ApexState CRC rejections", m["ApexState"]["crc"], A["corrupted"] + junk["ApexState"])
        expect("logged GoalCommand ok", m["GoalCommand"]["ok"], G["sent"] - G["dropped"] + G["duplicated"] - G["corrupted"])
        expect("logged GoalCommand CRC rejections", m["GoalCommand"]["crc"], G["corrupted"] + junk["GoalCommand"])
        expect("logged PlannedAction ok", m["PlannedAction"]["ok"], n["answered"])
        expect("logged PlannerStatus ok", m["PlannerStatus"]["ok"], n["answered"])
        expect("logged PlannerHeartbeat ok", m["PlannerHeartbeat"]["ok"], n["heartbeats"])
        if lock:
            expect("logged foreign frames (junk + end marker)", d["foreign"], junk["foreign"] + end_marker)
        for name in ("PlannedAction", "PlannerStatus", "PlannerHeartbeat"):
            expect(f"logged {name} rejections", m[name]["rejected"], 0)
    else:
        print(f"hil_check[{a.name}]: candump dropped {d['candump_dropped']} frames: per-message log counts not compared")
elif a.min_logged_share is not None:
    if d["messages"]["ApexState"]["ok"] < a.min_logged_share * steps or \
            d["messages"]["PlannedAction"]["ok"] < a.min_logged_share * steps:
        fails.append("the candump log does not decode to the run's ApexState/PlannedAction frames")
if a.min_junk_fps is not None:
    span = max(d["seconds"], 1e-9)
    if d["foreign"] / span < a.min_junk_fps:
        fails.append(f"junk rate {d['foreign'] / span:.0f} frames/s < {a.min_junk_fps}")
if a.min_rejected is not None and n["apex"]["rejected"] < a.min_rejected:
    fails.append(f"the node rejected {n['apex']['rejected']} ApexState frames < {a.min_rejected}")
placeholder = False
if a.models:
    for f in ("failure_margin.hpp", "return_map.hpp"):
        try:
            with open(os.path.join(a.models, f)) as fh:
                placeholder |= "PLACEHOLDER" in fh.read(4000)
        except OSError:
            pass
pct = 100.0 * s["falls"] / max(steps, 1)
if a.max_fall_pct is not None or a.max_falls is not None:
    if placeholder:
        print(f"hil_check[{a.name}]: WARNING: falls {s['falls']} ({pct:.2f} %) not asserted: the committed "
              f"learned models are PLACEHOLDERS (not trained on the simulator)")
    else:
        if a.max_fall_pct is not None and pct > a.max_fall_pct:
            fails.append(f"falls {s['falls']} = {pct:.2f} % > {a.max_fall_pct} %")
        if a.max_falls is not None and s["falls"] > a.max_falls:
            fails.append(f"falls {s['falls']} > {a.max_falls}")
for f in fails: print(f"hil_check[{a.name}]: FAIL: {f}")
print(f"hil_check[{a.name}]: {'FAIL' if fails else 'PASS'}")
sys.exit(1 if fails else 0)

#!/usr/bin/env python3
"""Checks what a figure did under the pen, from `penmime run --log` logs
(the pelvis's world position "root" and the character frame's "yaw"):
  slow_stroke         forward (+Z) at 1.0 m/s +- 5 %, heading within 10 deg
  hover_still         drift <= 1 cm/s and <= 2 deg/s
  curved_left_stroke  turns left by 25 % either side of STUDIO_TURN degrees
  toward_user         (when the set steps back) facing changes <= 15 deg
  recipe_behaviour.py LOG_DIR [STUDIO_TURN]"""
import json
import math
import os
import sys


def frames(path):
    with open(path) as f:
        return [json.loads(line) for line in f if '"root"' in line]


def travel(rows, t0, t1):
    w = [r for r in rows if t0 <= r["t"] <= t1]
    a, b = w[0], w[-1]
    dx, dz = b["root"][0] - a["root"][0], b["root"][2] - a["root"][2]
    return math.hypot(dx, dz) / (b["t"] - a["t"]), math.degrees(math.atan2(dx, dz))


def main():
    logs = sys.argv[1]
    studio_turn = float(sys.argv[2]) if len(sys.argv) > 2 else 108.0
    failures = []

    def check(ok, text):
        print(("ok   " if ok else "FAIL ") + text)
        if not ok:
            failures.append(text)

    rows = frames(os.path.join(logs, "slow_stroke.jsonl"))
    speed, heading = travel(rows, 1.5, 4.0)  # the stroke runs 0.5-4.5 s at 1.0 m/s
    check(abs(speed - 1.0) <= 0.05, "slow_stroke: %.3f m/s (1.0 +- 5 %%)" % speed)
    check(abs(heading) <= 10, "slow_stroke: heading %.1f deg (within 10)" % heading)

    rows = frames(os.path.join(logs, "hover_still.jsonl"))
    span = rows[-1]["t"] - rows[0]["t"]
    drift = math.hypot(rows[-1]["root"][0] - rows[0]["root"][0],
                       rows[-1]["root"][2] - rows[0]["root"][2]) / span
    turn = abs(rows[-1]["yaw"] - rows[0]["yaw"]) / span
    check(drift <= 0.01, "hover_still: drift %.4f m/s (at most 0.01)" % drift)
    check(turn <= 2, "hover_still: turning %.2f deg/s (at most 2)" % turn)

    rows = frames(os.path.join(logs, "curved_left_stroke.jsonl"))
    turned = rows[-1]["yaw"] - rows[0]["yaw"]
    check(abs(turned - studio_turn) <= 0.25 * studio_turn,
          "curved_left_stroke: turned %.1f deg (studio %.1f +- 25 %%)" % (turned, studio_turn))

    path = os.path.join(logs, "toward_user.jsonl")
    rows = frames(path) if os.path.exists(path) else []
    if any(r["module"] == "step_back" for r in rows):
        change = abs(rows[-1]["yaw"] - rows[0]["yaw"])
        limit = float(os.environ.get("STEP_FACING_LIMIT", "15"))
        check(change <= limit, "toward_user: facing changed %.1f deg (at most %g)" % (change, limit))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

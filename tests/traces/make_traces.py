#!/usr/bin/env python3
"""Writes the behaviour-scenario pen traces of tests/traces/ (DESIGN §2 format).

Each trace is a stroke as a person would draw it on a tablet, sampled at
200 Hz: positions in mm (x to the right, y toward the user), pressure 0..1,
tilt in degrees. Run it from this folder to regenerate the files:
    python3 make_traces.py
"""

import math
import random

RATE = 200.0


class Trace:
    def __init__(self, x=150.0, y=150.0):
        self.t, self.x, self.y = 0.0, x, y
        self.lines = []

    def sample(self, pressure=0.0, tilt_x=0.0, tilt_y=0.0, in_range=True):
        buttons = 1 if pressure > 0 else 0
        self.lines.append("%.3f,%.3f,%.3f,%.4f,%.2f,%.2f,%d,%d" % (
            self.t, self.x, self.y, pressure, tilt_x, tilt_y, buttons, 1 if in_range else 0))
        self.t += 1 / RATE

    def move(self, vx, vy, seconds, **kw):
        """Straight motion at (vx, vy) mm/s."""
        for _ in range(int(seconds * RATE)):
            self.x += vx / RATE
            self.y += vy / RATE
            self.sample(**kw)
        return self

    def hold(self, seconds, **kw):
        return self.move(0, 0, seconds, **kw)

    def arc(self, speed, degrees_per_second, seconds, heading=0.0):
        """A curve at `speed` mm/s; heading 0 is away from the user (-y), positive turns left."""
        for _ in range(int(seconds * RATE)):
            heading += math.radians(degrees_per_second) / RATE
            # Left on the tablet is -x; away from the user is -y.
            self.x -= speed * math.sin(heading) / RATE
            self.y -= speed * math.cos(heading) / RATE
            self.sample()
        return self

    def press(self, pressure, rise, hold, fall):
        """Pressure up over `rise` s, held, down over `fall` s; the pen stays still."""
        steps = max(1, int(rise * RATE))
        for k in range(1, steps + 1):
            self.sample(pressure=pressure * k / steps)
        self.hold(hold, pressure=pressure)
        steps = max(1, int(fall * RATE))
        for k in range(steps - 1, -1, -1):
            self.sample(pressure=pressure * k / steps)
        return self

    def write(self, name):
        with open(name + ".pen.csv", "w") as f:
            f.write("# penmime pen trace 1\n# %s (tests/traces/make_traces.py)\n" % name)
            f.write("t,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n")
            f.write("\n".join(self.lines) + "\n")


# The S-shaped corridor of issue 23 (tests/unit/absolute_mode_test.cpp):
# its centreline x = A sin(2 pi z / WAVE) on the floor for z in 0..WAVE
# (8.03 m long), drawn on a large tablet (311 x 216 mm) at 0.04 m of floor
# per mm, the figure's start under the pen at START; tablet +x is world -X,
# tablet +y world -Z (DESIGN §2).
CORRIDOR_A, CORRIDOR_WAVE = 0.9, 7.0
CORRIDOR_SCALE, CORRIDOR_START = 0.04, (155.5, 195.0)


def corridor_trace(speed, seed, tremor, drift):
    """The corridor's centreline drawn with the tip down at `speed` mm/s (a
    hand slows in the bends, by up to a fifth), with a tremor of `tremor` mm
    per sample and a slow wander of up to `drift` mm, seeded."""
    rng = random.Random(seed)
    # The centreline as a fine polyline on the tablet, by arc length.
    points = []
    for k in range(7001):
        z = CORRIDOR_WAVE * k / 7000
        x = CORRIDOR_A * math.sin(2 * math.pi * z / CORRIDOR_WAVE)
        points.append((CORRIDOR_START[0] - x / CORRIDOR_SCALE, CORRIDOR_START[1] - z / CORRIDOR_SCALE))
    lengths = [0.0]
    for a, b in zip(points, points[1:]):
        lengths.append(lengths[-1] + math.hypot(b[0] - a[0], b[1] - a[1]))
    trace = Trace(*CORRIDOR_START)
    trace.hold(0.5)
    wander = [0.0, 0.0]
    phase = rng.uniform(0, 2 * math.pi)
    s, k = 0.0, 0
    press = 0.4
    while k < len(points) - 1:
        z = CORRIDOR_WAVE * k / 7000
        bend = abs(math.sin(2 * math.pi * z / CORRIDOR_WAVE))
        s += speed * (1 - 0.2 * bend) / RATE
        while k < len(points) - 1 and lengths[k + 1] <= s:
            k += 1
        u = 0.0 if k == len(points) - 1 else (s - lengths[k]) / (lengths[k + 1] - lengths[k])
        a, b = points[k], points[min(k + 1, len(points) - 1)]
        for i in range(2):
            wander[i] = 0.995 * wander[i] + rng.gauss(0, drift * 0.1)
        phase += 2 * math.pi * 0.7 / RATE
        trace.x = a[0] + u * (b[0] - a[0]) + wander[0] + rng.gauss(0, tremor)
        trace.y = a[1] + u * (b[1] - a[1]) + wander[1] + rng.gauss(0, tremor)
        trace.sample(pressure=press + 0.05 * math.sin(phase))
    trace.hold(0.3, pressure=press)
    trace.hold(0.5)
    return trace


def main():
    Trace().hold(3.0).write("hover_still")
    Trace().hold(0.5).move(0, -50, 4.0).hold(1.0).write("slow_stroke")        # 1.0 m/s
    Trace().hold(0.5).move(0, -175, 3.0).hold(1.0).write("fast_stroke")       # 3.5 m/s
    Trace().hold(0.5).move(0, -60, 1.0).arc(60, 30, 4.0).hold(1.0).write("curved_left_stroke")
    Trace().hold(0.5).move(0, -60, 2.5).move(0, 60, 3.0).hold(1.0).write("opposite_stroke")
    Trace().hold(0.5).press(0.8, 0.8, 2.0, 0.8).hold(1.0).write("press_and_hold")
    Trace().hold(0.5).press(0.8, 0.04, 0.08, 0.02).hold(2.5).write("quick_press_release")
    Trace().hold(0.5).move(-60, 0, 1.5).hold(1.5).write("sideways_left")
    Trace().hold(0.5).move(60, 0, 1.5).hold(1.5).write("sideways_right")
    Trace().hold(0.5).move(0, 60, 1.5).hold(1.5).write("toward_user")
    Trace().hold(0.5).move(0, -5, 0.4).move(-60, 0, 1.2).hold(2.0).write("forward_then_sideways")
    tilt = Trace()
    tilt.hold(0.5)
    for _ in range(int(1.5 * RATE)):
        tilt.sample(tilt_y=-30)  # top leaning away from the user: bend forward
    for _ in range(int(1.5 * RATE)):
        tilt.sample(tilt_x=25)   # top leaning right: tilt right
    tilt.hold(0.5)
    for _ in range(int(2.0 * RATE)):
        tilt.y -= 50 / RATE      # walking, leaning back: stretch
        tilt.sample(tilt_y=30)
    tilt.hold(1.0).write("pen_tilt")
    Trace().hold(0.5).move(0, -60, 2.0).move(0, -60, 2.5, in_range=False).write("leaves_range")
    corridor_trace(25, 1, 0.1, 0.5).write("corridor_slow")
    corridor_trace(30, 2, 0.1, 0.5).write("corridor_natural")
    corridor_trace(35, 3, 0.1, 0.5).write("corridor_brisk")
    corridor_trace(30, 4, 0.25, 1.0).write("corridor_shaky")


if __name__ == "__main__":
    main()

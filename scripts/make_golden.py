"""Writes the golden scenes (tests/golden/): a handful of scenes covering
free flight, a tethered dragonfly, a route with a hover, cruising, both
perches (one taking off again), a six-dragonfly crossing with avoidance and
three sharing one route (a moving hover point, a start delay, a route
offset, a perch taken in turn), and the dynamic attitude's flights, with the
arrays and report the core gives for them. tests/python/test_golden.py
checks that the core still gives exactly these bits.

Regenerate them only when behaviour changes on purpose, and say why in the
commit (a refactor must leave them as they are):

    .venv/bin/python scripts/make_golden.py                  # all of them
    .venv/bin/python scripts/make_golden.py six_crossing     # only those named
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))

import numpy as np  # noqa: E402

import courses  # noqa: E402
import dragonfly_core as dc  # noqa: E402

GOLDEN = os.path.join(HERE, "..", "tests", "golden")
# What differs between runs of the same scene: left out of the golden reports.
UNSTABLE = ("wall_seconds", "real_time_factor")


def golden_scenes():
    """name -> scene dict."""
    azuma = [0.27, 0.0, 0.4676537180435969]  # 0.54 m/s at 60 deg above the horizontal
    free = courses.scene([
        {"name": "free", "position": [0, 0, 1], "velocity": azuma, "pitch_deg": 10.0},
        {"name": "turned", "position": [1, 0, 1], "heading_deg": 35.0, "pitch_deg": -4.0, "bank_deg": 7.0},
        {"name": "tethered", "position": [0, 1, 1], "velocity": azuma, "pitch_deg": 10.0, "tethered": True},
    ], 0.5, 1000.0)
    odd_fps = courses.scene([{"name": "odd", "position": [0, 0, 1], "velocity": [0.3, 0, 0]}], 0.5, 7.0)
    hover = courses.hover(fps=100.0)
    cruise = courses.cruise(1, fps=50.0)
    perches = courses.scene([
        {"name": "prone", "position": [0, 0, 1], "route": courses.perch("prone")["dragonflies"][0]["route"]},
        {"name": "hanging", "position": [0, 3, 1], "route": [
            {"kind": "waypoint", "position": [1.5, 3, 1]},
            {"kind": "perch", "position": [3.0, 3, 0.5], "style": "hanging"}]},
        {"name": "takes off", "position": [0, -3, 1], "route": [
            {"kind": "perch", "position": [1.0, -3, 0.5], "style": "prone", "duration": 1.5},
            {"kind": "waypoint", "position": [2.5, -3, 1.0]}]},
    ], 10.0, 100.0)
    six = courses.six_crossing(fps=50.0)
    return {"free_flight": free, "odd_fps": odd_fps, "hover": hover, "cruise": cruise, "perches": perches,
            "six_crossing": six, "shared_routes": shared_routes(), "dynamic": dynamic(azuma)}


def dynamic(azuma):
    """The dynamic attitude (attitude from torques, docs/model.md): open loop
    and tethered, a hover on the way to a waypoint, and a prone perch taken,
    held (the grip) and left, in still air."""
    dyn = {"attitude_model": "dynamic"}
    return courses.scene([
        {"name": "free", "position": [0, 0, 1], "velocity": azuma, "pitch_deg": 10.0, "params": dyn},
        {"name": "tethered", "position": [0, 1, 1], "velocity": azuma, "pitch_deg": 10.0, "tethered": True,
         "params": dyn},
        {"name": "hovers", "position": [0, 2, 1], "params": dyn, "route": [
            {"kind": "hover", "position": [0.5, 2, 1.1], "duration": 1.0},
            {"kind": "waypoint", "position": [1.5, 2.3, 1.0]}]},
        {"name": "perches", "position": [0, -2, 1], "params": dyn, "route": [
            {"kind": "perch", "position": [1.0, -2, 0.5], "style": "prone", "duration": 1.0},
            {"kind": "waypoint", "position": [2.0, -2, 1.0]}]},
    ], 6.0, 100.0)


def shared_routes():
    """Three dragonflies on one route round a hover point that drifts, one
    starting later, one offset to the side, two sharing a perch in turn."""
    route = [{"kind": "waypoint", "position": [1.5, 0.0, 1.2]},
             {"kind": "hover", "target": "drifting", "duration": 1.5},
             {"kind": "perch", "position": [3.0, 1.0, 0.6], "style": "prone", "duration": 1.0},
             {"kind": "waypoint", "target": "leaving"}]
    scene = courses.scene([
        {"name": "first", "position": [0, 0, 1], "route": route},
        {"name": "later", "position": [-0.3, 0.25, 1], "start_delay": 1.0, "route": route},
        {"name": "beside", "position": [-0.3, -0.25, 1], "route_offset": [0, -0.6, 0], "route": route},
    ], 20.0, 50.0)
    scene["targets"] = [
        {"name": "drifting", "time": [1.0, 6.0], "position": [[2.5, 0.5, 1.2], [2.7, 0.8, 1.3]]},
        {"name": "leaving", "time": [0.0], "position": [[4.0, 2.0, 1.0]]},
    ]
    return scene


def stable_report(report):
    return {k: v for k, v in report.items() if k not in UNSTABLE}


def main(names):
    os.makedirs(GOLDEN, exist_ok=True)
    scenes = golden_scenes()
    unknown = set(names) - set(scenes)
    if unknown:
        sys.exit(f"no golden scene named {', '.join(sorted(unknown))} (known: {', '.join(scenes)})")
    for name, scene in scenes.items():
        if names and name not in names:
            continue
        result = dc.simulate(scene)
        np.savez_compressed(os.path.join(GOLDEN, name + ".npz"), **result.arrays)
        with open(os.path.join(GOLDEN, name + ".json"), "w", encoding="utf-8") as f:
            json.dump({"scene": scene, "report": stable_report(result.report)}, f, indent=1)
            f.write("\n")
        print(f"{name}: {result['position'].shape}")


if __name__ == "__main__":
    main(sys.argv[1:])

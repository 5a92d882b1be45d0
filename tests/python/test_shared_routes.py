"""Shared routes that keep spacing (docs/steering.md, "Many dragonflies"):
avoidance while holding a point (eq. 24's displacement of the held point),
start delays, route offsets and a perch taken in turn. The checks are
geometric facts (separations, where eq. 24's displacement balances) and the
times and places the user asked for, never the core's own construction."""

import numpy as np
import pytest

import courses
import dragonfly_core as dc
from courses import QUEUE_PERCH, separations, shared_route, sharing_a_hover_point
from flight import DEFAULTS

# Every scene flown with each attitude model (conftest.py: the dynamic model's known failures).
pytestmark = pytest.mark.usefixtures("attitude_model")

REACH = DEFAULTS["reach_radius"]
AVOID = DEFAULTS["avoid_radius"]


def scene(dragonflies, duration, fps):
    return {"version": 1, "duration": duration, "fps": fps, "dragonflies": dragonflies}


def test_ten_dragonflies_on_one_shared_route_keep_apart_and_all_finish():
    r = dc.simulate(shared_route())
    closest = separations(r["position"]).min()
    assert closest >= 0.02, f"the smallest separation is {100 * closest:.1f} cm"
    finished = []
    for d in r.report["dragonflies"]:
        assert d["skipped"] == [], (d["name"], d["skipped"])
        assert all(item["reached"] is not None for item in d["route"]), d["name"]
        hover = d["route"][2]["hover"]
        assert hover["end"] - hover["start"] == pytest.approx(2.0, abs=2e-3)
        finished.append(d["route"][-1]["reached"])
    # measured: 6.0 cm apart at the closest, the last one done at 16.7 s
    assert max(finished) < 20.0, f"the last one finished at {max(finished):.1f} s"
    print(f"smallest separation {100 * closest:.1f} cm, all done at {max(finished):.1f} s")


def test_the_same_shared_route_gives_the_same_bits_on_any_thread_count():
    one, two = (dc.simulate(shared_route(fps=20.0, duration=10.0), threads=n) for n in (1, 2))
    for name in ("position", "quaternion", "state"):
        assert np.array_equal(one[name], two[name]), name


HOVER_POINT = np.array(courses.SHARED_HOVER_POINT)


@pytest.mark.parametrize("n, spacing", [(2, AVOID / 2), (3, 2 * AVOID / 3)])
def test_dragonflies_holding_one_point_settle_side_by_side(n, spacing):
    """Eq. 24's Vca moves each held point away from the others: holding
    still, each is where its displaced point is. Two settle where
    s = 2 s (1 - s/r), r/2 apart; three on an equilateral triangle where
    R = 2 s (1 - s/r) cos 30 deg with R = s / sqrt 3, 2r/3 apart; both
    centred on the point."""
    r = dc.simulate(sharing_a_hover_point(n))
    final = r["position"][:, -1]
    apart = separations(r["position"][:, -1:])[:, 0]
    assert apart == pytest.approx(spacing, abs=0.002), apart  # measured within 0.4 mm
    assert np.linalg.norm(final.mean(axis=0) - HOVER_POINT) < 0.002
    assert np.all(r["state"][:, -1] == 1)
    assert all(d["route"][0]["hover"]["start"] < 3.0 for d in r.report["dragonflies"])  # each is still, at its place


def test_without_the_displacement_they_pile_up_on_the_point():
    """avoid_hold_share 0: the held points stay where they are, and the
    dragonflies hold the same point, millimetres apart (as before the
    displacement)."""
    r = dc.simulate(sharing_a_hover_point(2, avoid_hold_share=0.0))
    assert separations(r["position"][:, -1:])[0, 0] < 0.01


DELAY = 2.0


def start_delay_runs():
    """One route flown with a start delay of DELAY and without: (late, now)."""
    route = [{"kind": "waypoint", "position": [1.5, 0, 1.1]}, {"kind": "hover", "position": [2.5, 0, 1.2], "duration": 0.5}]

    def fly(**extra):
        return dc.simulate(scene([{"name": "a", "position": [0, 0, 1], "route": route, **extra}], 6.0, 200.0))

    return fly(start_delay=DELAY), fly()


def test_a_start_delay_holds_the_start_position_then_flies_the_route():
    late, now = start_delay_runs()
    t, p = late["time"], late["position"][0]
    waiting = t < DELAY
    moved = np.linalg.norm(p[waiting] - [0, 0, 1], axis=1).max()
    assert moved < 0.02, f"moved {1000 * moved:.0f} mm before the delay ended"  # measured 9 mm
    assert np.all(late["state"][0, waiting] == 1)  # hovering
    assert np.linalg.norm(p[-1] - p[waiting][-1]) > 1.0  # then it flies
    # it flies the same route, the delay later (it started hovering both times)
    shift = late.report["dragonflies"][0]["route"][0]["reached"] - now.report["dragonflies"][0]["route"][0]["reached"]
    assert shift == pytest.approx(DELAY, abs=0.05), shift  # measured 2.016 s
    assert late.report["dragonflies"][0]["start_delay"] == DELAY


OFFSET = np.array([0.3, -0.4, 0.2])
OFFSET_POINT = np.array([1.5, 0.0, 1.1])
OFFSET_TRACK = {"name": "M", "time": [0.0, 6.0], "position": [[0.5, 1.0, 1.0], [0.8, 1.0, 1.0]]}


def route_offset_run():
    """A hover point and a moving waypoint flown with OFFSET: the run and the
    hover's RMS distance (m) from the point plus the offset."""
    route = [{"kind": "hover", "position": list(OFFSET_POINT), "duration": 3.0}, {"kind": "waypoint", "target": "M"}]
    d = {"name": "a", "position": [0, 0, 1], "route_offset": list(OFFSET), "route": route}
    r = dc.simulate({**scene([d], 10.0, 200.0), "targets": [OFFSET_TRACK]})
    hover = r.report["dragonflies"][0]["route"][0]["hover"]
    t, p = r["time"], r["position"][0]
    during = (t >= hover["start"]) & (t <= hover["end"])
    return r, np.sqrt(np.mean(np.linalg.norm(p[during] - (OFFSET_POINT + OFFSET), axis=1) ** 2))


def test_a_route_offset_moves_every_point_static_or_moving():
    r, rms = route_offset_run()
    assert rms < 0.003, f"{1000 * rms:.1f} mm RMS off the offset point"  # measured 1.2 mm
    report = r.report["dragonflies"][0]
    assert report["route"][0]["position"] == pytest.approx(list(OFFSET_POINT + OFFSET))
    # the moving target's point is offset too: reached within reach of it
    # (where the target was then, plus the offset)
    waypoint = report["route"][1]
    there = courses.track_position(OFFSET_TRACK, waypoint["reached"]) + OFFSET
    assert np.linalg.norm(np.array(waypoint["reached_at"]) - there) < REACH
    assert report["route_offset"] == pytest.approx(list(OFFSET))


@pytest.mark.parametrize("style", ["prone", "hanging"])
def test_a_later_arrival_waits_for_the_perch_then_lands(style):
    """Three dragonflies, one perch, each sitting 1.5 s: one at a time, each
    landing only after the one before has taken off, the others waiting."""
    r = dc.simulate(courses.perch_queue(style))
    perches = [d["route"][0] for d in r.report["dragonflies"]]
    assert all(p["perched"] is not None and p["took_off"] is not None for p in perches), perches
    turns = sorted(perches, key=lambda p: p["perched"])
    for before, after in zip(turns, turns[1:]):
        assert after["perched"] > before["took_off"], (before, after)  # never two on it
        assert after["waits"] and after["waits"][-1]["end"] >= before["took_off"]  # it waited its turn
    assert "waits" not in turns[0]
    for p in perches:
        assert np.linalg.norm(np.subtract(p["perched_at"], QUEUE_PERCH)) < 0.01
    assert all(d["route"][1]["reached"] is not None for d in r.report["dragonflies"])
    closest = separations(r["position"]).min()
    assert closest > 0.10, f"{100 * closest:.0f} cm apart at the closest"  # measured 27 (prone), 16 cm (hanging)

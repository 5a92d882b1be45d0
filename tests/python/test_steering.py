"""Steering and behaviour through the module (docs/steering.md; the paper's sections 4 to 6): the
courses of the paper's figures 25 to 28, with numbers a user would check."""

import numpy as np
import pytest

import courses
import dragonfly_core as dc
from courses import COURSE, FAST_ZIGZAG, waypoints
from flight import DEFAULTS, MASS

# Every scene flown with each attitude model (conftest.py: the dynamic model's known failures).
pytestmark = pytest.mark.usefixtures("attitude_model")

REACH = DEFAULTS["reach_radius"]


def fly(route, duration, fps=500.0, seed=0, **dragonfly):
    return dc.simulate(courses.single(route, duration, fps, seed, **dragonfly))


def attitude_angles(q):
    """Pitch (long axis against the horizontal) and bank (lateral axis against
    the horizontal, positive lowering the right wing) of w, x, y, z quaternions."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    body_x_z = 2 * (x * z - w * y)
    body_y_z = 2 * (y * z + w * x)
    return np.degrees(np.arcsin(body_x_z)), np.degrees(np.arcsin(body_y_z))


def beat_average(values, fps, frequency):
    """Means over windows of one beat; window j covers samples j .. j + n - 1."""
    n = max(1, int(round(fps / frequency)))
    kernel = np.ones(n) / n
    return np.array([np.convolve(values[:, c], kernel, mode="valid") for c in range(values.shape[1])]).T, n


def test_course_of_five_points_reached_in_order_within_the_limits():
    r = dc.simulate(courses.course())
    report = r.report["dragonflies"][0]
    times = [item["reached"] for item in report["route"]]
    assert None not in times, report["route"]
    assert times == sorted(times) and report["skipped"] == []
    position = r["position"][0]
    for item, point in zip(report["route"], COURSE):
        assert np.linalg.norm(np.array(item["reached_at"]) - point) < REACH
    # the sharp turn between the close points 1 and 2 (0.45 m apart, 45 then 84 deg)
    assert np.linalg.norm(np.subtract(COURSE[2], COURSE[1])) < 0.5
    pitch, bank = attitude_angles(r["quaternion"][0])
    assert np.abs(pitch).max() <= DEFAULTS["pitch_limit_deg"] + 1e-9
    assert np.abs(bank).max() <= DEFAULTS["bank_limit_deg"] + 1e-9
    assert np.abs(bank).max() > 10  # it does bank into the turns
    # eq. 20: halfway along the climbing first segment (0.4 m up over 2 m), on the straight line
    horizontal_to_p0 = np.hypot(position[:, 0] - 2.0, position[:, 1])
    halfway = np.argmax(horizontal_to_p0 <= 1.0)
    assert halfway > 0 and r["time"][halfway] < times[0]
    assert abs(position[halfway, 2] - 1.2) < 0.10, position[halfway]


def test_banking_matters_on_a_fast_turning_course():
    banked = dc.simulate(courses.fast_zigzag(DEFAULTS["bank_limit_deg"])).report["dragonflies"][0]
    flat = dc.simulate(courses.fast_zigzag(0.0))
    flat_report = flat.report["dragonflies"][0]
    assert banked["skipped"] == [] and all(item["reached"] for item in banked["route"])
    # without banking it skids wide of at least one point: never within reach, skipped
    assert flat_report["skipped"], flat_report["route"]
    missed = flat_report["skipped"][0]
    closest = np.linalg.norm(flat["position"][0] - FAST_ZIGZAG[missed], axis=1).min()
    assert closest > REACH
    pitch, bank = attitude_angles(flat["quaternion"][0])
    assert np.abs(bank).max() < 1e-9


HOVER_POINT = np.array(courses.HOVER_POINT)


def _hover_gait_trim():
    """The stroke plane at which the hover gait, tethered at rest, has no
    fore-aft force (found here, apart from the pilot)."""
    from flight import beat_mean_force, bisect

    return bisect(lambda sp: beat_mean_force({"fore_stroke_plane_deg": sp, "gait": "hover"})[0],
                  DEFAULTS["stroke_plane_min_deg"], DEFAULTS["stroke_plane_max_deg"], 0.1)


def test_hover_brakes_holds_still_then_goes_on():
    fps = 1000.0
    r = dc.simulate(courses.hover(fps))
    report = r.report["dragonflies"][0]
    hover = report["route"][1]["hover"]
    t, position, velocity = r["time"], r["position"][0], r["velocity"][0]
    distance = np.linalg.norm(position - HOVER_POINT, axis=1)
    stroke_plane = np.degrees(r["wing_angles"][0, :, 0, 0])
    # brakes inside hover_radius: the stroke plane, at its travel angle there
    # (the forward and the hover gait's cruising angles blended as the gait
    # is), tilts back below the angle at which the hover gait holds still
    inside = np.argmax(distance < DEFAULTS["hover_radius"])
    gait = r["gait"][0, inside]
    travel = (1 - gait) * DEFAULTS["cruise_stroke_plane_deg"] + gait * DEFAULTS["hover_cruise_stroke_plane_deg"]
    assert stroke_plane[inside] == pytest.approx(travel, abs=1.0)
    assert stroke_plane[inside:int(hover["start"] * fps)].min() < _hover_gait_trim()
    # holds for the duration: within 3 cm RMS, beat-averaged speed under 5 cm/s
    assert hover["end"] - hover["start"] == pytest.approx(3.0, abs=2e-3)
    # (at the instant hover["end"] it has left the hover: a sample falling on
    # it shows the dragonfly flying on)
    during = (t >= hover["start"]) & (t < hover["end"])
    assert np.sqrt(np.mean(distance[during] ** 2)) < 0.03
    mean_velocity, n = beat_average(velocity, fps, r["frequency"][0, during].mean())
    held = during[: len(during) - n + 1] & during[n - 1:]  # beat windows wholly inside the hover
    assert held.sum() > 2500
    assert np.linalg.norm(mean_velocity[held], axis=1).max() < 0.05
    assert np.all(r["state"][0, during] == 1)
    # then goes on
    assert report["route"][2]["reached"] > hover["end"]


def _path_length(position):
    return float(np.linalg.norm(np.diff(position, axis=0), axis=1).sum())


def test_cruising_zigzags_by_seed_between_distant_points():
    straight = dc.simulate(courses.cruise(0, enabled=False))
    lengths = {}
    for seed in (1, 2):
        r = dc.simulate(courses.cruise(seed))
        report = r.report["dragonflies"][0]
        reached = report["route"][0]["reached"]
        assert reached is not None and report["skipped"] == []
        flown = r["position"][0][r["time"] <= reached]
        lengths[seed] = _path_length(flown)
        assert lengths[seed] >= 1.15 * 6.0, lengths[seed]
        # straight runs between sub-points: h within [cruise_run_min, cruise_run_max]
        subs = [np.array(s["position"]) for s in report["sub_points"]]
        assert len(subs) >= 3 and all(s["role"] == "cruise" for s in report["sub_points"])
        for a, b in zip([np.array([0.0, 0.0, 1.0])] + subs[:-1], subs):
            assert DEFAULTS["cruise_run_min"] - 1e-9 <= np.linalg.norm(b - a) <= DEFAULTS["cruise_run_max"] + 1e-9
        assert all(s["reached"] is not None for s in report["sub_points"])
    assert lengths[1] != lengths[2]  # another seed, another path
    again = dc.simulate(courses.cruise(1))
    first = dc.simulate(courses.cruise(1))
    assert np.array_equal(again["position"], first["position"])  # the same seed, the same bits
    # without cruising the flight is straight
    reached = straight.report["dragonflies"][0]["route"][0]["reached"]
    assert _path_length(straight["position"][0][straight["time"] <= reached]) < 1.01 * 6.0
    assert straight.report["dragonflies"][0]["sub_points"] == []


PERCH = np.array(courses.PERCH)


def _perch(style):
    fps = 1000.0
    r = dc.simulate(courses.perch(style, fps))
    item = r.report["dragonflies"][0]["route"][1]
    assert item["perched"] is not None, item
    landed = int(np.ceil(item["perched"] * fps))
    position = r["position"][0]
    final = position[-1]
    assert np.linalg.norm(final - PERCH) < 0.01  # stops within 1 cm of the perch
    assert np.all(r["velocity"][0, landed:] == 0.0)  # and sits still, speed zero
    assert np.all(position[landed:] == final)
    assert np.all(r["state"][0, landed:] == 2)
    # the approach over its last 10 cm
    distance = np.linalg.norm(position[:landed] - PERCH, axis=1)
    start = np.nonzero(distance > 0.10)[0][-1]
    approach = final - position[start]
    elevation = np.degrees(np.arctan2(abs(approach[2]), np.hypot(approach[0], approach[1])))
    wings = r["wing_angles"][0, -1]
    return r, elevation, approach, wings


def test_prone_perch_descends_from_above():
    r, elevation, approach, wings = _perch("prone")
    assert elevation >= 60.0, elevation  # within 30 deg of vertical
    assert approach[2] < 0  # downwards
    report = r.report["dragonflies"][0]
    assert [s["role"] for s in report["sub_points"]] == ["perch_approach"]
    assert report["sub_points"][0]["position"][2] > PERCH[2]  # the sub-point above it
    # wings come to rest: beating stopped, spread (stroke plane across the
    # body), the hindwings' offset that of the gait they rest in
    assert r["amplitude"][0, -1] == 0.0
    gait = r["gait"][0, -1]
    offset = (1 - gait) * DEFAULTS["hind_stroke_plane_offset_deg"] + gait * DEFAULTS["hover_hind_stroke_plane_offset_deg"]
    assert np.allclose(np.degrees(wings[:, 0]), [90.0, 90.0, 90.0 + offset, 90.0 + offset])
    assert report["final_state"] == "perched"


def test_hanging_perch_comes_in_from_the_side():
    r, elevation, approach, wings = _perch("hanging")
    assert elevation <= 30.0, elevation  # within 30 deg of horizontal
    report = r.report["dragonflies"][0]
    sub = np.array(report["sub_points"][0]["position"])
    assert sub[2] == pytest.approx(PERCH[2]) and np.hypot(*(sub - PERCH)[:2]) > 0.1  # in front, level
    pitch, _ = attitude_angles(r["quaternion"][0, -1])
    assert pitch == pytest.approx(DEFAULTS["hanging_pitch_deg"], abs=0.5)  # hangs from its grip
    assert report["final_state"] == "perched"


def test_perch_with_a_duration_takes_off_again():
    route = [{"kind": "perch", "position": [1.0, 0, 0.5], "style": "prone", "duration": 1.5},
             {"kind": "waypoint", "position": [2.5, 0, 1.0]}]
    r = fly(route, 12.0, fps=200)
    report = r.report["dragonflies"][0]
    perch = report["route"][0]
    assert perch["took_off"] - perch["perched"] >= 1.5
    assert report["route"][1]["reached"] > perch["took_off"]
    # the wings never jump: perched, taking off and flying again, the stroke
    # plane turns no faster than its rate, plus, for the hindwings, the
    # gait's change of their offset
    angles = r["wing_angles"][0]
    offsets = abs(DEFAULTS["hover_hind_stroke_plane_offset_deg"] - DEFAULTS["hind_stroke_plane_offset_deg"])
    fastest = DEFAULTS["stroke_plane_rate_deg"] + DEFAULTS["gait_rate"] * offsets  # deg/s
    assert np.abs(np.diff(angles[:, :2, 0], axis=0)).max() < np.radians(DEFAULTS["stroke_plane_rate_deg"] / 200 * 1.01)
    assert np.abs(np.diff(angles[:, 2:, 0], axis=0)).max() < np.radians(fastest / 200 * 1.01)


def _head_on(avoid_radius):
    r = dc.simulate(courses.head_on(avoid_radius))
    return r, np.linalg.norm(r["position"][0] - r["position"][1], axis=1).min()


def test_head_on_pair_avoids_each_other():
    avoided, closest = _head_on(DEFAULTS["avoid_radius"])
    assert closest > 0.05, closest
    assert all(d["route"][0]["reached"] for d in avoided.report["dragonflies"])
    _, collided = _head_on(0.0)
    assert collided < 0.01, collided


def test_six_dragonflies_on_crossing_routes_finish_or_report_skips():
    r = dc.simulate(courses.six_crossing())
    p = r["position"]
    closest = min(np.linalg.norm(p[i] - p[j], axis=1).min() for i in range(6) for j in range(i + 1, 6))
    assert closest > 0.05, closest
    # The routes are level (at 1 to 1.25 m): swerving round each other, the
    # lowest sinks 12 cm (measured), none falls.
    heights = np.array([d["route"][-1]["position"][2] for d in r.report["dragonflies"]])
    sunk = heights - p[:, :, 2].min(axis=1)
    assert sunk.max() < 0.15, sunk
    for d in r.report["dragonflies"]:
        for item in d["route"]:
            assert (item["reached"] is not None) != item["skipped"], (d["name"], item)


def test_steered_flight_still_moves_only_by_the_integrated_force():
    r = fly(waypoints(COURSE[:3]), 5.0, fps=12000.0)
    t, v, f = r["time"], r["velocity"][0], r["force"][0]
    acceleration = f / MASS + np.array([0.0, 0.0, -DEFAULTS["gravity"]])
    step = np.diff(v, axis=0) - acceleration[:-1] * (t[1] - t[0])
    assert np.abs(step).max() < 1e-12


def test_report_lists_every_event():
    route = [{"kind": "waypoint", "position": [1.5, 0, 1]},
             {"kind": "hover", "position": [2.5, 0, 1.2], "duration": 1.0},
             {"kind": "perch", "position": [3.5, 0, 0.6], "style": "prone"}]
    report = fly(route, 14.0, fps=100).report["dragonflies"][0]
    waypoint, hover, perch = report["route"]
    assert waypoint["reached"] < hover["reached"] <= hover["hover"]["start"] < hover["hover"]["end"]
    assert hover["hover"]["end"] < perch["perched"] == perch["reached"]
    assert report["sub_points"][0]["for_item"] == 2
    assert report["final_state"] == "perched"

"""The test courses of the steering and behaviour, as scene dicts: shared by
the tests (test_steering.py, test_wind.py) and the scripts that plot them
(scripts/plot_courses.py, plot_perch_breeze.py: docs/figures), so that the
figures show exactly what the tests check."""

import numpy as np

DURATION_COURSE = 14.0


def scene(dragonflies, duration, fps, seed=0):
    return {"version": 1, "seed": seed, "duration": duration, "fps": fps, "dragonflies": dragonflies}


def waypoints(points):
    return [{"kind": "waypoint", "position": list(p)} for p in points]


def single(route, duration, fps, seed=0, **dragonfly):
    return scene([{"name": "dragonfly", "position": [0, 0, 1], "route": route, **dragonfly}], duration, fps, seed)


# Five points at different heights; 1 and 2 are 0.45 m apart with a 45 and an
# 84 degree turn (the paper's Fig. 25 is this kind of course).
COURSE = [(2.0, 0.0, 1.4), (3.5, 0.5, 1.7), (3.7, 0.9, 1.6), (2.0, 2.0, 1.0), (0.0, 1.5, 1.3)]


def course(fps=500.0):
    return single(waypoints(COURSE), DURATION_COURSE, fps)


# A fast zigzag: 1.4 m legs turning by 90 degrees, flown at about 1.5 m/s.
FAST_ZIGZAG = [(1.5, 0, 1.0), (2.5, 1.0, 1.1), (1.5, 2.0, 1.0), (2.5, 3.0, 1.1), (1.5, 4.0, 1.0)]


def fast_zigzag(bank_limit_deg, fps=500.0):
    params = {"cruise_stroke_plane_deg": 70.0, "bank_limit_deg": bank_limit_deg}
    return single(waypoints(FAST_ZIGZAG), 12.0, fps, params=params)


HOVER_POINT = (3.0, 0.0, 1.2)


def hover(fps=1000.0):
    route = [{"kind": "waypoint", "position": [1.5, 0, 1]},
             {"kind": "hover", "position": list(HOVER_POINT), "duration": 3.0},
             {"kind": "waypoint", "position": [4.5, 0, 1]}]
    return single(route, 12.0, fps)


CRUISE_TARGET = (6.0, 0.0, 1.0)


def cruise(seed, enabled=True, fps=200.0):
    return single([{"kind": "waypoint", "position": list(CRUISE_TARGET)}], 14.0, fps, seed=seed, cruise=enabled)


PERCH = (3.0, 0.0, 0.5)


def perch(style, fps=1000.0):
    route = [{"kind": "waypoint", "position": [1.5, 0, 1]},
             {"kind": "perch", "position": list(PERCH), "style": style}]
    return single(route, 10.0, fps)


def head_on(avoid_radius, fps=1000.0):
    params = {"avoid_radius": avoid_radius}
    a = {"name": "a", "position": [0, 0, 1], "route": waypoints([(4, 0, 1)]), "params": params}
    b = {"name": "b", "position": [4, 0, 1], "heading_deg": 180, "route": waypoints([(0, 0, 1)]), "params": params}
    return scene([a, b], 8.0, fps)


def six_crossing(fps=200.0):
    """Six dragonflies from a 2 m circle to the opposite side, all through the
    middle (the paper's Fig. 28)."""
    dragonflies = []
    for i in range(6):
        a = 2 * np.pi * i / 6
        start = [2 * np.cos(a), 2 * np.sin(a), 1 + 0.05 * i]
        end = [-2 * np.cos(a), -2 * np.sin(a), 1 + 0.05 * i]
        dragonflies.append({"name": f"dragonfly {i + 1}", "position": start, "heading_deg": float(np.degrees(a) + 180),
                            "route": waypoints([(0.5 * end[0], 0.5 * end[1], end[2]), end])})
    return scene(dragonflies, 12.0, fps)


def body_pitch(quaternion):
    """The long axis's angle above the horizontal (deg), per sample of w, x, y, z."""
    w, x, y, z = np.asarray(quaternion).T
    return np.degrees(np.arcsin(np.clip(2 * (x * z - w * y), -1.0, 1.0)))


def level_cruise(simulate, stroke_plane_deg):
    """Piloted level travel towards a far point at this cruising stroke
    plane, seconds 4 to 6: ground speed (m/s), mean beat frequency (Hz),
    amplitude factor and forewing stroke plane to the horizontal (deg)."""
    route = [{"kind": "waypoint", "position": [30.0, 0.0, 1.0]}]
    r = simulate(single(route, 6.0, 100.0, params={"cruise_stroke_plane_deg": stroke_plane_deg}))
    t, p = r["time"], r["position"][0]
    a, b = np.searchsorted(t, 4.0), np.searchsorted(t, 6.0)
    inclination = np.degrees(r["wing_angles"][0, a:b, 0, 0]) - body_pitch(r["quaternion"][0, a:b])
    return (float(np.hypot(*(p[b, :2] - p[a, :2])) / (t[b] - t[a])), float(r["frequency"][0, a:b].mean()),
            float(r["amplitude"][0, a:b].mean()), float(inclination.mean()))


# Cruising stroke planes whose level cruise spans about 0.5 to 1.5 m/s.
CRUISE_STROKE_PLANES = (50.0, 62.0, 75.0)


# One route shared by ten dragonflies (docs/steering.md, "Many dragonflies"):
# two waypoints, a hover point held for 2 s, a waypoint.
SHARED_ROUTE = [
    {"kind": "waypoint", "position": [2.0, 0.0, 1.2]},
    {"kind": "waypoint", "position": [3.0, 1.0, 1.2]},
    {"kind": "hover", "position": [3.0, 2.5, 1.2], "duration": 2.0},
    {"kind": "waypoint", "position": [1.5, 3.0, 1.0]},
]


def shared_route(fps=200.0, duration=30.0, stagger=0.125):
    """Two staggered rows of five, 25 cm apart in a row and 28 cm from the
    neighbours in the other (stagger 0: a square grid), all flying
    SHARED_ROUTE from t = 0."""
    starts = [[-0.25 * row, 0.25 * (col - 2) + stagger * row, 1.0] for row in range(2) for col in range(5)]
    return scene([{"name": f"d{i}", "position": p, "route": SHARED_ROUTE} for i, p in enumerate(starts)], duration, fps)


SHARED_HOVER_POINT = (1.0, 0.0, 1.2)


def sharing_a_hover_point(n, fps=50.0, **params):
    """n dragonflies from a 0.6 m circle round one hover point, holding it."""
    dragonflies = []
    for i in range(n):
        a = 2 * np.pi * i / n
        dragonflies.append({"name": f"p{i}", "position": [1.0 + 0.6 * np.cos(a), 0.6 * np.sin(a), 1.0],
                            "route": [{"kind": "hover", "position": list(SHARED_HOVER_POINT), "duration": 60.0}],
                            **({"params": params} if params else {})})
    return scene(dragonflies, 12.0, fps)


QUEUE_PERCH = (2.0, 0.0, 0.6)


def perch_queue(style, fps=200.0):
    """Three dragonflies, one perch, each sitting 1.5 s, then a waypoint."""
    route = [{"kind": "perch", "position": list(QUEUE_PERCH), "style": style, "duration": 1.5},
             {"kind": "waypoint", "position": [3.5, 0.5, 1.0]}]
    starts = [[0, 0, 1], [-0.3, 0.25, 1.0], [-0.3, -0.25, 1.0]]
    return scene([{"name": f"p{i}", "position": s, "route": route} for i, s in enumerate(starts)], 30.0, fps)


# A hover point that starts moving at 2 s and stops at 8 s: 0.24 m along a
# rising diagonal, 4 cm/s (docs/steering.md, "Moving targets").
DRIFTING = {"name": "P.3", "time": [2.0, 8.0], "position": [[1.0, 0.0, 1.2], [1.18, 0.1, 1.32]]}


def drifting_hover(fps=200.0):
    s = single([{"kind": "hover", "target": "P.3", "duration": 60.0}], 10.0, fps)
    return {**s, "targets": [DRIFTING]}


def track_position(track, t):
    """Where a moving target is at times t: linear between its samples, held
    outside them (numpy's interpolation, apart from the core's)."""
    position = np.asarray(track["position"], dtype=float)
    return np.stack([np.interp(t, track["time"], position[:, k]) for k in range(3)], axis=-1)


def separations(position):
    """The distance between every pair of dragonflies at every sample: (pairs, samples)."""
    n = position.shape[0]
    return np.array([np.linalg.norm(position[i] - position[j], axis=1) for i in range(n) for j in range(i + 1, n)])


# A prone perch at (1, 0, 0.5) m, approached along +x and left for a point
# beyond, in a steady wind (None: still air): test_wind.py's breeze from
# every side and scripts/plot_perch_breeze.py.
BREEZE_PERCH = (1.0, 0.0, 0.5)


def prone_perch_in_breeze(wind_velocity, duration=12.0, fps=100.0):
    route = [{"kind": "perch", "position": list(BREEZE_PERCH), "style": "prone", "duration": 1.0},
             {"kind": "waypoint", "position": [2.0, 0.0, 1.0]}]
    s = scene([{"name": "d", "position": [0, 0, 1], "route": route}], duration, fps)
    if wind_velocity is not None:
        s["wind"] = {"velocity": list(wind_velocity)}
    return s

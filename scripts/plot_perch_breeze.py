"""Plots a prone perch come down on in a 0.3 m/s breeze from four sides and
in still air (docs/steering.md, "Wind"; the scenes of
tests/python/test_wind.py's test_a_prone_perch_is_landed_on_in_a_breeze_from_any_side):
height and heading against time, the landings marked.

    .venv/bin/python scripts/plot_perch_breeze.py [docs/images/perch-breeze.png]
"""

import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "python"))

import courses  # noqa: E402
import dragonfly_core as dc  # noqa: E402

BREEZES = [("still air", None), ("from behind", [0.3, 0, 0]), ("from ahead", [-0.3, 0, 0]),
           ("from the right", [0, 0.3, 0]), ("from the left", [0, -0.3, 0])]


def main(out):
    fig, (height, heading) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for label, wind in BREEZES:
        r = dc.simulate(courses.prone_perch_in_breeze(wind, duration=9.0))
        t, p, q = r["time"], r["position"][0], r["quaternion"][0]
        w, x, y, z = q.T
        h = np.degrees(np.unwrap(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))))
        landed = r.report["dragonflies"][0]["route"][0]["reached"]
        line, = height.plot(t, p[:, 2], label=f"{label}: lands at {landed:.2f} s")
        height.axvline(landed, color=line.get_color(), lw=0.8, ls=":")
        heading.plot(t, h, color=line.get_color())
        if wind:  # into the breeze, on the heading's own turn
            upwind = math.degrees(math.atan2(-wind[1], -wind[0]))
            upwind += 360.0 * round((h[int(landed * 100)] - upwind) / 360.0)
            heading.axhline(upwind, color=line.get_color(), lw=0.6, ls="--")
    height.axhline(0.5, color="k", lw=0.6)
    height.set_ylabel("height (m)")
    height.set_title("A prone perch at (1, 0, 0.5) m, approached along +x, in a 0.3 m/s breeze")
    height.legend(fontsize=8)
    heading.set_ylabel("heading (deg; dashed: into the breeze)")
    heading.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "docs", "images", "perch-breeze.png"))

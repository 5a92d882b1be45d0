"""The step batched across dragonflies (cpp/core/batch.hpp; docs/DEVELOPERS.md,
"The batch layout") records the same arrays, bit for bit, as each dragonfly
stepped alone: DRAGONFLY_SIMD=off against the scalar kernel and every SIMD
width this processor runs, on 1 and 2 threads, for a scene of eleven
dragonflies of all three species (a batch of eight and one of three, so the
batch size does not divide the count), open loop and on routes, one tethered
and one in the dynamic attitude (which steps alone), in still air and in a
gusty wind with a local source; and the same eleven all in the dynamic
attitude (batches of their own: the forces batched, the rigid body and its
inner loop stepped per dragonfly) in the wind. The golden scenes hold
with the batch off as they do with it on (test_golden.py)."""

import json
import os

import numpy as np
import pytest

import dragonfly_core as dc

GOLDEN = os.path.join(os.path.dirname(__file__), "..", "golden")
SPECIES = ("sympetrum_frequens", "anax_parthenope_julius", "wang_russell_2007")
WIDTHS = ("scalar", "sse2", "avx2", "avx512")


def mixed_scene():
    flies = []
    for i in range(11):
        d = {"name": f"d{i}", "species": SPECIES[i % 3], "position": [0.4 * i, 0.1 * (i % 4), 1.0],
             "velocity": [1.5 if i % 3 == 0 else 0.0, 0.0, 0.0], "params": {}}
        if i % 4 == 1:
            d["params"]["force_fit"] = "wang2004"
        if i % 4 == 2:
            d["params"]["hover_force_fit"] = "dickinson1999"
        if i % 2 == 1:
            d["route"] = [{"kind": "waypoint", "position": [0.4 * i + 1.0, 0.3, 1.2]},
                          {"kind": "hover", "position": [0.4 * i + 0.3, -0.2, 1.0], "duration": 0.1}]
        if i == 4:
            d["tethered"] = True
        if i == 7:
            d["params"]["attitude_model"] = "dynamic"
        flies.append(d)
    return {"version": 1, "seed": 5, "duration": 0.3, "fps": 120.0, "dragonflies": flies}


@pytest.fixture
def simd(monkeypatch):
    """Sets DRAGONFLY_SIMD for the worlds built next."""
    return lambda value: monkeypatch.setenv("DRAGONFLY_SIMD", value)


def arrays(scene, threads):
    result = dc.simulate(scene, threads=threads)
    return {name: np.ascontiguousarray(a) for name, a in result.arrays.items()}


def assert_same_bits(a, b, where):
    assert sorted(a) == sorted(b)
    for name in a:
        assert a[name].dtype == b[name].dtype and a[name].shape == b[name].shape, (where, name)
        assert a[name].tobytes() == b[name].tobytes(), f"{where}: {name} differs"


def test_the_switch_names_the_kernel(simd):
    scene = dc.parse_scene(mixed_scene())
    simd("off")
    assert dc.World(scene, threads=1).simd == "off"
    simd("scalar")
    assert dc.World(scene, threads=1).simd == "scalar"
    for width in WIDTHS[1:]:
        simd(width)
        # A width this processor lacks falls back to the widest it has.
        assert dc.World(scene, threads=1).simd in WIDTHS[1:]
    simd("scalar")
    single = dict(mixed_scene(), dragonflies=mixed_scene()["dragonflies"][:1])
    assert dc.World(dc.parse_scene(single), threads=1).simd == "off"  # one alone steps alone


WINDY = {"velocity": [0.4, 0.2, 0.0], "gust_intensity": 0.3, "gust_length": 1.0,
         "sources": [{"position": [2.0, 0.0, 1.0], "velocity": [0.0, -0.8, 0.0], "radius": 1.0}]}


def assert_every_width_records_as_alone(simd, scene, where):
    """The scene's arrays with the batch off against every width, on 1 and 2 threads."""
    simd("off")
    alone = arrays(scene, 1)
    for width in WIDTHS:
        for threads in (1, 2):
            simd(width)
            assert_same_bits(alone, arrays(scene, threads), f"{where}{width}, {threads} threads")


@pytest.mark.parametrize("air", ["still", "windy"])
def test_batched_and_alone_record_the_same_bits(simd, air):
    scene = mixed_scene() if air == "still" else dict(mixed_scene(), wind=WINDY)
    assert_every_width_records_as_alone(simd, scene, "")


def test_dynamic_batched_and_alone_record_the_same_bits(simd):
    scene = dict(mixed_scene(), wind=WINDY, duration=0.15)
    for d in scene["dragonflies"]:
        d["params"]["attitude_model"] = "dynamic"
    simd("scalar")
    assert dc.World(dc.parse_scene(scene), threads=1).simd == "scalar"  # batched, not alone
    assert_every_width_records_as_alone(simd, scene, "dynamic, ")


@pytest.mark.parametrize("name", ["six_crossing", "shared_routes", "perches", "dynamic"])
def test_golden_scenes_hold_with_the_batch_off(simd, name):
    with open(os.path.join(GOLDEN, name + ".json"), encoding="utf-8") as f:
        golden = json.load(f)
    simd("off")
    result = dc.simulate(golden["scene"])
    with np.load(os.path.join(GOLDEN, name + ".npz")) as expected:
        for array in expected.files:
            assert expected[array].tobytes() == np.ascontiguousarray(result[array]).tobytes(), array

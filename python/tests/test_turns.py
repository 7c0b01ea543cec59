"""Steady turns from Python: Bicycle.turn and Bicycle.turn_region are the CLI's JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest

import bikestab


def test_turn_is_the_clis_json(cli):
    # The same analysis on the same doubles: compared exactly, no tolerance needed.
    want = json.loads(
        cli("turn", "benchmark", "--speed", "5 m/s", "--lean", "10 deg", "--hands-free",
            "--format", "json")
    )
    got = bikestab.load("benchmark").turn(speed="5 m/s", lean="10 deg", hands_free=True)
    assert got == want
    assert got.table is not None and "steer torque" in got.table
    # SI floats become "x unit" text that reads back to the same doubles.
    r = want["turn"]["rear_radius_m"]
    by_radius = json.loads(
        cli("turn", "benchmark", "--speed", "5 m/s", "--radius", f"{r!r} m", "--format", "json")
    )
    assert bikestab.load("benchmark").turn(speed=5.0, radius=r) == by_radius


def test_turn_region_is_the_clis_json_with_arrays(cli):
    want = json.loads(cli("turns", "benchmark", "--to", "9 m/s", "--format", "json"))
    got = bikestab.load("benchmark").turn_region(to=9.0)
    # Each boundary's points are columns of numpy arrays; back as rows they are the CLI's.
    for b in got["boundaries"]:
        cols = b["points"]
        assert all(isinstance(v, np.ndarray) for v in cols.values())
        n = len(cols["speed_m_per_s"])
        b["points"] = [{k: float(v[i]) for k, v in cols.items()} for i in range(n)]
    assert dict(got) == want
    assert abs(want["upright_weave_speed_m_per_s"] - 4.2924) < 1e-4


def test_turn_errors_name_the_keyword():
    b = bikestab.load("benchmark")
    with pytest.raises(bikestab.BikestabError, match=r'^lean "30 N"'):
        b.turn(speed=5.0, lean="30 N")
    with pytest.raises(bikestab.BikestabError, match="exactly one of lean, radius, lateral_acceleration, steer"):
        b.turn(speed=5.0)
    with pytest.raises(bikestab.BikestabError, match=r'^from_ "2 kg"'):
        b.turn_region(from_="2 kg")
    with pytest.raises(bikestab.BikestabError, match="benchmark parameters"):
        bikestab.load("baseline").turn(speed=5.0, lean=0.1)

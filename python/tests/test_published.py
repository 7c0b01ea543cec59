"""bikestab from Python against published numbers: Meijaard et al. (2007) Table 2 and the
Calspan report's Table 7 (as shared/spec/calspan-model.md reproduces it)."""

from __future__ import annotations

import numpy as np
import pytest

import bikestab

# Meijaard, Papadopoulos, Ruina & Schwab (2007), Table 2 (b, c): v, real roots, complex pair.
TABLE2 = [
    (0.0, [3.13164324790656, -3.13164324790656, 5.53094371765393, -5.53094371765393], None),
    (1.0, [-7.11008014637442, -3.13423125066578], (3.52696170990070, 0.80774027519930)),
    (2.0, [-8.67387984831735, -3.07158645641514], (2.68234517512745, 1.68066296590675)),
    (3.0, [-10.35101467245920, -2.63366137253667], (1.70675605663975, 2.31582447384325)),
    (4.0, [-12.15861426576450, -1.42944427361326], (0.41325331521125, 3.07910818603206)),
    (5.0, [-14.07838969279820, -0.32286642900409], (-0.77534188219585, 4.46486771378823)),
    (6.0, [-16.08537123098030, -0.00406690076970], (-1.52644486584142, 5.87673060598709)),
    (7.0, [-18.15788466125262, 0.10268170574766], (-2.13875644258362, 7.19525913329805)),
    (8.0, [-20.27940894394569, 0.14327879765713], (-2.69348683581097, 8.46037971396931)),
    (9.0, [-22.43788559040858, 0.15790184030917], (-3.21675402252485, 9.69377351531791)),
    (10.0, [-24.62459635017404, 0.16105338653172], (-3.72016840437287, 10.90681139476287)),
]


def table2_roots(reals, pair):
    want = [complex(r, 0.0) for r in reals]
    if pair:
        want += [complex(pair[0], pair[1]), complex(pair[0], -pair[1])]
    return want


def assert_same_roots(got, want, tol, what):
    """Every wanted root has a computed one within tol * max(|λ|, 1)."""
    assert len(got) == len(want), what
    for w in want:
        err = min(abs(g - w) for g in got)
        assert err <= tol * max(abs(w), 1.0), f"{what}: {w} off by {err:.3e}"


def test_table2_eigenvalues_to_1e12():
    # The table gives 14 decimals; the roots are computed to rounding, so 1e-12 relative to
    # max(|λ|, 1) (the capsize root at 6 m/s is -0.004, near its crossing) is what a
    # correct computation meets — the model crate's own test uses the same bound.
    bike = bikestab.load("benchmark")
    speeds = [row[0] for row in TABLE2]
    lam = bike.eigenvalues(speeds)
    assert lam.dtype == np.complex128
    assert lam.shape == (len(TABLE2), 4)
    for (v, reals, pair), got in zip(TABLE2, lam):
        assert_same_roots(list(got), table2_roots(reals, pair), 1e-12, f"v = {v}")
        # Exactly real roots stay exactly real (no 1e-17 imaginary dust).
        assert sum(1 for z in got if z.imag == 0.0) == len(reals), f"v = {v}"


def test_eigenvalues_do_not_depend_on_the_order_of_the_speeds():
    # Each row is solved to rounding whatever the path to it: reversed and shuffled speeds
    # give the same roots (as sets) to 1e-12 relative, the solver's accuracy.
    bike = bikestab.load("benchmark")
    v = np.linspace(0.0, 10.0, 41)
    forward = bike.eigenvalues(v)
    rng = np.random.default_rng(7)
    perm = rng.permutation(len(v))
    shuffled = bike.eigenvalues(v[perm])
    for i, p in enumerate(perm):
        assert_same_roots(list(shuffled[i]), list(forward[p]), 1e-12, f"v = {v[p]}")


def test_columns_are_continuous_tracks():
    # Column k is one root followed in speed: on a fine grid no column jumps by more than
    # the roots move between neighbouring speeds (|dλ/dv| < 3 /s per m/s here, so 0.05 for
    # a 0.01 m/s step, far below the 0.6 /s gap between any two roots off the bifurcation).
    bike = bikestab.load("benchmark")
    v = np.linspace(1.0, 10.0, 901)
    lam = bike.eigenvalues(v)
    jumps = np.abs(np.diff(lam, axis=0)).max()
    assert jumps < 0.05


def test_table2a_critical_speeds():
    # Table 2 (a) to 14 digits; weave and capsize speeds are simple roots of polynomial
    # criteria solved to machine precision: 1e-12 relative.
    ix = bikestab.load("benchmark").indices()
    assert ix["weave_speed_m_per_s"] == pytest.approx(4.29238253634111, rel=1e-12)
    assert ix["capsize_speed_m_per_s"] == pytest.approx(6.02426201538837, rel=1e-12)
    lo, hi = ix["stable_speed_range_m_per_s"]
    assert lo == pytest.approx(4.29238253634111, rel=1e-12)
    assert hi == pytest.approx(6.02426201538837, rel=1e-12)
    # The weave bifurcation is a double root: solved by Newton on p = dp/ds = 0, which
    # converges fully; 1e-10 leaves room for the double root's conditioning.
    assert ix["oscillatory_bifurcation_speed_m_per_s"] == pytest.approx(0.68428307889246, rel=1e-10)


def test_sweep_stability_matches_table2a():
    bike = bikestab.load("benchmark")
    v = np.linspace(0.5, 9.5, 19)
    s = bike.sweep(v)
    assert s.eigenvalues.shape == (19, 4) and s.modes.shape == (19, 4)
    want = (v > 4.29238253634111) & (v < 6.02426201538837)
    assert (s.stable == want).all()
    assert (s.stable == (s.eigenvalues.real < 0).all(axis=1)).all()
    np.testing.assert_array_equal(s.eigenvalues, bike.eigenvalues(v))
    assert "weave" in set(s.modes.ravel()) and "capsize" in set(s.modes.ravel())
    weave = s.of_mode("weave")
    assert np.isnan(weave[s.modes != "weave"]).all()
    np.testing.assert_array_equal(weave[s.modes == "weave"], s.eigenvalues[s.modes == "weave"])


# The Calspan report's Table 7 (reduced expression) as shared/spec/calspan-model.md,
# "What reproduces what", reproduces it: stable range (mph), onset (mph), frequency (Hz) and
# damping at 12 mph, capsize time constant at 20 mph (s), frequency at onset (Hz).
TABLE7 = {
    "baseline": ((10.72, 16.90), 35.01, 0.57, 0.33, 8.57, 3.80),
    "short-trail": ((8.74, 10.39), 14.05, 1.24, 0.03, 3.32, 1.54),
    "long-trail": ((11.61, 19.35), 44.15, 0.46, 0.09, 38.5, 4.24),
    "steep-head": ((10.05, 16.66), 35.86, 0.63, 0.42, 10.7, 3.79),
    "shallow-head": ((11.33, 17.23), 34.11, 0.53, 0.19, 7.48, 3.79),
    "low-spin-inertia": ((14.28, 26.24), 45.55, 0.38, -0.34, None, 4.11),
    "soft-tyres": ((10.88, 16.90), 26.36, 0.52, 0.35, 8.30, 2.53),
    "light-fork": ((10.25, 16.90), 54.33, 0.57, 0.43, 8.80, 5.62),
}
MPH = 0.44704


def half_unit(x):
    """Half a unit in the last digit the spec prints (38.5 and 10.7 have one decimal)."""
    return 0.05 if x in (38.5, 10.7) else 0.005


def test_table7_via_compare():
    # Every entry is rounded to the digits shown, so a correct computation lies within half
    # a unit of the last digit and nothing looser is allowed (as the model crate's test).
    names = list(TABLE7)
    c = bikestab.load(names[0]).compare(names[1:])
    # One model (each bicycle's own, calspan-reduced): one column per bicycle, in order.
    assert len(c["columns"]) == len(names)
    by_bike = dict(zip(names, c["columns"]))
    assert all(col["model"] == "calspan-reduced" for col in c["columns"])
    for name, (rng, onset, f12, z12, tau20, fon) in TABLE7.items():
        ix = by_bike[name]
        lo, hi = ix["stable_speed_range_m_per_s"]
        assert abs(lo / MPH - rng[0]) <= 0.005 + 1e-9, name
        assert abs(hi / MPH - rng[1]) <= 0.005 + 1e-9, name
        assert abs(ix["oscillatory_onset_speed_m_per_s"] / MPH - onset) <= 0.005 + 1e-9, name
        assert abs(ix["oscillatory_natural_frequency_hz"] - f12) <= 0.005 + 1e-9, name
        assert abs(ix["oscillatory_damping_ratio"] - z12) <= 0.005 + 1e-9, name
        assert abs(ix["oscillatory_frequency_at_onset_hz"] - fon) <= 0.005 + 1e-9, name
        if tau20 is None:
            assert ix["capsize_time_constant_s"] is None, name
        else:
            assert abs(ix["capsize_time_constant_s"] - tau20) <= half_unit(tau20) + 1e-9, name

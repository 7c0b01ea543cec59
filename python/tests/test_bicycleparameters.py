"""Interop with BicycleParameters (PyPI `bicycleparameters`, 1.5.2): its own Bicycle objects,
read from the example files in shared/data/bicycleparameters/, give through
`from_bicycleparameters` the eigenvalues of its `Bicycle.eig` to 1e-8."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

import bikestab

bp = pytest.importorskip("bicycleparameters", reason="pip install bicycleparameters==1.5.2")

NAMES = ["Benchmark", "Browser"]
SPEEDS = np.linspace(0.0, 10.0, 21)


@pytest.fixture(scope="module")
def data_dir(shared, tmp_path_factory):
    """BicycleParameters wants DIR/bicycles/NAME/Parameters/NAMEBenchmark.txt."""
    root = tmp_path_factory.mktemp("bp")
    for name in NAMES:
        d = root / "bicycles" / name / "Parameters"
        d.mkdir(parents=True)
        shutil.copy(shared / "data" / "bicycleparameters" / f"{name}Benchmark.txt", d)
    return root


def bp_bicycle(name, data_dir):
    return bp.Bicycle(name, pathToData=str(data_dir))


def bp_eig(bike, speeds):
    evals, _evecs = bike.eig(speeds)
    return np.asarray(evals)


def assert_close_sets(ours, theirs, tol, what):
    # numpy's eig and our polynomial roots order the roots differently: match as sets.
    for i, (a, b) in enumerate(zip(ours, theirs)):
        assert len(a) == len(b)
        for z in b:
            err = np.min(np.abs(a - z))
            assert err <= tol * max(abs(z), 1.0), f"{what} v={SPEEDS[i]}: {z} off by {err:.2e}"


@pytest.mark.parametrize("name", NAMES)
def test_eigenvalues_equal_bicycleparameters_eig(name, data_dir):
    # Both solve the same linear Whipple model from the same parameters: numpy's LAPACK
    # eig on the 4x4 state matrix and bikestab's polynomial roots each reach ~1e-13; 1e-8
    # relative to max(|λ|, 1) is the bound and leaves room only for rounding and
    # the weave bifurcation's double root near 0.68 m/s (half the digits, ~1e-8 at worst).
    theirs_bike = bp_bicycle(name, data_dir)
    ours = bikestab.from_bicycleparameters(theirs_bike)
    assert ours.parameterization == "benchmark"
    assert_close_sets(ours.eigenvalues(SPEEDS), bp_eig(theirs_bike, SPEEDS), 1e-8, name)


@pytest.mark.parametrize("name", NAMES)
def test_the_parameter_dict_with_ufloats(name, data_dir):
    theirs_bike = bp_bicycle(name, data_dir)
    params = theirs_bike.parameters["Benchmark"]
    ours = bikestab.from_bicycleparameters(params, label=name)
    from_obj = bikestab.from_bicycleparameters(theirs_bike)
    np.testing.assert_array_equal(ours.eigenvalues(SPEEDS), from_obj.eigenvalues(SPEEDS))
    # Nominal values are the parameters; standard deviations are kept as uncertainties.
    unc = ours.uncertainties
    got = ours.parameters
    for key, value in params.items():
        if key in got:
            nominal = getattr(value, "nominal_value", value)
            std = getattr(value, "std_dev", 0.0)
            assert got[key] == float(nominal), key
            if std:
                assert unc[key] == float(std), key


def test_plain_floats_and_the_same_roots_as_the_file(data_dir, shared):
    theirs_bike = bp_bicycle("Browser", data_dir)
    plain = {k: float(getattr(v, "nominal_value", v)) for k, v in theirs_bike.parameters["Benchmark"].items()}
    ours = bikestab.from_bicycleparameters(plain, label="Browser")
    assert ours.uncertainties == {}
    from_file = bikestab.load(str(shared / "data" / "bicycleparameters" / "BrowserBenchmark.txt"))
    # The file's text and repr() of the same doubles parse to the same doubles.
    np.testing.assert_array_equal(ours.eigenvalues(SPEEDS), from_file.eigenvalues(SPEEDS))


def test_bad_objects():
    with pytest.raises(bikestab.BikestabError, match="BicycleParameters"):
        bikestab.from_bicycleparameters(object())
    with pytest.raises(bikestab.BikestabError):
        bikestab.from_bicycleparameters({"w": 1.02})
    with pytest.raises(bikestab.BikestabError, match="not a number"):
        bikestab.from_bicycleparameters({"w": "wide"})

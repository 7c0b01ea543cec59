"""The Python API: loading, variants, errors, plots, and the same JSON as the CLI."""

from __future__ import annotations

import json
import re
import shutil

import numpy as np
import pytest

import bikestab


def test_presets_and_load():
    names = bikestab.presets()
    # The CLI's `presets` list (benchmark-geometry loads too, but is not listed there).
    for n in ("baseline", "short-trail", "benchmark"):
        assert n in names
    assert bikestab.load("benchmark-geometry").parameterization == "benchmark"
    for n in names:
        b = bikestab.load(n)
        assert b.label == n
        assert b.order() == (4 if b.parameterization == "benchmark" else 6)


def test_eigenvalue_shapes_per_model():
    base = bikestab.load("baseline")
    v = np.linspace(0.5, 15.0, 30)
    assert base.eigenvalues(v).shape == (30, 6)
    assert base.eigenvalues(v, model="calspan-full").shape == (30, 6)
    bench = bikestab.load("benchmark")
    assert bench.eigenvalues(v).shape == (30, 4)
    assert bench.eigenvalues(v, model="calspan-reduced").shape == (30, 6)
    # A scalar is one speed; a list, a tuple and an int array are all array-likes.
    assert bench.eigenvalues(5.0).shape == (1, 4)
    np.testing.assert_array_equal(bench.eigenvalues([1, 2, 3]), bench.eigenvalues(np.array([1.0, 2.0, 3.0])))
    assert bench.eigenvalues([]).shape == (0, 4)


def test_threads_give_the_same_roots():
    # Rising speeds on 2 threads: every row the same roots (as a set) to 1e-12 relative to
    # max(|λ|, 1), the solver's rounding from another warm start; columns still continuous.
    bike = bikestab.load("benchmark")
    v = np.linspace(0.0, 10.0, 5000)
    one = bike.eigenvalues(v)
    two = bike.eigenvalues(v, threads=2)
    assert two.shape == one.shape
    for a, b in zip(one, two):
        assert max(min(abs(a - z)) / max(abs(z), 1.0) for z in b) <= 1e-12
    assert np.abs(np.diff(two, axis=0)).max() <= np.abs(np.diff(one, axis=0)).max() * (1 + 1e-9)
    np.testing.assert_array_equal(bike.eigenvalues(v[::-1], threads=2), bike.eigenvalues(v[::-1]))
    with pytest.raises(bikestab.BikestabError, match="threads"):
        bike.eigenvalues(v, threads=-1)


def test_eigenvalues_agree_with_roots_json():
    # The same Tracker computes both: the roots of `roots` at a speed are a row of
    # `eigenvalues` at that speed (as sets; to 1e-12 relative, the solver's accuracy,
    # since the row's path from the anchor speed differs).
    bike = bikestab.load("baseline")
    r = bike.roots("12 mph")
    row = bike.eigenvalues([12 * 0.44704])[0]
    for root in r["roots"]:
        z = complex(root["re"], root["im"])
        assert min(abs(row - z)) <= 1e-12 * max(abs(z), 1.0)


def test_errors_are_bikestab_errors_with_the_message():
    assert issubclass(bikestab.BikestabError, ValueError)
    with pytest.raises(bikestab.BikestabError, match="nope"):
        bikestab.load("nope")
    bench = bikestab.load("benchmark")
    with pytest.raises(bikestab.BikestabError, match=r"speeds\[1\]"):
        bench.eigenvalues([1.0, -2.0])
    with pytest.raises(bikestab.BikestabError, match=r"speeds\[0\]"):
        bench.eigenvalues([float("nan")])
    with pytest.raises(bikestab.BikestabError, match=r"speeds\[2\]"):
        bench.eigenvalues([1.0, 2.0, 1e6])
    with pytest.raises(bikestab.BikestabError, match="1-D"):
        bench.eigenvalues(np.ones((2, 2)))
    with pytest.raises(bikestab.BikestabError, match="not a model"):
        bench.eigenvalues([1.0], model="nonsense")
    # The Calspan models are singular at rest; the message is the model's.
    with pytest.raises(bikestab.BikestabError):
        bikestab.load("baseline").eigenvalues([0.0])
    with pytest.raises(bikestab.BikestabError, match="whipple"):
        bikestab.load("baseline").indices(model="whipple")
    with pytest.raises(bikestab.BikestabError, match="speed"):
        bench.roots("12 parsecs")
    with pytest.raises(bikestab.BikestabError, match="output"):
        bench.tf(5.0, output="pitch")
    with pytest.raises(bikestab.BikestabError, match="kind"):
        bench.plot("pie")


def test_from_toml_and_its_errors_name_the_label():
    text = bikestab.load("baseline").toml()
    b = bikestab.from_toml(text, label="mine")
    assert b.label == "mine" and b.origin == "mine.toml"
    np.testing.assert_array_equal(b.eigenvalues([5.0]), bikestab.load("baseline").eigenvalues([5.0]))
    bad = re.sub(r'(?m)^trail = ".*"$', 'trail = "3 parsec"', text)
    assert bad != text
    with pytest.raises(bikestab.BikestabError) as e:
        bikestab.from_toml(bad, label="mine")
    assert "mine.toml" in str(e.value) and "bikestab-python" not in str(e.value)


def test_with_changes_by_text_or_si():
    base = bikestab.load("baseline")
    a = base.with_(trail="2 in")
    b = base.with_(trail=0.0508)
    # 2 in is 0.0508 m exactly (0.0254 m per inch by definition, doubled exactly).
    assert a.parameters["trail"] == 0.0508 == b.parameters["trail"]
    np.testing.assert_array_equal(a.eigenvalues([5.0, 7.0]), b.eigenvalues([5.0, 7.0]))
    assert a.indices()["stable_speed_range_m_per_s"] != base.indices()["stable_speed_range_m_per_s"]
    # Aliases replace each other: head_angle for steer_axis_tilt.
    h = base.with_(head_angle="74 deg")
    assert h.parameters["steer_axis_tilt"] == pytest.approx(np.radians(16.0), rel=1e-15)
    # Unknown keys are the file's error, with the nearest key.
    with pytest.raises(bikestab.BikestabError, match="trail"):
        base.with_(trial="2 in")
    with pytest.raises(bikestab.BikestabError, match="finite"):
        base.with_(trail=float("inf"))
    with pytest.raises(bikestab.BikestabError):
        base.with_(trail=True)


@pytest.mark.parametrize("preset", ["baseline", "benchmark", "benchmark-geometry"])
def test_parameters_round_trip_exactly(preset):
    # Parameters are written back as shortest round-trip decimals in SI units, which read
    # back as the same doubles: the variant's roots are bit-for-bit the bicycle's.
    b = bikestab.load(preset)
    p = b.parameters
    assert all(isinstance(x, float) for x in p.values())
    again = b.with_(**p)
    assert again.parameters == p
    v = np.linspace(0.5, 10.0, 20)
    np.testing.assert_array_equal(again.eigenvalues(v), b.eigenvalues(v))


def test_si_floats_keep_the_bicycles_units():
    # Issue 25, item 13: an SI float was written back in SI units, so an imperial bicycle's
    # wheelbase in metres made it a metric one: its default evaluation speeds became
    # 20 km/h instead of 12 mph (oscillatory damping 0.38887 instead of 0.32574). A float
    # is now written in the unit the file already has for its key (when that reads back as
    # the same double), so the variant is the same bicycle, units and defaults included.
    b = bikestab.load("baseline")
    w = b.with_(wheelbase=b.parameters["wheelbase"])
    assert w.parameters == b.parameters
    # The same doubles and the same defaults give the same numbers to the last bit.
    assert w.indices()["oscillatory_damping_ratio"] == b.indices()["oscillatory_damping_ratio"]
    again = b.with_(**b.parameters)
    for key in ("oscillatory_damping_ratio", "defaults_used", "stable_speed_range_m_per_s"):
        assert again.indices()[key] == b.indices()[key], key
    assert 'wheelbase = "41.5 in"' in again.toml()
    # A changed value is written in the file's unit too: 0.0508 m of trail is 2 in.
    assert 'trail = "2 in"' in b.with_(trail=0.0508).toml()


def test_benchmark_variant_by_bicycleparameters_key():
    bench = bikestab.load("benchmark")
    c = bench.with_(c=0.1, mB="90 kg")
    assert c.parameters["c"] == 0.1 and c.parameters["mB"] == 90.0
    assert c.indices()["weave_speed_m_per_s"] != bench.indices()["weave_speed_m_per_s"]


def test_snapshot_of_a_file(tmp_path):
    p = tmp_path / "mine.toml"
    p.write_text(bikestab.load("baseline").toml())
    b = bikestab.load(str(p))
    before = b.eigenvalues([5.0])
    p.write_text("garbage")
    np.testing.assert_array_equal(b.eigenvalues([5.0]), before)
    assert b.label == "mine"


def test_plots_are_svg():
    base = bikestab.load("baseline")
    for kind in ("root-locus", "eigenvalues", "bode", "response", "design-chart"):
        svg = base.plot(kind, width=400, height=300)
        assert isinstance(svg, str) and svg._repr_svg_() == svg
        assert "<svg" in svg and svg.rstrip().endswith("</svg>")
    m = base.plot("map", x_steps=3, y_steps=3, width=400, height=300)
    assert "<svg" in m
    assert "<svg" in base.plot("sensitivity", width=400, height=300)
    assert "<svg" in base.plot("uncertainty", sigmas={"trail": "2 mm"}, mc_samples=50, width=400, height=300)
    assert "<svg" in base.plot("modes", model="calspan-full", speeds=["12 mph"])
    locus = bikestab.load("benchmark").plot("root-locus", others=["benchmark-geometry"], model="whipple")
    assert "<svg" in locus


def test_repr_html():
    b = bikestab.load("benchmark")
    assert "Benchmark" in b._repr_html_()
    s = b.sweep(np.linspace(1, 9, 9))
    assert "Sweep" in s._repr_html_()
    # A result is the JSON dict, and in a notebook the CLI's table.
    ix = b.indices()
    assert isinstance(ix, dict) and isinstance(ix, bikestab.Result)
    assert ix._repr_html_().startswith("<pre>") and "weave" in ix.table.lower()
    assert b.simulate(5.0, samples=11).table is None


def test_convert_gives_a_loadable_file():
    r = bikestab.load("benchmark").convert("calspan")
    assert set(r) >= {"to", "file", "losses"}
    b = bikestab.from_toml(r["file"], label="converted")
    assert b.parameterization == "calspan"


# ------------------------------------------------------------------ same JSON as the CLI


@pytest.mark.parametrize(
    "args, call",
    [
        (["indices", "baseline"], lambda: bikestab.load("baseline").indices()),
        (["indices", "benchmark"], lambda: bikestab.load("benchmark").indices()),
        (
            ["indices", "benchmark", "--model", "calspan-full", "--eval-speed", "5 m/s"],
            lambda: bikestab.load("benchmark").indices(model="calspan-full", eval_speed=5.0),
        ),
        (["roots", "baseline", "--speed", "12 mph"], lambda: bikestab.load("baseline").roots("12 mph")),
        (["roots", "benchmark", "--speed", "5 m/s"], lambda: bikestab.load("benchmark").roots(5.0)),
        (["gains", "baseline", "--speed", "10 mph"], lambda: bikestab.load("baseline").gains("10 mph")),
        (
            ["tf", "baseline", "--speed", "12 mph", "--model", "calspan-full", "--input", "lean", "--output", "roll"],
            lambda: bikestab.load("baseline").tf("12 mph", input="lean", output="roll", model="calspan-full"),
        ),
        (
            ["simulate", "baseline", "--speed", "14 mph", "--model", "calspan-full", "--samples", "101"],
            lambda: bikestab.load("baseline").simulate("14 mph", model="calspan-full", samples=101),
        ),
        (
            ["compare", "baseline", "short-trail", "long-trail"],
            lambda: bikestab.load("baseline").compare(["short-trail", bikestab.load("long-trail")]),
        ),
        (
            ["compare", "benchmark", "--model", "whipple,calspan-full"],
            lambda: bikestab.load("benchmark").compare(model=["whipple", "calspan-full"]),
        ),
        (["show", "benchmark"], lambda: bikestab.load("benchmark").show()),
        (
            ["modes", "baseline", "--speed", "12 mph", "--model", "calspan-full"],
            lambda: bikestab.load("baseline").modes("12 mph", model="calspan-full"),
        ),
        (["modes", "benchmark", "--speed", "5 m/s"], lambda: bikestab.load("benchmark").modes(5.0)),
        (["check", "baseline"], lambda: bikestab.load("baseline").check()),
        (["check", "benchmark"], lambda: bikestab.load("benchmark").check()),
        (["sensitivity", "benchmark"], lambda: bikestab.load("benchmark").sensitivity()),
        (
            ["uncertainty", "baseline", "--sigma", "trail=2 mm", "--samples", "40", "--seed", "3"],
            lambda: bikestab.load("baseline").uncertainty({"trail": "2 mm"}, samples=40, seed=3),
        ),
    ],
)
def test_same_json_as_the_cli(cli, args, call):
    # `check` exits 1 when a criterion fails; its JSON is printed all the same.
    want = json.loads(cli(*args, "--format", "json", ok_codes=(0, 1) if args[0] == "check" else (0,)))
    assert call() == want


def test_check_with_criteria_text_and_file(tmp_path):
    base = bikestab.load("baseline")
    default = base.check()
    assert isinstance(default["pass"], bool)
    with pytest.raises(bikestab.BikestabError):
        base.check(criteria_text="this is not toml [")
    with pytest.raises(bikestab.BikestabError, match="nowhere"):
        base.check(criteria=tmp_path / "nowhere.toml")


def test_same_json_as_the_cli_for_files(cli, tmp_path, shared):
    src = shared / "data" / "bicycleparameters" / "BrowserBenchmark.txt"
    path = tmp_path / "BrowserBenchmark.txt"
    shutil.copy(src, path)
    want = json.loads(cli("indices", str(path), "--format", "json"))
    assert bikestab.load(str(path)).indices() == want
    # A variant is a file the CLI reads too: same JSON for the same file.
    v = bikestab.load("baseline").with_(trail="2 in", label="two-inch")
    f = tmp_path / "two-inch.toml"
    f.write_text(v.toml())
    assert json.loads(cli("indices", str(f), "--format", "json")) == v.indices()


def test_improve_is_the_clis_and_its_file_passes(cli, tmp_path):
    # The smallest passing change of the short-trail design's trail: the same JSON as
    # `bikestab improve` (which also writes the file), and the file passes `check`.
    out = tmp_path / "better.toml"
    want = json.loads(
        cli(
            "improve", "short-trail", "--vary", "trail", "--within", "trail=0.5 in..5 in",
            "-o", str(out), "--format", "json",
        )
    )
    got = bikestab.load("short-trail").improve(["trail"], within={"trail": "0.5 in..5 in"})
    assert got == want
    assert got["pass"] is True and got["already_passed"] is False
    assert bikestab.from_toml(got["file"]).check()["pass"] is True
    assert out.read_text() == got["file"]


# ------------------------------------------------------- the nonlinear Whipple bicycle


def test_state_is_the_clis_json(cli):
    # Basu-Mandal et al. (2007) Table 1 in Meijaard's axes: the dict is the CLI's JSON,
    # compared exactly (the same analysis on the same doubles: no tolerance is needed).
    args = dict(
        lean="0.6206670416476966 rad",
        steer="-0.2311385135743 rad",
        lean_rate="-0.6068425835418 rad/s",
        steer_rate="-0.4859824687093 rad/s",
        rear_wheel_rate="-8.912989661489 rad/s",
    )
    flags = [x for k, v in args.items() for x in ("--" + k.replace("_", "-"), v)]
    want = json.loads(cli("state", "benchmark", *flags, "--format", "json"))
    got = bikestab.load("benchmark").state(**args)
    assert got == want
    assert got.table is not None and "pitch" in got.table
    # SI floats become "x unit" text that reads back to the same doubles.
    si = bikestab.load("benchmark").state(
        lean=0.6206670416476966, steer=-0.2311385135743, lean_rate=-0.6068425835418,
        steer_rate=-0.4859824687093, rear_wheel_rate=-8.912989661489,
    )
    assert si == want
    # A Calspan bicycle is refused with what the model needs.
    with pytest.raises(bikestab.BikestabError, match="benchmark parameters"):
        bikestab.load("baseline").state(speed=5.0)


def test_nonlinear_simulate_arrays_are_the_clis(cli):
    # The arrays are the CLI's JSON arrays exactly (one analysis, shortest round-trip
    # decimals both ways), and the fall event is the same.
    for speed, extra, kw in [
        ("5 m/s", ["--push", "50 N*s", "--duration", "3 s", "--samples", "61"],
         dict(push="50 N*s", duration="3 s", samples=61)),
        ("3 m/s", ["--push", "50 N*s", "--fall-lean", "20 deg", "--samples", "101"],
         dict(push=50.0, fall_lean="20 deg", samples=101)),
        ("4 m/s", ["--steer-torque", "0.5 N*m", "--excitation", "pulse", "--hold-speed", "--duration", "2 s", "--samples", "21"],
         dict(steer_torque=0.5, excitation="pulse", hold_speed=True, duration=2.0, samples=21)),
    ]:
        want = json.loads(cli("simulate", "benchmark", "--model", "whipple-nonlinear", "--speed", speed, *extra, "--format", "json"))
        got = bikestab.load("benchmark").simulate(speed, model="whipple-nonlinear", **kw)
        assert set(got["series"]) == set(want["series"])
        for k, arr in got["series"].items():
            assert isinstance(arr, np.ndarray) and arr.dtype == np.float64
            assert arr.tolist() == want["series"][k], k
        rest = {k: v for k, v in got.items() if k != "series"}
        assert rest == {k: v for k, v in want.items() if k != "series"}
    assert got["speed_mode"] == "rear-wheel-rate-held"
    with pytest.raises(bikestab.BikestabError, match="whipple-nonlinear"):
        bikestab.load("benchmark").simulate(5.0, push=50.0)


# Issue 25, item 12: arguments of the wrong kind or out of range raised OverflowError
# (negative counts and seeds, threads=2**70), were truncated (samples=2.9 gave 2), lost
# their imaginary part with only a warning, or took a bool for 1 m/s.
@pytest.mark.parametrize(
    "call",
    [
        lambda b: b.simulate(5.0, samples=-1),
        lambda b: b.simulate(5.0, samples=2.9),
        lambda b: b.simulate(5.0, samples=2**70),
        lambda b: b.uncertainty({"trail": "0.1 in"}, samples=-1),
        lambda b: b.uncertainty({"trail": "0.1 in"}, seed=-1),
        lambda b: b.uncertainty({"trail": "0.1 in"}, seed=2**64),
        lambda b: b.uncertainty({"trail": "0.1 in"}, samples=10.0),
        lambda b: b.eigenvalues([5.0], threads=2**70),
        lambda b: b.eigenvalues([5.0], threads=-1),
        lambda b: b.plot("uncertainty", of="weave-speed", seed=-1),
        lambda b: b.plot("root-locus", width=640.5),
    ],
)
def test_counts_and_seeds_are_whole_numbers_in_range(call):
    with pytest.raises(bikestab.BikestabError) as e:
        call(bikestab.load("baseline"))
    assert "from" in str(e.value), str(e.value)


@pytest.mark.parametrize(
    "speeds",
    [np.array([5.0 + 1j]), np.array([5.0 + 0j]), [5.0, 6 + 0j], np.array([True]), [True, 5.0], True, np.bool_(True)],
)
def test_speeds_are_real_numbers(speeds):
    import warnings

    b = bikestab.load("baseline")
    for f in (b.eigenvalues, b.sweep):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # refused, not merely warned about
            with pytest.raises(bikestab.BikestabError, match="real"):
                f(speeds)


def test_simulate_releases_the_gil():
    # A million samples took 1.9 s with the GIL held (a ticking thread stood still). The
    # response and its JSON text are now computed without it: a thread that ticks every
    # millisecond never waits long. 0.25 s is far above a tick and the interpreter's 5 ms
    # switch interval, far below the ~0.6 s (release build) the Rust part takes; json.loads
    # in Python holds the GIL by nature, so the Rust call is timed alone.
    import threading
    import time

    b = bikestab.load("baseline")
    gaps, stop = [], threading.Event()

    def tick():
        last = time.perf_counter()
        while not stop.is_set():
            time.sleep(0.001)
            now = time.perf_counter()
            gaps.append(now - last)
            last = now

    t = threading.Thread(target=tick)
    t.start()
    time.sleep(0.05)
    try:
        start = time.perf_counter()
        text, _ = b._b.simulate_json("5 m/s", None, "torque", "step", None, "0.5 s", "10 s", 1_000_000)
        took = time.perf_counter() - start
    finally:
        stop.set()
        t.join()
    assert len(text) > 10_000_000
    assert took > 0.25, f"too quick to tell ({took:.2f} s)"
    assert max(gaps) < 0.25, f"a tick waited {max(gaps):.2f} s of {took:.2f} s"


def test_a_million_speed_sweep_keeps_only_its_arrays():
    # 10⁶ speeds peaked at 694 MB: a labelled row per speed and a str per root. Now the
    # arrays are filled as rows are computed and mode names are shared. The arrays: roots
    # 96 MB, mode codes 6 MB, the object array of modes 48 MB, speeds 8 MB twice, stable
    # 1 MB: ~167 MB. 260 MB above the interpreter's start allows allocator slack and the
    # eigenvalue input copy; before the fix the growth was ~650 MB. In a subprocess, so the
    # peak is the sweep's own.
    import subprocess
    import sys

    script = (
        "import resource, numpy as np, bikestab\n"
        "b = bikestab.load('baseline')\n"
        "v = np.linspace(1.0, 15.0, 1_000_000)\n"
        "b.sweep(v[:10])\n"
        "before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "s = b.sweep(v)\n"
        "after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "assert s.modes.shape == (1_000_000, 6) and s.stable.dtype == bool\n"
        "print((after - before) // 1024, s.modes[500_000].tolist(), int(s.stable.sum()))\n"
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    grew_mb = int(r.stdout.split()[0])
    assert grew_mb < 260, r.stdout
    # The same labels and flags as a short sweep at those speeds.
    b = bikestab.load("baseline")
    v = np.linspace(1.0, 15.0, 1_000_000)
    short = b.sweep(v[499_990:500_010])
    assert str(short.modes[10].tolist()) in r.stdout

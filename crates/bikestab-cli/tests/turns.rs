//! Steady turns of the nonlinear Whipple bicycle as a user reaches them: `turn`, `turns`,
//! `plot turn-region` / `turn-torque`, the Whipple turn gains of `gains`, POST /api/turn and
//! /api/turns (the CLI's output byte for byte), and the errors naming their flag.

use bikestab_web::api::{handle, Command as Api};
use serde_json::{json, Value};
use std::path::PathBuf;
use std::process::{Command, Output};

fn bikestab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bikestab"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run bikestab")
}

fn ok(args: &[&str]) -> String {
    let out = bikestab(args);
    assert!(
        out.status.success(),
        "bikestab {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn fails(args: &[&str]) -> String {
    let out = bikestab(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "bikestab {args:?} should fail");
    assert!(
        !err.contains("panicked"),
        "bikestab {args:?} panicked: {err}"
    );
    assert!(
        out.stdout.is_empty(),
        "bikestab {args:?} printed output on failure"
    );
    err
}

fn json_of(args: &[&str]) -> Value {
    let mut a = args.to_vec();
    a.extend(["--format", "json"]);
    serde_json::from_str(&ok(&a)).expect("valid JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Compares with `tests/snapshots/NAME.txt`; `BIKESTAB_UPDATE_SNAPSHOTS=1` rewrites it.
fn snapshot(name: &str, text: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/snapshots")
        .join(format!("{name}.txt"));
    if std::env::var_os("BIKESTAB_UPDATE_SNAPSHOTS").is_some() {
        std::fs::write(&path, text).unwrap();
        return;
    }
    let want = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing snapshot {}", path.display()));
    assert_eq!(
        text, want,
        "snapshot {name} differs (BIKESTAB_UPDATE_SNAPSHOTS=1 to accept)"
    );
}

/// The shared data folder (`$BIKESTAB_SHARED`, else beside the repository, else
/// /work/shared) holding `rel`, as the other tests find shared data.
fn shared_dir(rel: &str) -> Option<PathBuf> {
    let beside = format!("{}/../../../shared", env!("CARGO_MANIFEST_DIR"));
    std::env::var("BIKESTAB_SHARED")
        .into_iter()
        .chain([beside, "/work/shared".to_string()])
        .map(|r| PathBuf::from(r).join(rel))
        .find(|p| p.is_dir())
}

/// The benchmark's region through the JSON: the weave and capsize boundaries leave the
/// speed axis at the linear model's exact weave and capsize speeds (4.2924 / 6.0243 m/s,
/// here from `indices`, certified roots). The turn at zero lean is upright running, so the
/// criteria there are the linear quartic's up to the Richardson Jacobian's error (~1e-10),
/// which moves a simple root by ~1e-9, and the axis crossings are bisected to the region's
/// tolerance (1e-8): 1e-6 m/s is a margin of 100 over both. The tip and the largest stable
/// lean are present, the tip at positive lean below the weave speed, and the CSV has every
/// boundary point plus the three special ones.
#[test]
fn the_benchmark_region_starts_at_the_linear_weave_and_capsize_speeds() {
    let r = json_of(&["turns", "benchmark"]);
    let ix = json_of(&["indices", "benchmark"]);
    let (weave, capsize) = (
        f(&ix["weave_speed_m_per_s"]),
        f(&ix["capsize_speed_m_per_s"]),
    );
    assert!((weave - 4.2924).abs() < 1e-4 && (capsize - 6.0243).abs() < 1e-4);
    let w = f(&r["upright_weave_speed_m_per_s"]);
    let c = f(&r["upright_capsize_speed_m_per_s"]);
    assert!((w - weave).abs() < 1e-6, "{w} vs {weave}");
    assert!((c - capsize).abs() < 1e-6, "{c} vs {capsize}");
    let bs = r["boundaries"].as_array().unwrap();
    for (kind, v) in [("weave", weave), ("capsize", capsize)] {
        let b = bs
            .iter()
            .find(|b| b["kind"] == kind && f(&b["points"][0]["lean_rad"]) == 0.0)
            .unwrap_or_else(|| panic!("a {kind} boundary from the axis"));
        assert!((f(&b["points"][0]["speed_m_per_s"]) - v).abs() < 1e-6);
        assert_eq!(b["end"], "meets-other", "{kind}");
        for p in b["points"].as_array().unwrap() {
            for k in [
                "speed_m_per_s",
                "lean_rad",
                "lateral_acceleration_m_per_s2",
                "steer_rad",
                "steer_torque_n_m",
            ] {
                assert!(f(&p[k]).is_finite(), "{kind} {k}");
            }
        }
    }
    let tip = &r["tip"];
    assert!(
        f(&tip["lean_rad"]) > 0.1 && f(&tip["speed_m_per_s"]) < weave,
        "{tip}"
    );
    let m = &r["max_stable_lean"];
    assert!(f(&m["lean_rad"]) >= f(&tip["lean_rad"]), "{m}");
    assert!(r["max_stable_lateral_acceleration"].is_object());
    // The part containing upright tops out at 12.47 deg near 4.5 m/s (the benchmark's
    // island of stable turns at large lean is reported apart, as any part's largest).
    let u = &r["upright_part_max_stable_lean"];
    assert!((f(&u["lean_rad"]).to_degrees() - 12.47).abs() < 0.01, "{u}");
    assert!(r["upright_part_max_stable_lateral_acceleration"].is_object());
    assert!(r["drive_torque_note"]
        .as_str()
        .unwrap()
        .contains("needs no drive torque"));
    let n: usize = bs
        .iter()
        .map(|b| b["points"].as_array().unwrap().len())
        .sum();
    let csv = ok(&["turns", "benchmark", "--format", "csv"]);
    // Header, the boundary points, and five special points (tip and four extremes).
    assert_eq!(csv.lines().count(), 1 + n + 5, "{}", &csv[..200]);
    assert!(csv.starts_with(
        "point,speed_m_per_s,lean_rad,lateral_acceleration_m_per_s2,steer_rad,steer_torque_n_m\n"
    ));
}

/// A turn asked by lean and the same turn asked by its radius (as the JSON printed it,
/// shortest round trip) are one turn: the radius target is solved by Newton to 1e-13 in
/// curvature, which holds the lean to ~1e-12 rad; 1e-9 leaves room for the continuation's
/// different path. The mirror turn (lean −10°) negates steer, torque, yaw rate and radius
/// (the bicycle is symmetric; the forward-difference Jacobians are not mirrored bit for
/// bit, so 1e-10) and has the same eigenvalues (1e-7: Richardson differences, ~1e-10
/// relative, on roots of size up to 14 1/s).
#[test]
fn a_turn_by_lean_by_its_radius_and_its_mirror() {
    let base = ["turn", "benchmark", "--speed", "5 m/s"];
    let by_lean = json_of(&[&base[..], &["--lean", "10 deg"]].concat());
    let r = by_lean["turn"]["rear_radius_m"].to_string();
    let by_radius = json_of(&[&base[..], &["--radius", &format!("{r} m")]].concat());
    for k in [
        "lean_rad",
        "steer_rad",
        "steer_torque_n_m",
        "yaw_rate_rad_per_s",
        "pitch_rad",
    ] {
        let (a, b) = (f(&by_lean["turn"][k]), f(&by_radius["turn"][k]));
        assert!((a - b).abs() < 1e-9, "{k}: {a} vs {b}");
    }
    assert_eq!(by_radius["given"], "radius");
    let t = &by_lean["turn"];
    assert!((f(&t["lean_rad"]) - 10f64.to_radians()).abs() < 1e-12);
    assert_eq!(by_lean["direction"], "right");
    // The benchmark at 5 m/s, 10 deg: a small counter-steer torque (left, out of the turn).
    assert!(f(&t["steer_torque_n_m"]) < 0.0);
    assert_eq!(by_lean["steer_torque"]["direction"], "out-of-the-turn");
    assert_eq!(by_lean["steer_torque"]["counter_steer_torque"], true);
    assert_eq!(by_lean["drive_torque_n_m"], 0.0);
    let st = by_lean["stability"].as_array().unwrap();
    assert_eq!(st[0]["speed_mode"], "free-rolling");
    assert_eq!(st[1]["speed_mode"], "rear-wheel-rate-held");
    assert!(st[0]["neutral_root_per_s"].as_f64().unwrap().abs() < 1e-6);
    assert!(st[1]["neutral_root_per_s"].is_null());
    for s in st {
        let modes: Vec<&str> = s["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["mode"].as_str().unwrap())
            .collect();
        assert_eq!(s["eigenvalues"].as_array().unwrap().len(), 4);
        for m in ["weave", "capsize", "castering"] {
            assert!(modes.contains(&m), "{modes:?}");
        }
        let weave = s["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["mode"] == "weave")
            .unwrap();
        assert!(f(&weave["natural_frequency_hz"]) > 0.0 && f(&weave["damping_ratio"]) > 0.0);
    }
    let mirror = json_of(&[&base[..], &["--lean", "-10 deg"]].concat());
    assert_eq!(mirror["direction"], "left");
    assert_eq!(mirror["steer_torque"]["direction"], "out-of-the-turn");
    for k in [
        "lean_rad",
        "steer_rad",
        "steer_torque_n_m",
        "yaw_rate_rad_per_s",
        "rear_radius_m",
    ] {
        let (a, b) = (f(&by_lean["turn"][k]), f(&mirror["turn"][k]));
        assert!((a + b).abs() < 1e-10 * a.abs().max(1.0), "{k}: {a} vs {b}");
    }
    for (a, b) in st.iter().zip(mirror["stability"].as_array().unwrap()) {
        let roots = |s: &Value| {
            let mut v: Vec<(f64, f64)> = s["eigenvalues"]
                .as_array()
                .unwrap()
                .iter()
                .map(|e| (f(&e["re"]), f(&e["im"])))
                .collect();
            v.sort_by(|x, y| x.partial_cmp(y).unwrap());
            v
        };
        for (x, y) in roots(a).iter().zip(roots(b)) {
            assert!(
                (x.0 - y.0).abs() < 1e-7 && (x.1 - y.1).abs() < 1e-7,
                "{x:?} {y:?}"
            );
        }
    }
}

/// `gains --model whipple` carries the Whipple model's steady turn per unit lean/steer, the
/// s → 0 limit of Meijaard's equations. The nonlinear steady turn at small lean φ approaches
/// it with relative error c φ²: the turn's equations are odd in (φ, δ, T), so the ratios are
/// even in φ. Measured, c is ≈ 10.6 for the torque per lean at 3 m/s (its largest here:
/// 1.06e-5 at φ = 1e-3) and the Newton solution is exact to ~1e-13 relative; so the
/// tolerance at φ = 1e-3 is 3e-5 (c ≤ 30), and that the error is the φ² term and not a slip
/// is checked by halving φ: the error falls by 4 (3.5 to 4.5) wherever it is above 1e-9
/// (where it is below, the linear kinematics are exact to rounding).
#[test]
fn whipple_turn_gains_are_the_nonlinear_turn_at_small_lean() {
    for v in ["3 m/s", "5 m/s", "8 m/s"] {
        let g = json_of(&["gains", "benchmark", "--speed", v, "--model", "whipple"]);
        let tg = &g["turn_gains"];
        let ratios = |lean: &str| {
            let t = json_of(&["turn", "benchmark", "--speed", v, "--lean", lean]);
            let t = &t["turn"];
            let (phi, delta) = (f(&t["lean_rad"]), f(&t["steer_rad"]));
            let a = f(&t["lateral_acceleration_m_per_s2"]);
            [
                delta / phi,
                f(&t["steer_torque_n_m"]) / phi,
                f(&t["yaw_rate_rad_per_s"]) / delta,
                a / delta,
                a / phi,
            ]
        };
        let linear = [
            f(&tg["steer_per_lean"]),
            f(&tg["torque_per_lean_n_m_per_rad"]),
            f(&tg["yaw_rate_per_steer"]),
            f(&tg["lateral_acceleration_per_steer"]),
            f(&tg["lateral_acceleration_per_lean"]),
        ];
        let (at1, at2) = (ratios("0.001 rad"), ratios("0.0005 rad"));
        for (k, what) in [
            "steer/lean",
            "torque/lean",
            "yaw rate/steer",
            "a/steer",
            "a/lean",
        ]
        .iter()
        .enumerate()
        {
            let rel = |x: f64| (x - linear[k]).abs() / linear[k].abs();
            let (e1, e2) = (rel(at1[k]), rel(at2[k]));
            assert!(
                e1 < 3e-5,
                "{v} {what}: {} vs {} ({e1:.2e})",
                at1[k],
                linear[k]
            );
            if e1 > 1e-9 {
                assert!(
                    (3.5..4.5).contains(&(e1 / e2)),
                    "{v} {what}: {e1:.3e} then {e2:.3e}"
                );
            }
        }
    }
    // The Calspan models have none.
    let g = json_of(&["gains", "baseline", "--speed", "10 mph"]);
    assert!(g["turn_gains"].is_null());
    let csv = ok(&[
        "gains",
        "benchmark",
        "--speed",
        "5 m/s",
        "--model",
        "whipple",
        "--format",
        "csv",
    ]);
    assert!(csv.contains("\nturn_torque_per_g,"), "{csv}");
}

/// The handling sweep's slope near upright (the torque at 0.01 g over 0.01) is the linear
/// steady state's to O(φ²) with φ ≈ 0.01 rad: relative 1e-4 times an O(1) coefficient, so
/// 2e-3. At 4 m/s the benchmark's torque changes sign below 0.5 g (counter-steer torque
/// near upright, below the weave speed, turns into a torque into the turn).
#[test]
fn handling_slopes_match_the_linear_model_near_upright() {
    let r = json_of(&["turns", "benchmark", "--to", "7 m/s"]);
    let curves = r["handling"]["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 3);
    for c in curves {
        let (s, l) = (f(&c["slope_n_m_per_g"]), f(&c["linear_slope_n_m_per_g"]));
        assert!((s - l).abs() < 2e-3 * l.abs(), "{c}");
        let a = c["lateral_acceleration_m_per_s2"].as_array().unwrap();
        assert_eq!(f(&a[0]), 0.0);
        assert_eq!(a.len(), c["steer_torque_n_m"].as_array().unwrap().len());
    }
    let at4 = &curves[0];
    assert_eq!(f(&at4["speed_m_per_s"]), 4.0);
    let changes = at4["sign_changes_m_per_s2"].as_array().unwrap();
    assert_eq!(changes.len(), 1, "{at4}");
    assert!(f(&changes[0]) > 0.0 && f(&changes[0]) < 0.5 * 9.81);
}

/// Every BicycleParameters benchmark file of the shared data gives a region, or a clear
/// message naming why (never a panic, never an empty answer).
#[test]
fn bicycleparameters_bicycles_give_a_region_or_a_clear_message() {
    let Some(dir) = shared_dir("data/bicycleparameters") else {
        eprintln!("skipped: no shared data/bicycleparameters");
        return;
    };
    let mut seen = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if !p.to_string_lossy().ends_with("Benchmark.txt") {
            continue;
        }
        seen += 1;
        let out = bikestab(&["turns", p.to_str().unwrap(), "--format", "json"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{}: {err}", p.display());
        if out.status.success() {
            let r: Value = serde_json::from_slice(&out.stdout).unwrap();
            assert!(r["boundaries"].is_array(), "{}", p.display());
            assert!(
                r["upright_weave_speed_m_per_s"].is_number()
                    || r["upright_capsize_speed_m_per_s"].is_number()
                    || r["boundaries"].as_array().unwrap().is_empty(),
                "{}",
                p.display()
            );
        } else {
            assert!(
                err.starts_with("error: ") && err.len() > 20,
                "{}: {err}",
                p.display()
            );
        }
    }
    assert!(seen >= 2, "BicycleParameters files in {}", dir.display());
}

/// A Calspan bicycle has no benchmark parameters: `turn` and `turns` say so and what to
/// give instead.
#[test]
fn a_calspan_bicycle_gets_the_clear_error() {
    for args in [
        &["turn", "baseline", "--speed", "5 m/s", "--lean", "10 deg"][..],
        &["turns", "baseline"][..],
    ] {
        let e = fails(args);
        assert!(
            e.contains("needs the benchmark parameters") && e.contains("this is a Calspan bicycle"),
            "{e}"
        );
    }
}

/// Errors name the flag, the value as written, the unit and what is allowed.
#[test]
fn errors_name_the_flag_value_and_what_is_allowed() {
    let t = ["turn", "benchmark", "--speed", "5 m/s"];
    for (extra, needles) in [
        (
            &["--lean", "30 N"][..],
            &["--lean \"30 N\"", "expected an angle"][..],
        ),
        (
            &["--lean", "95 deg"][..],
            &["--lean \"95 deg\"", "below 90 deg"][..],
        ),
        (
            &["--radius", "0 m"][..],
            &["--radius \"0 m\"", "must not be zero"][..],
        ),
        (
            &["--radius", "20 s"][..],
            &["--radius \"20 s\"", "length"][..],
        ),
        (
            &["--lateral-acceleration", "2 m"][..],
            &["--lateral-acceleration \"2 m\""][..],
        ),
        (
            &["--steer", "200 deg"][..],
            &["--steer \"200 deg\"", "below 180 deg"][..],
        ),
        (
            &[][..],
            &["exactly one of --lean, --radius, --lateral-acceleration, --steer"][..],
        ),
        (
            &["--lean", "1 deg", "--radius", "20 m"][..],
            &["not --lean, --radius"][..],
        ),
    ] {
        let e = fails(&[&t[..], extra].concat());
        for n in needles {
            assert!(e.contains(n), "{extra:?}: {e}");
        }
    }
    let e = fails(&["turn", "benchmark", "--speed", "0 m/s", "--lean", "1 deg"]);
    assert!(
        e.contains("--speed \"0 m/s\"") && e.contains("greater than zero"),
        "{e}"
    );
    // A turn the branch from upright does not reach names the target and where it stopped.
    let e = fails(&[
        "turn",
        "benchmark",
        "--speed",
        "5 m/s",
        "--steer",
        "170 deg",
    ]);
    assert!(e.contains("steer") && e.contains("5 m/s"), "{e}");
    for (args, needle) in [
        (
            &["turns", "benchmark", "--max-lean", "100 deg"][..],
            "--max-lean \"100 deg\"",
        ),
        (
            &["turns", "benchmark", "--from", "5 m/s", "--to", "2 m/s"][..],
            "--to \"2 m/s\"",
        ),
        (
            &["turns", "benchmark", "--from", "2 kg"][..],
            "--from \"2 kg\"",
        ),
        (
            &["turns", "benchmark", "--torque-speeds", "0 m/s"][..],
            "--torque-speeds \"0 m/s\"",
        ),
        (
            &[
                "turns",
                "benchmark",
                "--max-lateral-acceleration",
                "-1 m/s^2",
            ][..],
            "--max-lateral-acceleration \"-1 m/s^2\"",
        ),
    ] {
        let e = fails(args);
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

/// `turn` (table, by lean, with its hands-free turns) and `turns` (table) as a user sees
/// them.
#[test]
fn turn_and_turns_snapshots() {
    snapshot(
        "turn_benchmark_5ms_10deg",
        &ok(&[
            "turn",
            "benchmark",
            "--speed",
            "5 m/s",
            "--lean",
            "10 deg",
            "--hands-free",
        ]),
    );
    snapshot("turns_benchmark", &ok(&["turns", "benchmark"]));
}

/// `plot turn-region` and `plot turn-torque` write their pictures, naming the boundaries
/// weave and capsize and the speeds in the bicycle's unit.
#[test]
fn turn_plots_are_drawn() {
    let dir = std::env::temp_dir().join(format!("bikestab-turn-plots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let region = dir.join("region.svg");
    ok(&[
        "plot",
        "turn-region",
        "benchmark",
        "-o",
        region.to_str().unwrap(),
        "--force",
    ]);
    let svg = std::fs::read_to_string(&region).unwrap();
    for n in [
        "weave boundary",
        "capsize boundary",
        "speed (m/s)",
        "lean φ (deg)",
        "lateral acceleration (g)",
        "tip",
    ] {
        assert!(svg.contains(n), "{n}");
    }
    let torque = dir.join("torque.svg");
    ok(&[
        "plot",
        "turn-torque",
        "benchmark",
        "--speed",
        "4 m/s,8 m/s",
        "--speed-unit",
        "km/h",
        "-o",
        torque.to_str().unwrap(),
        "--force",
    ]);
    let svg = std::fs::read_to_string(&torque).unwrap();
    for n in [
        "14.40 km/h",
        "28.80 km/h",
        "steer torque (N*m)",
        "lateral acceleration (g)",
    ] {
        assert!(svg.contains(n), "{n}");
    }
    let e = fails(&[
        "plot",
        "turn-region",
        "baseline",
        "-o",
        dir.join("x.svg").to_str().unwrap(),
    ]);
    assert!(e.contains("needs the benchmark parameters"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// POST /api/turn and /api/turns answer the CLI's output byte for byte (JSON, table, CSV),
/// and refuse what it refuses with the same message.
#[test]
fn the_api_answers_what_the_cli_prints() {
    let same = |cmd: Api, body: Value, args: &[&str]| {
        let r = handle(cmd, body.to_string().as_bytes());
        assert_eq!(
            r.status,
            200,
            "{body}: {}",
            String::from_utf8_lossy(&r.body)
        );
        assert_eq!(
            String::from_utf8_lossy(&r.body),
            ok(args),
            "API {} {body} differs from bikestab {args:?}",
            cmd.name()
        );
    };
    same(
        Api::Turn,
        json!({"bicycle": "benchmark", "speed": "5 m/s", "lean": "10 deg"}),
        &[
            "turn",
            "benchmark",
            "--speed",
            "5 m/s",
            "--lean",
            "10 deg",
            "--format",
            "json",
        ],
    );
    same(
        Api::Turn,
        json!({"bicycle": "benchmark", "speed": "18 km/h", "lateral_acceleration": "2 m/s^2", "hands-free": true, "format": "table", "speed-unit": "km/h"}),
        &[
            "turn",
            "benchmark",
            "--speed",
            "18 km/h",
            "--lateral-acceleration",
            "2 m/s^2",
            "--hands-free",
            "--speed-unit",
            "km/h",
        ],
    );
    same(
        Api::Turns,
        json!({"bicycle": "benchmark", "to": "8 m/s", "max-lean": "45 deg"}),
        &[
            "turns",
            "benchmark",
            "--to",
            "8 m/s",
            "--max-lean",
            "45 deg",
            "--format",
            "json",
        ],
    );
    same(
        Api::Turns,
        json!({"bicycle": "benchmark", "hold-speed": true, "torque-speeds": ["3 m/s", "6 m/s"], "format": "csv"}),
        &[
            "turns",
            "benchmark",
            "--hold-speed",
            "--torque-speeds",
            "3 m/s,6 m/s",
            "--format",
            "csv",
        ],
    );
    let r = handle(
        Api::Turn,
        json!({"bicycle": "benchmark", "speed": "5 m/s", "lean": "30 N"})
            .to_string()
            .as_bytes(),
    );
    assert_eq!(r.status, 400);
    let e = fails(&["turn", "benchmark", "--speed", "5 m/s", "--lean", "30 N"]);
    let body = String::from_utf8_lossy(&r.body);
    let msg = e.trim().trim_start_matches("error: ");
    assert!(body.contains(&msg.replace('"', "\\\"")), "{body} vs {msg}");
}

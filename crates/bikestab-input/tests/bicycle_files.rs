//! Bicycle files and presets: what loads, what it loads to, and what is refused.

use bikestab_input::units::factor::{DEGREE, INCH, POUND_FORCE};
use bikestab_input::{parse_bicycle, presets, to_toml, InputError, UnitSystem, PRESETS};
use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::indices::{stability_indices, IndexSettings};
use bikestab_model::model::{Model, ModelId};

fn baseline() -> CalspanBicycle {
    presets::load(presets::find("baseline").unwrap())
        .unwrap()
        .bike
}

fn same(a: &CalspanBicycle, b: &CalspanBicycle) -> bool {
    let fa = fields(a);
    let fb = fields(b);
    fa.iter().zip(fb.iter()).all(|(x, y)| rel(*x, *y) <= 1e-15)
}

fn fields(b: &CalspanBicycle) -> Vec<f64> {
    let r = b.rider_lean.unwrap();
    vec![
        b.wheelbase,
        b.steer_axis_tilt,
        b.trail,
        b.fork_cg_offset,
        b.cg_height,
        b.cg_ahead_of_rear_axle,
        b.wheel_radius,
        b.front_cornering_stiffness,
        b.rear_cornering_stiffness,
        b.total_mass,
        b.fork_mass,
        b.roll_inertia,
        b.yaw_inertia,
        b.steer_inertia,
        b.front_spin_inertia,
        b.rear_spin_inertia,
        b.steer_damping,
        b.gravity,
        r.upper_body_mass,
        r.cg_above_pivot,
    ]
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

#[test]
fn baseline_preset_is_table6() {
    // Exact unit definitions: agreement to a few ulps (1e-15).
    let b = baseline();
    let g = 9.80665;
    let checks = [
        (b.wheelbase, 41.5 * INCH),
        (b.steer_axis_tilt, 21.0 * DEGREE),
        (b.trail, 3.0 * INCH),
        (b.fork_cg_offset, 1.5 * INCH),
        (b.cg_height, 39.54 * INCH),
        (b.cg_ahead_of_rear_axle, 16.57 * INCH),
        (b.wheel_radius, 13.6 * INCH),
        (b.front_cornering_stiffness, -14.19 * POUND_FORCE / DEGREE),
        (b.rear_cornering_stiffness, -18.46 * POUND_FORCE / DEGREE),
        (b.total_mass, 200.8 * POUND_FORCE / g),
        (b.fork_mass, 11.4 * POUND_FORCE / g),
        (b.roll_inertia, 134.22 * POUND_FORCE * INCH),
        (b.yaw_inertia, 42.39 * POUND_FORCE * INCH),
        (b.steer_inertia, 1.86 * POUND_FORCE * INCH),
        (b.front_spin_inertia, 1.76 * POUND_FORCE * INCH),
        (b.rear_spin_inertia, 1.76 * POUND_FORCE * INCH),
    ];
    for (i, (got, want)) in checks.iter().enumerate() {
        assert!(rel(*got, *want) <= 1e-15, "entry {i}: {got} vs {want}");
    }
    assert_eq!(b.steer_damping, 0.0);
    assert!(b.rider_lean.is_some());
    // The model crate's own constant (used by its tests and benchmarks) is the same bicycle.
    assert!(same(&b, &CalspanBicycle::TABLE6));
}

#[test]
fn each_variant_changes_only_what_section_2_5_says() {
    let base = baseline();
    for p in &PRESETS {
        let v = presets::load(p).unwrap();
        assert_eq!(v.units, UnitSystem::Imperial);
        assert!(
            v.notes.as_deref().unwrap().contains("ASSUMED"),
            "{}",
            p.name
        );
        let b = v.bike;
        let expected = match p.name {
            "baseline" => base,
            "short-trail" => CalspanBicycle {
                trail: 1.0 * INCH,
                ..base
            },
            "long-trail" => CalspanBicycle {
                trail: 4.0 * INCH,
                ..base
            },
            "steep-head" => CalspanBicycle {
                steer_axis_tilt: 16.0 * DEGREE,
                ..base
            },
            "shallow-head" => CalspanBicycle {
                steer_axis_tilt: 26.0 * DEGREE,
                ..base
            },
            "low-spin-inertia" => CalspanBicycle {
                front_spin_inertia: 0.73 * POUND_FORCE * INCH,
                rear_spin_inertia: 0.73 * POUND_FORCE * INCH,
                ..base
            },
            "soft-tyres" => CalspanBicycle {
                front_cornering_stiffness: -9.44 * POUND_FORCE / DEGREE,
                rear_cornering_stiffness: -7.38 * POUND_FORCE / DEGREE,
                ..base
            },
            "light-fork" => CalspanBicycle {
                steer_inertia: 0.71 * POUND_FORCE * INCH,
                ..base
            },
            other => panic!("untested preset {other}"),
        };
        // The parser multiplies the unit factors in its own order: equal to an ulp or two.
        assert!(same(&b, &expected), "{}: {b:?} vs {expected:?}", p.name);
    }
}

#[test]
fn the_same_bicycle_in_si_gives_the_same_results() {
    // Written in mm, kg, N/deg, kg*m^2 at 12 significant digits, read back, analysed: the
    // parameters agree to 1e-11 relative and every index to 1e-9 relative (the bisection
    // tolerance is 1e-7 mph on speeds of ~10 mph, 1e-8 relative).
    let loaded = presets::load(presets::find("baseline").unwrap()).unwrap();
    let si_text = to_toml(&loaded, UnitSystem::Metric);
    assert!(si_text.contains(" mm\"") && si_text.contains(" kg\"") && si_text.contains("kg*m^2"));
    let si = parse_bicycle(&si_text, "si.toml").unwrap();
    assert_eq!(si.units, UnitSystem::Metric);
    let (a, b) = (loaded.bike, si.bike);
    for (x, y) in [
        (a.wheelbase, b.wheelbase),
        (a.total_mass, b.total_mass),
        (a.front_cornering_stiffness, b.front_cornering_stiffness),
        (a.roll_inertia, b.roll_inertia),
        (
            a.rider_lean.unwrap().upper_body_mass,
            b.rider_lean.unwrap().upper_body_mass,
        ),
    ] {
        assert!(rel(x, y) <= 1e-11, "{x} vs {y}");
    }
    for id in ModelId::CALSPAN {
        let ia = stability_indices(&Model::new(id, a).unwrap(), &IndexSettings::default()).unwrap();
        let ib = stability_indices(&Model::new(id, b).unwrap(), &IndexSettings::default()).unwrap();
        let (ra, rb) = (ia.stable_range.unwrap(), ib.stable_range.unwrap());
        assert!(rel(ra.lo.speed(), rb.lo.speed()) <= 1e-8);
        assert!(rel(ra.hi.speed(), rb.hi.speed()) <= 1e-8);
        assert!(
            rel(
                ia.capsize_time_constant.unwrap(),
                ib.capsize_time_constant.unwrap()
            ) <= 1e-9
        );
        let (oa, ob) = (
            ia.oscillatory_at_eval.unwrap(),
            ib.oscillatory_at_eval.unwrap(),
        );
        assert!(rel(oa.natural_frequency_hz, ob.natural_frequency_hz) <= 1e-9);
    }
    // And back to imperial: the same file as the preset's numbers.
    let back = parse_bicycle(&to_toml(&si, UnitSystem::Imperial), "back.toml").unwrap();
    assert!(rel(back.bike.wheelbase, a.wheelbase) <= 1e-11);
}

#[test]
fn aliases_head_angle_and_masses() {
    let text = presets::find("baseline").unwrap().text;
    let t = text
        .replace("steer_axis_tilt = \"21 deg\"", "head_angle = \"69 deg\"")
        .replace("total_weight = \"200.8 lbf\"", "total_mass = \"91.08 kg\"");
    let b = parse_bicycle(&t, "alias.toml").unwrap().bike;
    assert!(rel(b.steer_axis_tilt, 21.0 * DEGREE) <= 1e-14);
    assert!(rel(b.total_mass, 91.08) <= 1e-15);
}

fn err(text: &str) -> String {
    let e = parse_bicycle(text, "bad.toml").unwrap_err();
    e.to_string()
}

fn with(key: &str, value: &str) -> String {
    let text = presets::find("baseline").unwrap().text;
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with(&format!("{key} =")) {
            out += &format!("{key} = {value}\n");
        } else {
            out += line;
            out += "\n";
        }
    }
    out
}

#[test]
fn bad_files_get_one_clear_message() {
    let base = presets::find("baseline").unwrap().text;
    // Unknown key, with a suggestion.
    let m = err(&format!("{base}\ntrial = \"3 in\"\n"));
    assert!(
        m.contains("unknown key `trial`") && m.contains("did you mean `trail`"),
        "{m}"
    );
    // Missing key.
    let m = err(&base.replace("cg_height = \"39.54 in\"", ""));
    assert!(
        m.contains("missing key `cg_height`") && m.contains("a length"),
        "{m}"
    );
    // Both a key and its alias.
    let m = err(&format!("{base}\nhead_angle = \"69 deg\"\n"));
    assert!(m.contains("`steer_axis_tilt` and `head_angle`"), "{m}");
    // A bare number.
    let m = err(&with("trail", "3.0"));
    assert!(
        m.contains("`trail` = 3.0 must be a string with its unit") && m.contains("\"3.0 in\""),
        "{m}"
    );
    // Unknown unit and wrong dimension.
    assert!(err(&with("trail", "\"3 furlong\"")).contains("unknown unit \"furlong\""));
    let m = err(&with("wheel_radius", "\"13.6 lbf\""));
    assert!(
        m.contains("`wheel_radius`") && m.contains("is a force") && m.contains("expected a length"),
        "{m}"
    );
    // Non-physical values, named with the user's text.
    let m = err(&with("fork_weight", "\"-11.4 lbf\""));
    assert!(
        m.contains("`fork_weight` = \"-11.4 lbf\"") && m.contains("zero or more"),
        "{m}"
    );
    let m = err(&with("roll_inertia", "\"-1 lbf*in*s^2\""));
    assert!(
        m.contains("`roll_inertia`") && m.contains("greater than zero"),
        "{m}"
    );
    let m = err(&with("cg_ahead_of_rear_axle", "\"50 in\""));
    assert!(
        m.contains("`cg_ahead_of_rear_axle` = \"50 in\"") && m.contains("between the axles"),
        "{m}"
    );
    let m = err(&with("wheelbase", "\"0 in\""));
    assert!(
        m.contains("`wheelbase`") && m.contains("greater than zero"),
        "{m}"
    );
    let m = err(&with("steer_axis_tilt", "\"95 deg\""));
    assert!(
        m.contains("`steer_axis_tilt`") && m.contains("90 deg"),
        "{m}"
    );
    let m = err(&with("front_cornering_stiffness", "\"14.19 lbf/deg\""));
    assert!(m.contains("negative") && m.contains("SAE"), "{m}");
    let m = err(&with("trail", "\"nan in\""));
    assert!(m.contains("not a finite number"), "{m}");
    // Only one of the rider keys.
    let m = err(&base.replace("rider_upper_body_cg_above_pivot = \"12 in\"", ""));
    assert!(m.contains("needs `rider_upper_body_cg_above_pivot`"), "{m}");
    // Not TOML at all.
    let m = err("wheelbase = \"41.5 in\nname = ");
    assert!(m.contains("not a valid TOML"), "{m}");
}

#[test]
fn missing_files_and_presets_are_named() {
    let e = bikestab_input::load_bicycle("no/such/bike.toml").unwrap_err();
    assert!(matches!(e, InputError::NotFound { .. }));
    let m = e.to_string();
    assert!(
        m.contains("no/such/bike.toml") && m.contains("does not exist") && m.contains("baseline"),
        "{m}"
    );
    let m = bikestab_input::load_bicycle("basline")
        .unwrap_err()
        .to_string();
    assert!(m.contains("Presets: baseline, short-trail"), "{m}");
    assert!(bikestab_input::load_bicycle("soft-tires").is_ok());
}

#[test]
fn every_problem_of_a_file_is_reported_in_one_run() {
    // An unknown key, a value without a unit, a value that is not a number, and two
    // missing keys: all five in one error, in that order (unknown keys first, then the
    // invalid values and the missing keys, each in the schema's order), the file named
    // once.
    let text = presets::find("baseline").unwrap().text;
    let mut bad = String::new();
    for line in text.lines() {
        let line = match line.split(" =").next().unwrap_or("") {
            "trail" | "cg_height" => continue,
            "wheelbase" => "wheelbase = \"41.5\"".to_string(),
            "yaw_inertia" => "yaw_inertia = \"abc lbf*in*s^2\"".to_string(),
            "steer_damping" => line.replace("steer_damping", "steer_dampin"),
            _ => line.to_string(),
        };
        bad += &line;
        bad += "\n";
    }
    let e = parse_bicycle(&bad, "bad.toml").unwrap_err();
    let InputError::Several { problems, more, .. } = &e else {
        panic!("one error for five problems: {e}");
    };
    assert_eq!(*more, 0);
    let kinds: Vec<String> = problems
        .iter()
        .map(|p| match p {
            InputError::UnknownKey { key, .. } => format!("unknown {key}"),
            InputError::Quantity { key, .. } => format!("invalid {key}"),
            InputError::MissingKey { key, .. } => format!("missing {key}"),
            other => format!("other {other}"),
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "unknown steer_dampin",
            "invalid wheelbase",
            "invalid yaw_inertia",
            "missing trail",
            "missing cg_height",
        ]
    );
    let text = e.to_string();
    assert!(
        text.starts_with("bad.toml: 5 problems:\n  - unknown key `steer_dampin`"),
        "{text}"
    );
    assert_eq!(
        text.matches("bad.toml").count(),
        1,
        "the file named once: {text}"
    );
    // Many missing keys are named on one line.
    let e = parse_bicycle("name = \"x\"\n", "bad.toml").unwrap_err();
    let t = e.to_string();
    assert!(matches!(e, InputError::MissingKey { .. }), "{t}");
    assert!(
        t.starts_with(
            "bad.toml: missing key `wheelbase`, `steer_axis_tilt` or `head_angle`, `trail`"
        ),
        "{t}"
    );
    // One problem alone is reported as itself, not as a list of one.
    let e = parse_bicycle(&with("trail", "\"3\""), "bad.toml").unwrap_err();
    assert!(matches!(e, InputError::Quantity { .. }), "{e}");
}

#[test]
fn the_list_of_problems_is_bounded() {
    // 500 unknown keys: 20 listed, the rest counted, so a pathological file gives a short
    // message (the bound is `problems::MAX_LISTED`).
    let mut text = presets::find("baseline").unwrap().text.to_string();
    for k in 0..500 {
        text += &format!("junk_{k} = \"1 m\"\n");
    }
    let e = parse_bicycle(&text, "bad.toml").unwrap_err();
    let InputError::Several { problems, more, .. } = &e else {
        panic!("{e}");
    };
    assert_eq!(problems.len(), bikestab_input::problems::MAX_LISTED);
    assert_eq!(problems.len() + more, 500);
    assert!(e.to_string().starts_with("bad.toml: 500 problems:"));
    let text = e.to_string();
    assert!(text.ends_with("\n  - … and 480 more"), "{text}");
    assert_eq!(
        text.matches("Known keys: name, notes, ").count(),
        1,
        "{text}"
    );
}

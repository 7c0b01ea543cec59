//! One function per command: load, compute with the model, render in the asked format.
//! Every number printed here was computed by `bikestab-model`.

use crate::args::*;
use crate::display::{self, csv_field, jnum, opt, sig, table, SpeedUnit};
use crate::subject::{model_id, Subject};
use anyhow::{bail, Context, Result};
use bikestab_input::units::{factor, parse_quantity, parse_speed, Kind};
use bikestab_input::{benchmark_to_toml, presets, to_toml, AnyBicycle, LoadedBicycle, UnitSystem};
use bikestab_model::gains::{steady_state_gains, torque_per_lean_equivalent, Gain};
use bikestab_model::indices::{
    stability_indices, IndexSettings, Limit, SpeedInterval, StabilityIndices,
};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::modes::{sweep, ModalRoot, ModalRoots, Mode, RootStability};
use bikestab_model::transfer::{table1_numerator, transfer_function, Input, Output};
use serde_json::{json, Value};

const RAD2DEG: f64 = 180.0 / std::f64::consts::PI;

/// A speed argument: with a unit, finite, not negative. (Zero is refused by the Calspan
/// models, which are singular at rest, and accepted by the Whipple model.)
pub fn speed_arg(flag: &str, text: &str) -> Result<f64> {
    let v = parse_speed(text).with_context(|| format!("{flag} \"{text}\""))?;
    if v < 0.0 {
        bail!("{flag} \"{text}\": the speed must be zero or more (and greater than zero for the Calspan models, which are singular at rest)");
    }
    Ok(v)
}

fn heading(subject: &Subject, model: ModelId, extra: &str) -> String {
    let mut s = format!("{} — model {}", subject.name(), model.name());
    if !extra.is_empty() {
        s += " — ";
        s += extra;
    }
    s
}

/// Notes about a model built from converted parameters, one per line.
fn notes_text(notes: &[String]) -> String {
    notes.iter().map(|n| format!("note: {n}\n")).collect()
}

// ---------------------------------------------------------------- presets, show

pub fn presets(args: &FormatOnly) -> Result<String> {
    let mut rows = Vec::new();
    for p in &presets::PRESETS {
        let b = presets::load(p)?;
        rows.push((p, b));
    }
    match args.format {
        Format::Json => {
            let mut v: Vec<Value> = rows
                .iter()
                .map(|(p, b)| {
                    json!({"preset": p.name, "aliases": p.aliases, "table7_configuration": p.configuration,
                           "parameterization": "calspan", "summary": p.summary, "name": b.name, "notes": b.notes})
                })
                .collect();
            let bm = Subject::load("benchmark")?;
            v.push(json!({"preset": "benchmark", "aliases": ["meijaard2007"], "table7_configuration": null,
                          "parameterization": "benchmark", "summary": "Meijaard et al. 2007, Table 1",
                          "name": bm.name(), "notes": bm.any.notes()}));
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table => {
            let mut t = table(vec![
                "preset".into(),
                "Table 7 config".into(),
                "what".into(),
                "name".into(),
            ]);
            for (p, b) in &rows {
                t.add_row(vec![
                    p.name.to_string(),
                    p.configuration.to_string(),
                    p.summary.to_string(),
                    b.name.clone(),
                ]);
            }
            Ok(format!(
                "{t}\nUse a preset wherever a bicycle file goes; `bikestab show PRESET --format toml` prints it as a file.\n\
                 The rider-lean parameters of every preset are assumed (the report does not give them).\n"
            ))
        }
        f => bail!("--format {f:?} is not available for `presets` (use table or json)"),
    }
}

fn parameter_json(loaded: &LoadedBicycle) -> Value {
    let b = &loaded.bike;
    json!({
        "name": loaded.name,
        "notes": loaded.notes,
        "origin": loaded.origin,
        "wheelbase_m": b.wheelbase,
        "steer_axis_tilt_rad": b.steer_axis_tilt,
        "head_angle_rad": b.head_angle(),
        "trail_m": b.trail,
        "fork_cg_offset_m": b.fork_cg_offset,
        "cg_height_m": b.cg_height,
        "cg_ahead_of_rear_axle_m": b.cg_ahead_of_rear_axle,
        "wheel_radius_m": b.wheel_radius,
        "front_cornering_stiffness_n_per_rad": b.front_cornering_stiffness,
        "rear_cornering_stiffness_n_per_rad": b.rear_cornering_stiffness,
        "total_mass_kg": b.total_mass,
        "fork_mass_kg": b.fork_mass,
        "roll_inertia_kg_m2": b.roll_inertia,
        "yaw_inertia_kg_m2": b.yaw_inertia,
        "steer_inertia_kg_m2": b.steer_inertia,
        "front_spin_inertia_kg_m2": b.front_spin_inertia,
        "rear_spin_inertia_kg_m2": b.rear_spin_inertia,
        "steer_damping_n_m_s": b.steer_damping,
        "gravity_m_per_s2": b.gravity,
        "rider_upper_body_mass_kg": b.rider_lean.map(|r| r.upper_body_mass),
        "rider_upper_body_cg_above_pivot_m": b.rider_lean.map(|r| r.cg_above_pivot),
        "derived": {
            "front_load_n": b.front_load(),
            "fork_geometry_a_n_m": b.a_fork(),
            "a_cg_to_front_axle_m": b.a(),
        }
    })
}

pub fn show(args: &ShowArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    match &subject.any {
        AnyBicycle::Calspan(loaded) => show_calspan(args, loaded),
        AnyBicycle::Benchmark(b) => show_benchmark(args, b),
    }
}

fn show_benchmark(args: &ShowArgs, b: &bikestab_input::LoadedBenchmark) -> Result<String> {
    use bikestab_input::benchmark::BENCHMARK_KEYS;
    match args.format {
        Format::Toml => Ok(match args.bike.as_str() {
            "benchmark" | "meijaard2007" if !std::path::Path::new(&args.bike).exists() => {
                presets::BENCHMARK_PRESET.to_string()
            }
            _ => benchmark_to_toml(b),
        }),
        Format::Json => {
            let mut m = serde_json::Map::new();
            m.insert("name".into(), json!(b.name));
            m.insert("parameterization".into(), json!("benchmark"));
            m.insert("origin".into(), json!(b.origin));
            m.insert("notes".into(), json!(b.notes));
            let mut values = serde_json::Map::new();
            for (k, v) in b.bike.named() {
                values.insert(k.into(), json!(v));
            }
            m.insert("values_si".into(), Value::Object(values));
            let unc: serde_json::Map<String, Value> = b
                .uncertainties
                .iter()
                .map(|(k, s)| ((*k).into(), json!(s)))
                .collect();
            m.insert("uncertainties_si".into(), Value::Object(unc));
            Ok(serde_json::to_string_pretty(&Value::Object(m))? + "\n")
        }
        Format::Table => {
            let mut t = table(vec![
                "key".into(),
                "value (SI)".into(),
                "±".into(),
                "meaning".into(),
            ]);
            for ((k, kind, meaning), (_, v)) in BENCHMARK_KEYS.iter().zip(b.bike.named()) {
                let unit = kind.si_unit();
                let sigma = b
                    .uncertainties
                    .iter()
                    .find(|(n, _)| n == k)
                    .map(|(_, s)| sig(*s, 3))
                    .unwrap_or_default();
                t.add_row(vec![
                    k.to_string(),
                    format!("{} {unit}", sig(v, 8)),
                    sigma,
                    meaning.to_string(),
                ]);
            }
            let mut out = format!(
                "{} (benchmark parameterisation, Meijaard et al. 2007)\n{t}\n",
                b.name
            );
            if let Some(n) = &b.notes {
                out += &format!("notes: {n}\n");
            }
            if !b.uncertainties.is_empty() {
                out += "Uncertainties are shown as given; every result uses the nominal values.\n";
            }
            Ok(out)
        }
        Format::Csv => bail!("--format csv is not available for `show` (use table, json or toml)"),
    }
}

fn show_calspan(args: &ShowArgs, loaded: &LoadedBicycle) -> Result<String> {
    let system = display::units_system(args.units, loaded.units);
    match args.format {
        Format::Toml => Ok(match presets::find(&args.bike) {
            // A preset in its own units is printed exactly as shipped, comments included.
            Some(p) if args.units.is_none() && !std::path::Path::new(&args.bike).exists() => {
                p.text.to_string()
            }
            _ => to_toml(loaded, system),
        }),
        Format::Json => Ok(serde_json::to_string_pretty(&parameter_json(loaded))? + "\n"),
        Format::Table => {
            let file = to_toml(loaded, system);
            let mut t = table(vec![
                "key".into(),
                "value".into(),
                "symbol".into(),
                "meaning".into(),
            ]);
            for line in file.lines() {
                let Some((k, v)) = line.split_once(" = ") else {
                    continue;
                };
                if k == "name" || k == "notes" {
                    continue;
                }
                let spec = bikestab_input::bicycle::KEYS
                    .iter()
                    .find(|s| s.key == k || s.alias == Some(k));
                t.add_row(vec![
                    k.to_string(),
                    v.trim_matches('"').to_string(),
                    spec.map(|s| s.symbol).unwrap_or("").to_string(),
                    spec.map(|s| s.meaning).unwrap_or("").to_string(),
                ]);
            }
            let b = &loaded.bike;
            let a = match system {
                UnitSystem::Imperial => format!(
                    "{} lbf*in",
                    sig(b.a_fork() / (factor::POUND_FORCE * factor::INCH), 5)
                ),
                UnitSystem::Metric => format!("{} N*m", sig(b.a_fork(), 5)),
            };
            t.add_row(vec![
                "(derived) A".into(),
                a,
                "A".into(),
                "Z_F t + M_F g f, fork geometry term (the report prints −A)".into(),
            ]);
            let mut out = format!("{}\n{t}\n", loaded.name);
            if let Some(n) = &loaded.notes {
                out += &format!("notes: {n}\n");
            }
            Ok(out)
        }
        Format::Csv => bail!("--format csv is not available for `show` (use table, json or toml)"),
    }
}

// ---------------------------------------------------------------- roots, sweep

fn stability_word(r: &ModalRoot) -> &'static str {
    match r.stability() {
        RootStability::Stable => "stable",
        RootStability::Neutral => "neutral",
        RootStability::Unstable => "unstable",
    }
}

fn root_json(r: &ModalRoot, model: ModelId) -> Value {
    json!({
        "re": r.value.re,
        "im": r.value.im,
        "mode": r.mode.key_for(model),
        "track": r.track,
        "natural_frequency_hz": jnum(r.natural_frequency_hz()),
        "damped_frequency_hz": jnum(r.damped_frequency_hz()),
        "damping_ratio": jnum(r.damping_ratio()),
        "time_constant_s": jnum(r.time_constant_s()),
        "stability": stability_word(r),
    })
}

fn roots_json(subject: &Subject, model: ModelId, r: &ModalRoots, notes: &[String]) -> Value {
    json!({
        "bicycle": subject.name(),
        "model": model.name(),
        "speed_m_per_s": r.speed,
        "stable": r.is_stable(),
        "roots": r.roots.iter().map(|x| root_json(x, model)).collect::<Vec<_>>(),
        "notes": notes,
    })
}

pub fn roots(args: &RootsArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let built = subject.build(subject.model_or_default(args.common.model))?;
    let model = &built.model;
    let id = model.id();
    let v = speed_arg("--speed", &args.speed)?;
    let unit = subject.speed_unit(args.common.speed_unit);
    let r = bikestab_model::modes::modal_roots(model, v)?;
    match args.common.format {
        Format::Json => {
            Ok(serde_json::to_string_pretty(&roots_json(&subject, id, &r, &built.notes))? + "\n")
        }
        Format::Table => {
            let mut t = table(
                [
                    "mode",
                    "Re λ (1/s)",
                    "Im λ (1/s)",
                    "natural freq (Hz)",
                    "damping ratio",
                    "time constant (s)",
                    "",
                ]
                .map(String::from)
                .to_vec(),
            );
            for root in &r.roots {
                t.add_row(vec![
                    root.mode.label_for(id).to_string(),
                    sig(root.value.re, 6),
                    sig(root.value.im, 6),
                    opt(root.natural_frequency_hz(), |f| sig(f, 4)),
                    opt(root.damping_ratio(), |z| sig(z, 3)),
                    opt(root.time_constant_s(), |tc| sig(tc, 4)),
                    stability_word(root).to_string(),
                ]);
            }
            let verdict = if r.is_stable() {
                "stable: every root has a negative real part".to_string()
            } else {
                let n = r.roots.iter().filter(|x| x.value.re >= 0.0).count();
                format!("not stable: {n} root(s) with Re λ ≥ 0")
            };
            Ok(format!(
                "{}\n{t}\n{verdict}. Time constants are 1/|λ| (decay when stable, growth when unstable).\n{}",
                heading(&subject, id, &format!("{} ({:.4} m/s)", unit.fmt(v), v)),
                notes_text(&built.notes)
            ))
        }
        Format::Csv => {
            let mut s = String::from("mode,re_per_s,im_per_s,natural_frequency_hz,damping_ratio,time_constant_s,stability\n");
            for root in &r.roots {
                s += &format!(
                    "{},{},{},{},{},{},{}\n",
                    root.mode.key_for(id),
                    root.value.re,
                    root.value.im,
                    opt_csv(root.natural_frequency_hz()),
                    opt_csv(root.damping_ratio()),
                    opt_csv(root.time_constant_s()),
                    stability_word(root)
                );
            }
            Ok(s)
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

fn opt_csv(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// Most speeds in one sweep (CSV and JSON; the output is built in memory, ~300 bytes a row).
pub const MAX_SWEEP_POINTS: u64 = 1_000_000;
/// Most rows of a sweep printed as a table.
pub const MAX_TABLE_POINTS: u64 = 10_000;

/// `points` speeds evenly spaced in the display unit from `from` to `to` (m/s), ends
/// included, so that a sweep "from 1 mph to 40 mph" lands on round numbers of mph.
fn sweep_speeds(
    from: f64,
    to: f64,
    points: u64,
    unit: &SpeedUnit,
    from_text: &str,
    to_text: &str,
) -> Result<Vec<f64>> {
    if points == 0 {
        bail!("--points 0: a sweep needs at least 1 speed (allowed: 1 to {MAX_SWEEP_POINTS})");
    }
    if points > MAX_SWEEP_POINTS {
        bail!("--points {points} is too many (allowed: 1 to {MAX_SWEEP_POINTS})");
    }
    if points == 1 {
        return Ok(vec![from]);
    }
    if to <= from {
        bail!("--from \"{from_text}\" must be below --to \"{to_text}\" for a sweep of {points} points");
    }
    let (a, b) = (from / unit.factor, to / unit.factor);
    let n = points - 1;
    Ok((0..points)
        .map(|k| match k {
            0 => from,
            k if k == n => to,
            k => (a + (b - a) * k as f64 / n as f64) * unit.factor,
        })
        .collect())
}

fn oscillatory(r: &ModalRoots) -> Option<&ModalRoot> {
    r.roots
        .iter()
        .find(|x| x.mode == Mode::Oscillatory && x.value.im > 0.0)
}

pub fn sweep_cmd(args: &SweepArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let built = subject.build(subject.model_or_default(args.common.model))?;
    let model = &built.model;
    let id = model.id();
    let from = speed_arg("--from", &args.from)?;
    let to = speed_arg("--to", &args.to)?;
    let unit = subject.speed_unit(args.common.speed_unit);
    if args.common.format == Format::Table && args.points > MAX_TABLE_POINTS {
        bail!(
            "--points {} is too many rows for a table (at most {MAX_TABLE_POINTS}); use --format csv for up to {MAX_SWEEP_POINTS}",
            args.points
        );
    }
    let speeds = sweep_speeds(from, to, args.points, &unit, &args.from, &args.to)?;
    let rows = sweep(model, &speeds)?;
    match args.common.format {
        Format::Csv => {
            let n = rows.first().map(|r| r.roots.len()).unwrap_or(0);
            let mut s = format!("speed_m_per_s,speed_{},model,stable,max_re_per_s", unit.key);
            for k in 1..=n {
                s += &format!(",root{k}_mode,root{k}_re_per_s,root{k}_im_per_s");
            }
            s += "\n";
            for r in &rows {
                s += &format!(
                    "{},{},{},{},{}",
                    r.speed,
                    r.speed / unit.factor,
                    id.name(),
                    r.is_stable(),
                    r.max_real()
                );
                let mut by_track: Vec<&ModalRoot> = r.roots.iter().collect();
                by_track.sort_by_key(|x| x.track);
                for x in by_track {
                    s += &format!(",{},{},{}", x.mode.key_for(id), x.value.re, x.value.im);
                }
                s += "\n";
            }
            Ok(s)
        }
        Format::Json => {
            let v: Vec<Value> = rows
                .iter()
                .map(|r| roots_json(&subject, id, r, &built.notes))
                .collect();
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table => {
            let mut t = table(
                [
                    format!("speed ({})", unit.label),
                    "stable".into(),
                    format!("{} f (Hz)", Mode::Oscillatory.label_for(id)),
                    format!("{} ζ", Mode::Oscillatory.label_for(id)),
                    "capsize λ (1/s)".into(),
                    "max Re λ (1/s)".into(),
                    "other roots".into(),
                ]
                .to_vec(),
            );
            for r in &rows {
                let osc = oscillatory(r);
                let capsize = r.roots.iter().find(|x| x.mode == Mode::Capsize);
                let others: Vec<String> = r
                    .roots
                    .iter()
                    .filter(|x| {
                        !matches!(x.mode, Mode::Oscillatory | Mode::Capsize) && x.value.im >= 0.0
                    })
                    .map(|x| {
                        if x.value.im > 0.0 {
                            format!("{}±{}i", sig(x.value.re, 4), sig(x.value.im, 4))
                        } else {
                            sig(x.value.re, 4)
                        }
                    })
                    .collect();
                t.add_row(vec![
                    unit.num(r.speed, 2),
                    if r.is_stable() {
                        "yes".into()
                    } else {
                        "no".into()
                    },
                    opt(osc.and_then(|x| x.natural_frequency_hz()), |f| sig(f, 3)),
                    opt(osc.and_then(|x| x.damping_ratio()), |z| sig(z, 3)),
                    opt(capsize.map(|x| x.value.re), |v| sig(v, 4)),
                    sig(r.max_real(), 4),
                    others.join("  "),
                ]);
            }
            Ok(format!(
                "{}\n{t}\nModes are followed by continuity in speed; `--format csv` gives every root.\n{}",
                heading(&subject, id, &format!("{} to {}", unit.fmt(from), unit.fmt(to))),
                notes_text(&built.notes)
            ))
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

// ---------------------------------------------------------------- indices, compare

fn settings(opts: &IndexOptions) -> Result<IndexSettings> {
    let mut s = IndexSettings {
        eval_speed: speed_arg("--eval-speed", &opts.eval_speed)?,
        capsize_speed: speed_arg("--capsize-speed", &opts.capsize_speed)?,
        max_speed: speed_arg("--max-speed", &opts.max_speed)?,
        ..IndexSettings::default()
    };
    if s.max_speed <= s.min_speed {
        bail!(
            "--max-speed \"{}\" must be above the lowest speed searched, {} m/s (0.1 mph)",
            opts.max_speed,
            s.min_speed
        );
    }
    if s.max_speed > 1000.0 {
        bail!(
            "--max-speed \"{}\" is above 1000 m/s, far outside what a linear bicycle model means",
            opts.max_speed
        );
    }
    // Keep the grid resolution for long ranges (it is capped inside the model).
    s.grid_step = s.grid_step.max((s.max_speed - s.min_speed) / 100_000.0);
    Ok(s)
}

fn interval_json(i: &SpeedInterval) -> Value {
    json!([i.lo.speed(), i.hi.speed()])
}

fn limit_kind(l: Limit) -> &'static str {
    match l {
        Limit::Crossing(_) => "crossing",
        Limit::SearchBound(_) => "search-bound",
    }
}

fn indices_json(subject: &Subject, ix: &StabilityIndices, notes: &[String]) -> Value {
    let fc = ix.free_control.as_ref();
    let id = ix.model;
    json!({
        "bicycle": subject.name(),
        "model": id.name(),
        "stable_speed_range_m_per_s": ix.stable_range.as_ref().map(interval_json),
        "stable_speed_range_limits": ix.stable_range.map(|r| [limit_kind(r.lo), limit_kind(r.hi)]),
        "stable_intervals_m_per_s": ix.stable_intervals.iter().map(interval_json).collect::<Vec<_>>(),
        "weave_speed_m_per_s": jnum(ix.weave_speed),
        "capsize_speed_m_per_s": jnum(ix.capsize_speed),
        "capsize_speed_mode": ix.capsize_crossing_mode.map(|m| m.key_for(id)),
        "oscillatory_bifurcation_speed_m_per_s": jnum(ix.oscillatory_bifurcation.map(|b| b.speed)),
        "oscillatory_bifurcation_double_root_per_s": jnum(ix.oscillatory_bifurcation.map(|b| b.double_root)),
        "inversion_speed_m_per_s": jnum(ix.inversion_speed),
        "vg_speed_m_per_s": jnum(ix.vg_speed),
        "oscillatory_onset_speed_m_per_s": jnum(ix.oscillatory_onset.map(|o| o.speed)),
        "oscillatory_frequency_at_onset_hz": jnum(ix.oscillatory_onset.map(|o| o.frequency_hz)),
        "oscillatory_onset_mode": ix.oscillatory_onset.map(|o| o.mode.key_for(id)),
        "eval_speed_m_per_s": ix.settings.eval_speed,
        "oscillatory_natural_frequency_hz": jnum(ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz)),
        "oscillatory_damping_ratio": jnum(ix.oscillatory_at_eval.map(|o| o.damping_ratio)),
        "capsize_eval_speed_m_per_s": ix.settings.capsize_speed,
        "capsize_time_constant_s": jnum(ix.capsize_time_constant),
        "min_free_control_speed_torque_m_per_s": jnum(fc.and_then(|f| f.torque_closed_form)),
        "min_free_control_speed_torque_exact_m_per_s": jnum(fc.and_then(|f| f.torque_exact)),
        "min_free_control_speed_lean_table3_m_per_s": jnum(fc.and_then(|f| f.lean_table3)),
        "min_free_control_speed_lean_exact_m_per_s": jnum(fc.and_then(|f| f.lean_exact)),
        "search_m_per_s": [ix.settings.min_speed, ix.settings.max_speed],
        "notes": notes,
    })
}

fn range_text(r: Option<SpeedInterval>, unit: &SpeedUnit) -> String {
    match r {
        None => "none".into(),
        Some(i) => {
            let hi = match i.hi {
                Limit::Crossing(v) => unit.num(v, 2),
                Limit::SearchBound(v) => format!("≥{}", unit.num(v, 2)),
            };
            let lo = match i.lo {
                Limit::Crossing(v) => unit.num(v, 2),
                Limit::SearchBound(v) => format!("≤{}", unit.num(v, 2)),
            };
            format!("{lo}–{hi}")
        }
    }
}

/// One row of the index table (Table 7 and the rest), as text and as a number (for
/// differences).
pub(crate) struct IndexRow {
    pub(crate) label: String,
    pub(crate) text: String,
    pub(crate) value: Option<f64>,
    pub(crate) digits: usize,
}

fn row(label: String, value: Option<f64>, digits: usize) -> IndexRow {
    IndexRow {
        label,
        text: opt(value, |v| format!("{v:.digits$}")),
        value,
        digits,
    }
}

pub(crate) fn index_rows(ix: &StabilityIndices, unit: &SpeedUnit) -> Vec<IndexRow> {
    let u = unit.label;
    let ev = unit.short(ix.settings.eval_speed);
    let cs = unit.short(ix.settings.capsize_speed);
    let sp = |v: Option<f64>| v.map(|x| x / unit.factor);
    let fc = ix.free_control.as_ref();
    let both = |a: Option<f64>, b: Option<f64>| {
        format!(
            "{} / {}",
            opt(a, |v| format!("{v:.2}")),
            opt(b, |v| format!("{v:.2}"))
        )
    };
    let osc = Mode::Oscillatory.label_for(ix.model);
    let mut rows = vec![
        IndexRow {
            label: format!("speed range for unconditional stability ({u})"),
            text: range_text(ix.stable_range, unit),
            value: ix.stable_range.map(|r| r.width() / unit.factor),
            digits: 2,
        },
        row(
            format!("speed for onset of oscillatory instability ({u})"),
            sp(ix.oscillatory_onset.map(|o| o.speed)),
            2,
        ),
        row(
            format!("{osc} mode frequency at {ev} {u} (Hz)"),
            ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz),
            3,
        ),
        row(
            format!("{osc} mode damping ratio at {ev} {u}"),
            ix.oscillatory_at_eval.map(|o| o.damping_ratio),
            3,
        ),
        row(
            format!("capsize mode time constant at {cs} {u} (s)"),
            ix.capsize_time_constant,
            2,
        ),
        row(
            "frequency of oscillatory mode at zero damping (Hz)".into(),
            ix.oscillatory_onset.map(|o| o.frequency_hz),
            2,
        ),
        row(
            format!("weave speed: {osc} pair becomes stable ({u})"),
            sp(ix.weave_speed),
            3,
        ),
        row(
            format!("capsize speed: a real root becomes unstable ({u})"),
            sp(ix.capsize_speed),
            3,
        ),
        row(
            format!("{osc} bifurcation: two real roots meet ({u})"),
            sp(ix.oscillatory_bifurcation.map(|b| b.speed)),
            3,
        ),
        row(
            format!("inversion speed V_i ({u})"),
            sp(ix.inversion_speed),
            2,
        ),
        row(
            format!("V_G, gyroscopic-torque index ({u})"),
            sp(ix.vg_speed),
            2,
        ),
        IndexRow {
            label: format!("min free-control speed, steer torque: V_Φ closed form / exact ({u})"),
            text: both(
                sp(fc.and_then(|f| f.torque_closed_form)),
                sp(fc.and_then(|f| f.torque_exact)),
            ),
            value: sp(fc.and_then(|f| f.torque_closed_form)),
            digits: 2,
        },
        IndexRow {
            label: format!("min free-control speed, rider lean: Table 3 / exact ({u})"),
            text: both(
                sp(fc.and_then(|f| f.lean_table3)),
                sp(fc.and_then(|f| f.lean_exact)),
            ),
            value: sp(fc.and_then(|f| f.lean_table3)),
            digits: 2,
        },
    ];
    if ix.stable_intervals.len() > 1 {
        rows.insert(
            1,
            IndexRow {
                label: format!("all stable intervals ({u})"),
                text: ix
                    .stable_intervals
                    .iter()
                    .map(|i| range_text(Some(*i), unit))
                    .collect::<Vec<_>>()
                    .join(", "),
                value: None,
                digits: 2,
            },
        );
    }
    rows
}

pub(crate) const INDEX_NOTES: &str = "Frequencies are natural frequencies |λ|/2π; the damping ratio is −Re λ/|λ| (Table 7's \"% of critical\" column holds this ratio).\n\
Crossing speeds are solved on their polynomial criterion (constant coefficient or Hurwitz determinant) to machine precision. The minimum free-control speeds come from the report's earlier steady-state study (its Reference 2): the speed where the steady-state roll response to the control changes sign.";

pub fn indices(args: &IndicesArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let built = subject.build(subject.model_or_default(args.common.model))?;
    let s = settings(&args.index)?;
    let unit = subject.speed_unit(args.common.speed_unit);
    let ix = stability_indices(&built.model, &s)?;
    match args.common.format {
        Format::Json => {
            Ok(serde_json::to_string_pretty(&indices_json(&subject, &ix, &built.notes))? + "\n")
        }
        Format::Table => {
            let mut t = table(vec!["index".into(), "value".into()]);
            for r in index_rows(&ix, &unit) {
                t.add_row(vec![r.label, r.text]);
            }
            let mut notes = INDEX_NOTES.to_string();
            if let Some(o) = ix.oscillatory_onset {
                notes += &format!(
                    "\nThe pair that loses damping at the onset is the {} mode (by continuity).",
                    o.mode.label_for(ix.model)
                );
            }
            if let Some(m) = ix.capsize_crossing_mode.filter(|m| *m != Mode::Capsize) {
                notes += &format!(
                    "\nThe real root that crosses at the capsize speed is, by continuity, from the {} mode, not the capsize root.",
                    m.label_for(ix.model)
                );
            }
            Ok(format!(
                "{}\n{t}\n{notes}\n{}",
                heading(
                    &subject,
                    ix.model,
                    &format!(
                        "searched {} to {}",
                        unit.fmt(s.min_speed),
                        unit.fmt(s.max_speed)
                    )
                ),
                notes_text(&built.notes)
            ))
        }
        Format::Csv => {
            let mut out = String::from("index,value\n");
            for (k, v) in indices_json(&subject, &ix, &built.notes)
                .as_object()
                .into_iter()
                .flatten()
            {
                out += &format!("{},{}\n", csv_field(k), csv_field(&v.to_string()));
            }
            Ok(out)
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

/// An index comparison, one row per index (`label`, one cell per column): Table 7 and the
/// other indices. Each cell after the first carries its difference from the first column,
/// after `difference_separator`, when one is given. Rows are matched by position (every
/// column has the same rows except "all stable intervals", left out here); when the columns
/// are of different models, the oscillatory mode is named in both vocabularies.
pub(crate) fn comparison_grid(
    ixs: &[&StabilityIndices],
    unit: &SpeedUnit,
    difference_separator: Option<&str>,
) -> Vec<(String, Vec<String>)> {
    let rows: Vec<Vec<IndexRow>> = ixs
        .iter()
        .map(|ix| {
            index_rows(ix, unit)
                .into_iter()
                .filter(|x| !x.label.starts_with("all stable intervals"))
                .collect()
        })
        .collect();
    let several_models = ixs.iter().any(|ix| ix.model != ixs[0].model);
    (0..rows[0].len())
        .map(|k| {
            let mut label = rows[0][k].label.clone();
            if several_models {
                label = label
                    .replace("weave mode", "oscillatory (weave) mode")
                    .replace("weave pair", "oscillatory (weave) pair")
                    .replace("weave bifurcation", "oscillatory (weave) bifurcation");
            }
            let reference = rows[0][k].value;
            let cells = rows
                .iter()
                .enumerate()
                .map(|(c, col)| {
                    let r = &col[k];
                    let mut cell = r.text.clone();
                    if let (Some(sep), true, Some(v), Some(v0)) =
                        (difference_separator, c > 0, r.value, reference)
                    {
                        let what = if r.label.starts_with("speed range") {
                            "width "
                        } else {
                            ""
                        };
                        cell += &format!("{sep}({what}{:+.*})", r.digits, v - v0);
                    }
                    cell
                })
                .collect();
            (label, cells)
        })
        .collect()
}

fn short_label(subject: &Subject) -> String {
    let spec = &subject.spec;
    if !std::path::Path::new(spec).exists() {
        spec.to_string()
    } else {
        std::path::Path::new(spec)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| subject.name().to_string())
    }
}

pub fn compare(args: &CompareArgs) -> Result<String> {
    let s = settings(&args.index)?;
    let subjects: Vec<Subject> = args
        .bikes
        .iter()
        .map(|b| Subject::load(b))
        .collect::<Result<_>>()?;
    // One column per (bicycle, model).
    struct Column<'a> {
        subject: &'a Subject,
        ix: StabilityIndices,
        notes: Vec<String>,
    }
    let mut columns = Vec::new();
    for subject in &subjects {
        let ids: Vec<ModelId> = if args.model.is_empty() {
            vec![subject.default_model()]
        } else {
            args.model.iter().map(|m| model_id(*m)).collect()
        };
        for id in ids {
            let built = subject.build(id)?;
            let ix = stability_indices(&built.model, &s)
                .with_context(|| format!("bicycle {}, model {}", subject.spec, id.name()))?;
            columns.push(Column {
                subject,
                ix,
                notes: built.notes,
            });
        }
    }
    let unit = subjects[0].speed_unit(args.speed_unit);
    match args.format {
        Format::Json => {
            let v: Vec<Value> = columns
                .iter()
                .map(|c| indices_json(c.subject, &c.ix, &c.notes))
                .collect();
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table | Format::Csv => {
            let several_models = columns.iter().any(|c| c.ix.model != columns[0].ix.model);
            let labels: Vec<String> = columns
                .iter()
                .map(|c| {
                    if several_models {
                        format!("{} [{}]", short_label(c.subject), c.ix.model.name())
                    } else {
                        short_label(c.subject)
                    }
                })
                .collect();
            let ixs: Vec<&StabilityIndices> = columns.iter().map(|c| &c.ix).collect();
            if args.format == Format::Csv {
                let mut out = String::from("index");
                for l in &labels {
                    out += &format!(",{}", csv_field(l));
                }
                out += "\n";
                for (label, cells) in comparison_grid(&ixs, &unit, None) {
                    out += &csv_field(&label);
                    for c in cells {
                        out += &format!(",{}", csv_field(&c));
                    }
                    out += "\n";
                }
                return Ok(out);
            }
            let mut header = vec!["index".to_string()];
            header.extend(
                labels
                    .iter()
                    .enumerate()
                    .map(|(k, l)| format!("{} {l}", k + 1)),
            );
            let mut t = table(header);
            for (label, cells) in comparison_grid(&ixs, &unit, Some("\n")) {
                let mut row = vec![label];
                row.extend(cells);
                t.add_row(row);
            }
            let mut legend = String::new();
            for (k, c) in columns.iter().enumerate() {
                legend += &format!(
                    "{} {}: {} ({}), model {}\n",
                    k + 1,
                    short_label(c.subject),
                    c.subject.name(),
                    c.subject.any.origin(),
                    c.ix.model.name()
                );
            }
            let mut notes = String::new();
            let mut seen = std::collections::BTreeSet::new();
            for c in &columns {
                for n in &c.notes {
                    if seen.insert((c.subject.spec.clone(), n.clone())) {
                        notes += &format!("note ({}): {n}\n", short_label(c.subject));
                    }
                }
            }
            let title = if several_models {
                "Comparison of bicycles and models (the report's Table 7 and more) — differences from column 1 in brackets".to_string()
            } else {
                format!(
                    "Comparison (the report's Table 7) — model {} — differences from 1 in brackets",
                    columns[0].ix.model.name()
                )
            };
            Ok(format!("{title}\n{t}\n{legend}{INDEX_NOTES}\n{notes}"))
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

// ---------------------------------------------------------------- gains

/// Display units of a gain in the user's system: (label, factor from SI).
pub(crate) fn gain_display(kind: &str, system: UnitSystem) -> (&'static str, f64) {
    let torque = match system {
        UnitSystem::Imperial => factor::POUND_FORCE * factor::FOOT,
        UnitSystem::Metric => 1.0,
    };
    match (kind, system) {
        ("angle/torque", UnitSystem::Imperial) => ("deg/(lbf*ft)", RAD2DEG * torque),
        ("angle/torque", UnitSystem::Metric) => ("deg/(N*m)", RAD2DEG),
        ("rate/torque", UnitSystem::Imperial) => ("(deg/s)/(lbf*ft)", RAD2DEG * torque),
        ("rate/torque", UnitSystem::Metric) => ("(deg/s)/(N*m)", RAD2DEG),
        ("angle/angle", _) => ("deg/deg", 1.0),
        ("rate/angle", _) => ("(deg/s)/deg", 1.0),
        _ => ("SI", 1.0),
    }
}

/// The report's tentative criterion (section 2.3): 0.5–1.0 deg/s per ft·lb up to 10 mph.
const CRITERION_RANGE: (f64, f64) = (0.5, 1.0);
const CRITERION_UP_TO: f64 = 10.0 * factor::MPH;

pub fn gains(args: &GainsArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let v = speed_arg("--speed", &args.speed)?;
    let (bike, conversion_notes) = subject.calspan()?;
    Model::new(ModelId::CalspanFull, bike)
        .with_context(|| format!("bicycle {}", subject.any.origin()))?;
    let g = steady_state_gains(&bike, v)?;
    let unit = subject.speed_unit(args.speed_unit);
    let system = match &subject.any {
        AnyBicycle::Calspan(b) => b.units,
        AnyBicycle::Benchmark(_) => UnitSystem::Metric,
    };
    let per_ft_lb = RAD2DEG * factor::POUND_FORCE * factor::FOOT;
    let crit_exact = g.yaw_rate_per_torque.exact.map(|x| x * per_ft_lb);
    let crit_reduced = g.yaw_rate_per_torque.reduced.map(|x| x * per_ft_lb);
    let meets =
        |x: Option<f64>| x.map(|x| (CRITERION_RANGE.0..=CRITERION_RANGE.1).contains(&x.abs()));
    let applies = v <= CRITERION_UP_TO + 1e-12;
    let rows: Vec<(&str, &str, Option<Gain>, &str)> = vec![
        (
            "delta_per_torque",
            "steer angle per steer torque δ/T",
            Some(g.delta_per_torque),
            "angle/torque",
        ),
        (
            "yaw_rate_per_torque",
            "yaw rate per steer torque r/T",
            Some(g.yaw_rate_per_torque),
            "rate/torque",
        ),
        (
            "roll_per_torque",
            "roll angle per steer torque φ/T",
            Some(g.roll_per_torque),
            "angle/torque",
        ),
        (
            "roll_per_delta",
            "roll angle per steer angle φ/δ (position control)",
            Some(g.roll_per_delta),
            "angle/angle",
        ),
        (
            "yaw_rate_per_delta",
            "yaw rate per steer angle r/δ (position control)",
            Some(g.yaw_rate_per_delta),
            "rate/angle",
        ),
        (
            "delta_per_lean",
            "steer angle per rider lean δ/φ_R",
            g.delta_per_lean,
            "angle/angle",
        ),
        (
            "roll_per_lean",
            "roll angle per rider lean φ/φ_R",
            g.roll_per_lean,
            "angle/angle",
        ),
        (
            "yaw_rate_per_lean",
            "yaw rate per rider lean r/φ_R",
            g.yaw_rate_per_lean,
            "rate/angle",
        ),
    ];
    match args.format {
        Format::Json => {
            let mut m = serde_json::Map::new();
            m.insert("bicycle".into(), json!(subject.name()));
            m.insert("notes".into(), json!(conversion_notes));
            m.insert("speed_m_per_s".into(), json!(v));
            m.insert("exact_model".into(), json!("calspan-full, s -> 0 limit"));
            m.insert(
                "reduced_model".into(),
                json!("report closed forms (section 2.3, Tables 3 and 4)"),
            );
            for (key, _, gain, _) in &rows {
                m.insert(
                    (*key).into(),
                    match gain {
                        Some(g) => json!({"exact": jnum(g.exact), "reduced": jnum(g.reduced), "unit": g.unit}),
                        None => Value::Null,
                    },
                );
            }
            m.insert(
                "torque_per_lean_equivalent_n_m_per_rad".into(),
                jnum(torque_per_lean_equivalent(&bike)),
            );
            m.insert(
                "yaw_rate_per_torque_criterion".into(),
                json!({
                    "source": "report section 2.3, tentative: 0.5 to 1.0 deg/s per ft*lb at low speed (up to 10 mph)",
                    "range_deg_per_s_per_ft_lbf": [CRITERION_RANGE.0, CRITERION_RANGE.1],
                    "applies_up_to_m_per_s": CRITERION_UP_TO,
                    "applies_at_this_speed": applies,
                    "exact_deg_per_s_per_ft_lbf": jnum(crit_exact),
                    "reduced_deg_per_s_per_ft_lbf": jnum(crit_reduced),
                    "exact_meets": meets(crit_exact),
                    "reduced_meets": meets(crit_reduced),
                }),
            );
            Ok(serde_json::to_string_pretty(&Value::Object(m))? + "\n")
        }
        Format::Table | Format::Csv => {
            if args.format == Format::Csv {
                let mut out = String::from("gain,exact,reduced,unit\n");
                for (key, _, gain, _) in &rows {
                    if let Some(g) = gain {
                        out += &format!(
                            "{key},{},{},{}\n",
                            opt_csv(g.exact),
                            opt_csv(g.reduced),
                            csv_field(g.unit)
                        );
                    }
                }
                return Ok(out);
            }
            let mut t = table(vec![
                "gain".into(),
                "exact (full model)".into(),
                "report closed form".into(),
                "unit".into(),
            ]);
            for (_, label, gain, kind) in &rows {
                let (ulabel, f) = gain_display(kind, system);
                match gain {
                    Some(g) => t.add_row(vec![
                        label.to_string(),
                        opt(g.exact, |x| sig(x * f, 4)),
                        opt(g.reduced, |x| sig(x * f, 4)),
                        ulabel.to_string(),
                    ]),
                    None => t.add_row(vec![
                        label.to_string(),
                        "—".into(),
                        "—".into(),
                        "needs rider_upper_body_* in the file".into(),
                    ]),
                };
            }
            let verdict = |x: Option<f64>| match meets(x) {
                Some(true) => "inside",
                Some(false) => "outside",
                None => "undefined",
            };
            let crit = format!(
                "Report's tentative yaw-rate criterion: 0.5–1.0 deg/s per ft·lb up to 10 mph{}.\n  computed |r/T| = {} deg/s per ft·lb exact ({}), {} closed form ({}).",
                if applies { "" } else { " (it applies up to 10 mph; shown for reference)" },
                opt(crit_exact.map(f64::abs), |x| sig(x, 3)),
                verdict(crit_exact),
                opt(crit_reduced.map(f64::abs), |x| sig(x, 3)),
                verdict(crit_reduced),
            );
            let mut notes = notes_text(&conversion_notes);
            if subject.any.notes().is_some_and(|n| n.contains("ASSUMED"))
                && g.delta_per_lean.is_some()
            {
                notes += "The rider-lean parameters of this bicycle are assumed (see its notes); the lean gains depend on them.\n";
            }
            Ok(format!(
                "{}\n{t}\n{crit}\nSigns: SAE axes; a positive steer torque below the inversion speed gives a negative steady steer angle.\n{notes}",
                heading(&subject, ModelId::CalspanFull, &format!("steady state at {}", unit.fmt(v)))
            ))
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

// ---------------------------------------------------------------- tf

fn descending_monic(num: &[f64], den: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let lead = den.last().copied().unwrap_or(1.0);
    let n: Vec<f64> = num.iter().rev().map(|c| c / lead).collect();
    let d: Vec<f64> = den.iter().rev().map(|c| c / lead).collect();
    (n, d)
}

fn complex_list(z: &[num_complex::Complex64]) -> Vec<Value> {
    z.iter().map(|c| json!({"re": c.re, "im": c.im})).collect()
}

fn poly_text(c: &[f64]) -> String {
    let n = c.len();
    c.iter()
        .enumerate()
        .map(|(k, v)| {
            let p = n - 1 - k;
            match p {
                0 => sig(*v, 6),
                1 => format!("{} s", sig(*v, 6)),
                _ => format!("{} s^{p}", sig(*v, 6)),
            }
        })
        .collect::<Vec<_>>()
        .join(" + ")
        .replace("+ -", "- ")
}

fn roots_text(z: &[num_complex::Complex64]) -> String {
    if z.is_empty() {
        return "none".into();
    }
    z.iter()
        .map(|c| {
            if c.im == 0.0 {
                sig(c.re, 5)
            } else {
                format!(
                    "{} {} {}i",
                    sig(c.re, 5),
                    if c.im < 0.0 { "-" } else { "+" },
                    sig(c.im.abs(), 5)
                )
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn tf(args: &TfArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let built = subject.build(subject.model_or_default(args.common.model))?;
    let model = &built.model;
    let v = speed_arg("--speed", &args.speed)?;
    let unit = subject.speed_unit(args.common.speed_unit);
    let input = match args.input {
        InputArg::Torque => Input::SteerTorque,
        InputArg::Lean => Input::RiderLean,
    };
    let output = match args.output {
        OutputArg::Steer => Output::Steer,
        OutputArg::Roll => Output::Roll,
        OutputArg::Yaw => Output::YawRate,
        OutputArg::Sideslip => Output::Sideslip,
    };
    let h = transfer_function(model, v, input, output)?;
    let (num, den) = descending_monic(h.numerator.trimmed(), h.denominator.trimmed());
    let table1 = model
        .calspan_bicycle()
        .filter(|_| input == Input::SteerTorque && output == Output::Steer)
        .map(|bike| {
            let n1 = table1_numerator(bike, v);
            let d1 = bikestab_model::calspan::reduced_coefficients(bike, v).poly();
            let zeros = bikestab_model::roots::solve(&n1).ok();
            (descending_monic(n1.trimmed(), d1.trimmed()), zeros)
        });
    let unit_si = format!("{}/{}", output.unit(), input.unit());
    match args.common.format {
        Format::Json => {
            let v = json!({
                "bicycle": subject.name(),
                "model": model.id().name(),
                "speed_m_per_s": v,
                "input": input.key(),
                "output": output.key(),
                "gain_unit": unit_si,
                "coefficient_order": "descending powers of s; numerator and denominator divided by the denominator's leading coefficient",
                "numerator": num,
                "denominator": den,
                "poles": complex_list(h.poles.as_slice()),
                "zeros": complex_list(h.zeros.as_slice()),
                "dc_gain": jnum(h.dc_gain()),
                "table1_numerator": table1.as_ref().map(|((n, _), _)| n.clone()),
                "table1_denominator_reduced": table1.as_ref().map(|((_, d), _)| d.clone()),
                "table1_zeros": table1.as_ref().and_then(|(_, z)| z.as_ref().map(|z| complex_list(z.as_slice()))),
            });
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table => {
            let mut t = table(vec!["".into(), "".into()]);
            t.add_row(vec!["numerator".into(), poly_text(&num)]);
            t.add_row(vec!["denominator".into(), poly_text(&den)]);
            t.add_row(vec!["poles (1/s)".into(), roots_text(h.poles.as_slice())]);
            t.add_row(vec!["zeros (1/s)".into(), roots_text(h.zeros.as_slice())]);
            t.add_row(vec![
                format!("steady-state gain ({unit_si})"),
                opt(h.dc_gain(), |g| sig(g, 6)),
            ]);
            if let Some(((n1, d1), z1)) = &table1 {
                if model.id() == ModelId::CalspanFull {
                    t.add_row(vec!["Table 1 numerator (over Δ_T)".into(), poly_text(n1)]);
                    t.add_row(vec!["Δ_T (reduced, monic)".into(), poly_text(d1)]);
                    t.add_row(vec![
                        "Table 1 zeros (1/s)".into(),
                        z1.as_ref()
                            .map(|z| roots_text(z.as_slice()))
                            .unwrap_or_else(|| "—".into()),
                    ]);
                }
            }
            let what = format!("{} / {} at {}", output.key(), input.key(), unit.fmt(v));
            let note = match model.id() {
                ModelId::CalspanFull => "Cramer's rule on the 4x4 equations of motion; coefficients divided by the denominator's leading one.",
                ModelId::CalspanReduced => "The report's Table 1 numerator over the reduced Δ_T (its D_δ read with M h g, the dimensionally consistent reading); coefficients divided by Δ_T's leading one.",
                ModelId::Whipple => "Cramer's rule on M s² + v C1 s + g K0 + v² K2 (Meijaard et al. 2007); the yaw rate from ψ̇ = (v δ + c δ̇) cos λ / w. Coefficients divided by the denominator's leading one.",
            };
            Ok(format!(
                "{}\n{t}\n{note}\n{}",
                heading(&subject, model.id(), &what),
                notes_text(&built.notes)
            ))
        }
        Format::Csv => {
            let mut out = String::from("part,power_of_s,coefficient\n");
            for (name, c) in [("numerator", &num), ("denominator", &den)] {
                for (k, x) in c.iter().enumerate() {
                    out += &format!("{name},{},{x}\n", c.len() - 1 - k);
                }
            }
            Ok(out)
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

// ---------------------------------------------------------------- convert

fn stiffness_arg(flag: &str, text: &Option<String>) -> Result<Option<f64>> {
    match text {
        None => Ok(None),
        Some(t) => {
            let v = parse_quantity(t, Kind::CorneringStiffness)
                .with_context(|| format!("{flag} \"{t}\""))?;
            if v >= 0.0 {
                bail!("{flag} \"{t}\": a cornering stiffness is negative (SAE sign convention, the report's Appendix A)");
            }
            Ok(Some(v))
        }
    }
}

pub fn convert(args: &ConvertArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let front = stiffness_arg(
        "--front-cornering-stiffness",
        &args.front_cornering_stiffness,
    )?;
    let rear = stiffness_arg("--rear-cornering-stiffness", &args.rear_cornering_stiffness)?;
    let text = match (&subject.any, args.to) {
        (AnyBicycle::Benchmark(b), ConvertTo::Calspan) => {
            let (f, r) = match (front, rear, b.cornering_stiffness) {
                (Some(f), Some(r), _) => (Some(f), Some(r)),
                (None, None, Some((f, r))) => (Some(f), Some(r)),
                (None, None, None) => (None, None),
                _ => bail!("give both --front-cornering-stiffness and --rear-cornering-stiffness, or neither"),
            };
            let c = bikestab_model::whipple::to_calspan(&b.bike, f, r);
            let mut notes = format!("Converted by bikestab from the benchmark parameterisation ({}).", b.origin);
            for l in &c.losses {
                notes += &format!(" Note: {l}.");
            }
            let loaded = LoadedBicycle {
                name: format!("{} (as Calspan parameters)", b.name),
                notes: Some(notes),
                bike: c.bike,
                units: display::units_system(args.units, UnitSystem::Metric),
                origin: b.origin.clone(),
            };
            let mut out = String::from("# bikestab bicycle file (Calspan parameterisation), converted from a benchmark bicycle.\n");
            for l in &c.losses {
                out += &format!("# NOTE: {l}\n");
            }
            out + &to_toml(&loaded, loaded.units)
        }
        (AnyBicycle::Benchmark(b), ConvertTo::Benchmark) => {
            if front.is_some() || rear.is_some() {
                let mut b = b.clone();
                if let (Some(f), Some(r)) = (front, rear) {
                    b.cornering_stiffness = Some((f, r));
                } else {
                    bail!("give both --front-cornering-stiffness and --rear-cornering-stiffness, or neither");
                }
                benchmark_to_toml(&b)
            } else {
                benchmark_to_toml(b)
            }
        }
        (AnyBicycle::Calspan(_), ConvertTo::Benchmark) => bail!(
            "{}: a Calspan bicycle cannot be converted to the benchmark parameterisation: it lacks the separate frame and wheel masses, positions and inertia tensors the Whipple model needs",
            subject.any.origin()
        ),
        (AnyBicycle::Calspan(b), ConvertTo::Calspan) => to_toml(b, display::units_system(args.units, b.units)),
    };
    match &args.output {
        None => Ok(text),
        Some(path) => {
            if path.exists() && !args.force {
                bail!("{} exists; use --force to overwrite it", path.display());
            }
            // Write to a temporary file beside the target, then rename: no half-written file.
            let tmp = path.with_extension("bikestab-tmp");
            std::fs::write(&tmp, &text)
                .with_context(|| format!("cannot write {}", tmp.display()))?;
            std::fs::rename(&tmp, path).map_err(|e| {
                let _ = std::fs::remove_file(&tmp);
                anyhow::anyhow!("cannot write {}: {e}", path.display())
            })?;
            Ok(format!("wrote {}\n", path.display()))
        }
    }
}

// ---------------------------------------------------------------- plot, simulate

fn built_subjects(
    specs: &[String],
    model: Option<ModelArg>,
) -> Result<Vec<(Subject, crate::subject::Built)>> {
    specs
        .iter()
        .map(|s| {
            let subject = Subject::load(s)?;
            let built = subject.build(subject.model_or_default(model))?;
            Ok((subject, built))
        })
        .collect()
}

/// Refuses to overwrite nothing but checks the output folder and extension before any work.
fn check_output(path: &std::path::Path) -> Result<()> {
    bikestab_plot::ImageFormat::of_path(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    if !dir.is_dir() {
        bail!(
            "cannot write {}: the folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    Ok(())
}

pub fn plot(args: &PlotArgs) -> Result<String> {
    use crate::figures;
    check_output(&args.output)?;
    if !(200..=8000).contains(&args.width) || !(200..=8000).contains(&args.height) {
        bail!(
            "--width {} --height {}: each must be from 200 to 8000 px",
            args.width,
            args.height
        );
    }
    let subjects = if args.kind == PlotKind::RootLocus && args.model.len() > 1 {
        // Every bicycle in every model, overlaid.
        let mut all = Vec::new();
        for m in &args.model {
            all.extend(built_subjects(&args.bikes, Some(*m))?);
        }
        all
    } else {
        built_subjects(&args.bikes, args.model.first().copied())?
    };
    let unit = subjects[0].0.speed_unit(args.speed_unit);
    let one = |what: &str| -> Result<()> {
        if subjects.len() > 1 {
            bail!("`plot {what}` draws one bicycle; give one (root-locus, design-chart and map take several)");
        }
        Ok(())
    };
    let first_speed = || -> Result<f64> {
        let s = args.speed.first().context("--speed: give a speed")?;
        speed_arg("--speed", s)
    };
    let mut extra = String::new();
    let fig = match args.kind {
        PlotKind::RootLocus => {
            let marks = args
                .marks
                .iter()
                .map(|m| speed_arg("--marks", m))
                .collect::<Result<Vec<_>>>()?;
            figures::root_locus(&figures::LocusInput {
                subjects: &subjects,
                speeds: figures::speeds(&args.range, &unit)?,
                marks,
                unit,
                xlim: lim_arg(&args.xlim, "--xlim")?,
                ylim: lim_arg(&args.ylim, "--ylim")?,
            })?
        }
        PlotKind::Eigenvalues => {
            one("eigenvalues")?;
            figures::eigenvalues(
                &subjects[0].0,
                &subjects[0].1,
                &figures::speeds(&args.range, &unit)?,
                &unit,
            )?
        }
        PlotKind::Bode => {
            one("bode")?;
            let speeds = args
                .speed
                .iter()
                .map(|s| speed_arg("--speed", s))
                .collect::<Result<Vec<_>>>()?;
            let f0 = parse_quantity(&args.fmin, Kind::Frequency).context("--fmin")?;
            let f1 = parse_quantity(&args.fmax, Kind::Frequency).context("--fmax")?;
            figures::bode(
                &subjects[0].0,
                &subjects[0].1,
                &speeds,
                args.response.input,
                args.output_variable,
                (f0, f1),
                &unit,
            )?
        }
        PlotKind::Response => {
            one("response")?;
            figures::response(
                &subjects[0].0,
                &subjects[0].1,
                first_speed()?,
                &unit,
                &args.response,
            )?
        }
        PlotKind::DesignChart => {
            let rule = match &args.rule {
                Some(p) => figures::read_rule(p)?,
                None => bikestab_model::rules::DesignRule::Iso4210Annex,
            };
            let system = match &subjects[0].0.any {
                AnyBicycle::Calspan(b) => b.units,
                AnyBicycle::Benchmark(_) => UnitSystem::Metric,
            };
            for (s, _) in &subjects {
                let (b, _) = s.calspan()?;
                let c = rule.check(&b);
                extra += &format!(
                    "{}: {}{}\n",
                    figures::label_of(s),
                    if c.pass { "passes" } else { "fails" },
                    if c.reasons.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", c.reasons.join("; "))
                    }
                );
            }
            figures::design_chart(&subjects, &rule, args.trail, system)?
        }
        PlotKind::Map => {
            if let Some(csv) = &args.map.csv {
                if let Some(d) = csv.parent().filter(|d| !d.as_os_str().is_empty()) {
                    if !d.is_dir() {
                        bail!(
                            "--csv {}: the folder {} does not exist",
                            csv.display(),
                            d.display()
                        );
                    }
                }
            }
            let progress = std::io::IsTerminal::is_terminal(&std::io::stderr());
            let r = figures::map(&subjects, &args.map, &unit, progress)?;
            if let Some(csv) = &args.map.csv {
                write_whole(csv, &r.csv)?;
                extra += &format!("wrote {}\n", csv.display());
            }
            r.figure
        }
    };
    bikestab_plot::render_file(&fig, args.width, args.height, &args.output)?;
    Ok(format!("{extra}wrote {}\n", args.output.display()))
}

fn lim_arg(text: &Option<String>, flag: &str) -> Result<Option<(f64, f64)>> {
    let Some(t) = text else { return Ok(None) };
    let parsed: Option<Vec<f64>> = t
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match parsed.as_deref() {
        Some([a, b]) if b > a => Ok(Some((*a, *b))),
        _ => bail!("{flag} \"{t}\": give two increasing numbers in 1/s, e.g. {flag} \"-15,5\""),
    }
}

/// Writes a file whole: to a temporary file beside it, renamed when complete.
pub fn write_whole(path: &std::path::Path, text: &str) -> Result<()> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", path.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow::anyhow!("cannot write {}: {e}", path.display())
    })
}

pub fn simulate(args: &SimulateArgs) -> Result<String> {
    let subject = Subject::load(&args.bike)?;
    let built = subject.build(subject.model_or_default(args.model))?;
    let v = speed_arg("--speed", &args.speed)?;
    let d = crate::figures::response_data(&built, v, &args.response)?;
    let key = |o: Output| match o {
        Output::Steer => "steer_deg",
        Output::Roll => "roll_deg",
        Output::YawRate => "yaw_rate_deg_per_s",
        Output::Sideslip => "sideslip_deg",
    };
    match args.format {
        Format::Csv => {
            let mut out = format!(
                "# {} — {} at {v} m/s — model {} — {}\ntime_s",
                subject.name(),
                d.input_text,
                built.model.id().name(),
                d.notes.join(" ")
            );
            for (o, _, _) in &d.outputs {
                out += &format!(",{}", key(*o));
            }
            out += "\n";
            for (k, t) in d.times.iter().enumerate() {
                out += &t.to_string();
                for (_, y, _) in &d.outputs {
                    out += &format!(",{}", y[k]);
                }
                out += "\n";
            }
            Ok(out)
        }
        Format::Json => {
            let mut m = serde_json::Map::new();
            m.insert("bicycle".into(), json!(subject.name()));
            m.insert("model".into(), json!(built.model.id().name()));
            m.insert("speed_m_per_s".into(), json!(v));
            m.insert("input".into(), json!(d.input_text));
            m.insert("time_s".into(), json!(d.times));
            for (o, y, s) in &d.outputs {
                m.insert(key(*o).into(), json!(y));
                m.insert(format!("{}_steady_state", key(*o)), jnum(*s));
            }
            m.insert("notes".into(), json!(d.notes));
            Ok(serde_json::to_string_pretty(&Value::Object(m))? + "\n")
        }
        f => bail!("--format {f:?} is not available for `simulate` (use csv or json)"),
    }
}

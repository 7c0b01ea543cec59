//! One function per command: load, compute with the model, render in the asked format.
//! Every number printed here was computed by `bikestab-model`.

use crate::args::*;
use crate::display::{self, csv_field, jnum, opt, sig, table, SpeedUnit};
use anyhow::{bail, Context, Result};
use bikestab_input::units::{factor, parse_speed};
use bikestab_input::{load_bicycle, presets, to_toml, LoadedBicycle, UnitSystem};
use bikestab_model::gains::{steady_state_gains, torque_per_lean_equivalent, Gain};
use bikestab_model::indices::{
    stability_indices, IndexSettings, Limit, SpeedInterval, StabilityIndices,
};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::modes::{sweep, ModalRoot, ModalRoots, Mode, RootStability};
use bikestab_model::transfer::{table1_numerator, transfer_function, Input, Output};
use serde_json::{json, Value};

const RAD2DEG: f64 = 180.0 / std::f64::consts::PI;

fn model_id(m: ModelArg) -> ModelId {
    match m {
        ModelArg::CalspanReduced => ModelId::CalspanReduced,
        ModelArg::CalspanFull => ModelId::CalspanFull,
    }
}

fn load(spec: &str) -> Result<LoadedBicycle> {
    Ok(load_bicycle(spec)?)
}

/// A speed argument: with a unit, finite, greater than zero.
fn speed_arg(flag: &str, text: &str) -> Result<f64> {
    let v = parse_speed(text).with_context(|| format!("{flag} \"{text}\""))?;
    if v <= 0.0 {
        bail!(
            "{flag} \"{text}\": the speed must be greater than zero (the models are singular at zero speed)"
        );
    }
    Ok(v)
}

fn model_for(loaded: &LoadedBicycle, m: ModelArg) -> Result<Model> {
    Model::new(model_id(m), loaded.bike).with_context(|| format!("bicycle {}", loaded.origin))
}

fn heading(loaded: &LoadedBicycle, model: ModelId, extra: &str) -> String {
    let mut s = format!("{} — model {}", loaded.name, model.name());
    if !extra.is_empty() {
        s += " — ";
        s += extra;
    }
    s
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
            let v: Vec<Value> = rows
                .iter()
                .map(|(p, b)| {
                    json!({"preset": p.name, "aliases": p.aliases, "table7_configuration": p.configuration,
                           "summary": p.summary, "name": b.name, "notes": b.notes})
                })
                .collect();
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
    let loaded = load(&args.bike)?;
    let system = display::units_system(args.units, loaded.units);
    match args.format {
        Format::Toml => Ok(match presets::find(&args.bike) {
            // A preset in its own units is printed exactly as shipped, comments included.
            Some(p) if args.units.is_none() && !std::path::Path::new(&args.bike).exists() => {
                p.text.to_string()
            }
            _ => to_toml(&loaded, system),
        }),
        Format::Json => Ok(serde_json::to_string_pretty(&parameter_json(&loaded))? + "\n"),
        Format::Table => {
            let file = to_toml(&loaded, system);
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

fn root_json(r: &ModalRoot) -> Value {
    json!({
        "re": r.value.re,
        "im": r.value.im,
        "mode": r.mode.key(),
        "track": r.track,
        "natural_frequency_hz": jnum(r.natural_frequency_hz()),
        "damped_frequency_hz": jnum(r.damped_frequency_hz()),
        "damping_ratio": jnum(r.damping_ratio()),
        "time_constant_s": jnum(r.time_constant_s()),
        "stability": stability_word(r),
    })
}

fn roots_json(loaded: &LoadedBicycle, model: ModelId, r: &ModalRoots) -> Value {
    json!({
        "bicycle": loaded.name,
        "model": model.name(),
        "speed_m_per_s": r.speed,
        "stable": r.is_stable(),
        "roots": r.roots.iter().map(root_json).collect::<Vec<_>>(),
    })
}

pub fn roots(args: &RootsArgs) -> Result<String> {
    let loaded = load(&args.bike)?;
    let model = model_for(&loaded, args.common.model)?;
    let v = speed_arg("--speed", &args.speed)?;
    let unit = SpeedUnit::choose(args.common.speed_unit, loaded.units);
    let r = bikestab_model::modes::modal_roots(&model, v)?;
    match args.common.format {
        Format::Json => {
            Ok(serde_json::to_string_pretty(&roots_json(&loaded, model.id, &r))? + "\n")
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
                    root.mode.label().to_string(),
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
                "{}\n{t}\n{verdict}. Time constants are 1/|λ| (decay when stable, growth when unstable).\n",
                heading(&loaded, model.id, &format!("{} ({:.4} m/s)", unit.fmt(v), v))
            ))
        }
        Format::Csv => {
            let mut s = String::from("mode,re_per_s,im_per_s,natural_frequency_hz,damping_ratio,time_constant_s,stability\n");
            for root in &r.roots {
                s += &format!(
                    "{},{},{},{},{},{},{}\n",
                    root.mode.key(),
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
    let loaded = load(&args.bike)?;
    let model = model_for(&loaded, args.common.model)?;
    let from = speed_arg("--from", &args.from)?;
    let to = speed_arg("--to", &args.to)?;
    let unit = SpeedUnit::choose(args.common.speed_unit, loaded.units);
    if args.common.format == Format::Table && args.points > MAX_TABLE_POINTS {
        bail!(
            "--points {} is too many rows for a table (at most {MAX_TABLE_POINTS}); use --format csv for up to {MAX_SWEEP_POINTS}",
            args.points
        );
    }
    let speeds = sweep_speeds(from, to, args.points, &unit, &args.from, &args.to)?;
    let rows = sweep(&model, &speeds)?;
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
                    model.id.name(),
                    r.is_stable(),
                    r.max_real()
                );
                let mut by_track: Vec<&ModalRoot> = r.roots.iter().collect();
                by_track.sort_by_key(|x| x.track);
                for x in by_track {
                    s += &format!(",{},{},{}", x.mode.key(), x.value.re, x.value.im);
                }
                s += "\n";
            }
            Ok(s)
        }
        Format::Json => {
            let v: Vec<Value> = rows
                .iter()
                .map(|r| roots_json(&loaded, model.id, r))
                .collect();
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table => {
            let mut t = table(
                [
                    format!("speed ({})", unit.label),
                    "stable".into(),
                    "oscillatory f (Hz)".into(),
                    "oscillatory ζ".into(),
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
                "{}\n{t}\nModes are followed by continuity in speed; `--format csv` gives every root.\n",
                heading(&loaded, model.id, &format!("{} to {}", unit.fmt(from), unit.fmt(to)))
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

fn indices_json(loaded: &LoadedBicycle, ix: &StabilityIndices) -> Value {
    let fc = &ix.free_control;
    json!({
        "bicycle": loaded.name,
        "model": ix.model.name(),
        "stable_speed_range_m_per_s": ix.stable_range.as_ref().map(interval_json),
        "stable_speed_range_limits": ix.stable_range.map(|r| [limit_kind(r.lo), limit_kind(r.hi)]),
        "stable_intervals_m_per_s": ix.stable_intervals.iter().map(interval_json).collect::<Vec<_>>(),
        "inversion_speed_m_per_s": jnum(ix.inversion_speed),
        "vg_speed_m_per_s": jnum(ix.vg_speed),
        "oscillatory_onset_speed_m_per_s": jnum(ix.oscillatory_onset.map(|o| o.speed)),
        "oscillatory_frequency_at_onset_hz": jnum(ix.oscillatory_onset.map(|o| o.frequency_hz)),
        "oscillatory_onset_mode": ix.oscillatory_onset.map(|o| o.mode.key()),
        "eval_speed_m_per_s": ix.settings.eval_speed,
        "oscillatory_natural_frequency_hz": jnum(ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz)),
        "oscillatory_damping_ratio": jnum(ix.oscillatory_at_eval.map(|o| o.damping_ratio)),
        "capsize_speed_m_per_s": ix.settings.capsize_speed,
        "capsize_time_constant_s": jnum(ix.capsize_time_constant),
        "min_free_control_speed_torque_m_per_s": jnum(fc.torque_closed_form),
        "min_free_control_speed_torque_exact_m_per_s": jnum(fc.torque_exact),
        "min_free_control_speed_lean_table3_m_per_s": jnum(fc.lean_table3),
        "min_free_control_speed_lean_exact_m_per_s": jnum(fc.lean_exact),
        "search_m_per_s": [ix.settings.min_speed, ix.settings.max_speed],
        "crossing_tolerance_m_per_s": ix.settings.tolerance,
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

/// The rows of Table 7 (and the extra indices) for one bicycle, as text and as numbers
/// (for differences).
struct IndexRow {
    label: String,
    text: String,
    value: Option<f64>,
    digits: usize,
}

fn index_rows(ix: &StabilityIndices, unit: &SpeedUnit) -> Vec<IndexRow> {
    let u = unit.label;
    let ev = unit.num(ix.settings.eval_speed, 0);
    let cs = unit.num(ix.settings.capsize_speed, 0);
    let sp = |v: Option<f64>| v.map(|x| x / unit.factor);
    let fc = &ix.free_control;
    let mut rows = vec![
        IndexRow {
            label: format!("speed range for unconditional stability ({u})"),
            text: range_text(ix.stable_range, unit),
            value: ix.stable_range.map(|r| r.width() / unit.factor),
            digits: 2,
        },
        IndexRow {
            label: format!("speed for onset of oscillatory instability ({u})"),
            text: opt(sp(ix.oscillatory_onset.map(|o| o.speed)), |v| {
                format!("{v:.2}")
            }),
            value: sp(ix.oscillatory_onset.map(|o| o.speed)),
            digits: 2,
        },
        IndexRow {
            label: format!("oscillatory mode frequency at {ev} {u} (Hz)"),
            text: opt(
                ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz),
                |v| format!("{v:.3}"),
            ),
            value: ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz),
            digits: 3,
        },
        IndexRow {
            label: format!("oscillatory mode damping ratio at {ev} {u}"),
            text: opt(ix.oscillatory_at_eval.map(|o| o.damping_ratio), |v| {
                format!("{v:.3}")
            }),
            value: ix.oscillatory_at_eval.map(|o| o.damping_ratio),
            digits: 3,
        },
        IndexRow {
            label: format!("capsize mode time constant at {cs} {u} (s)"),
            text: opt(ix.capsize_time_constant, |v| format!("{v:.2}")),
            value: ix.capsize_time_constant,
            digits: 2,
        },
        IndexRow {
            label: "frequency of oscillatory mode at zero damping (Hz)".into(),
            text: opt(ix.oscillatory_onset.map(|o| o.frequency_hz), |v| {
                format!("{v:.2}")
            }),
            value: ix.oscillatory_onset.map(|o| o.frequency_hz),
            digits: 2,
        },
        IndexRow {
            label: format!("inversion speed V_i ({u})"),
            text: opt(sp(ix.inversion_speed), |v| format!("{v:.2}")),
            value: sp(ix.inversion_speed),
            digits: 2,
        },
        IndexRow {
            label: format!("V_G, gyroscopic-torque index ({u})"),
            text: opt(sp(ix.vg_speed), |v| format!("{v:.2}")),
            value: sp(ix.vg_speed),
            digits: 2,
        },
        IndexRow {
            label: format!("min free-control speed, steer torque: V_Φ closed form / exact ({u})"),
            text: format!(
                "{} / {}",
                opt(sp(fc.torque_closed_form), |v| format!("{v:.2}")),
                opt(sp(fc.torque_exact), |v| format!("{v:.2}"))
            ),
            value: sp(fc.torque_closed_form),
            digits: 2,
        },
        IndexRow {
            label: format!("min free-control speed, rider lean: Table 3 / exact ({u})"),
            text: format!(
                "{} / {}",
                opt(sp(fc.lean_table3), |v| format!("{v:.2}")),
                opt(sp(fc.lean_exact), |v| format!("{v:.2}"))
            ),
            value: sp(fc.lean_table3),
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

const INDEX_NOTES: &str = "Frequencies are natural frequencies |λ|/2π; the damping ratio is −Re λ/|λ| (Table 7's \"% of critical\" column holds this ratio).\n\
Crossing speeds are bisected to 1e-7 mph. The minimum free-control speeds come from the report's earlier steady-state study (its Reference 2): the speed where the steady-state roll response to the control changes sign.";

pub fn indices(args: &IndicesArgs) -> Result<String> {
    let loaded = load(&args.bike)?;
    let model = model_for(&loaded, args.common.model)?;
    let s = settings(&args.index)?;
    let unit = SpeedUnit::choose(args.common.speed_unit, loaded.units);
    let ix = stability_indices(&model, &s)?;
    match args.common.format {
        Format::Json => Ok(serde_json::to_string_pretty(&indices_json(&loaded, &ix))? + "\n"),
        Format::Table => {
            let mut t = table(vec!["index".into(), "value".into()]);
            for r in index_rows(&ix, &unit) {
                t.add_row(vec![r.label, r.text]);
            }
            let mut notes = INDEX_NOTES.to_string();
            if let Some(o) = ix.oscillatory_onset {
                notes += &format!(
                    "\nThe pair that loses damping at the onset is the {} mode (by continuity).",
                    o.mode.label()
                );
            }
            Ok(format!(
                "{}\n{t}\n{notes}\n",
                heading(
                    &loaded,
                    model.id,
                    &format!(
                        "searched {} to {}",
                        unit.fmt(s.min_speed),
                        unit.fmt(s.max_speed)
                    )
                )
            ))
        }
        Format::Csv => {
            let mut out = String::from("index,value\n");
            for (k, v) in indices_json(&loaded, &ix).as_object().into_iter().flatten() {
                out += &format!("{},{}\n", csv_field(k), csv_field(&v.to_string()));
            }
            Ok(out)
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

fn short_label(spec: &str, loaded: &LoadedBicycle) -> String {
    if presets::find(spec).is_some() && !std::path::Path::new(spec).exists() {
        spec.to_string()
    } else {
        std::path::Path::new(spec)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| loaded.name.clone())
    }
}

pub fn compare(args: &CompareArgs) -> Result<String> {
    let s = settings(&args.index)?;
    let mut all = Vec::new();
    for spec in &args.bikes {
        let loaded = load(spec)?;
        let model = model_for(&loaded, args.common.model)?;
        let ix = stability_indices(&model, &s).with_context(|| format!("bicycle {spec}"))?;
        all.push((spec.clone(), loaded, ix));
    }
    let first_units = all
        .first()
        .map(|(_, l, _)| l.units)
        .unwrap_or(UnitSystem::Imperial);
    let unit = SpeedUnit::choose(args.common.speed_unit, first_units);
    let id = model_id(args.common.model);
    match args.common.format {
        Format::Json => {
            let v: Vec<Value> = all.iter().map(|(_, l, ix)| indices_json(l, ix)).collect();
            Ok(serde_json::to_string_pretty(&v)? + "\n")
        }
        Format::Table | Format::Csv => {
            let rows: Vec<Vec<IndexRow>> =
                all.iter().map(|(_, _, ix)| index_rows(ix, &unit)).collect();
            let labels: Vec<String> = all
                .iter()
                .map(|(spec, l, _)| short_label(spec, l))
                .collect();
            // Rows present for every bicycle (the "all intervals" row appears only for some).
            let base_labels: Vec<String> = index_rows(&all[0].2, &unit)
                .into_iter()
                .map(|r| r.label)
                .filter(|l| !l.starts_with("all stable intervals"))
                .collect();
            let find = |k: usize, label: &str| rows[k].iter().find(|r| r.label == label);
            if args.common.format == Format::Csv {
                let mut out = String::from("index");
                for l in &labels {
                    out += &format!(",{}", csv_field(l));
                }
                out += "\n";
                for label in &base_labels {
                    out += &csv_field(label);
                    for k in 0..all.len() {
                        out += &format!(
                            ",{}",
                            csv_field(&find(k, label).map(|r| r.text.clone()).unwrap_or_default())
                        );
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
            for label in &base_labels {
                let mut row = vec![label.clone()];
                let reference = find(0, label).and_then(|r| r.value);
                for k in 0..all.len() {
                    let Some(r) = find(k, label) else {
                        row.push("—".into());
                        continue;
                    };
                    let mut cell = r.text.clone();
                    if k > 0 {
                        if let (Some(v), Some(v0)) = (r.value, reference) {
                            let d = v - v0;
                            let what = if label.starts_with("speed range") {
                                "width "
                            } else {
                                ""
                            };
                            cell += &format!("\n({what}{d:+.*})", r.digits);
                        }
                    }
                    row.push(cell);
                }
                t.add_row(row);
            }
            let mut legend = String::new();
            for (k, (spec, l, _)) in all.iter().enumerate() {
                legend += &format!(
                    "{} {}: {} ({})\n",
                    k + 1,
                    short_label(spec, l),
                    l.name,
                    l.origin
                );
            }
            Ok(format!(
                "Comparison (the report's Table 7) — model {} — differences from 1 in brackets\n{t}\n{legend}{INDEX_NOTES}\n",
                id.name()
            ))
        }
        Format::Toml => bail!("--format toml is only for `show`"),
    }
}

// ---------------------------------------------------------------- gains

/// Display units of a gain in the user's system: (label, factor from SI).
fn gain_display(kind: &str, system: UnitSystem) -> (&'static str, f64) {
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
    let loaded = load(&args.bike)?;
    let v = speed_arg("--speed", &args.speed)?;
    Model::new(ModelId::CalspanFull, loaded.bike)
        .with_context(|| format!("bicycle {}", loaded.origin))?;
    let g = steady_state_gains(&loaded.bike, v)?;
    let unit = SpeedUnit::choose(args.speed_unit, loaded.units);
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
            m.insert("bicycle".into(), json!(loaded.name));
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
                jnum(torque_per_lean_equivalent(&loaded.bike)),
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
                let (ulabel, f) = gain_display(kind, loaded.units);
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
            let mut notes = String::new();
            if loaded
                .notes
                .as_deref()
                .is_some_and(|n| n.contains("ASSUMED"))
                && g.delta_per_lean.is_some()
            {
                notes += "The rider-lean parameters of this bicycle are assumed (see its notes); the lean gains depend on them.\n";
            }
            Ok(format!(
                "{}\n{t}\n{crit}\nSigns: SAE axes; a positive steer torque below the inversion speed gives a negative steady steer angle.\n{notes}",
                heading(&loaded, ModelId::CalspanFull, &format!("steady state at {}", unit.fmt(v)))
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
    let loaded = load(&args.bike)?;
    let model = model_for(&loaded, args.common.model)?;
    let v = speed_arg("--speed", &args.speed)?;
    let unit = SpeedUnit::choose(args.common.speed_unit, loaded.units);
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
    let h = transfer_function(&model, v, input, output)?;
    let (num, den) = descending_monic(h.numerator.trimmed(), h.denominator.trimmed());
    let table1 = (input == Input::SteerTorque && output == Output::Steer).then(|| {
        let n1 = table1_numerator(&model.bike, v);
        let d1 = bikestab_model::calspan::reduced_coefficients(&model.bike, v).poly();
        let zeros = bikestab_model::roots::solve(&n1).ok();
        (descending_monic(n1.trimmed(), d1.trimmed()), zeros)
    });
    let unit_si = format!("{}/{}", output.unit(), input.unit());
    match args.common.format {
        Format::Json => {
            let v = json!({
                "bicycle": loaded.name,
                "model": model.id.name(),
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
                if model.id == ModelId::CalspanFull {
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
            let note = match model.id {
                ModelId::CalspanFull => "Cramer's rule on the 4x4 equations of motion; coefficients divided by the denominator's leading one.",
                ModelId::CalspanReduced => "The report's Table 1 numerator over the reduced Δ_T (its D_δ read with M h g, the dimensionally consistent reading); coefficients divided by Δ_T's leading one.",
            };
            Ok(format!(
                "{}\n{t}\n{note}\n",
                heading(&loaded, model.id, &what)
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

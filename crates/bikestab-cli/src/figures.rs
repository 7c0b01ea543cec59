//! Builds the figures: computes with the model, hands plain data to `bikestab-plot`.

use crate::args::*;
use crate::display::SpeedUnit;
use crate::subject::{Built, Subject};
use anyhow::{bail, Context, Result};
use bikestab_input::units::{factor, parse_quantity, Kind};
use bikestab_input::{AnyBicycle, UnitSystem};
use bikestab_model::calspan::{CalspanParameter, ParameterDimension};
use bikestab_model::indices::{stability_indices, IndexKind, IndexSettings};
use bikestab_model::model::ModelId;
use bikestab_model::modes::{sweep, ModalRoots, Mode};
use bikestab_model::response::{frequency_response, Excitation, ModalResponse};
use bikestab_model::rules::{DesignRule, TrailKind};
use bikestab_model::transfer::{transfer_function, Input, Output};
use bikestab_plot::{
    Bode, Curve, DesignChart, Eigenvalues, Figure, Map, Marker, PlacedBicycle, ResponsePanel,
    RootLocus, SpeedMark,
};

/// Evenly spaced speeds in the display unit.
pub fn speeds(range: &SpeedRange, unit: &SpeedUnit) -> Result<Vec<f64>> {
    let from = crate::commands::speed_arg("--from", &range.from)?;
    let to = crate::commands::speed_arg("--to", &range.to)?;
    if to <= from {
        bail!(
            "--from \"{}\" must be below --to \"{}\"",
            range.from,
            range.to
        );
    }
    if !(2..=100_000).contains(&range.points) {
        bail!(
            "--points {}: a plotted sweep needs 2 to 100000 speeds",
            range.points
        );
    }
    let (a, b) = (from / unit.factor, to / unit.factor);
    let n = range.points - 1;
    Ok((0..=n)
        .map(|k| (a + (b - a) * k as f64 / n as f64) * unit.factor)
        .collect())
}

fn mode_colour(m: Mode) -> usize {
    match m {
        Mode::Oscillatory => 3,
        Mode::OscillatoryReal => 1,
        Mode::Capsize => 4,
        Mode::FastReal => 2,
        Mode::SecondOscillatory => 5,
    }
}

/// Tracks of a sweep as point lists, by track id.
/// (speed, root, mode) along one track.
type TrackPoint = (f64, num_complex::Complex64, Mode);

fn tracks(rows: &[ModalRoots]) -> Vec<(usize, Vec<TrackPoint>)> {
    let mut map: std::collections::BTreeMap<usize, Vec<TrackPoint>> = Default::default();
    for r in rows {
        for x in &r.roots {
            map.entry(x.track)
                .or_default()
                .push((r.speed, x.value, x.mode));
        }
    }
    map.into_iter().collect()
}

/// The default root-locus view: the oscillatory loop and the two slow real roots (capsize
/// and the slowest fast real root), with a margin; and the modes left off it.
fn slow_view(rows: &[ModalRoots]) -> ((f64, f64), (f64, f64)) {
    let first = &rows[0];
    let castor = first
        .roots
        .iter()
        .filter(|x| x.mode == Mode::FastReal)
        .min_by(|a, b| a.value.norm().total_cmp(&b.value.norm()))
        .map(|x| x.track);
    let slow: std::collections::HashSet<usize> = first
        .roots
        .iter()
        .filter(|x| {
            matches!(
                x.mode,
                Mode::Oscillatory | Mode::OscillatoryReal | Mode::Capsize
            ) || Some(x.track) == castor
        })
        .map(|x| x.track)
        .collect();
    let (mut x0, mut x1, mut y1) = (f64::INFINITY, f64::NEG_INFINITY, 0.0f64);
    for r in rows {
        for x in r.roots.iter().filter(|x| slow.contains(&x.track)) {
            x0 = x0.min(x.value.re);
            x1 = x1.max(x.value.re);
            y1 = y1.max(x.value.im.abs());
        }
    }
    let w = (x1 - x0).max(1.0);
    let y1 = y1.max(1.0);
    ((x0 - 0.05 * w, x1 + 0.05 * w), (-0.05 * y1, 1.08 * y1))
}

pub struct LocusInput<'a> {
    pub subjects: &'a [(Subject, Built)],
    pub speeds: Vec<f64>,
    pub marks: Vec<f64>,
    pub unit: SpeedUnit,
    pub xlim: Option<(f64, f64)>,
    pub ylim: Option<(f64, f64)>,
}

pub fn root_locus(inp: &LocusInput) -> Result<Figure> {
    let mut curves = Vec::new();
    let mut markers = Vec::new();
    let mut all_rows = Vec::new();
    for (b, (subject, built)) in inp.subjects.iter().enumerate() {
        let id = built.model.id();
        let rows = sweep(&built.model, &inp.speeds)?;
        for (_, pts) in tracks(&rows) {
            curves.push(Curve {
                label: format!("{} [{}]", subject.name(), id.name()),
                points: pts
                    .iter()
                    .filter(|p| p.1.im >= 0.0 || p.2 != Mode::Oscillatory)
                    .map(|p| Some((p.1.re, p.1.im)))
                    .collect(),
                colour: b,
                dashed: false,
            });
        }
        let at_marks = sweep(&built.model, &inp.marks)?;
        for r in &at_marks {
            for x in r.roots.iter().filter(|x| {
                x.value.im >= 0.0
                    && matches!(
                        x.mode,
                        Mode::Oscillatory | Mode::Capsize | Mode::OscillatoryReal
                    )
            }) {
                markers.push(Marker {
                    at: (x.value.re, x.value.im),
                    label: inp.unit.short(r.speed),
                    colour: b,
                });
            }
        }
        all_rows.push(rows);
    }
    let (dx, dy) = all_rows.iter().map(|r| slow_view(r)).fold(
        (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        ),
        |a, v| {
            (
                (a.0 .0.min(v.0 .0), a.0 .1.max(v.0 .1)),
                (a.1 .0.min(v.1 .0), a.1 .1.max(v.1 .1)),
            )
        },
    );
    let view = (inp.xlim.unwrap_or(dx), inp.ylim.unwrap_or(dy));
    // Which modes have roots off the view?
    let mut off: std::collections::BTreeMap<String, f64> = Default::default();
    for (rows, (_, built)) in all_rows.iter().zip(inp.subjects) {
        for r in rows {
            for x in &r.roots {
                let p = (x.value.re, x.value.im.abs());
                if p.0 < view.0 .0 || p.0 > view.0 .1 || p.1 > view.1 .1 {
                    let e = off
                        .entry(x.mode.label_for(built.model.id()).to_string())
                        .or_insert(0.0);
                    *e = e.min(x.value.re);
                }
            }
        }
    }
    let mut note = format!(
        "Speeds {} to {}; arrows point toward increasing speed; circles mark {}.",
        inp.unit.fmt(inp.speeds[0]),
        inp.unit.fmt(inp.speeds[inp.speeds.len() - 1]),
        inp.marks
            .iter()
            .map(|m| inp.unit.fmt(*m))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if !off.is_empty() {
        note += "\nOff this view (use --xlim/--ylim): ";
        note += &off
            .iter()
            .map(|(m, re)| format!("{m} (Re λ down to {re:.0} 1/s)"))
            .collect::<Vec<_>>()
            .join("; ");
    }
    let mut names: Vec<&str> = Vec::new();
    let mut models: Vec<&str> = Vec::new();
    for (s, b) in inp.subjects {
        if !names.contains(&s.name()) {
            names.push(s.name());
        }
        if !models.contains(&b.model.id().name()) {
            models.push(b.model.id().name());
        }
    }
    Ok(Figure::RootLocus(RootLocus {
        title: format!(
            "Root locus — {} — model {}",
            names.join(" vs "),
            models.join(", ")
        ),
        tracks: curves,
        markers,
        view,
        note,
    }))
}

pub fn eigenvalues(
    subject: &Subject,
    built: &Built,
    speeds: &[f64],
    unit: &SpeedUnit,
) -> Result<Figure> {
    let id = built.model.id();
    let rows = sweep(&built.model, speeds)?;
    let mut real = Vec::new();
    let mut freq = Vec::new();
    for (_, pts) in tracks(&rows) {
        // Split each track where its mode changes, so that colour follows the mode.
        let mut start = 0;
        for k in 1..=pts.len() {
            if k == pts.len() || pts[k].2 != pts[start].2 {
                let seg = &pts[start..k.min(pts.len())];
                let m = seg[0].2;
                real.push(Curve {
                    label: m.label_for(id).to_string(),
                    points: seg
                        .iter()
                        .map(|p| Some((p.0 / unit.factor, p.1.re)))
                        .collect(),
                    colour: mode_colour(m),
                    dashed: false,
                });
                freq.push(Curve {
                    label: m.label_for(id).to_string(),
                    points: seg
                        .iter()
                        .map(|p| {
                            (p.1.im > 0.0)
                                .then(|| (p.0 / unit.factor, p.1.norm() / std::f64::consts::TAU))
                        })
                        .collect(),
                    colour: mode_colour(m),
                    dashed: false,
                });
                start = k;
            }
        }
    }
    let ((x0, x1), (_, y1)) = slow_view(&rows);
    let settings = IndexSettings {
        max_speed: speeds[speeds.len() - 1],
        ..IndexSettings::default()
    };
    let ix = stability_indices(&built.model, &settings)?;
    let mut marks = Vec::new();
    if let Some(r) = ix.stable_range {
        marks.push(SpeedMark {
            at: r.lo.speed() / unit.factor,
            label: format!("stable from {}", unit.fmt(r.lo.speed())),
        });
        marks.push(SpeedMark {
            at: r.hi.speed() / unit.factor,
            label: format!("to {}", unit.fmt(r.hi.speed())),
        });
    }
    if let Some(v) = ix.inversion_speed {
        marks.push(SpeedMark {
            at: v / unit.factor,
            label: format!("inversion {}", unit.fmt(v)),
        });
    }
    if let Some(o) = ix.oscillatory_onset {
        marks.push(SpeedMark {
            at: o.speed / unit.factor,
            label: format!("onset {} ({:.2} Hz)", unit.fmt(o.speed), o.frequency_hz),
        });
    }
    let fmax = rows
        .iter()
        .flat_map(|r| {
            r.roots
                .iter()
                .filter(|x| x.mode == Mode::Oscillatory)
                .map(|x| x.value.norm() / std::f64::consts::TAU)
        })
        .fold(1.0f64, f64::max);
    Ok(Figure::Eigenvalues(Eigenvalues {
        title: format!("Eigenvalues against speed — {} — model {}", subject.name(), id.name()),
        speed_label: format!("speed ({})", unit.label),
        real,
        frequency: freq,
        shaded: ix.stable_intervals.iter().map(|i| (i.lo.speed() / unit.factor, i.hi.speed() / unit.factor)).collect(),
        marks,
        speed_range: (speeds[0] / unit.factor, speeds[speeds.len() - 1] / unit.factor),
        real_range: (x0, x1.max(0.5)),
        frequency_range: (0.0, (1.15 * fmax).max(y1 / std::f64::consts::TAU)),
        note: "Shaded: every root stable. Colours follow the modes (identified by continuity); frequencies are |λ|/2π of the complex roots.".into(),
    }))
}

fn input_of(a: InputArg) -> Input {
    match a {
        InputArg::Torque => Input::SteerTorque,
        InputArg::Lean => Input::RiderLean,
    }
}

fn output_of(a: OutputArg) -> Output {
    match a {
        OutputArg::Steer => Output::Steer,
        OutputArg::Roll => Output::Roll,
        OutputArg::Yaw => Output::YawRate,
        OutputArg::Sideslip => Output::Sideslip,
    }
}

fn output_label(o: Output) -> (&'static str, &'static str) {
    match o {
        Output::Steer => ("steer angle δ", "deg"),
        Output::Roll => ("roll angle φ", "deg"),
        Output::YawRate => ("yaw rate r", "deg/s"),
        Output::Sideslip => ("sideslip β", "deg"),
    }
}

pub fn bode(
    subject: &Subject,
    built: &Built,
    speeds: &[f64],
    input: InputArg,
    output: OutputArg,
    f: (f64, f64),
    unit: &SpeedUnit,
) -> Result<Figure> {
    if !(f.0 > 0.0 && f.1 > f.0) {
        bail!("--fmin and --fmax must be positive and increasing");
    }
    let n = 400;
    let freqs: Vec<f64> = (0..n)
        .map(|k| f.0 * (f.1 / f.0).powf(k as f64 / (n - 1) as f64))
        .collect();
    let (input, output) = (input_of(input), output_of(output));
    let mut mag = Vec::new();
    let mut ph = Vec::new();
    for (k, &v) in speeds.iter().enumerate() {
        let h = transfer_function(&built.model, v, input, output)?;
        let fr = frequency_response(&h, &freqs)?;
        mag.push(Curve {
            label: unit.fmt(v),
            points: fr
                .iter()
                .map(|p| Some((p.frequency_hz, p.magnitude_db)))
                .collect(),
            colour: k,
            dashed: false,
        });
        ph.push(Curve {
            label: unit.fmt(v),
            points: fr
                .iter()
                .map(|p| Some((p.frequency_hz, p.phase_deg)))
                .collect(),
            colour: k,
            dashed: false,
        });
    }
    let (name, _) = output_label(output);
    Ok(Figure::Bode(Bode {
        title: format!(
            "{} / {} — {} — model {}",
            name,
            if input == Input::SteerTorque {
                "steer torque T"
            } else {
                "rider lean φ_R"
            },
            subject.name(),
            built.model.id().name()
        ),
        magnitude_label: format!("|H| (dB re 1 {}/{})", output.unit(), input.unit()),
        magnitude: mag,
        phase: ph,
        frequency_range: f,
    }))
}

/// A computed time response: times and, per output, values in display units.
pub struct ResponseData {
    pub times: Vec<f64>,
    pub outputs: Vec<(Output, Vec<f64>, Option<f64>)>,
    pub input_text: String,
    pub notes: Vec<String>,
}

pub fn response_data(built: &Built, v: f64, opts: &ResponseOptions) -> Result<ResponseData> {
    let input = input_of(opts.input);
    let duration = parse_quantity(&opts.duration, Kind::Time).context("--duration")?;
    if !(duration > 0.0 && duration <= 1e4) {
        bail!(
            "--duration \"{}\" must be greater than zero and at most 10000 s",
            opts.duration
        );
    }
    if !(2..=1_000_000).contains(&opts.samples) {
        bail!("--samples {} must be from 2 to 1000000", opts.samples);
    }
    let (amplitude, amp_text) = match (input, &opts.amplitude) {
        (Input::SteerTorque, None) => (1.0, "1 N*m".to_string()),
        (Input::RiderLean, None) => (1f64.to_radians(), "1 deg".to_string()),
        (Input::SteerTorque, Some(t)) => (
            parse_quantity(t, Kind::Torque).context("--amplitude")?,
            t.clone(),
        ),
        (Input::RiderLean, Some(t)) => (
            parse_quantity(t, Kind::Angle).context("--amplitude")?,
            t.clone(),
        ),
    };
    let excitation = match opts.excitation {
        ExcitationArg::Step => Excitation::Step,
        ExcitationArg::Impulse => Excitation::Impulse,
        ExcitationArg::Pulse => {
            let w = parse_quantity(&opts.pulse_length, Kind::Time).context("--pulse-length")?;
            if w.is_nan() || w <= 0.0 {
                bail!(
                    "--pulse-length \"{}\" must be greater than zero",
                    opts.pulse_length
                );
            }
            Excitation::Pulse(w)
        }
    };
    let times: Vec<f64> = (0..opts.samples)
        .map(|k| duration * k as f64 / (opts.samples - 1) as f64)
        .collect();
    let candidates: &[Output] = match built.model.id() {
        ModelId::CalspanReduced => &[Output::Steer],
        ModelId::CalspanFull => &[
            Output::Steer,
            Output::Roll,
            Output::YawRate,
            Output::Sideslip,
        ],
        ModelId::Whipple => &[Output::Steer, Output::Roll, Output::YawRate],
    };
    let mut outputs = Vec::new();
    for &o in candidates {
        let h = transfer_function(&built.model, v, input, o)?;
        let r = ModalResponse::new(&h)?;
        let y = r.evaluate(excitation, &times)?;
        // rad → deg and rad/s → deg/s alike.
        let to_display = 180.0 / std::f64::consts::PI;
        let steady = if excitation == Excitation::Step {
            r.steady_state().map(|s| s * amplitude * to_display)
        } else {
            None
        };
        outputs.push((
            o,
            y.iter().map(|v| v * amplitude * to_display).collect(),
            steady,
        ));
    }
    let mut notes = vec![
        "Computed exactly by partial fractions of the transfer functions (no time stepping)."
            .to_string(),
    ];
    if built.model.id() == ModelId::CalspanReduced {
        notes.push("The reduced expression gives only the steer angle (Table 1); use --model calspan-full for all four outputs.".into());
    }
    if excitation == Excitation::Step && outputs.iter().all(|o| o.2.is_none()) {
        notes.push("Not stable at this speed: no steady state; the response grows.".into());
    }
    let what = match excitation {
        Excitation::Step => "step",
        Excitation::Impulse => "impulse",
        Excitation::Pulse(_) => "pulse",
    };
    let input_text = format!(
        "{what} of {amp_text} {}",
        if input == Input::SteerTorque {
            "steer torque"
        } else {
            "rider lean"
        }
    );
    Ok(ResponseData {
        times,
        outputs,
        input_text,
        notes,
    })
}

pub fn response(
    subject: &Subject,
    built: &Built,
    v: f64,
    unit: &SpeedUnit,
    opts: &ResponseOptions,
) -> Result<Figure> {
    let d = response_data(built, v, opts)?;
    let panels = d
        .outputs
        .iter()
        .enumerate()
        .map(|(k, (o, y, s))| {
            let (name, u) = output_label(*o);
            ResponsePanel {
                label: format!("{name} ({u})"),
                curve: Curve {
                    label: name.to_string(),
                    points: d.times.iter().zip(y).map(|(t, v)| Some((*t, *v))).collect(),
                    colour: [3, 4, 2, 5][k % 4],
                    dashed: false,
                },
                steady_state: *s,
            }
        })
        .collect();
    Ok(Figure::Response(bikestab_plot::Response {
        title: format!(
            "Response to a {} — {} at {} — model {}",
            d.input_text,
            subject.name(),
            unit.fmt(v),
            built.model.id().name()
        ),
        panels,
        time_range: (0.0, d.times[d.times.len() - 1]),
        note: d.notes.join("\n"),
    }))
}

/// Reads a rule polygon file: `name`, `trail = "mechanical"|"ground"`, and `points`, a list
/// of [head angle, trail] pairs with units.
pub fn read_rule(path: &std::path::Path) -> Result<DesignRule> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read rule file {}", path.display()))?;
    let t: toml::Table = text
        .parse()
        .with_context(|| format!("{}: not valid TOML", path.display()))?;
    for k in t.keys() {
        if !["name", "trail", "points"].contains(&k.as_str()) {
            bail!(
                "{}: unknown key `{k}` (a rule file has name, trail and points)",
                path.display()
            );
        }
    }
    let name = t
        .get("name")
        .and_then(|v| v.as_str())
        .unwrap_or("user rule")
        .to_string();
    let trail = match t
        .get("trail")
        .and_then(|v| v.as_str())
        .unwrap_or("mechanical")
    {
        "mechanical" => TrailKind::Mechanical,
        "ground" => TrailKind::Ground,
        other => bail!(
            "{}: trail = \"{other}\": use \"mechanical\" or \"ground\"",
            path.display()
        ),
    };
    let points = t
        .get("points")
        .and_then(|v| v.as_array())
        .with_context(|| {
            format!(
                "{}: missing `points = [[\"65 deg\", \"2 in\"], …]`",
                path.display()
            )
        })?;
    let mut vertices = Vec::new();
    for p in points {
        let pair = p.as_array().filter(|a| a.len() == 2).with_context(|| {
            format!(
                "{}: each point is [head angle, trail], e.g. [\"65 deg\", \"2 in\"]",
                path.display()
            )
        })?;
        let (Some(h), Some(tr)) = (pair[0].as_str(), pair[1].as_str()) else {
            bail!(
                "{}: point values are strings with units, e.g. [\"65 deg\", \"2 in\"]",
                path.display()
            );
        };
        let h = parse_quantity(h, Kind::Angle)
            .with_context(|| format!("{}: head angle", path.display()))?;
        let tr = parse_quantity(tr, Kind::Length)
            .with_context(|| format!("{}: trail", path.display()))?;
        vertices.push((h, tr));
    }
    if vertices.len() < 3 {
        bail!("{}: a region needs at least 3 points", path.display());
    }
    Ok(DesignRule::Polygon {
        name,
        trail,
        vertices,
    })
}

fn length_display(system: UnitSystem) -> (&'static str, f64) {
    match system {
        UnitSystem::Imperial => ("in", factor::INCH),
        UnitSystem::Metric => ("mm", 0.001),
    }
}

pub fn design_chart(
    subjects: &[(Subject, Built)],
    rule: &DesignRule,
    trail: TrailArg,
    system: UnitSystem,
) -> Result<Figure> {
    let kind = match trail {
        TrailArg::Mechanical => TrailKind::Mechanical,
        TrailArg::Ground => TrailKind::Ground,
    };
    let (lu, lf) = length_display(system);
    let mut placed = Vec::new();
    let mut bikes = Vec::new();
    for (s, _) in subjects {
        let (b, _) = s.calspan()?;
        let c = rule.check(&b);
        let t = match kind {
            TrailKind::Mechanical => b.trail,
            TrailKind::Ground => b.trail / b.steer_axis_tilt.cos(),
        };
        placed.push(PlacedBicycle {
            label: label_of(s),
            at: (b.head_angle().to_degrees(), t / lf),
            pass: c.pass,
        });
        bikes.push(b);
    }
    let r = bikes[0].wheel_radius;
    let region: Vec<(f64, f64)> = rule
        .region(r, kind)
        .iter()
        .map(|(h, t)| (h.to_degrees(), t / lf))
        .collect();
    let xs = region
        .iter()
        .map(|p| p.0)
        .chain(placed.iter().map(|p| p.at.0));
    let ys = region
        .iter()
        .map(|p| p.1)
        .chain(placed.iter().map(|p| p.at.1));
    let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(v), a.1.max(v))
    });
    let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
        (a.0.min(v), a.1.max(v))
    });
    let mut note = format!(
        "Region: {}; drawn for R = {:.2} {lu} ({}). The ISO region scales with the wheel radius.",
        rule.name(),
        r / lf,
        subjects[0].0.name()
    );
    if matches!(rule, DesignRule::Iso4210Annex) {
        note += "\nThe report's Figure 4 (lost from the scan) has configurations 3, 4, 5 outside and 1, 2 inside. With its 3.0 in read as mechanical trail, 1 lands just outside (ground trail 3.21 in > 3.13 in); read as ground trail it passes.";
    }
    Ok(Figure::DesignChart(DesignChart {
        title: "Design-rule check: head angle × trail".into(),
        trail_label: format!(
            "{} trail ({lu})",
            if kind == TrailKind::Mechanical {
                "mechanical"
            } else {
                "ground"
            }
        ),
        region,
        region_label: "rule region".into(),
        bicycles: placed,
        view: (
            (x0 - 2.0, x1 + 2.0),
            ((y0 - 0.1 * (y1 - y0)).min(0.0), y1 + 0.15 * (y1 - y0)),
        ),
        note,
    }))
}

pub fn label_of(s: &Subject) -> String {
    let p = std::path::Path::new(&s.spec);
    if p.exists() {
        p.file_stem()
            .map(|x| x.to_string_lossy().into_owned())
            .unwrap_or_else(|| s.name().to_string())
    } else {
        s.spec.clone()
    }
}

/// Display unit of a map parameter.
fn param_display(p: CalspanParameter, system: UnitSystem) -> (&'static str, f64) {
    match (p.dimension(), system) {
        (ParameterDimension::Length, s) => length_display(s),
        (ParameterDimension::Angle, _) => ("deg", std::f64::consts::PI / 180.0),
        (ParameterDimension::Mass, _) => ("kg", 1.0),
        (ParameterDimension::CorneringStiffness, UnitSystem::Imperial) => {
            ("lbf/deg", factor::POUND_FORCE / factor::DEGREE)
        }
        (ParameterDimension::CorneringStiffness, UnitSystem::Metric) => {
            ("N/deg", 1.0 / factor::DEGREE)
        }
        (ParameterDimension::Inertia, UnitSystem::Imperial) => {
            ("lbf*in*s^2", factor::POUND_FORCE * factor::INCH)
        }
        (ParameterDimension::Inertia, UnitSystem::Metric) => ("kg*m^2", 1.0),
        (ParameterDimension::Damping, UnitSystem::Imperial) => {
            ("lbf*in*s", factor::POUND_FORCE * factor::INCH)
        }
        (ParameterDimension::Damping, UnitSystem::Metric) => ("N*m*s", 1.0),
        (ParameterDimension::Ratio, _) => ("x", 1.0),
    }
}

fn kind_of(p: CalspanParameter) -> Kind {
    match p.dimension() {
        ParameterDimension::Length => Kind::Length,
        ParameterDimension::Angle => Kind::Angle,
        ParameterDimension::Mass => Kind::Mass,
        ParameterDimension::CorneringStiffness => Kind::CorneringStiffness,
        ParameterDimension::Inertia => Kind::Inertia,
        ParameterDimension::Damping => Kind::Damping,
        ParameterDimension::Ratio => Kind::Ratio,
    }
}

fn axis(name: &str, range: &str, steps: usize, flag: &str) -> Result<(CalspanParameter, Vec<f64>)> {
    let p = CalspanParameter::from_name(name).with_context(|| {
        format!(
            "--{flag} {name}: unknown parameter; use one of {}",
            CalspanParameter::ALL
                .iter()
                .map(|p| p.name())
                .collect::<Vec<_>>()
                .join(", ")
        )
    })?;
    let Some((a, b)) = range.split_once("..") else {
        bail!(
            "--{flag}-range \"{range}\": write it as \"lo..hi\" with units, e.g. \"0.5 in..5 in\""
        );
    };
    let lo =
        parse_quantity(a, kind_of(p)).with_context(|| format!("--{flag}-range \"{range}\""))?;
    let hi =
        parse_quantity(b, kind_of(p)).with_context(|| format!("--{flag}-range \"{range}\""))?;
    if hi <= lo || hi.is_nan() || lo.is_nan() {
        bail!(
            "--{flag}-range \"{range}\": the range is empty or reversed; give lo..hi with lo < hi"
        );
    }
    if !(2..=1000).contains(&steps) {
        bail!("--{flag}-steps {steps}: use 2 to 1000 steps");
    }
    Ok((
        p,
        (0..steps)
            .map(|k| lo + (hi - lo) * k as f64 / (steps - 1) as f64)
            .collect(),
    ))
}

pub struct MapResult {
    pub figure: Figure,
    pub csv: String,
}

pub fn index_kind(name: &str) -> Result<IndexKind> {
    IndexKind::ALL
        .into_iter()
        .find(|k| k.name() == name)
        .with_context(|| {
            format!(
                "--index {name}: unknown index; use one of {}",
                IndexKind::ALL
                    .iter()
                    .map(|k| k.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })
}

pub fn map(
    subjects: &[(Subject, Built)],
    opts: &MapOptions,
    unit: &SpeedUnit,
    progress: bool,
) -> Result<MapResult> {
    use rayon::prelude::*;
    let (subject, built) = &subjects[0];
    let id = built.model.id();
    if id == ModelId::Whipple {
        bail!("maps vary Calspan parameters: use --model calspan-reduced or calspan-full (a benchmark bicycle is converted)");
    }
    let (base, _) = subject.calspan()?;
    let kind = index_kind(&opts.index)?;
    if opts.x == opts.y {
        bail!(
            "--x and --y are both {}: choose two different parameters",
            opts.x
        );
    }
    let (px, xs) = axis(&opts.x, &opts.x_range, opts.x_steps, "x")?;
    let (py, ys) = axis(&opts.y, &opts.y_range, opts.y_steps, "y")?;
    if px == py {
        bail!(
            "--x and --y are both {}: choose two different parameters",
            px.name()
        );
    }
    let max_speed = crate::commands::speed_arg("--map-max-speed", &opts.map_max_speed)?;
    let settings = bikestab_model::indices::map_settings(max_speed);
    let system = match &subject.any {
        AnyBicycle::Calspan(b) => b.units,
        AnyBicycle::Benchmark(_) => UnitSystem::Metric,
    };
    let total = xs.len() * ys.len();
    let bar = if progress {
        indicatif::ProgressBar::new(total as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} {bar:40} {pos}/{len} cells, {elapsed} (eta {eta})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(format!("map of {}", kind.name()));
    let cells: Vec<(f64, f64, Option<f64>)> = ys
        .par_iter()
        .flat_map_iter(|&y| xs.iter().map(move |&x| (x, y)))
        .map(|(x, y)| {
            let v = bikestab_model::indices::map_cell(&base, id, (px, x), (py, y), kind, &settings);
            bar.inc(1);
            (x, y, v)
        })
        .collect();
    bar.finish_and_clear();
    let (xu, xf) = param_display(px, system);
    let (yu, yf) = param_display(py, system);
    let (vu, vf) = if kind.is_speed() {
        (unit.label, unit.factor)
    } else if kind == IndexKind::CapsizeTimeConstant {
        ("s", 1.0)
    } else if matches!(
        kind,
        IndexKind::OnsetFrequency | IndexKind::OscillatoryFrequency
    ) {
        ("Hz", 1.0)
    } else {
        ("", 1.0)
    };
    let mut values = vec![vec![None; xs.len()]; ys.len()];
    for (k, c) in cells.iter().enumerate() {
        values[k / xs.len()][k % xs.len()] = c.2.map(|v| v / vf);
    }
    let defined: Vec<f64> = values.iter().flatten().flatten().copied().collect();
    let (lo, hi) = defined
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, &v| {
            (a.0.min(v), a.1.max(v))
        });
    let contours: Vec<f64> = if defined.len() > 1 && hi > lo && opts.contours > 0 {
        (1..=opts.contours)
            .map(|k| lo + (hi - lo) * k as f64 / (opts.contours + 1) as f64)
            .collect()
    } else {
        Vec::new()
    };
    let bicycles = subjects
        .iter()
        .filter_map(|(s, _)| s.calspan().ok().map(|(b, _)| (label_of(s), b)))
        .map(|(l, b)| Marker {
            at: (px.get(&b) / xf, py.get(&b) / yf),
            label: l,
            colour: 4,
        })
        .collect();
    let mut csv = format!(
        "{}_{},{}_{},{}_{}\n",
        px.name(),
        si_unit(px),
        py.name(),
        si_unit(py),
        kind.name(),
        if kind.is_speed() { "m_per_s" } else { vu }
    );
    for (x, y, v) in &cells {
        csv += &format!("{x},{y},{}\n", v.map(|v| v.to_string()).unwrap_or_default());
    }
    let figure = Figure::Map(Map {
        title: format!(
            "{} over {} × {} — {} — model {}",
            kind.name(),
            px.name(),
            py.name(),
            subject.name(),
            id.name()
        ),
        x_label: format!("{} ({xu})", px.name()),
        y_label: format!("{} ({yu})", py.name()),
        value_label: if vu.is_empty() {
            kind.name().to_string()
        } else {
            format!("{} ({vu})", kind.name())
        },
        xs: xs.iter().map(|x| x / xf).collect(),
        ys: ys.iter().map(|y| y / yf).collect(),
        values,
        undefined_label: match kind {
            IndexKind::OnsetSpeed | IndexKind::OnsetFrequency => {
                format!("no onset below {}, or not allowed", unit.fmt(max_speed))
            }
            IndexKind::StableRangeWidth
            | IndexKind::StableRangeLow
            | IndexKind::StableRangeHigh => "no stable range, or not allowed".into(),
            IndexKind::CapsizeTimeConstant => "capsize stable, or not allowed".into(),
            _ => "undefined or not allowed".into(),
        },
        contours,
        bicycles,
    });
    Ok(MapResult { figure, csv })
}

fn si_unit(p: CalspanParameter) -> &'static str {
    match p.dimension() {
        ParameterDimension::Length => "m",
        ParameterDimension::Angle => "rad",
        ParameterDimension::Mass => "kg",
        ParameterDimension::CorneringStiffness => "n_per_rad",
        ParameterDimension::Inertia => "kg_m2",
        ParameterDimension::Damping => "n_m_s",
        ParameterDimension::Ratio => "ratio",
    }
}

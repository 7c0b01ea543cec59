//! `indices` (every stability index of one bicycle) and `compare` (the report's Table 7 for
//! any set of bicycles and models). Rows are keyed by [`IndexId`], never by their text.

use crate::error::{Context, Error, Result};
use crate::export::{Format, Output};
use crate::fmt::{csv_field, opt, push_num, table};
use crate::options::Speed;
use crate::roots::{heading, Target};
use crate::subject::Subject;
use crate::units::{Defaults, SpeedUnit};
use bikestab_model::indices::{
    stability_indices, IndexSettings, Limit, SpeedInterval, StabilityIndices,
};
use bikestab_model::model::ModelId;
use bikestab_model::modes::Mode;
use serde::Serialize;

/// Where the indices are evaluated; `None` takes the bicycle's round default (12 mph,
/// 20 mph and 100 mph for imperial files, as the report).
#[derive(Clone, Copy, Debug, Default)]
pub struct IndexOptions {
    /// Speed of the oscillatory-mode evaluation.
    pub eval_speed: Option<Speed>,
    /// Speed of the capsize time constant.
    pub capsize_speed: Option<Speed>,
    /// Highest speed searched.
    pub max_speed: Option<Speed>,
}

/// The settings of `opts` with `defaults` where a value is not given, and which defaults
/// were used (`"12 mph"` texts, for the output to say).
pub fn settings(opts: &IndexOptions, defaults: &Defaults) -> Result<(IndexSettings, Vec<String>)> {
    let mut used = Vec::new();
    let mut pick = |v: Option<Speed>, d: f64, what: &str| -> f64 {
        v.map(|s| s.si).unwrap_or_else(|| {
            used.push(format!("{what} {}", defaults.text(d)));
            defaults.si(d)
        })
    };
    let mut s = IndexSettings {
        eval_speed: pick(opts.eval_speed, defaults.eval_speed, "oscillatory mode at"),
        capsize_speed: pick(
            opts.capsize_speed,
            defaults.capsize_speed,
            "capsize time constant at",
        ),
        max_speed: pick(opts.max_speed, defaults.max_speed, "searched up to"),
        ..IndexSettings::default()
    };
    for (flag, v) in [
        ("--eval-speed", s.eval_speed),
        ("--capsize-speed", s.capsize_speed),
    ] {
        if v <= 0.0 {
            return Err(Error::option_number(
                flag,
                format!("{} m/s", bikestab_model::calspan::compact(v)),
                "give a speed greater than zero",
            ));
        }
    }
    if s.max_speed <= s.min_speed {
        return Err(Error::option_number(
            "--max-speed",
            format!("{} m/s", bikestab_model::calspan::compact(s.max_speed)),
            format!(
                "must be above the lowest speed searched, {} m/s (0.1 mph)",
                bikestab_model::calspan::compact(s.min_speed)
            ),
        ));
    }
    // Keep the grid resolution for long ranges (it is capped inside the model).
    s.grid_step = s.grid_step.max((s.max_speed - s.min_speed) / 100_000.0);
    Ok((s, used))
}

/// One index of the report (a row of `indices` and of Table 7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum IndexId {
    /// The widest interval where every root has Re λ < 0.
    StableSpeedRange,
    /// Every interval where every root has Re λ < 0 (shown when there are several).
    StableSpeedWindows,
    /// First speed above the stable range's lower limit where a pair reaches Re λ = 0.
    OscillatoryOnsetSpeed,
    /// Natural frequency of the oscillatory mode at the evaluation speed.
    OscillatoryNaturalFrequency,
    /// Damping ratio of the oscillatory mode at the evaluation speed.
    OscillatoryDampingRatio,
    /// Time constant of the unstable capsize root at the capsize evaluation speed.
    CapsizeTimeConstant,
    /// Frequency of the pair at the onset.
    OscillatoryFrequencyAtOnset,
    /// Where the oscillatory pair becomes stable.
    WeaveSpeed,
    /// Where a real root becomes unstable.
    CapsizeSpeed,
    /// Where the oscillatory pair's two real roots meet.
    OscillatoryBifurcationSpeed,
    /// The report's V_i.
    InversionSpeed,
    /// The report's V_G.
    VgSpeed,
    /// Minimum free-control speed for steer torque (closed form / exact).
    MinFreeControlSpeedTorque,
    /// Minimum free-control speed for rider lean (Table 3 / exact).
    MinFreeControlSpeedLean,
}

/// One row of the index table, as text and as a number (for differences).
#[derive(Clone, Debug)]
pub struct IndexRow {
    /// Which index.
    pub id: IndexId,
    /// Its label, with units.
    pub label: String,
    /// Its value as shown.
    pub text: String,
    /// The number differences are taken of (in display units).
    pub value: Option<f64>,
    /// Decimals of differences.
    pub digits: usize,
    /// Why the value is blank, when it is.
    pub blank_why: Option<String>,
}

fn range_text(r: Option<SpeedInterval>, unit: SpeedUnit) -> String {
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

/// The rows of the index table of `ix` in `unit`. `several_models` names the oscillatory
/// mode in both vocabularies (a comparison across models); `has_lean` says whether the
/// bicycle has rider-lean parameters (for the reason of a blank).
pub fn index_rows(
    ix: &StabilityIndices,
    unit: SpeedUnit,
    several_models: bool,
    has_lean: bool,
) -> Vec<IndexRow> {
    let u = unit.label();
    let ev = unit.short(ix.settings.eval_speed);
    let cs = unit.short(ix.settings.capsize_speed);
    let top = unit.fmt(ix.settings.max_speed);
    let sp = |v: Option<f64>| v.map(|x| unit.from_si(x));
    let fc = ix.free_control.as_ref();
    let both = |a: Option<f64>, b: Option<f64>| {
        format!(
            "{} / {}",
            opt(a, |v| format!("{v:.2}")),
            opt(b, |v| format!("{v:.2}"))
        )
    };
    let osc = if several_models {
        "oscillatory (weave)"
    } else {
        Mode::Oscillatory.label_for(ix.model)
    };
    let calspan_only =
        (!ix.model.is_calspan()).then(|| "defined for the Calspan models only".to_string());
    let why = |id: IndexId| -> String {
        match id {
            IndexId::StableSpeedRange | IndexId::StableSpeedWindows => {
                format!("no speed up to {top} has every root stable")
            }
            IndexId::OscillatoryOnsetSpeed | IndexId::OscillatoryFrequencyAtOnset => {
                format!(
                    "no pair reaches Re λ = 0 above the stable range's lower limit, up to {top}"
                )
            }
            IndexId::OscillatoryNaturalFrequency | IndexId::OscillatoryDampingRatio => {
                format!("no complex pair at {ev} {u}")
            }
            IndexId::CapsizeTimeConstant => format!("no unstable capsize root at {cs} {u}"),
            IndexId::WeaveSpeed => format!("the {osc} pair does not become stable up to {top}"),
            IndexId::CapsizeSpeed => format!("no real root becomes unstable up to {top}"),
            IndexId::OscillatoryBifurcationSpeed => {
                format!("no two real roots of the {osc} mode meet up to {top}")
            }
            IndexId::InversionSpeed | IndexId::VgSpeed => calspan_only
                .clone()
                .unwrap_or_else(|| "its radicand is not positive for this bicycle".into()),
            IndexId::MinFreeControlSpeedTorque => calspan_only.clone().unwrap_or_else(|| {
                format!("the steady roll response to steer torque does not change sign up to {top}")
            }),
            IndexId::MinFreeControlSpeedLean => calspan_only.clone().unwrap_or_else(|| {
                if has_lean {
                    format!(
                        "the steady roll response to rider lean does not change sign up to {top}"
                    )
                } else {
                    "the bicycle has no rider-lean parameters (rider_upper_body_*)".into()
                }
            }),
        }
    };
    let row = |id: IndexId, label: String, value: Option<f64>, digits: usize| IndexRow {
        id,
        label,
        text: opt(value, |v| format!("{v:.digits$}")),
        value,
        digits,
        blank_why: value.is_none().then(|| why(id)),
    };
    let torque = (
        sp(fc.and_then(|f| f.torque_closed_form)),
        sp(fc.and_then(|f| f.torque_exact)),
    );
    let lean = (
        sp(fc.and_then(|f| f.lean_table3)),
        sp(fc.and_then(|f| f.lean_exact)),
    );
    let mut rows = vec![
        IndexRow {
            id: IndexId::StableSpeedRange,
            label: format!("speed range for unconditional stability ({u})"),
            text: range_text(ix.stable_range, unit),
            value: ix.stable_range.map(|r| unit.from_si(r.width())),
            digits: 2,
            blank_why: ix
                .stable_range
                .is_none()
                .then(|| why(IndexId::StableSpeedRange)),
        },
        row(
            IndexId::OscillatoryOnsetSpeed,
            format!("speed for onset of oscillatory instability ({u})"),
            sp(ix.oscillatory_onset.map(|o| o.speed)),
            2,
        ),
        row(
            IndexId::OscillatoryNaturalFrequency,
            format!("{osc} mode frequency at {ev} {u} (Hz)"),
            ix.oscillatory_at_eval.map(|o| o.natural_frequency_hz),
            3,
        ),
        row(
            IndexId::OscillatoryDampingRatio,
            format!("{osc} mode damping ratio at {ev} {u}"),
            ix.oscillatory_at_eval.map(|o| o.damping_ratio),
            3,
        ),
        row(
            IndexId::CapsizeTimeConstant,
            format!("capsize mode time constant at {cs} {u} (s)"),
            ix.capsize_time_constant,
            2,
        ),
        row(
            IndexId::OscillatoryFrequencyAtOnset,
            "frequency of oscillatory mode at zero damping (Hz)".into(),
            ix.oscillatory_onset.map(|o| o.frequency_hz),
            2,
        ),
        row(
            IndexId::WeaveSpeed,
            format!("weave speed: {osc} pair becomes stable ({u})"),
            sp(ix.weave_speed),
            3,
        ),
        row(
            IndexId::CapsizeSpeed,
            format!("capsize speed: a real root becomes unstable ({u})"),
            sp(ix.capsize_speed),
            3,
        ),
        row(
            IndexId::OscillatoryBifurcationSpeed,
            format!("{osc} bifurcation: two real roots meet ({u})"),
            sp(ix.oscillatory_bifurcation.map(|b| b.speed)),
            3,
        ),
        row(
            IndexId::InversionSpeed,
            format!("inversion speed V_i ({u})"),
            sp(ix.inversion_speed),
            2,
        ),
        row(
            IndexId::VgSpeed,
            format!("V_G, gyroscopic-torque index ({u})"),
            sp(ix.vg_speed),
            2,
        ),
        IndexRow {
            id: IndexId::MinFreeControlSpeedTorque,
            label: format!("min free-control speed, steer torque: V_Φ closed form / exact ({u})"),
            text: both(torque.0, torque.1),
            value: torque.0,
            digits: 2,
            blank_why: (torque.0.is_none() || torque.1.is_none())
                .then(|| why(IndexId::MinFreeControlSpeedTorque)),
        },
        IndexRow {
            id: IndexId::MinFreeControlSpeedLean,
            label: format!("min free-control speed, rider lean: Table 3 / exact ({u})"),
            text: both(lean.0, lean.1),
            value: lean.0,
            digits: 2,
            blank_why: (lean.0.is_none() || lean.1.is_none())
                .then(|| why(IndexId::MinFreeControlSpeedLean)),
        },
    ];
    if ix.stable_intervals.len() > 1 {
        rows.insert(
            1,
            IndexRow {
                id: IndexId::StableSpeedWindows,
                label: format!("all stable intervals ({u})"),
                text: ix
                    .stable_intervals
                    .iter()
                    .map(|i| range_text(Some(*i), unit))
                    .collect::<Vec<_>>()
                    .join(", "),
                value: None,
                digits: 2,
                blank_why: None,
            },
        );
    }
    rows
}

/// What the index notes say under every index table.
pub const INDEX_NOTES: &str = "Frequencies are natural frequencies |λ|/2π; the damping ratio is −Re λ/|λ| (Table 7's \"% of critical\" column holds this ratio).\n\
Crossing speeds are solved on their polynomial criterion (constant coefficient or Hurwitz determinant); each has an error bound from that polynomial's conditioning (`crossings` in JSON), machine precision only where the bound is within 1e-12 relative. The minimum free-control speeds come from the report's earlier steady-state study (its Reference 2): the speed where the steady-state roll response to the control changes sign.";

/// The largest relative error bound of a crossing speed still called machine precision:
/// about 4500 ulps, far above the few ulps of a simple root's enclosure ends and far below
/// the 1e-9 of a near-double root.
pub const MACHINE_PRECISION_RELATIVE: f64 = 1e-12;

/// Real root or pair, as JSON names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum CrossingKindKey {
    /// A real root through s = 0 (a zero of the constant coefficient).
    RealRoot,
    /// A complex pair through s = ±iω (a zero of the Hurwitz determinant).
    ComplexPair,
}

/// Which way a crossing goes as speed rises, as JSON names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum DirectionKey {
    /// A root enters the right half-plane.
    ToUnstable,
    /// A root leaves it.
    ToStable,
}

/// One imaginary-axis crossing with the error bound of its speed.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CrossingRow {
    /// Speed (m/s).
    pub speed_m_per_s: f64,
    /// A bound on the error of the speed (m/s) from the conditioning of its criterion
    /// polynomial at the root: ρ/|p′| at a simple root, √(2ρ/|p″|) at a near-double one
    /// (ρ the polynomial's rounding radius there), at least the certified enclosure.
    pub error_bound_m_per_s: f64,
    /// Whether the bound is within [`MACHINE_PRECISION_RELATIVE`] of the speed.
    pub machine_precision: bool,
    /// Real root or pair.
    pub kind: CrossingKindKey,
    /// Which way as speed rises.
    pub direction: DirectionKey,
    /// The mode of the crossing root, by continuity.
    pub mode: String,
}

fn crossing_rows(ix: &StabilityIndices) -> Vec<CrossingRow> {
    use bikestab_model::boundaries::{CrossingKind, Direction};
    ix.crossings
        .iter()
        .map(|c| {
            let x = c.crossing;
            CrossingRow {
                speed_m_per_s: x.speed,
                error_bound_m_per_s: x.error_bound,
                machine_precision: x.error_bound <= MACHINE_PRECISION_RELATIVE * x.speed.abs(),
                kind: match x.kind {
                    CrossingKind::RealRoot => CrossingKindKey::RealRoot,
                    CrossingKind::ComplexPair => CrossingKindKey::ComplexPair,
                },
                direction: match x.direction {
                    Direction::ToUnstable => DirectionKey::ToUnstable,
                    Direction::ToStable => DirectionKey::ToStable,
                },
                mode: c.mode.key_for(ix.model).to_string(),
            }
        })
        .collect()
}

/// The table's line on the crossings' accuracy: machine precision with the largest
/// relative bound, or each crossing that is not, with its bound.
fn accuracy_line(rows: &[CrossingRow], unit: SpeedUnit) -> Option<String> {
    if rows.is_empty() {
        return None;
    }
    let worst = rows
        .iter()
        .map(|r| r.error_bound_m_per_s / r.speed_m_per_s.abs())
        .fold(0.0, f64::max);
    let loose: Vec<String> = rows
        .iter()
        .filter(|r| !r.machine_precision)
        .map(|r| {
            format!(
                "{} (± {:.1e} m/s, {:.0e} relative)",
                unit.fmt(r.speed_m_per_s),
                r.error_bound_m_per_s,
                r.error_bound_m_per_s / r.speed_m_per_s.abs()
            )
        })
        .collect();
    Some(if loose.is_empty() {
        format!("Every crossing speed is good to machine precision (error bounds within {worst:.0e} relative).")
    } else {
        format!(
            "Not to machine precision, the criterion polynomial ill-conditioned there (its rounding error over its slope; large near a double root, such as two windows nearly touching): {}.",
            loose.join(", ")
        )
    })
}

/// Whether an end of an interval is a crossing or the end of the searched range.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum LimitKind {
    /// A root crosses the imaginary axis here.
    Crossing,
    /// The searched range ends here: the property holds at least this far.
    SearchBound,
}

fn limit_kind(l: Limit) -> LimitKind {
    match l {
        Limit::Crossing(_) => LimitKind::Crossing,
        Limit::SearchBound(_) => LimitKind::SearchBound,
    }
}

/// `indices`: the request.
#[derive(Clone, Debug)]
pub struct IndicesRequest {
    /// Bicycle, model, unit.
    pub target: Target,
    /// Evaluation speeds and search range.
    pub options: IndexOptions,
}

/// Every index of one bicycle in one model: the JSON of `indices`, one column of `compare`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct IndicesResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// The model.
    pub model: String,
    /// The report's speed range for unconditional stability: the widest stable interval.
    pub stable_speed_range_m_per_s: Option<[f64; 2]>,
    /// Whether each end of that range is a crossing or the end of the search.
    pub stable_speed_range_limits: Option<[LimitKind; 2]>,
    /// Every stable interval, in increasing order (an open upper end as the top of the
    /// search).
    pub stable_intervals_m_per_s: Vec<[f64; 2]>,
    /// Every window of unconditional stability in the searched range, in increasing order,
    /// from the exact boundaries; the upper end is `null` when the window is still open at
    /// the top of the range. `stable_speed_range_m_per_s` is the widest of them.
    pub stable_speed_windows_m_per_s: Vec<(f64, Option<f64>)>,
    /// Where the oscillatory pair becomes stable.
    pub weave_speed_m_per_s: Option<f64>,
    /// Where a real root becomes unstable.
    pub capsize_speed_m_per_s: Option<f64>,
    /// The mode of the root that crosses there.
    pub capsize_speed_mode: Option<String>,
    /// Where the oscillatory pair's two real roots meet.
    pub oscillatory_bifurcation_speed_m_per_s: Option<f64>,
    /// The double root there (1/s).
    pub oscillatory_bifurcation_double_root_per_s: Option<f64>,
    /// The report's V_i.
    pub inversion_speed_m_per_s: Option<f64>,
    /// The report's V_G.
    pub vg_speed_m_per_s: Option<f64>,
    /// Onset of oscillatory instability.
    pub oscillatory_onset_speed_m_per_s: Option<f64>,
    /// Frequency of the pair at the onset (Hz).
    pub oscillatory_frequency_at_onset_hz: Option<f64>,
    /// The mode that loses damping there.
    pub oscillatory_onset_mode: Option<String>,
    /// Where the oscillatory mode is evaluated.
    pub eval_speed_m_per_s: f64,
    /// Its natural frequency there (Hz).
    pub oscillatory_natural_frequency_hz: Option<f64>,
    /// Its damping ratio there.
    pub oscillatory_damping_ratio: Option<f64>,
    /// Where the capsize time constant is evaluated.
    pub capsize_eval_speed_m_per_s: f64,
    /// The capsize time constant there (s).
    pub capsize_time_constant_s: Option<f64>,
    /// V_Φ, the report's closed form.
    pub min_free_control_speed_torque_m_per_s: Option<f64>,
    /// The exact sign change of the steady roll response to steer torque.
    pub min_free_control_speed_torque_exact_m_per_s: Option<f64>,
    /// The decoded Table 3 form for rider lean.
    pub min_free_control_speed_lean_table3_m_per_s: Option<f64>,
    /// The exact sign change of the steady roll response to rider lean.
    pub min_free_control_speed_lean_exact_m_per_s: Option<f64>,
    /// The searched range.
    pub search_m_per_s: [f64; 2],
    /// Which settings were defaults (`"oscillatory mode at 12 mph"`).
    pub defaults_used: Vec<String>,
    /// Why each blank index is blank, by its id.
    pub blank: Vec<Blank>,
    /// Every imaginary-axis crossing in the searched range, with the error bound of its
    /// speed.
    pub crossings: Vec<CrossingRow>,
    /// What building the model converted or assumed.
    pub notes: Vec<String>,
    /// The model's result, for exporters.
    #[serde(skip)]
    pub indices: Option<StabilityIndices>,
    #[serde(skip)]
    pub(crate) unit: Option<SpeedUnit>,
    #[serde(skip)]
    pub(crate) has_lean: bool,
    #[serde(skip)]
    pub(crate) label: String,
    #[serde(skip)]
    pub(crate) origin: String,
}

/// Why an index is blank.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Blank {
    /// The index.
    pub index: IndexId,
    /// Why.
    pub why: String,
}

fn interval(i: &SpeedInterval) -> [f64; 2] {
    [i.lo.speed(), i.hi.speed()]
}

impl IndicesResult {
    fn new(
        subject: &Subject,
        ix: StabilityIndices,
        notes: Vec<String>,
        unit: SpeedUnit,
        defaults_used: Vec<String>,
    ) -> IndicesResult {
        let fc = ix.free_control;
        let id = ix.model;
        let has_lean = subject
            .calspan()
            .map(|(b, _)| b.rider_lean.is_some())
            .unwrap_or(false);
        let blank = index_rows(&ix, unit, false, has_lean)
            .into_iter()
            .filter_map(|r| r.blank_why.map(|why| Blank { index: r.id, why }))
            .collect();
        IndicesResult {
            bicycle: subject.name().to_string(),
            model: id.name().to_string(),
            stable_speed_range_m_per_s: ix.stable_range.as_ref().map(interval),
            stable_speed_range_limits: ix
                .stable_range
                .map(|r| [limit_kind(r.lo), limit_kind(r.hi)]),
            stable_intervals_m_per_s: ix.stable_intervals.iter().map(interval).collect(),
            stable_speed_windows_m_per_s: ix
                .stable_speed_windows
                .iter()
                .map(|w| (w.lo.speed(), w.hi))
                .collect(),
            weave_speed_m_per_s: ix.weave_speed,
            capsize_speed_m_per_s: ix.capsize_speed,
            capsize_speed_mode: ix.capsize_crossing_mode.map(|m| m.key_for(id).to_string()),
            oscillatory_bifurcation_speed_m_per_s: ix.oscillatory_bifurcation.map(|b| b.speed),
            oscillatory_bifurcation_double_root_per_s: ix
                .oscillatory_bifurcation
                .map(|b| b.double_root),
            inversion_speed_m_per_s: ix.inversion_speed,
            vg_speed_m_per_s: ix.vg_speed,
            oscillatory_onset_speed_m_per_s: ix.oscillatory_onset.map(|o| o.speed),
            oscillatory_frequency_at_onset_hz: ix.oscillatory_onset.map(|o| o.frequency_hz),
            oscillatory_onset_mode: ix.oscillatory_onset.map(|o| o.mode.key_for(id).to_string()),
            eval_speed_m_per_s: ix.settings.eval_speed,
            oscillatory_natural_frequency_hz: ix
                .oscillatory_at_eval
                .map(|o| o.natural_frequency_hz),
            oscillatory_damping_ratio: ix.oscillatory_at_eval.map(|o| o.damping_ratio),
            capsize_eval_speed_m_per_s: ix.settings.capsize_speed,
            capsize_time_constant_s: ix.capsize_time_constant,
            min_free_control_speed_torque_m_per_s: fc.and_then(|f| f.torque_closed_form),
            min_free_control_speed_torque_exact_m_per_s: fc.and_then(|f| f.torque_exact),
            min_free_control_speed_lean_table3_m_per_s: fc.and_then(|f| f.lean_table3),
            min_free_control_speed_lean_exact_m_per_s: fc.and_then(|f| f.lean_exact),
            search_m_per_s: [ix.settings.min_speed, ix.settings.max_speed],
            defaults_used,
            blank,
            crossings: crossing_rows(&ix),
            notes,
            unit: Some(unit),
            has_lean,
            label: subject.label(),
            origin: subject.any.origin().to_string(),
            indices: Some(ix),
        }
    }

    fn ix(&self) -> &StabilityIndices {
        self.indices
            .as_ref()
            .expect("an IndicesResult is built with its indices")
    }

    /// The numeric columns of the CSV of `indices` and `compare`: (name, value in SI).
    fn csv_columns(&self) -> Vec<(&'static str, Option<f64>)> {
        let r = self.stable_speed_range_m_per_s;
        vec![
            ("stable_speed_range_low_m_per_s", r.map(|r| r[0])),
            ("stable_speed_range_high_m_per_s", r.map(|r| r[1])),
            (
                "stable_intervals",
                Some(self.stable_intervals_m_per_s.len() as f64),
            ),
            (
                "oscillatory_onset_speed_m_per_s",
                self.oscillatory_onset_speed_m_per_s,
            ),
            ("eval_speed_m_per_s", Some(self.eval_speed_m_per_s)),
            (
                "oscillatory_natural_frequency_hz",
                self.oscillatory_natural_frequency_hz,
            ),
            ("oscillatory_damping_ratio", self.oscillatory_damping_ratio),
            (
                "capsize_eval_speed_m_per_s",
                Some(self.capsize_eval_speed_m_per_s),
            ),
            ("capsize_time_constant_s", self.capsize_time_constant_s),
            (
                "oscillatory_frequency_at_onset_hz",
                self.oscillatory_frequency_at_onset_hz,
            ),
            ("weave_speed_m_per_s", self.weave_speed_m_per_s),
            ("capsize_speed_m_per_s", self.capsize_speed_m_per_s),
            (
                "oscillatory_bifurcation_speed_m_per_s",
                self.oscillatory_bifurcation_speed_m_per_s,
            ),
            (
                "oscillatory_bifurcation_double_root_per_s",
                self.oscillatory_bifurcation_double_root_per_s,
            ),
            ("inversion_speed_m_per_s", self.inversion_speed_m_per_s),
            ("vg_speed_m_per_s", self.vg_speed_m_per_s),
            (
                "min_free_control_speed_torque_m_per_s",
                self.min_free_control_speed_torque_m_per_s,
            ),
            (
                "min_free_control_speed_torque_exact_m_per_s",
                self.min_free_control_speed_torque_exact_m_per_s,
            ),
            (
                "min_free_control_speed_lean_table3_m_per_s",
                self.min_free_control_speed_lean_table3_m_per_s,
            ),
            (
                "min_free_control_speed_lean_exact_m_per_s",
                self.min_free_control_speed_lean_exact_m_per_s,
            ),
            ("search_low_m_per_s", Some(self.search_m_per_s[0])),
            ("search_high_m_per_s", Some(self.search_m_per_s[1])),
        ]
    }
}

/// CSV of index results: one row per (bicycle, model), one column per number (SI).
fn indices_csv(cols: &[&IndicesResult]) -> String {
    let mut out = String::from("bicycle,model");
    if let Some(c) = cols.first() {
        for (k, _) in c.csv_columns() {
            out.push(',');
            out += k;
        }
    }
    out.push('\n');
    for c in cols {
        out += &csv_field(&c.bicycle);
        out.push(',');
        out += &c.model;
        for (_, v) in c.csv_columns() {
            out.push(',');
            if let Some(v) = v {
                push_num(&mut out, v);
            }
        }
        out.push('\n');
    }
    out
}

/// `indices`: every index of one bicycle.
pub fn indices(req: &IndicesRequest) -> Result<IndicesResult> {
    let (subject, built, unit) = req.target.load()?;
    indices_of(&subject, built, unit, &req.options)
}

/// The indices of a built model.
pub fn indices_of(
    subject: &Subject,
    built: crate::subject::Built,
    unit: SpeedUnit,
    opts: &IndexOptions,
) -> Result<IndicesResult> {
    let (s, used) = settings(opts, &subject.defaults())?;
    let ix = stability_indices(&built.model, &s)?;
    Ok(IndicesResult::new(subject, ix, built.notes, unit, used))
}

/// Lines under an index table: why each blank is blank.
fn blank_lines(rows: &[IndexRow]) -> String {
    rows.iter()
        .filter_map(|r| {
            r.blank_why
                .as_ref()
                .map(|w| format!("\n— in \"{}\": {w}.", r.label))
        })
        .collect()
}

impl Output for IndicesResult {
    const COMMAND: &'static str = "indices";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json, Format::Csv];
    fn table(&self) -> String {
        let ix = self.ix();
        let unit = self.unit.unwrap_or(SpeedUnit::Mph);
        let mut t = table(vec!["index".into(), "value".into()]);
        let rows = index_rows(ix, unit, false, self.has_lean);
        for r in &rows {
            t.add_row(vec![r.label.clone(), r.text.clone()]);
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
        if let Some(line) = accuracy_line(&self.crossings, unit) {
            notes += &format!("\n{line}");
        }
        notes += &blank_lines(&rows);
        if !self.defaults_used.is_empty() {
            notes += &format!("\nDefaults used: {}.", self.defaults_used.join(", "));
        }
        format!(
            "{}\n{t}\n{notes}\n{}",
            format_heading(
                &self.bicycle,
                ix.model,
                &format!(
                    "searched {} to {}",
                    unit.fmt(ix.settings.min_speed),
                    unit.fmt(ix.settings.max_speed)
                )
            ),
            crate::fmt::notes_text(&self.notes)
        )
    }
    fn csv(&self) -> String {
        indices_csv(&[self])
    }
}

fn format_heading(name: &str, model: ModelId, extra: &str) -> String {
    format!("{name} — model {} — {extra}", model.name())
}

// ---------------------------------------------------------------- compare

/// `compare`: the request.
#[derive(Clone, Debug)]
pub struct CompareRequest {
    /// Bicycle files or presets; the first is the reference.
    pub bikes: Vec<String>,
    /// Models: one column for every bicycle in every model (empty: each bicycle's own).
    pub models: Vec<ModelId>,
    /// Evaluation speeds and search range (defaults: the first bicycle's).
    pub options: IndexOptions,
    /// The speed unit (default: the first bicycle's).
    pub speed_unit: Option<SpeedUnit>,
    /// The layout of the table.
    pub layout: CompareLayout,
}

/// How the comparison table is laid out.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CompareLayout {
    /// One column per bicycle (the report's Table 7).
    #[default]
    Columns,
    /// One row per bicycle and one column per index: fits a narrow terminal.
    Rows,
}

/// Most columns (bicycles × models) in one comparison.
pub const MAX_COMPARE_COLUMNS: usize = 64;

/// `compare`: the result, one column per (bicycle, model).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct CompareResult {
    /// The columns, each the `indices` result of one bicycle in one model.
    pub columns: Vec<IndicesResult>,
    #[serde(skip)]
    pub(crate) unit: Option<SpeedUnit>,
    #[serde(skip)]
    pub(crate) layout: CompareLayout,
}

/// `compare`: indices of every bicycle in every model.
pub fn compare(req: &CompareRequest) -> Result<CompareResult> {
    if req.bikes.is_empty() {
        return Err(Error::Unsupported(
            "compare needs at least one bicycle".into(),
        ));
    }
    let subjects: Vec<Subject> = req
        .bikes
        .iter()
        .map(|b| Subject::load(b))
        .collect::<Result<_>>()?;
    let n = subjects.len() * req.models.len().max(1);
    if n > MAX_COMPARE_COLUMNS {
        return Err(Error::option_number(
            "bicycles × models",
            n,
            format!("a comparison has at most {MAX_COMPARE_COLUMNS} columns"),
        ));
    }
    let unit = subjects[0].speed_unit(req.speed_unit);
    let (s, used) = settings(&req.options, &subjects[0].defaults())?;
    let mut columns = Vec::new();
    for subject in &subjects {
        let ids: Vec<ModelId> = if req.models.is_empty() {
            vec![subject.default_model()]
        } else {
            req.models.clone()
        };
        for id in ids {
            let built = subject.build(id)?;
            let ix = stability_indices(&built.model, &s)
                .context_with(|| format!("bicycle {}, model {}", subject.spec, id.name()))?;
            columns.push(IndicesResult::new(
                subject,
                ix,
                built.notes,
                unit,
                used.clone(),
            ));
        }
    }
    Ok(CompareResult {
        columns,
        unit: Some(unit),
        layout: req.layout,
    })
}

/// An index comparison, one row per index (label, one cell per column): Table 7 and the
/// other indices. Each cell after the first carries its difference from the first column
/// after `difference_separator`, when one is given. Rows are matched by [`IndexId`]; when
/// the columns are of different models, the oscillatory mode is named in both vocabularies.
pub fn comparison_grid(
    cols: &[&IndicesResult],
    unit: SpeedUnit,
    difference_separator: Option<&str>,
) -> Vec<(String, Vec<String>)> {
    let several_models = cols.iter().any(|c| c.ix().model != cols[0].ix().model);
    let rows: Vec<Vec<IndexRow>> = cols
        .iter()
        .map(|c| {
            index_rows(c.ix(), unit, several_models, c.has_lean)
                .into_iter()
                .filter(|x| x.id != IndexId::StableSpeedWindows)
                .collect()
        })
        .collect();
    rows[0]
        .iter()
        .map(|r0| {
            let cells = rows
                .iter()
                .enumerate()
                .map(|(c, col)| {
                    let Some(r) = col.iter().find(|r| r.id == r0.id) else {
                        return "—".to_string();
                    };
                    let mut cell = r.text.clone();
                    if let (Some(sep), true, Some(v), Some(v0)) =
                        (difference_separator, c > 0, r.value, r0.value)
                    {
                        let what = if r.id == IndexId::StableSpeedRange {
                            "width "
                        } else {
                            ""
                        };
                        cell += &format!("{sep}({what}{:+.*})", r.digits, v - v0);
                    }
                    cell
                })
                .collect();
            (r0.label.clone(), cells)
        })
        .collect()
}

impl CompareResult {
    fn several_models(&self) -> bool {
        self.columns
            .iter()
            .any(|c| c.model != self.columns[0].model)
    }
    /// Column labels: the preset or file stem, with the model when several.
    pub fn labels(&self) -> Vec<String> {
        let several = self.several_models();
        self.columns
            .iter()
            .map(|c| {
                if several {
                    format!("{} [{}]", c.label, c.model)
                } else {
                    c.label.clone()
                }
            })
            .collect()
    }
    /// The width of the Table 7 layout in characters.
    pub fn table_width(&self) -> usize {
        self.columns_table()
            .lines()
            .nth(1)
            .map(|l| l.chars().count())
            .unwrap_or(0)
    }

    fn columns_table(&self) -> String {
        let unit = self.unit.unwrap_or(SpeedUnit::Mph);
        let cols: Vec<&IndicesResult> = self.columns.iter().collect();
        let mut header = vec!["index".to_string()];
        header.extend(
            self.labels()
                .iter()
                .enumerate()
                .map(|(k, l)| format!("{} {l}", k + 1)),
        );
        let mut t = table(header);
        for (label, cells) in comparison_grid(&cols, unit, Some("\n")) {
            let mut row = vec![label];
            row.extend(cells);
            t.add_row(row);
        }
        t.to_string()
    }

    fn rows_table(&self) -> String {
        // Bicycles as rows; each index a column with a short heading.
        let unit = self.unit.unwrap_or(SpeedUnit::Mph);
        let cols: Vec<&IndicesResult> = self.columns.iter().collect();
        let grid = comparison_grid(&cols, unit, None);
        let short = |id: IndexId| -> &'static str {
            match id {
                IndexId::StableSpeedRange => "stable range",
                IndexId::OscillatoryOnsetSpeed => "onset",
                IndexId::OscillatoryNaturalFrequency => "osc f (Hz)",
                IndexId::OscillatoryDampingRatio => "osc ζ",
                IndexId::CapsizeTimeConstant => "capsize τ (s)",
                _ => "",
            }
        };
        let ids = [
            IndexId::StableSpeedRange,
            IndexId::OscillatoryOnsetSpeed,
            IndexId::OscillatoryNaturalFrequency,
            IndexId::OscillatoryDampingRatio,
            IndexId::CapsizeTimeConstant,
        ];
        let rows0 = index_rows(cols[0].ix(), unit, false, cols[0].has_lean);
        let pick: Vec<usize> = ids
            .iter()
            .filter_map(|id| {
                rows0
                    .iter()
                    .filter(|r| r.id != IndexId::StableSpeedWindows)
                    .position(|r| r.id == *id)
            })
            .collect();
        let mut header = vec!["#".to_string(), "bicycle".to_string()];
        header.extend(ids.iter().map(|id| {
            let s = short(*id);
            if matches!(
                id,
                IndexId::StableSpeedRange | IndexId::OscillatoryOnsetSpeed
            ) {
                format!("{s} ({})", unit.label())
            } else {
                s.to_string()
            }
        }));
        let mut t = table(header);
        for (c, label) in self.labels().iter().enumerate() {
            let mut row = vec![(c + 1).to_string(), label.clone()];
            for &k in &pick {
                row.push(grid[k].1[c].clone());
            }
            t.add_row(row);
        }
        format!("{t}\nThe oscillatory mode is evaluated at {} and the capsize time constant at {}; `--layout columns` shows every index (the report's Table 7 layout).", unit.fmt(cols[0].eval_speed_m_per_s), unit.fmt(cols[0].capsize_eval_speed_m_per_s))
    }
}

impl Output for CompareResult {
    const COMMAND: &'static str = "compare";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json, Format::Csv];
    fn table(&self) -> String {
        let several = self.several_models();
        let body = match self.layout {
            CompareLayout::Columns => self.columns_table(),
            CompareLayout::Rows => self.rows_table(),
        };
        let mut legend = String::new();
        for (k, c) in self.columns.iter().enumerate() {
            legend += &format!(
                "{} {}: {} ({}), model {}\n",
                k + 1,
                c.label,
                c.bicycle,
                c.origin,
                c.model
            );
        }
        let mut notes = String::new();
        let mut seen = std::collections::BTreeSet::new();
        for c in &self.columns {
            for n in &c.notes {
                if seen.insert((c.origin.clone(), n.clone())) {
                    notes += &format!("note ({}): {n}\n", c.label);
                }
            }
        }
        if let Some(d) = self.columns.first().filter(|c| !c.defaults_used.is_empty()) {
            notes += &format!("Defaults used: {}.\n", d.defaults_used.join(", "));
        }
        let title = if several {
            "Comparison of bicycles and models (the report's Table 7 and more) — differences from column 1 in brackets".to_string()
        } else {
            format!(
                "Comparison (the report's Table 7) — model {} — differences from 1 in brackets",
                self.columns[0].model
            )
        };
        format!("{title}\n{body}\n{legend}{INDEX_NOTES}\n{notes}")
    }
    fn csv(&self) -> String {
        indices_csv(&self.columns.iter().collect::<Vec<_>>())
    }
}

/// For `heading` users elsewhere.
pub fn indices_heading(subject: &Subject, model: ModelId, extra: &str) -> String {
    heading(subject, model, extra)
}

#[cfg(test)]
mod accuracy_tests {
    use super::*;

    fn row(speed: f64, bound: f64) -> CrossingRow {
        CrossingRow {
            speed_m_per_s: speed,
            error_bound_m_per_s: bound,
            machine_precision: bound <= MACHINE_PRECISION_RELATIVE * speed,
            kind: CrossingKindKey::ComplexPair,
            direction: DirectionKey::ToStable,
            mode: "weave".into(),
        }
    }

    #[test]
    fn an_ill_conditioned_crossing_is_named_with_its_bound() {
        // Issue 25, item 14: the edges of two windows nearly touching (2.6222454 m/s, good
        // to ~1.4e-9 m/s) were called machine precision. The line names the loose ones.
        let line = accuracy_line(
            &[row(2.6222454192879, 1.4e-9), row(6.0, 1e-14)],
            SpeedUnit::MS,
        )
        .unwrap();
        assert!(line.starts_with("Not to machine precision"), "{line}");
        assert!(
            line.contains("2.62 m/s (± 1.4e-9 m/s, 5e-10 relative)"),
            "{line}"
        );
        assert!(
            !line.contains("6.00"),
            "the well-conditioned one is not listed: {line}"
        );
        let line = accuracy_line(&[row(6.0, 1e-14)], SpeedUnit::MS).unwrap();
        assert!(
            line.starts_with("Every crossing speed is good to machine precision"),
            "{line}"
        );
        assert_eq!(accuracy_line(&[], SpeedUnit::MS), None);
    }
}

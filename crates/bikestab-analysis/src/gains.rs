//! `gains`: steady-state control gains (the report's section 2.3), exact beside the
//! report's closed forms, and the report's tentative yaw-rate criterion.

use crate::error::{Context, Error, Result};
use crate::export::{Format, Output};
use crate::fmt::{csv_field, opt, opt_num, sig, table};
use crate::options::Speed;
use crate::roots::{heading, Target};
use bikestab_input::units::factor;
use bikestab_input::UnitSystem;
use bikestab_model::gains::{steady_state_gains, torque_per_lean_equivalent, Gain};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::transfer::{transfer_function, Input, Output as Motion};
use serde::Serialize;

const RAD2DEG: f64 = 180.0 / std::f64::consts::PI;

/// The physical kind of a gain, which decides its display unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum GainKind {
    /// rad per N·m.
    AnglePerTorque,
    /// (rad/s) per N·m.
    RatePerTorque,
    /// rad per rad.
    AnglePerAngle,
    /// (rad/s) per rad.
    RatePerAngle,
}

/// Display unit of a gain in a unit system: (label, factor from SI).
pub fn gain_display(kind: GainKind, system: UnitSystem) -> (&'static str, f64) {
    let torque = factor::POUND_FORCE * factor::FOOT;
    match (kind, system) {
        (GainKind::AnglePerTorque, UnitSystem::Imperial) => ("deg/(lbf*ft)", RAD2DEG * torque),
        (GainKind::AnglePerTorque, UnitSystem::Metric) => ("deg/(N*m)", RAD2DEG),
        (GainKind::RatePerTorque, UnitSystem::Imperial) => ("(deg/s)/(lbf*ft)", RAD2DEG * torque),
        (GainKind::RatePerTorque, UnitSystem::Metric) => ("(deg/s)/(N*m)", RAD2DEG),
        (GainKind::AnglePerAngle, _) => ("deg/deg", 1.0),
        (GainKind::RatePerAngle, _) => ("(deg/s)/deg", 1.0),
    }
}

/// Which gain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum GainId {
    /// δ/T.
    DeltaPerTorque,
    /// r/T.
    YawRatePerTorque,
    /// φ/T.
    RollPerTorque,
    /// φ/δ (position control).
    RollPerDelta,
    /// r/δ (position control).
    YawRatePerDelta,
    /// δ/φ_R.
    DeltaPerLean,
    /// φ/φ_R.
    RollPerLean,
    /// r/φ_R.
    YawRatePerLean,
}

impl GainId {
    /// Every gain, in table order.
    pub const ALL: [GainId; 8] = [
        GainId::DeltaPerTorque,
        GainId::YawRatePerTorque,
        GainId::RollPerTorque,
        GainId::RollPerDelta,
        GainId::YawRatePerDelta,
        GainId::DeltaPerLean,
        GainId::RollPerLean,
        GainId::YawRatePerLean,
    ];
    /// The key (JSON, CSV).
    pub fn key(self) -> &'static str {
        match self {
            GainId::DeltaPerTorque => "delta_per_torque",
            GainId::YawRatePerTorque => "yaw_rate_per_torque",
            GainId::RollPerTorque => "roll_per_torque",
            GainId::RollPerDelta => "roll_per_delta",
            GainId::YawRatePerDelta => "yaw_rate_per_delta",
            GainId::DeltaPerLean => "delta_per_lean",
            GainId::RollPerLean => "roll_per_lean",
            GainId::YawRatePerLean => "yaw_rate_per_lean",
        }
    }
    /// The label.
    pub fn label(self) -> &'static str {
        match self {
            GainId::DeltaPerTorque => "steer angle per steer torque δ/T",
            GainId::YawRatePerTorque => "yaw rate per steer torque r/T",
            GainId::RollPerTorque => "roll angle per steer torque φ/T",
            GainId::RollPerDelta => "roll angle per steer angle φ/δ (position control)",
            GainId::YawRatePerDelta => "yaw rate per steer angle r/δ (position control)",
            GainId::DeltaPerLean => "steer angle per rider lean δ/φ_R",
            GainId::RollPerLean => "roll angle per rider lean φ/φ_R",
            GainId::YawRatePerLean => "yaw rate per rider lean r/φ_R",
        }
    }
    /// Its kind.
    pub fn kind(self) -> GainKind {
        match self {
            GainId::DeltaPerTorque | GainId::RollPerTorque => GainKind::AnglePerTorque,
            GainId::YawRatePerTorque => GainKind::RatePerTorque,
            GainId::RollPerDelta | GainId::DeltaPerLean | GainId::RollPerLean => {
                GainKind::AnglePerAngle
            }
            GainId::YawRatePerDelta | GainId::YawRatePerLean => GainKind::RatePerAngle,
        }
    }
}

/// One gain: exact and the report's closed form (SI).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct GainValue {
    /// Which gain.
    pub gain: GainId,
    /// The s → 0 limit of the model's transfer function.
    pub exact: Option<f64>,
    /// The report's closed form (Calspan models only).
    pub reduced: Option<f64>,
    /// SI unit.
    pub unit: String,
    /// Why a value is missing, when one is.
    pub why_missing: Option<String>,
}

/// The report's tentative criterion (section 2.3): 0.5–1.0 deg/s per ft·lb up to 10 mph.
pub const CRITERION_RANGE: (f64, f64) = (0.5, 1.0);
/// Up to which speed the criterion applies (m/s).
pub const CRITERION_UP_TO: f64 = 10.0 * factor::MPH;

/// The yaw-rate criterion checked against the computed gain.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct YawRateCriterion {
    /// Where it comes from.
    pub source: String,
    /// The band (deg/s per ft·lbf).
    pub range_deg_per_s_per_ft_lbf: [f64; 2],
    /// Up to which speed it applies (m/s).
    pub applies_up_to_m_per_s: f64,
    /// Whether this speed is within that.
    pub applies_at_this_speed: bool,
    /// |r/T| exact.
    pub exact_deg_per_s_per_ft_lbf: Option<f64>,
    /// |r/T| closed form.
    pub reduced_deg_per_s_per_ft_lbf: Option<f64>,
    /// Whether the exact value is in the band.
    pub exact_meets: Option<bool>,
    /// Whether the closed form is in the band.
    pub reduced_meets: Option<bool>,
}

/// `gains`: the request.
#[derive(Clone, Debug)]
pub struct GainsRequest {
    /// Bicycle, model (default calspan-full), unit.
    pub target: Target,
    /// The speed.
    pub speed: Speed,
}

/// `gains`: the result.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct GainsResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// The model whose s → 0 limit is the exact gain.
    pub model: String,
    /// The speed (m/s).
    pub speed_m_per_s: f64,
    /// What the exact column is.
    pub exact_model: String,
    /// What the reduced column is.
    pub reduced_model: String,
    /// Every gain.
    pub gains: Vec<GainValue>,
    /// The steer torque equivalent to one radian of rider lean (N·m/rad).
    pub torque_per_lean_equivalent_n_m_per_rad: Option<f64>,
    /// The report's yaw-rate criterion.
    pub yaw_rate_per_torque_criterion: YawRateCriterion,
    /// Whipple bicycles: the steady turn per unit lean or steer (Meijaard's axes), the
    /// s → 0 limit of the benchmark's equations; null for the Calspan models.
    pub turn_gains: Option<crate::turns::TurnGains>,
    /// What building the model converted or assumed.
    pub notes: Vec<String>,
    #[serde(skip)]
    heading: String,
    #[serde(skip)]
    system: Option<UnitSystem>,
    #[serde(skip)]
    assumed_rider: bool,
}

fn dc(model: &Model, v: f64, out: Motion) -> Result<Option<f64>> {
    Ok(transfer_function(model, v, Input::SteerTorque, out)?.dc_gain())
}

/// `gains`: steady-state control gains.
pub fn gains(req: &GainsRequest) -> Result<GainsResult> {
    let mut target = req.target.clone();
    target.model = Some(target.model.unwrap_or(ModelId::CalspanFull));
    let (subject, built, unit) = target.load()?;
    gains_of(&subject, built, unit, req.speed.si)
}

/// The gains of a built model at speed `v` (m/s).
pub fn gains_of(
    subject: &crate::subject::Subject,
    built: crate::subject::Built,
    unit: crate::units::SpeedUnit,
    v: f64,
) -> Result<GainsResult> {
    built.model.check_speed(v)?;
    let id = built.model.id();
    let no_lean = "the bicycle has no rider-lean parameters (rider_upper_body_*)";
    let (gains, eq, exact_model, reduced_model) = match id {
        ModelId::Whipple => {
            let m = &built.model;
            let d = dc(m, v, Motion::Steer)?;
            let r = dc(m, v, Motion::YawRate)?;
            let p = dc(m, v, Motion::Roll)?;
            let ratio = |a: Option<f64>, b: Option<f64>| match (a, b) {
                (Some(a), Some(b)) if b != 0.0 => Some(a / b),
                _ => None,
            };
            let g = |gain: GainId, exact: Option<f64>, unit: &str, why: Option<&str>| GainValue {
                gain,
                exact,
                reduced: None,
                unit: unit.to_string(),
                why_missing: Some(
                    why.unwrap_or("the report's closed forms are for the Calspan model")
                        .to_string(),
                ),
            };
            let lean = "the Whipple model has no rider-lean input";
            (
                vec![
                    g(GainId::DeltaPerTorque, d, "rad/(N*m)", None),
                    g(GainId::YawRatePerTorque, r, "(rad/s)/(N*m)", None),
                    g(GainId::RollPerTorque, p, "rad/(N*m)", None),
                    g(GainId::RollPerDelta, ratio(p, d), "rad/rad", None),
                    g(GainId::YawRatePerDelta, ratio(r, d), "(rad/s)/rad", None),
                    g(GainId::DeltaPerLean, None, "rad/rad", Some(lean)),
                    g(GainId::RollPerLean, None, "rad/rad", Some(lean)),
                    g(GainId::YawRatePerLean, None, "(rad/s)/rad", Some(lean)),
                ],
                None,
                "whipple, s -> 0 limit of the transfer functions".to_string(),
                "none (the report's closed forms are for the Calspan model)".to_string(),
            )
        }
        _ => {
            let bike = *built.model.calspan_bicycle().ok_or_else(|| {
                Error::Unsupported("a Calspan model without Calspan parameters".into())
            })?;
            let g = steady_state_gains(&bike, v)
                .context_with(|| format!("gains at {} m/s", bikestab_model::calspan::compact(v)))?;
            let items: [(GainId, Option<Gain>); 8] = [
                (GainId::DeltaPerTorque, Some(g.delta_per_torque)),
                (GainId::YawRatePerTorque, Some(g.yaw_rate_per_torque)),
                (GainId::RollPerTorque, Some(g.roll_per_torque)),
                (GainId::RollPerDelta, Some(g.roll_per_delta)),
                (GainId::YawRatePerDelta, Some(g.yaw_rate_per_delta)),
                (GainId::DeltaPerLean, g.delta_per_lean),
                (GainId::RollPerLean, g.roll_per_lean),
                (GainId::YawRatePerLean, g.yaw_rate_per_lean),
            ];
            // The exact column is the full model's s → 0 limit; under --model
            // calspan-reduced only the report's closed forms are shown.
            let reduced_only = id == ModelId::CalspanReduced;
            let vals = items
                .into_iter()
                .map(|(gain, x)| match x {
                    Some(x) => {
                        let exact = if reduced_only { None } else { x.exact };
                        let why = if reduced_only {
                            Some("the reduced model has only the report's closed forms; use --model calspan-full for the exact gain".to_string())
                        } else if exact.is_none() || x.reduced.is_none() {
                            Some(format!("singular at {} m/s (the gain's denominator vanishes)", bikestab_model::calspan::compact(v)))
                        } else {
                            None
                        };
                        GainValue { gain, exact, reduced: x.reduced, unit: x.unit.to_string(), why_missing: why }
                    }
                    None => GainValue { gain, exact: None, reduced: None, unit: "rad/rad".into(), why_missing: Some(no_lean.into()) },
                })
                .collect();
            (
                vals,
                torque_per_lean_equivalent(&bike),
                if reduced_only {
                    "none (--model calspan-reduced)".to_string()
                } else {
                    "calspan-full, s -> 0 limit".to_string()
                },
                "report closed forms (section 2.3, Tables 3 and 4)".to_string(),
            )
        }
    };
    for g in &gains {
        for x in [g.exact, g.reduced].into_iter().flatten() {
            if !x.is_finite() {
                return Err(Error::Unsupported(format!(
                    "the gain {} at {} m/s is not a finite number",
                    g.gain.key(),
                    bikestab_model::calspan::compact(v)
                )));
            }
        }
    }
    let turn_gains = built
        .model
        .whipple_bicycle()
        .and_then(|(b, _)| crate::turns::turn_gains(b, v));
    if let Some(t) = &turn_gains {
        for (key, _, x, _) in crate::turns::turn_gain_rows(t) {
            if x.is_some_and(|x| !x.is_finite()) {
                return Err(Error::Unsupported(format!(
                    "the gain {key} at {v} m/s is not a finite number"
                )));
            }
        }
    }
    let per_ft_lb = RAD2DEG * factor::POUND_FORCE * factor::FOOT;
    let yaw = gains.iter().find(|g| g.gain == GainId::YawRatePerTorque);
    let crit_exact = yaw.and_then(|g| g.exact).map(|x| x * per_ft_lb);
    let crit_reduced = yaw.and_then(|g| g.reduced).map(|x| x * per_ft_lb);
    let meets =
        |x: Option<f64>| x.map(|x| (CRITERION_RANGE.0..=CRITERION_RANGE.1).contains(&x.abs()));
    let assumed_rider = subject.any.notes().is_some_and(|n| n.contains("ASSUMED"))
        && gains
            .iter()
            .any(|g| g.gain == GainId::DeltaPerLean && (g.exact.is_some() || g.reduced.is_some()));
    Ok(GainsResult {
        bicycle: subject.name().to_string(),
        model: id.name().to_string(),
        speed_m_per_s: v,
        exact_model,
        reduced_model,
        gains,
        torque_per_lean_equivalent_n_m_per_rad: eq,
        yaw_rate_per_torque_criterion: YawRateCriterion {
            source: "report section 2.3, tentative: 0.5 to 1.0 deg/s per ft*lb at low speed (up to 10 mph)".into(),
            range_deg_per_s_per_ft_lbf: [CRITERION_RANGE.0, CRITERION_RANGE.1],
            applies_up_to_m_per_s: CRITERION_UP_TO,
            applies_at_this_speed: v <= CRITERION_UP_TO + 1e-12,
            exact_deg_per_s_per_ft_lbf: crit_exact,
            reduced_deg_per_s_per_ft_lbf: crit_reduced,
            exact_meets: meets(crit_exact),
            reduced_meets: meets(crit_reduced),
        },
        turn_gains,
        notes: built.notes,
        heading: heading(subject, id, &format!("steady state at {}", unit.fmt(v))),
        system: Some(subject.system()),
        assumed_rider,
    })
}

impl Output for GainsResult {
    const COMMAND: &'static str = "gains";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json, Format::Csv];
    fn table(&self) -> String {
        let system = self.system.unwrap_or(UnitSystem::Metric);
        let mut t = table(vec![
            "gain".into(),
            format!(
                "exact ({} model)",
                if self.model == "whipple" {
                    "whipple"
                } else {
                    "full"
                }
            ),
            "report closed form".into(),
            "unit".into(),
        ]);
        let mut why = Vec::new();
        for g in &self.gains {
            let (ulabel, f) = gain_display(g.gain.kind(), system);
            if g.exact.is_none() && g.reduced.is_none() {
                t.add_row(vec![
                    g.gain.label().to_string(),
                    "—".into(),
                    "—".into(),
                    if g.why_missing
                        .as_deref()
                        .is_some_and(|w| w.contains("rider-lean parameters"))
                    {
                        "needs rider_upper_body_* in the file".to_string()
                    } else {
                        ulabel.to_string()
                    },
                ]);
            } else {
                t.add_row(vec![
                    g.gain.label().to_string(),
                    opt(g.exact, |x| sig(x * f, 4)),
                    opt(g.reduced, |x| sig(x * f, 4)),
                    ulabel.to_string(),
                ]);
            }
            if let Some(w) = &g.why_missing {
                if !why.contains(w) && !w.contains("rider-lean parameters") {
                    why.push(w.clone());
                }
            }
        }
        let c = &self.yaw_rate_per_torque_criterion;
        let verdict = |x: Option<bool>| match x {
            Some(true) => "inside",
            Some(false) => "outside",
            None => "undefined",
        };
        let crit = format!(
            "Report's tentative yaw-rate criterion: 0.5–1.0 deg/s per ft·lb up to 10 mph{}.\n  computed |r/T| = {} deg/s per ft·lb exact ({}), {} closed form ({}).",
            if c.applies_at_this_speed { "" } else { " (it applies up to 10 mph; shown for reference)" },
            opt(c.exact_deg_per_s_per_ft_lbf.map(f64::abs), |x| sig(x, 3)),
            verdict(c.exact_meets),
            opt(c.reduced_deg_per_s_per_ft_lbf.map(f64::abs), |x| sig(x, 3)),
            verdict(c.reduced_meets),
        );
        let mut notes = crate::fmt::notes_text(&self.notes);
        for w in why {
            notes += &format!("A blank (—): {w}.\n");
        }
        if self.assumed_rider {
            notes += "The rider-lean parameters of this bicycle are assumed (see its notes); the lean gains depend on them.\n";
        }
        let turn = match &self.turn_gains {
            None => String::new(),
            Some(tg) => {
                let mut t = table(vec![
                    "steady turn (Whipple, s → 0)".into(),
                    "value".into(),
                    "unit".into(),
                ]);
                for (_, label, x, unit) in crate::turns::turn_gain_rows(tg) {
                    t.add_row(vec![
                        label.to_string(),
                        opt(x, |x| sig(x, 5)),
                        unit.to_string(),
                    ]);
                }
                format!("\n{t}\nSteady turn: {}.\n", tg.source)
            }
        };
        format!(
            "{}\n{t}\n{crit}\nSigns: SAE axes; a positive steer torque below the inversion speed gives a negative steady steer angle.\n{turn}{notes}",
            self.heading
        )
    }
    fn csv(&self) -> String {
        let mut out = String::from("gain,exact,reduced,unit\n");
        for g in &self.gains {
            out += &format!(
                "{},{},{},{}\n",
                g.gain.key(),
                opt_num(g.exact),
                opt_num(g.reduced),
                csv_field(&g.unit)
            );
        }
        if let Some(tg) = &self.turn_gains {
            for (key, _, x, unit) in crate::turns::turn_gain_rows(tg) {
                out += &format!("{key},{},,{}\n", opt_num(x), csv_field(unit));
            }
        }
        out
    }
}

//! Steady turns of the nonlinear Whipple bicycle (`bikestab-model`'s `nonlinear::turns`):
//! `turn` (one steady turn, by lean, radius, lateral acceleration or steer, with its steer
//! torque and its stability under both speed assumptions), `turns` (the region of stable
//! turns over speed × lean, the handling measures: steer torque against lateral
//! acceleration, and optionally the hands-free families), and the pictures of both.
//!
//! Everything here is SI in Meijaard's axes ([`crate::ride::AXES`]); tables convert angles
//! to degrees, speeds to the bicycle's speed unit and lateral accelerations to the
//! bicycle's g at the output edge only. Options arrive as text with units ([`TurnText`],
//! [`TurnsText`]) from every front end alike and are turned into SI once, here, each error
//! naming the flag.

use crate::error::{Error, Result};
use crate::export::{Format, Output};
use crate::fmt::{num, opt, push_num, sig, table};
use crate::options::{self, echo, Speed};
use crate::ride::{whipple_of, SpeedModeName, AXES, MODEL_NAME};
use crate::roots::RootInfo;
use crate::subject::Subject;
use crate::units::SpeedUnit;
use bikestab_input::units::Kind;
use bikestab_model::model::ModelId;
use bikestab_model::modes::{ModalRoot, Mode};
use bikestab_model::whipple::{BenchmarkMatrices, WhippleBicycle};
use bikestab_nonlinear::turns::{
    BoundaryEnd, BoundaryKind, BoundaryPoint, FamilyEnd, HandsFreeFamily, HandsFreeSettings,
    RegionSettings, SteadyTurn, TurnError, TurnTarget,
};
use bikestab_nonlinear::{NonlinearWhipple, SpeedMode};
use serde::Serialize;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// What every steady turn's output says about the drive torque.
pub const NO_DRIVE_TORQUE: &str = "a steady turn needs no drive torque (the rear wheel's equation holds identically on it), so it is the same turn whether the rear wheel rolls freely or its rate is held; the two assumptions differ only in the turn's stability";

/// How the turn's eigenvalues are named.
pub const NAMED_BY: &str = "each eigenvalue is named by continuity from upright running at the same speed (turns at leans 0, Δ, 2Δ, … with Δ ≤ 0.01 rad, roots matched by least total distance), as the linear Whipple model names the upright roots";

/// Most points of the handling sweep per speed.
pub const HANDLING_POINTS: usize = 26;
/// The handling sweep's default largest lateral acceleration, in g.
pub const HANDLING_MAX_G: f64 = 0.5;
/// Lateral acceleration (in g) of the turn whose torque gives the slope near upright.
pub const SLOPE_AT_G: f64 = 0.01;

/// The flag of `name` as the front end spells it (`--lean`, or `lean` in Python, where
/// `from` is spelled `from_`).
fn flag(prefix: &str, name: &str) -> String {
    if prefix.is_empty() && name == "from" {
        "from_".to_string()
    } else if prefix.is_empty() {
        name.replace('-', "_")
    } else {
        format!("{prefix}{name}")
    }
}

fn finite_quantity(prefix: &str, name: &str, text: &str, kind: Kind) -> Result<f64> {
    let v = options::quantity(&flag(prefix, name), text, kind)?;
    if !v.is_finite() {
        return Err(Error::option(
            &flag(prefix, name),
            &echo(text),
            "must be a finite number",
        ));
    }
    Ok(v)
}

fn model_error(e: TurnError) -> Error {
    Error::Unsupported(match e {
        TurnError::NoTurn { .. } | TurnError::Target { .. } | TurnError::Speed(_) => e.to_string(),
        TurnError::Nonlinear(n) => {
            format!("the nonlinear Whipple model has no steady turn here: {n}")
        }
    })
}

// ------------------------------------------------------------------------------ turn

/// `turn`'s options as every front end receives them: text with units, `None` for an
/// option not given. The speed and exactly one of lean, radius, lateral acceleration and
/// steer are required.
#[derive(Clone, Debug, Default)]
pub struct TurnText {
    /// `--speed` ("5 m/s").
    pub speed: Option<String>,
    /// `--lean` ("10 deg"), positive to the right.
    pub lean: Option<String>,
    /// `--radius` ("20 m") of the rear contact's path, positive turning right.
    pub radius: Option<String>,
    /// `--lateral-acceleration` ("2 m/s^2"), positive to the right.
    pub lateral_acceleration: Option<String>,
    /// `--steer` ("2 deg"), positive to the right.
    pub steer: Option<String>,
    /// `--hands-free`: also the hands-free turns at this speed.
    pub hands_free: bool,
}

/// `turn`'s options in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnOptions {
    /// The speed.
    pub speed: Speed,
    /// Which turn.
    pub target: TurnTarget,
    /// What picked it (`lean`, `radius`, `lateral-acceleration`, `steer`) and its value
    /// as written (`"10 deg"`).
    pub given: (String, String),
    /// Also the hands-free turns at this speed.
    pub hands_free: bool,
}

impl TurnText {
    /// The options in SI. `prefix` is how flags are spelled in messages (`"--"`; `""` for
    /// keyword arguments).
    pub fn parse(&self, prefix: &str) -> Result<TurnOptions> {
        let Some(st) = &self.speed else {
            return Err(Error::Unsupported(format!(
                "give the turn's forward speed: {} (e.g. \"5 m/s\" or \"18 km/h\")",
                flag(prefix, "speed")
            )));
        };
        let speed = options::speed(&flag(prefix, "speed"), st)?;
        if speed.si.is_nan() || speed.si <= 0.0 {
            return Err(Error::option(
                &flag(prefix, "speed"),
                &echo(st),
                "a steady turn needs a forward speed greater than zero",
            ));
        }
        let given: Vec<(&str, &String)> = [
            ("lean", &self.lean),
            ("radius", &self.radius),
            ("lateral-acceleration", &self.lateral_acceleration),
            ("steer", &self.steer),
        ]
        .into_iter()
        .filter_map(|(n, t)| t.as_ref().map(|t| (n, t)))
        .collect();
        let names = |v: &[&str]| {
            v.iter()
                .map(|n| flag(prefix, n))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let (name, text) = match given.as_slice() {
            [one] => *one,
            [] => {
                return Err(Error::Unsupported(format!(
                    "give exactly one of {} to pick the turn (e.g. {} \"10 deg\", {} \"20 m\", {} \"2 m/s^2\", {} \"2 deg\")",
                    names(&["lean", "radius", "lateral-acceleration", "steer"]),
                    flag(prefix, "lean"),
                    flag(prefix, "radius"),
                    flag(prefix, "lateral-acceleration"),
                    flag(prefix, "steer"),
                )))
            }
            many => {
                return Err(Error::Unsupported(format!(
                    "give exactly one of {}, not {}: each picks the turn by itself",
                    names(&["lean", "radius", "lateral-acceleration", "steer"]),
                    names(&many.iter().map(|(n, _)| *n).collect::<Vec<_>>()),
                )))
            }
        };
        let f = flag(prefix, name);
        let target = match name {
            "lean" => {
                let v = finite_quantity(prefix, name, text, Kind::Angle)?;
                if v.abs() >= std::f64::consts::FRAC_PI_2 {
                    return Err(Error::option(
                        &f,
                        &echo(text),
                        "the magnitude must be below 90 deg (e.g. \"10 deg\" or \"0.2 rad\"; positive leans right)",
                    ));
                }
                TurnTarget::Lean(v)
            }
            "steer" => {
                let v = finite_quantity(prefix, name, text, Kind::Angle)?;
                if v.abs() >= std::f64::consts::PI {
                    return Err(Error::option(
                        &f,
                        &echo(text),
                        "the magnitude must be below 180 deg (e.g. \"2 deg\"; positive steers right)",
                    ));
                }
                TurnTarget::Steer(v)
            }
            "radius" => {
                let v = finite_quantity(prefix, name, text, Kind::Length)?;
                if v == 0.0 {
                    return Err(Error::option(
                        &f,
                        &echo(text),
                        "the radius must not be zero (e.g. \"20 m\" turning right, \"-20 m\" turning left; for straight running give --lean \"0 deg\")",
                    ));
                }
                TurnTarget::Radius(v)
            }
            _ => TurnTarget::LateralAcceleration(finite_quantity(
                prefix,
                name,
                text,
                Kind::Acceleration,
            )?),
        };
        Ok(TurnOptions {
            speed,
            target,
            given: (name.to_string(), text.clone()),
            hands_free: self.hands_free,
        })
    }
}

/// `turn`: the request.
#[derive(Clone, Debug)]
pub struct TurnRequest {
    /// A bicycle file path or preset name.
    pub bike: String,
    /// Speed unit of the table (default: the bicycle's own).
    pub speed_unit: Option<SpeedUnit>,
    /// The turn.
    pub options: TurnOptions,
}

/// A steady turn (SI, Meijaard's axes).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TurnValues {
    /// Forward speed of the rear contact (m/s).
    pub speed_m_per_s: f64,
    /// Lean φ (rad), positive to the right.
    pub lean_rad: f64,
    /// Steer δ (rad), positive to the right.
    pub steer_rad: f64,
    /// Pitch θ (rad), positive nose up.
    pub pitch_rad: f64,
    /// Yaw rate (rad/s), positive turning right.
    pub yaw_rate_rad_per_s: f64,
    /// Radius of the rear contact's path (m), positive turning right; null running
    /// straight.
    pub rear_radius_m: Option<f64>,
    /// Radius of the front contact's path (m), positive turning right; null running
    /// straight.
    pub front_radius_m: Option<f64>,
    /// Lateral (centripetal) acceleration of the rear contact v ψ̇ (m/s²), positive to the
    /// right.
    pub lateral_acceleration_m_per_s2: f64,
    /// The same in units of the bicycle's g.
    pub lateral_acceleration_g: f64,
    /// The steer torque that holds the turn (N·m), positive steers right.
    pub steer_torque_n_m: f64,
    /// Rear wheel rate relative to the rear frame (rad/s), negative rolling forward.
    pub rear_wheel_rate_rad_per_s: f64,
    /// Front wheel rate relative to the front frame (rad/s).
    pub front_wheel_rate_rad_per_s: f64,
}

/// A path radius signed as `--radius` takes it: positive turning right (the model's
/// radii are magnitudes), `None` running straight.
fn signed_radius(r: f64, yaw_rate: f64) -> Option<f64> {
    (r.is_finite() && yaw_rate != 0.0).then(|| r.abs().copysign(yaw_rate))
}

impl TurnValues {
    fn of(t: &SteadyTurn, g: f64) -> TurnValues {
        TurnValues {
            speed_m_per_s: t.speed,
            lean_rad: t.lean,
            steer_rad: t.steer,
            pitch_rad: t.pitch,
            yaw_rate_rad_per_s: t.yaw_rate,
            rear_radius_m: signed_radius(t.rear_radius, t.yaw_rate),
            front_radius_m: signed_radius(t.front_radius, t.yaw_rate),
            lateral_acceleration_m_per_s2: t.lateral_acceleration,
            lateral_acceleration_g: t.lateral_acceleration / g,
            steer_torque_n_m: t.steer_torque,
            rear_wheel_rate_rad_per_s: t.rear_wheel_rate,
            front_wheel_rate_rad_per_s: t.front_wheel_rate,
        }
    }
}

/// Which way the bicycle turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TurnDirection {
    /// Yawing right (positive yaw rate).
    Right,
    /// Yawing left.
    Left,
    /// Running straight (upright).
    Straight,
}

/// Which way the steer torque that holds the turn acts, relative to the turn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum TorqueDirection {
    /// The rider turns the handlebar toward the turn (torque of the turn's sign).
    IntoTheTurn,
    /// The rider turns the handlebar away from the turn: counter-steer torque.
    OutOfTheTurn,
    /// No torque (a hands-free turn, or straight running).
    None,
}

/// The steer torque with its sign explained.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SteerTorque {
    /// The torque (N·m), positive steers right.
    pub value_n_m: f64,
    /// `positive steers right`.
    pub sign_convention: String,
    /// Into the turn, out of it (counter-steer torque), or none.
    pub direction: TorqueDirection,
    /// A torque opposite to the turn's direction.
    pub counter_steer_torque: bool,
    /// The same in words.
    pub meaning: String,
}

/// A torque of magnitude below this fraction of (total weight × wheelbase) is "none".
const TORQUE_ZERO: f64 = 1e-10;

fn direction_of(t: &SteadyTurn) -> TurnDirection {
    if t.yaw_rate > 0.0 {
        TurnDirection::Right
    } else if t.yaw_rate < 0.0 {
        TurnDirection::Left
    } else {
        TurnDirection::Straight
    }
}

fn steer_torque(t: &SteadyTurn, b: &WhippleBicycle) -> SteerTorque {
    let scale = (b.m_r + b.m_b + b.m_h + b.m_f) * b.g * b.w;
    let dir = direction_of(t);
    let tq = t.steer_torque;
    let side = if tq > 0.0 { "right" } else { "left" };
    let direction = if tq.abs() <= TORQUE_ZERO * scale || dir == TurnDirection::Straight {
        TorqueDirection::None
    } else if (tq > 0.0) == (dir == TurnDirection::Right) {
        TorqueDirection::IntoTheTurn
    } else {
        TorqueDirection::OutOfTheTurn
    };
    let meaning = match direction {
        TorqueDirection::None if dir == TurnDirection::Straight => {
            "running straight: no turn, no torque".to_string()
        }
        TorqueDirection::None => "a hands-free turn: it needs no steer torque".to_string(),
        TorqueDirection::IntoTheTurn => format!(
            "{} N*m to the {side}, into the turn: the rider turns the handlebar toward the turn to hold it (let go, and the steer first moves out of the turn)",
            sig(tq.abs(), 4)
        ),
        TorqueDirection::OutOfTheTurn => format!(
            "{} N*m to the {side}, out of the turn (counter-steer torque): the rider holds the handlebar back against the turn (let go, and the steer first moves further into the turn)",
            sig(tq.abs(), 4)
        ),
    };
    SteerTorque {
        value_n_m: tq,
        sign_convention: "positive steers right".into(),
        direction,
        counter_steer_torque: direction == TorqueDirection::OutOfTheTurn,
        meaning,
    }
}

/// The eigenvalues of the turn under one speed assumption.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TurnStabilityResult {
    /// The speed assumption.
    pub speed_mode: SpeedModeName,
    /// The same, in words.
    pub speed_assumption: String,
    /// Every eigenvalue (the neutral one apart) has a negative real part.
    pub stable: bool,
    /// The eigenvalues (1/s), named by continuity from upright (`names`), with frequency,
    /// damping ratio or time constant as `roots` gives them.
    pub eigenvalues: Vec<RootInfo>,
    /// Free rolling: the structurally zero eigenvalue of the family of turns at constant
    /// torque, as computed (its size measures the linearisation's error); null with the
    /// rate held (no such root).
    pub neutral_root_per_s: Option<f64>,
    /// Coefficients of the characteristic quartic, ascending, the neutral root divided out:
    /// a0 + a1 s + a2 s² + a3 s³ + s⁴.
    pub characteristic: [f64; 5],
}

fn assumption(m: SpeedMode) -> &'static str {
    match m {
        SpeedMode::FreeRolling => "free rolling: the rear wheel rolls freely with no drive torque; perturbed, the speed changes (state lean, steer, their rates and the rear wheel's rate)",
        SpeedMode::HeldRearWheelRate => "speed held: the rear wheel's rate is held constant by whatever drive torque that takes (state lean, steer and their rates)",
    }
}

fn root_infos(roots: &[(num_complex::Complex64, Option<Mode>)]) -> Vec<RootInfo> {
    roots
        .iter()
        .enumerate()
        .map(|(k, (z, m))| {
            let mut r = RootInfo::of(
                &ModalRoot {
                    value: *z,
                    mode: m.unwrap_or(Mode::FastReal),
                    track: k,
                },
                ModelId::Whipple,
            );
            if m.is_none() {
                r.mode = "unnamed".into();
                r.mode_id = None;
            }
            r
        })
        .collect()
}

fn stability_of(
    nl: &NonlinearWhipple,
    t: &SteadyTurn,
    mode: SpeedMode,
) -> Result<TurnStabilityResult> {
    // Named from upright by lean; where that branch does not reach the turn (a turn asked
    // by radius beyond the lean branch), the roots are given unnamed.
    let (s, roots) = match nl.turn_modes(t.speed, t.lean, mode) {
        Ok((_, s, named)) => {
            let r: Vec<_> = named.iter().map(|m| (m.value, Some(m.mode))).collect();
            (s, r)
        }
        Err(_) => {
            let s = nl.turn_stability(t, mode).map_err(model_error)?;
            let r = s.eigenvalues.iter().map(|z| (*z, None)).collect();
            (s, r)
        }
    };
    let name = mode_name(mode);
    Ok(TurnStabilityResult {
        speed_mode: name,
        speed_assumption: assumption(mode).to_string(),
        stable: s.is_stable(),
        eigenvalues: root_infos(&roots),
        neutral_root_per_s: s.neutral,
        characteristic: s.characteristic,
    })
}

/// The hands-free turn at the requested speed on one family.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HandsFreeAtSpeed {
    /// The family's index in `turns --hands-free`'s list (its order of discovery).
    pub family: usize,
    /// The family that branches from upright at the capsize speed.
    pub from_upright: bool,
    /// Lean (rad), right turn (the left turn is its mirror).
    pub lean_rad: f64,
    /// Steer (rad); beyond ±90° the front wheel is turned back.
    pub steer_rad: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate_rad_per_s: f64,
    /// Radius of the rear contact's path (m).
    pub rear_radius_m: Option<f64>,
    /// The front wheel is turned back (|steer| > 90°).
    pub reversed_front_wheel: bool,
}

/// `turn --hands-free`: the hands-free turns at the turn's speed.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HandsFreeTurns {
    /// How they were found.
    pub method: String,
    /// Families traced.
    pub families: usize,
    /// One entry per crossing of the speed by a family (a family may cross it more than
    /// once).
    pub at_speed: Vec<HandsFreeAtSpeed>,
}

/// Families where the speed `v` is crossed, by linear interpolation between the two traced
/// points whose speeds bracket it.
fn hands_free_at(fams: &[HandsFreeFamily], v: f64) -> Vec<HandsFreeAtSpeed> {
    let mut out = Vec::new();
    for (k, f) in fams.iter().enumerate() {
        for w in f.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            if (a.speed - v) * (b.speed - v) > 0.0 || a.speed == b.speed {
                continue;
            }
            // Count a crossing exactly at a point once.
            if b.speed == v {
                continue;
            }
            let s = (v - a.speed) / (b.speed - a.speed);
            let l = |x: f64, y: f64| x + s * (y - x);
            let steer = l(a.steer, b.steer);
            let yaw_rate = l(a.yaw_rate, b.yaw_rate);
            out.push(HandsFreeAtSpeed {
                family: k,
                from_upright: f.from_upright,
                lean_rad: l(a.lean, b.lean),
                steer_rad: steer,
                yaw_rate_rad_per_s: yaw_rate,
                rear_radius_m: (yaw_rate != 0.0).then(|| v / yaw_rate),
                reversed_front_wheel: steer.abs() > std::f64::consts::FRAC_PI_2,
            });
        }
    }
    out
}

/// `turn`: the result.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TurnResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// `whipple-nonlinear`.
    pub model: String,
    /// The axes and signs of every number.
    pub axes: String,
    /// What picked the turn: `lean`, `radius`, `lateral-acceleration` or `steer`.
    pub given: String,
    /// Its value as written.
    pub given_value: String,
    /// The turn.
    pub turn: TurnValues,
    /// Which way it turns.
    pub direction: TurnDirection,
    /// The steer torque that holds it, with its sign explained.
    pub steer_torque: SteerTorque,
    /// The drive torque a steady turn takes (N·m): zero (`drive_torque_note`).
    pub drive_torque_n_m: f64,
    /// Why there is no drive torque, and what that means for the two speed assumptions.
    pub drive_torque_note: String,
    /// max(|φ̈|, |δ̈|, |θ̈_R|) at the turn with its torque applied (rad/s²).
    pub residual_rad_per_s2: f64,
    /// Continuation steps taken from upright.
    pub continuation_steps: usize,
    /// How the eigenvalues are named.
    pub names: String,
    /// The stability under each speed assumption: free rolling first, then speed held.
    pub stability: Vec<TurnStabilityResult>,
    /// `--hands-free`: the hands-free turns at this speed.
    pub hands_free: Option<HandsFreeTurns>,
    /// What the bicycle's file estimated or assumed.
    pub notes: Vec<String>,
    #[serde(skip)]
    unit: Option<SpeedUnit>,
    #[serde(skip)]
    g: f64,
}

/// Hands-free settings covering the speed `v` (the default range widened to it).
fn hands_free_settings(speeds: (f64, f64)) -> HandsFreeSettings {
    HandsFreeSettings {
        speeds,
        ..HandsFreeSettings::default()
    }
}

/// `turn`: one steady turn and its stability.
pub fn turn(req: &TurnRequest) -> Result<TurnResult> {
    let subject = Subject::load(&req.bike)?;
    let (bike, notes) = whipple_of(&subject)?;
    let nl = NonlinearWhipple::new(&bike);
    let o = &req.options;
    let v = o.speed.si;
    let t = nl.steady_turn(v, o.target).map_err(model_error)?;
    let stability = [SpeedMode::FreeRolling, SpeedMode::HeldRearWheelRate]
        .into_iter()
        .map(|m| stability_of(&nl, &t, m))
        .collect::<Result<Vec<_>>>()?;
    let hands_free = if o.hands_free {
        let d = HandsFreeSettings::default().speeds;
        let fams = nl
            .hands_free_turns(&hands_free_settings((d.0.min(0.5 * v), d.1.max(1.5 * v))))
            .map_err(model_error)?;
        Some(HandsFreeTurns {
            method: "the hands-free families (as `turns --hands-free` traces them) crossed at this speed, each turn by linear interpolation between the two traced points whose speeds bracket it; right turns (the left ones mirror them)".into(),
            families: fams.len(),
            at_speed: hands_free_at(&fams, v),
        })
    } else {
        None
    };
    Ok(TurnResult {
        bicycle: subject.name().to_string(),
        model: MODEL_NAME.to_string(),
        axes: AXES.to_string(),
        given: o.given.0.clone(),
        given_value: o.given.1.clone(),
        turn: TurnValues::of(&t, bike.g),
        direction: direction_of(&t),
        steer_torque: steer_torque(&t, &bike),
        drive_torque_n_m: 0.0,
        drive_torque_note: NO_DRIVE_TORQUE.to_string(),
        residual_rad_per_s2: t.residual,
        continuation_steps: t.steps,
        names: NAMED_BY.to_string(),
        stability,
        hands_free,
        notes,
        unit: Some(subject.speed_unit(req.speed_unit)),
        g: bike.g,
    })
}

fn mode_name(m: SpeedMode) -> SpeedModeName {
    match m {
        SpeedMode::FreeRolling => SpeedModeName::FreeRolling,
        SpeedMode::HeldRearWheelRate => SpeedModeName::RearWheelRateHeld,
    }
}

fn mode_word(m: SpeedModeName) -> &'static str {
    match m {
        SpeedModeName::FreeRolling => "free rolling",
        SpeedModeName::RearWheelRateHeld => "speed held",
    }
}

fn radius_text(r: Option<f64>) -> String {
    opt(r, |r| sig(r, 6))
}

fn roots_table(s: &TurnStabilityResult) -> String {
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
    for r in &s.eigenvalues {
        t.add_row(vec![
            r.mode_id
                .map(|m| m.label_for(ModelId::Whipple))
                .unwrap_or(&r.mode)
                .to_string(),
            sig(r.re, 6),
            sig(r.im, 6),
            opt(r.natural_frequency_hz, |f| sig(f, 4)),
            opt(r.damping_ratio, |z| sig(z, 3)),
            opt(r.time_constant_s, |tc| sig(tc, 4)),
            r.stability.word().to_string(),
        ]);
    }
    t.to_string()
}

impl Output for TurnResult {
    const COMMAND: &'static str = "turn";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json];
    fn table(&self) -> String {
        let unit = self.unit.unwrap_or(SpeedUnit::MS);
        let g = if self.g > 0.0 { self.g } else { 9.81 };
        let mut t = table(vec!["quantity".into(), "value".into(), "unit".into()]);
        let mut row = |name: &str, v: String, u: &str| {
            t.add_row(vec![name.to_string(), v, u.to_string()]);
        };
        let deg = |x: f64| sig(x * DEG, 6);
        let s = &self.turn;
        row("speed", sig(unit.from_si(s.speed_m_per_s), 6), unit.label());
        row("lean φ", deg(s.lean_rad), "deg");
        row("steer δ", deg(s.steer_rad), "deg");
        row("pitch θ", deg(s.pitch_rad), "deg");
        row("yaw rate", deg(s.yaw_rate_rad_per_s), "deg/s");
        row(
            "rear contact path radius",
            radius_text(s.rear_radius_m),
            "m",
        );
        row(
            "front contact path radius",
            radius_text(s.front_radius_m),
            "m",
        );
        row(
            "lateral acceleration",
            sig(s.lateral_acceleration_m_per_s2, 6),
            "m/s^2",
        );
        row(
            "lateral acceleration / g",
            sig(s.lateral_acceleration_m_per_s2 / g, 6),
            "g",
        );
        row("steer torque", sig(s.steer_torque_n_m, 6), "N*m");
        row("drive torque", "0".into(), "N*m");
        row(
            "rear wheel rate",
            sig(s.rear_wheel_rate_rad_per_s, 6),
            "rad/s",
        );
        row(
            "front wheel rate",
            sig(s.front_wheel_rate_rad_per_s, 6),
            "rad/s",
        );
        row("residual", sig(self.residual_rad_per_s2, 3), "rad/s^2");
        let mut out = format!(
            "{} — model {} — steady turn at {} with {} {}\n{t}\nSteer torque: {} (positive steers right).\n",
            self.bicycle,
            self.model,
            unit.fmt(s.speed_m_per_s),
            self.given.replace('-', " "),
            self.given_value,
            self.steer_torque.meaning,
        );
        out += &format!("Drive torque: {}.\n", NO_DRIVE_TORQUE);
        for st in &self.stability {
            out += &format!(
                "\nStability, {} ({}): {}\n{}\n",
                mode_word(st.speed_mode),
                st.speed_assumption,
                if st.stable { "stable" } else { "not stable" },
                roots_table(st)
            );
            if let Some(n) = st.neutral_root_per_s {
                out += &format!(
                    "Neutral root (the family of turns at constant torque, divided out): {} 1/s.\n",
                    sig(n, 3)
                );
            }
        }
        out += &format!("Eigenvalue names: {}.\n", NAMED_BY);
        if let Some(h) = &self.hands_free {
            out += &format!(
                "\nHands-free turns at {} ({} families traced; {}):\n",
                unit.fmt(s.speed_m_per_s),
                h.families,
                h.method
            );
            if h.at_speed.is_empty() {
                out += "  none at this speed\n";
            } else {
                let mut t = table(
                    [
                        "family",
                        "from upright",
                        "lean φ (deg)",
                        "steer δ (deg)",
                        "yaw rate (deg/s)",
                        "radius (m)",
                        "front wheel",
                    ]
                    .map(String::from)
                    .to_vec(),
                );
                for p in &h.at_speed {
                    t.add_row(vec![
                        p.family.to_string(),
                        if p.from_upright { "yes" } else { "no" }.into(),
                        deg(p.lean_rad),
                        deg(p.steer_rad),
                        deg(p.yaw_rate_rad_per_s),
                        radius_text(p.rear_radius_m),
                        if p.reversed_front_wheel {
                            "reversed"
                        } else {
                            "forward"
                        }
                        .into(),
                    ]);
                }
                out += &format!("{t}\n");
            }
        }
        out += &format!("Axes: {}.\n", self.axes);
        out += &crate::fmt::notes_text(&self.notes);
        out
    }
}

// ----------------------------------------------------------------------------- turns

/// `turns`' options as every front end receives them: text with units, `None` for the
/// defaults.
#[derive(Clone, Debug, Default)]
pub struct TurnsText {
    /// `--from` (default 0.5 m/s).
    pub from: Option<String>,
    /// `--to` (default 15 m/s).
    pub to: Option<String>,
    /// `--max-lean` (default 70 deg).
    pub max_lean: Option<String>,
    /// `--hold-speed`: the stability of the turns with the rear wheel's rate held.
    pub hold_speed: bool,
    /// `--hands-free`: also the hands-free families.
    pub hands_free: bool,
    /// `--torque-speeds`: speeds of the handling sweep (default: the bicycle unit's three
    /// round speeds, 4, 8, 12 m/s; 10, 20, 30 mph; 15, 30, 45 km/h).
    pub torque_speeds: Option<Vec<String>>,
    /// `--max-lateral-acceleration` of the handling sweep (default 0.5 g).
    pub max_lateral_acceleration: Option<String>,
}

/// `turns`' options in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct TurnsOptions {
    /// Speeds traced (m/s).
    pub speeds: (f64, f64),
    /// Largest lean traced (rad).
    pub max_lean: f64,
    /// The speed assumption of the turns' stability.
    pub mode: SpeedMode,
    /// Also the hands-free families.
    pub hands_free: bool,
    /// Speeds of the handling sweep; `None`: the unit's round speeds.
    pub torque_speeds: Option<Vec<Speed>>,
    /// Largest lateral acceleration of the handling sweep (m/s²); `None`: 0.5 g.
    pub max_lateral_acceleration: Option<f64>,
    /// Trace the region (`false`: the handling sweep alone, for `plot turn-torque`).
    pub region: bool,
}

/// Most speeds of the handling sweep.
pub const MAX_TORQUE_SPEEDS: usize = 8;

impl TurnsText {
    /// The options in SI (`prefix` as [`TurnText::parse`]).
    pub fn parse(&self, prefix: &str) -> Result<TurnsOptions> {
        let d = RegionSettings::default();
        let sp = |name: &str, t: &Option<String>, dv: f64| -> Result<f64> {
            match t {
                None => Ok(dv),
                Some(t) => {
                    let s = options::speed(&flag(prefix, name), t)?;
                    if !(s.si > 0.0 && s.si <= 100.0) {
                        return Err(Error::option(
                            &flag(prefix, name),
                            &echo(t),
                            "must be above 0 and at most 100 m/s (e.g. \"2 m/s\")",
                        ));
                    }
                    Ok(s.si)
                }
            }
        };
        let from = sp("from", &self.from, d.speeds.0)?;
        let to = sp("to", &self.to, d.speeds.1)?;
        if to <= from {
            return Err(Error::option(
                &flag(prefix, "to"),
                &echo(self.to.as_deref().unwrap_or("15 m/s")),
                format!(
                    "must be above {} ({} m/s): the speeds traced are from < to",
                    flag(prefix, "from"),
                    num(from)
                ),
            ));
        }
        let max_lean = match &self.max_lean {
            None => d.max_lean,
            Some(t) => {
                let v = finite_quantity(prefix, "max-lean", t, Kind::Angle)?;
                if !(v > 0.0 && v < std::f64::consts::FRAC_PI_2) {
                    return Err(Error::option(
                        &flag(prefix, "max-lean"),
                        &echo(t),
                        "must be above 0 and below 90 deg (e.g. \"45 deg\")",
                    ));
                }
                v
            }
        };
        let torque_speeds = match &self.torque_speeds {
            None => None,
            Some(ts) => {
                let f = flag(prefix, "torque-speeds");
                let s = options::speeds(&f, ts)?;
                if s.is_empty() || s.len() > MAX_TORQUE_SPEEDS {
                    return Err(Error::option(
                        &f,
                        &echo(&ts.join(",")),
                        format!("give 1 to {MAX_TORQUE_SPEEDS} speeds, comma-separated"),
                    ));
                }
                if let Some((t, _)) = ts
                    .iter()
                    .zip(&s)
                    .find(|(_, s)| s.si.is_nan() || s.si <= 0.0)
                {
                    return Err(Error::option(
                        &f,
                        &echo(t),
                        "each speed must be above 0 (e.g. \"4 m/s\")",
                    ));
                }
                Some(s)
            }
        };
        let max_lateral_acceleration = match &self.max_lateral_acceleration {
            None => None,
            Some(t) => {
                let v = finite_quantity(prefix, "max-lateral-acceleration", t, Kind::Acceleration)?;
                if !(v > 0.0 && v <= 50.0) {
                    return Err(Error::option(
                        &flag(prefix, "max-lateral-acceleration"),
                        &echo(t),
                        "must be above 0 and at most 50 m/s^2 (e.g. \"5 m/s^2\")",
                    ));
                }
                Some(v)
            }
        };
        Ok(TurnsOptions {
            speeds: (from, to),
            max_lean,
            mode: if self.hold_speed {
                SpeedMode::HeldRearWheelRate
            } else {
                SpeedMode::FreeRolling
            },
            hands_free: self.hands_free,
            torque_speeds,
            max_lateral_acceleration,
            region: true,
        })
    }
}

/// `turns`: the request.
#[derive(Clone, Debug)]
pub struct TurnsRequest {
    /// A bicycle file path or preset name.
    pub bike: String,
    /// Speed unit of the table (default: the bicycle's own).
    pub speed_unit: Option<SpeedUnit>,
    /// The options.
    pub options: TurnsOptions,
}

/// A point of the region: a steady turn on a boundary.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct RegionPoint {
    /// Speed (m/s).
    pub speed_m_per_s: f64,
    /// Lean (rad), right turns.
    pub lean_rad: f64,
    /// Lateral acceleration v ψ̇ (m/s²).
    pub lateral_acceleration_m_per_s2: f64,
    /// Steer (rad).
    pub steer_rad: f64,
    /// Steer torque that holds the turn (N·m), positive steers right.
    pub steer_torque_n_m: f64,
}

impl RegionPoint {
    fn of(p: &BoundaryPoint) -> RegionPoint {
        RegionPoint {
            speed_m_per_s: p.speed,
            lean_rad: p.lean,
            lateral_acceleration_m_per_s2: p.turn.lateral_acceleration,
            steer_rad: p.turn.steer,
            steer_torque_n_m: p.turn.steer_torque,
        }
    }
}

/// Why a boundary's trace ended, as serialised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryEndName {
    /// It meets the other boundary (the region's tip).
    MeetsOther,
    /// It returns to upright.
    Upright,
    /// It closes on itself.
    Closed,
    /// It stops bounding stable turns without meeting the other boundary (another
    /// Hurwitz condition fails there).
    StopsBounding,
    /// It leaves the traced lean range.
    LeanLimit,
    /// It leaves the traced speed range.
    SpeedLimit,
    /// The turns stop existing.
    NoTurn,
    /// The point bound was reached.
    PointLimit,
}

impl BoundaryEndName {
    fn of(e: BoundaryEnd) -> BoundaryEndName {
        match e {
            BoundaryEnd::MeetsOther => BoundaryEndName::MeetsOther,
            BoundaryEnd::Upright => BoundaryEndName::Upright,
            BoundaryEnd::Closed => BoundaryEndName::Closed,
            BoundaryEnd::StopsBounding => BoundaryEndName::StopsBounding,
            BoundaryEnd::LeanLimit => BoundaryEndName::LeanLimit,
            BoundaryEnd::SpeedLimit => BoundaryEndName::SpeedLimit,
            BoundaryEnd::NoTurn => BoundaryEndName::NoTurn,
            BoundaryEnd::PointLimit => BoundaryEndName::PointLimit,
        }
    }
    fn words(self) -> &'static str {
        match self {
            BoundaryEndName::MeetsOther => "meets the other boundary (the tip)",
            BoundaryEndName::Upright => "returns to upright",
            BoundaryEndName::Closed => "closes on itself",
            BoundaryEndName::StopsBounding => {
                "stops bounding stable turns (another Hurwitz condition fails there)"
            }
            BoundaryEndName::LeanLimit => "leaves the lean range traced",
            BoundaryEndName::SpeedLimit => "leaves the speed range traced",
            BoundaryEndName::NoTurn => "the turns stop existing",
            BoundaryEndName::PointLimit => "the point bound was reached",
        }
    }
}

/// Which boundary, as serialised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum BoundaryName {
    /// A complex pair crosses the imaginary axis (the Hurwitz Δ₃ of the turn's quartic is
    /// zero).
    Weave,
    /// A real root crosses zero (a₀ = 0).
    Capsize,
}

/// One boundary of the region of stable turns.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct BoundaryResult {
    /// Weave or capsize.
    pub kind: BoundaryName,
    /// Why the trace ended.
    pub end: BoundaryEndName,
    /// Its points from the speed axis (zero lean) on.
    pub points: Vec<RegionPoint>,
}

/// The steer torque against lateral acceleration at one speed.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TorqueCurve {
    /// The speed (m/s).
    pub speed_m_per_s: f64,
    /// Lateral accelerations of the sweep (m/s²), from 0.
    pub lateral_acceleration_m_per_s2: Vec<f64>,
    /// The steer torque of each (N·m).
    pub steer_torque_n_m: Vec<f64>,
    /// The lean of each (rad).
    pub lean_rad: Vec<f64>,
    /// Why the sweep stopped before its end, if it did (the model's message).
    pub stopped: Option<String>,
    /// The slope near upright (N·m per g): the torque of the turn at 0.01 g over 0.01.
    pub slope_n_m_per_g: Option<f64>,
    /// The linear Whipple model's steady state, the same slope (N·m per g): T/φ from
    /// (g K0 + v² K2) with δ/φ = −K00/K01, over a/φ = v² (δ/φ) cos λ / w.
    pub linear_slope_n_m_per_g: Option<f64>,
    /// Lateral accelerations (m/s²) where the torque changes sign (linear interpolation
    /// between sweep points).
    pub sign_changes_m_per_s2: Vec<f64>,
}

/// The handling measures: steer torque against lateral acceleration at several speeds.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Handling {
    /// The bicycle's g (m/s²): lateral accelerations in g are over this.
    pub g_m_per_s2: f64,
    /// What was computed.
    pub method: String,
    /// One curve per speed.
    pub curves: Vec<TorqueCurve>,
}

/// A hands-free turn of a family.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HandsFreePointResult {
    /// Speed (m/s).
    pub speed_m_per_s: f64,
    /// Lean (rad).
    pub lean_rad: f64,
    /// Steer (rad); beyond ±90° the front wheel is turned back.
    pub steer_rad: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate_rad_per_s: f64,
}

/// Why a family's trace ended, as serialised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum FamilyEndName {
    /// It leaves the traced speed range.
    SpeedLimit,
    /// It leaves the traced lean range.
    LeanLimit,
    /// It returns to upright.
    Upright,
    /// The equations become singular.
    Singular,
    /// The point bound was reached.
    PointLimit,
    /// It closes on itself.
    Closed,
}

impl FamilyEndName {
    fn of(e: FamilyEnd) -> FamilyEndName {
        match e {
            FamilyEnd::SpeedLimit => FamilyEndName::SpeedLimit,
            FamilyEnd::LeanLimit => FamilyEndName::LeanLimit,
            FamilyEnd::Upright => FamilyEndName::Upright,
            FamilyEnd::Singular => FamilyEndName::Singular,
            FamilyEnd::PointLimit => FamilyEndName::PointLimit,
            FamilyEnd::Closed => FamilyEndName::Closed,
        }
    }
}

/// One family of hands-free turns (right turns; the left ones mirror them).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct HandsFreeFamilyResult {
    /// The family that branches from upright at the capsize speed.
    pub from_upright: bool,
    /// Why each end of the trace ended (start side, end side).
    pub ends: [FamilyEndName; 2],
    /// Some point has the front wheel turned back (|steer| > 90°).
    pub reversed_front_wheel: bool,
    /// Speeds spanned (m/s).
    pub speed_range_m_per_s: [f64; 2],
    /// Leans spanned (rad).
    pub lean_range_rad: [f64; 2],
    /// Its points in order along the curve.
    pub points: Vec<HandsFreePointResult>,
}

fn family_result(f: &HandsFreeFamily) -> HandsFreeFamilyResult {
    let range = |it: &mut dyn Iterator<Item = f64>| {
        it.fold([f64::INFINITY, f64::NEG_INFINITY], |r, x| {
            [r[0].min(x), r[1].max(x)]
        })
    };
    HandsFreeFamilyResult {
        from_upright: f.from_upright,
        ends: [FamilyEndName::of(f.ends.0), FamilyEndName::of(f.ends.1)],
        reversed_front_wheel: f
            .points
            .iter()
            .any(|p| p.steer.abs() > std::f64::consts::FRAC_PI_2),
        speed_range_m_per_s: range(&mut f.points.iter().map(|p| p.speed)),
        lean_range_rad: range(&mut f.points.iter().map(|p| p.lean)),
        points: f
            .points
            .iter()
            .map(|p| HandsFreePointResult {
                speed_m_per_s: p.speed,
                lean_rad: p.lean,
                steer_rad: p.steer,
                yaw_rate_rad_per_s: p.yaw_rate,
            })
            .collect(),
    }
}

/// `turns`: the result.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TurnsResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// `whipple-nonlinear`.
    pub model: String,
    /// The axes and signs of every number.
    pub axes: String,
    /// The speed assumption of the turns' stability.
    pub speed_mode: SpeedModeName,
    /// The same, in words.
    pub speed_assumption: String,
    /// Why no drive torque enters.
    pub drive_torque_note: String,
    /// What the region is.
    pub region: String,
    /// Speeds traced (m/s).
    pub speeds_traced_m_per_s: [f64; 2],
    /// Largest lean traced (rad).
    pub max_lean_traced_rad: f64,
    /// Where the weave boundary leaves the speed axis: the upright weave speed (m/s).
    pub upright_weave_speed_m_per_s: Option<f64>,
    /// Where the capsize boundary leaves the speed axis: the upright capsize speed (m/s).
    pub upright_capsize_speed_m_per_s: Option<f64>,
    /// The boundaries (right turns; left turns mirror them).
    pub boundaries: Vec<BoundaryResult>,
    /// Where the weave and capsize boundaries that leave the speed axis meet: the tip of
    /// the region of stable turns that contains upright running.
    pub tip: Option<RegionPoint>,
    /// Every point where a weave and a capsize boundary meet, in every part of the region.
    pub tips: Vec<RegionPoint>,
    /// The boundary point of largest lean in any part of the region: the largest stable
    /// lean and its speed (it may lie at the traced lean limit).
    pub max_stable_lean: Option<RegionPoint>,
    /// The boundary point of largest lateral acceleration in any part.
    pub max_stable_lateral_acceleration: Option<RegionPoint>,
    /// The largest stable lean of the part containing upright running (reached from
    /// upright through stable turns).
    pub upright_part_max_stable_lean: Option<RegionPoint>,
    /// The largest stable lateral acceleration of that part.
    pub upright_part_max_stable_lateral_acceleration: Option<RegionPoint>,
    /// Stability evaluations (each a turn and its eigenvalues).
    pub evaluations: usize,
    /// Steer torque against lateral acceleration at several speeds.
    pub handling: Handling,
    /// `--hands-free`: the families of hands-free turns.
    pub hands_free: Option<Vec<HandsFreeFamilyResult>>,
    /// What the bicycle's file estimated or assumed.
    pub notes: Vec<String>,
    #[serde(skip)]
    unit: Option<SpeedUnit>,
}

impl TurnsResult {
    /// The speed unit of the table and the pictures.
    pub fn speed_unit(&self) -> SpeedUnit {
        self.unit.unwrap_or(SpeedUnit::MS)
    }
}

/// The linear Whipple model's steady turn (the s → 0 limit of Meijaard's equations
/// `M q̈ + v C1 q̇ + (g K0 + v² K2) q = (0, T)` with `ψ̇ = v δ cos λ / w`), per unit lean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearTurn {
    /// δ/φ = −K00/K01 (rad/rad).
    pub steer_per_lean: f64,
    /// T/φ = K10 + K11 δ/φ (N·m/rad).
    pub torque_per_lean: f64,
    /// ψ̇/δ = v cos λ / w ((rad/s)/rad).
    pub yaw_rate_per_steer: f64,
    /// a/δ = v² cos λ / w ((m/s²)/rad).
    pub lateral_acceleration_per_steer: f64,
}

/// The linear steady turn at speed `v`, with K = g K0 + v² K2; `None` where K01 = 0
/// (the lean equation does not involve the steer: no steady turn per lean).
pub fn linear_turn(b: &WhippleBicycle, v: f64) -> Option<LinearTurn> {
    let m = BenchmarkMatrices::from_bicycle(b);
    let k = |i: usize, j: usize| b.g * m.k0[i][j] + v * v * m.k2[i][j];
    if k(0, 1) == 0.0 {
        return None;
    }
    let d = -k(0, 0) / k(0, 1);
    let r = v * b.lambda.cos() / b.w;
    Some(LinearTurn {
        steer_per_lean: d,
        torque_per_lean: k(1, 0) + k(1, 1) * d,
        yaw_rate_per_steer: r,
        lateral_acceleration_per_steer: v * r,
    })
}

/// Steer torque against lateral acceleration at speed `v`, from 0 to `a_max` (m/s²).
pub fn torque_curve(nl: &NonlinearWhipple, v: f64, a_max: f64) -> TorqueCurve {
    let b = nl.bicycle();
    let mut c = TorqueCurve {
        speed_m_per_s: v,
        lateral_acceleration_m_per_s2: Vec::new(),
        steer_torque_n_m: Vec::new(),
        lean_rad: Vec::new(),
        stopped: None,
        slope_n_m_per_g: None,
        linear_slope_n_m_per_g: None,
        sign_changes_m_per_s2: Vec::new(),
    };
    let n = HANDLING_POINTS;
    for k in 0..n {
        let a = a_max * k as f64 / (n - 1) as f64;
        match nl.steady_turn(v, TurnTarget::LateralAcceleration(a)) {
            Ok(t) => {
                c.lateral_acceleration_m_per_s2.push(a);
                c.steer_torque_n_m.push(t.steer_torque);
                c.lean_rad.push(t.lean);
            }
            Err(e) => {
                c.stopped = Some(e.to_string());
                break;
            }
        }
    }
    let a0 = SLOPE_AT_G * b.g;
    c.slope_n_m_per_g = nl
        .steady_turn(v, TurnTarget::LateralAcceleration(a0))
        .ok()
        .map(|t| t.steer_torque / SLOPE_AT_G);
    c.linear_slope_n_m_per_g = linear_turn(b, v).and_then(|l| {
        let a_per_lean = l.lateral_acceleration_per_steer * l.steer_per_lean;
        (a_per_lean != 0.0).then(|| l.torque_per_lean / a_per_lean * b.g)
    });
    let (xs, ts) = (&c.lateral_acceleration_m_per_s2, &c.steer_torque_n_m);
    // From the second point on (the first is upright, zero torque).
    for k in 1..ts.len().saturating_sub(1) {
        let (t0, t1) = (ts[k], ts[k + 1]);
        if t0 != 0.0 && t0.signum() != t1.signum() {
            let s = t0 / (t0 - t1);
            c.sign_changes_m_per_s2
                .push(xs[k] + s * (xs[k + 1] - xs[k]));
        }
    }
    c
}

/// The handling measures at the speeds given (m/s).
pub fn handling(nl: &NonlinearWhipple, speeds: &[f64], a_max: f64) -> Handling {
    let g = nl.bicycle().g;
    Handling {
        g_m_per_s2: g,
        method: format!(
            "steady turns by lateral acceleration from 0 to {} m/s^2 ({} g) in {} steps at each speed; the slope near upright is the torque at {} g over {}; the linear slope is the Whipple model's steady state (g K0 + v^2 K2) q = (0, T) with yaw rate v delta cos(lambda) / w; sign changes by linear interpolation",
            sig(a_max, 4),
            sig(a_max / g, 3),
            HANDLING_POINTS - 1,
            SLOPE_AT_G,
            SLOPE_AT_G
        ),
        curves: speeds.iter().map(|&v| torque_curve(nl, v, a_max)).collect(),
    }
}

/// `turns`: the region of stable turns, the handling measures and optionally the
/// hands-free families.
pub fn turns(req: &TurnsRequest) -> Result<TurnsResult> {
    let subject = Subject::load(&req.bike)?;
    let (bike, notes) = whipple_of(&subject)?;
    let nl = NonlinearWhipple::new(&bike);
    let o = &req.options;
    let settings = RegionSettings {
        mode: o.mode,
        speeds: o.speeds,
        max_lean: o.max_lean,
        ..RegionSettings::default()
    };
    let r = if o.region {
        Some(nl.turn_region(&settings).map_err(model_error)?)
    } else {
        None
    };
    let no_boundaries = Vec::new();
    let boundaries = r.as_ref().map_or(&no_boundaries, |r| &r.boundaries);
    let unit = subject.speed_unit(req.speed_unit);
    let speeds: Vec<f64> = match &o.torque_speeds {
        Some(s) => s.iter().map(|s| s.si).collect(),
        None => {
            let d = subject.defaults();
            d.marks.iter().map(|&x| d.si(x)).collect()
        }
    };
    let a_max = o
        .max_lateral_acceleration
        .unwrap_or(HANDLING_MAX_G * bike.g);
    let hands_free = if o.hands_free {
        Some(
            nl.hands_free_turns(&hands_free_settings(o.speeds))
                .map_err(model_error)?
                .iter()
                .map(family_result)
                .collect(),
        )
    } else {
        None
    };
    let start = |k: BoundaryKind| {
        boundaries
            .iter()
            .filter(|b| b.kind == k)
            .filter_map(|b| b.points.first())
            .find(|p| p.lean == 0.0)
            .map(|p| p.speed)
    };
    let mode = mode_name(o.mode);
    Ok(TurnsResult {
        bicycle: subject.name().to_string(),
        model: MODEL_NAME.to_string(),
        axes: AXES.to_string(),
        speed_mode: mode,
        speed_assumption: assumption(o.mode).to_string(),
        drive_torque_note: NO_DRIVE_TORQUE.to_string(),
        region: "steady turns (right; left ones mirror them) under constant steer torque over speed × lean: stable between the weave boundary (a complex pair crosses the imaginary axis) and the capsize boundary (a real root crosses zero), each traced by continuation from where it leaves the speed axis".into(),
        speeds_traced_m_per_s: [o.speeds.0, o.speeds.1],
        max_lean_traced_rad: o.max_lean,
        upright_weave_speed_m_per_s: start(BoundaryKind::Weave),
        upright_capsize_speed_m_per_s: start(BoundaryKind::Capsize),
        boundaries: boundaries
            .iter()
            .map(|b| BoundaryResult {
                kind: match b.kind {
                    BoundaryKind::Weave => BoundaryName::Weave,
                    BoundaryKind::Capsize => BoundaryName::Capsize,
                },
                end: BoundaryEndName::of(b.end),
                points: b.points.iter().map(RegionPoint::of).collect(),
            })
            .collect(),
        tip: r.as_ref().and_then(|r| r.tip.as_ref()).map(RegionPoint::of),
        tips: r
            .as_ref()
            .map(|r| r.tips.iter().map(RegionPoint::of).collect())
            .unwrap_or_default(),
        max_stable_lean: r
            .as_ref()
            .and_then(|r| r.max_lean.as_ref())
            .map(RegionPoint::of),
        max_stable_lateral_acceleration: r
            .as_ref()
            .and_then(|r| r.max_lateral_acceleration.as_ref())
            .map(RegionPoint::of),
        upright_part_max_stable_lean: r
            .as_ref()
            .and_then(|r| r.upright_max_lean.as_ref())
            .map(RegionPoint::of),
        upright_part_max_stable_lateral_acceleration: r
            .as_ref()
            .and_then(|r| r.upright_max_lateral_acceleration.as_ref())
            .map(RegionPoint::of),
        evaluations: r.as_ref().map_or(0, |r| r.evaluations),
        handling: handling(&nl, &speeds, a_max),
        hands_free,
        notes,
        unit: Some(unit),
    })
}

/// Rows of each boundary shown in the table (CSV and JSON have every point).
pub const TABLE_ROWS: usize = 8;

impl Output for TurnsResult {
    const COMMAND: &'static str = "turns";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json, Format::Csv];
    fn table(&self) -> String {
        let unit = self.speed_unit();
        let g = self.handling.g_m_per_s2;
        let deg = |x: f64| sig(x * DEG, 4);
        let spd = |v: f64| sig(unit.from_si(v), 5);
        let mut out = format!(
            "{} — model {} — region of stable steady turns, {} ({}–{}, lean up to {} deg)\n",
            self.bicycle,
            self.model,
            mode_word(self.speed_mode),
            unit.fmt(self.speeds_traced_m_per_s[0]),
            unit.fmt(self.speeds_traced_m_per_s[1]),
            sig(self.max_lean_traced_rad * DEG, 4)
        );
        let mut t = table(
            [
                "point".to_string(),
                format!("speed ({})", unit.label()),
                "lean φ (deg)".into(),
                "lateral accel (g)".into(),
                "steer δ (deg)".into(),
                "steer torque (N*m)".into(),
            ]
            .to_vec(),
        );
        let mut row = |name: &str, p: &RegionPoint| {
            t.add_row(vec![
                name.to_string(),
                spd(p.speed_m_per_s),
                deg(p.lean_rad),
                sig(p.lateral_acceleration_m_per_s2 / g, 4),
                deg(p.steer_rad),
                sig(p.steer_torque_n_m, 4),
            ]);
        };
        for b in &self.boundaries {
            if let Some(p) = b.points.first().filter(|p| p.lean_rad == 0.0) {
                row(
                    match b.kind {
                        BoundaryName::Weave => "upright weave speed",
                        BoundaryName::Capsize => "upright capsize speed",
                    },
                    p,
                );
            }
        }
        if let Some(p) = &self.tip {
            row("tip (weave meets capsize)", p);
        }
        for p in self.tips.iter().filter(|p| {
            self.tip.as_ref().is_none_or(|t| {
                (t.speed_m_per_s - p.speed_m_per_s).abs() + (t.lean_rad - p.lean_rad).abs() > 1e-9
            })
        }) {
            row("another tip", p);
        }
        if let Some(p) = &self.upright_part_max_stable_lean {
            row("largest stable lean from upright", p);
        }
        if let Some(p) = &self.upright_part_max_stable_lateral_acceleration {
            row("largest stable lat. accel from upright", p);
        }
        if let Some(p) = &self.max_stable_lean {
            row("largest stable lean, any part", p);
        }
        if let Some(p) = &self.max_stable_lateral_acceleration {
            row("largest stable lat. accel, any part", p);
        }
        out += &format!("{t}\n");
        for b in &self.boundaries {
            let n = b.points.len();
            out += &format!(
                "\n{} boundary: {} points, {} (every {}th shown; CSV and JSON have all)\n",
                match b.kind {
                    BoundaryName::Weave => "Weave",
                    BoundaryName::Capsize => "Capsize",
                },
                n,
                b.end.words(),
                (n.saturating_sub(1) / (TABLE_ROWS - 1)).max(1)
            );
            let mut t = table(
                [
                    format!("speed ({})", unit.label()),
                    "lean φ (deg)".into(),
                    "lateral accel (g)".into(),
                    "steer δ (deg)".into(),
                    "steer torque (N*m)".into(),
                ]
                .to_vec(),
            );
            let mut idx: Vec<usize> = (0..TABLE_ROWS)
                .map(|k| k * n.saturating_sub(1) / (TABLE_ROWS - 1))
                .collect();
            idx.dedup();
            for k in idx.into_iter().filter(|&k| k < n) {
                let p = &b.points[k];
                t.add_row(vec![
                    spd(p.speed_m_per_s),
                    deg(p.lean_rad),
                    sig(p.lateral_acceleration_m_per_s2 / g, 4),
                    deg(p.steer_rad),
                    sig(p.steer_torque_n_m, 4),
                ]);
            }
            out += &format!("{t}\n");
        }
        out += "\nHandling: steer torque against lateral acceleration (positive steers right; right turns).\n";
        let mut t = table(
            [
                format!("speed ({})", unit.label()),
                "slope near upright (N*m/g)".into(),
                "linear model (N*m/g)".into(),
                "torque at largest accel (N*m)".into(),
                "torque changes sign at (g)".into(),
            ]
            .to_vec(),
        );
        for c in &self.handling.curves {
            let last = c
                .lateral_acceleration_m_per_s2
                .last()
                .zip(c.steer_torque_n_m.last());
            t.add_row(vec![
                spd(c.speed_m_per_s),
                opt(c.slope_n_m_per_g, |x| sig(x, 4)),
                opt(c.linear_slope_n_m_per_g, |x| sig(x, 4)),
                match last {
                    Some((a, tq)) => format!("{} at {} g", sig(*tq, 4), sig(a / g, 3)),
                    None => "—".into(),
                },
                if c.sign_changes_m_per_s2.is_empty() {
                    "no change".into()
                } else {
                    c.sign_changes_m_per_s2
                        .iter()
                        .map(|a| sig(a / g, 3))
                        .collect::<Vec<_>>()
                        .join(", ")
                },
            ]);
        }
        out += &format!("{t}\n");
        for c in &self.handling.curves {
            if let Some(s) = &c.stopped {
                out += &format!(
                    "At {}: the sweep stopped: {s}.\n",
                    unit.fmt(c.speed_m_per_s)
                );
            }
        }
        if let Some(f) = &self.hands_free {
            out += &format!(
                "\nHands-free families (zero steer torque; right turns): {}\n",
                f.len()
            );
            let mut t = table(
                [
                    "family".to_string(),
                    "from upright".into(),
                    format!("speeds ({})", unit.label()),
                    "leans (deg)".into(),
                    "front wheel".into(),
                    "points".into(),
                ]
                .to_vec(),
            );
            for (k, fam) in f.iter().enumerate() {
                t.add_row(vec![
                    k.to_string(),
                    if fam.from_upright { "yes" } else { "no" }.into(),
                    format!(
                        "{}–{}",
                        spd(fam.speed_range_m_per_s[0]),
                        spd(fam.speed_range_m_per_s[1])
                    ),
                    format!(
                        "{}–{}",
                        deg(fam.lean_range_rad[0]),
                        deg(fam.lean_range_rad[1])
                    ),
                    if fam.reversed_front_wheel {
                        "reversed (|δ| > 90°)"
                    } else {
                        "forward"
                    }
                    .into(),
                    fam.points.len().to_string(),
                ]);
            }
            out += &format!("{t}\n");
        }
        out += &format!(
            "Stability: {}.\nDrive torque: {}.\nEvaluations: {}.\nAxes: {}.\n{}",
            self.speed_assumption,
            NO_DRIVE_TORQUE,
            self.evaluations,
            self.axes,
            crate::fmt::notes_text(&self.notes)
        );
        out
    }
    fn csv(&self) -> String {
        let mut s = String::from(
            "point,speed_m_per_s,lean_rad,lateral_acceleration_m_per_s2,steer_rad,steer_torque_n_m\n",
        );
        let mut row = |name: &str, p: &RegionPoint| {
            s += name;
            for x in [
                p.speed_m_per_s,
                p.lean_rad,
                p.lateral_acceleration_m_per_s2,
                p.steer_rad,
                p.steer_torque_n_m,
            ] {
                s.push(',');
                push_num(&mut s, x);
            }
            s.push('\n');
        };
        for b in &self.boundaries {
            let name = match b.kind {
                BoundaryName::Weave => "weave",
                BoundaryName::Capsize => "capsize",
            };
            for p in &b.points {
                row(name, p);
            }
        }
        for (name, p) in [
            ("tip", &self.tip),
            ("max-stable-lean", &self.max_stable_lean),
            (
                "max-stable-lateral-acceleration",
                &self.max_stable_lateral_acceleration,
            ),
            (
                "upright-part-max-stable-lean",
                &self.upright_part_max_stable_lean,
            ),
            (
                "upright-part-max-stable-lateral-acceleration",
                &self.upright_part_max_stable_lateral_acceleration,
            ),
        ] {
            if let Some(p) = p {
                row(name, p);
            }
        }
        s
    }
}

// -------------------------------------------------------------------------- pictures

/// The region of stable turns over speed × lean (deg) and speed × lateral acceleration
/// (g), the boundaries named weave and capsize, the tip and the extremes marked.
pub fn region_figure(r: &TurnsResult) -> bikestab_plot::Figure {
    use bikestab_plot::{ChartPanel, Curve, Marker};
    let unit = r.speed_unit();
    let g = r.handling.g_m_per_s2;
    let panel = |y_label: &str, y: &dyn Fn(&RegionPoint) -> f64| {
        let curves = r
            .boundaries
            .iter()
            .map(|b| {
                let (label, colour) = match b.kind {
                    BoundaryName::Weave => ("weave boundary", 4),
                    BoundaryName::Capsize => ("capsize boundary", 3),
                };
                Curve {
                    label: label.into(),
                    points: b
                        .points
                        .iter()
                        .map(|p| Some((unit.from_si(p.speed_m_per_s), y(p))))
                        .collect(),
                    colour,
                    dashed: false,
                }
            })
            .collect();
        let mut markers = Vec::new();
        let mut mark = |p: &Option<RegionPoint>, what: &str, colour: usize| {
            if let Some(p) = p {
                markers.push(Marker {
                    at: (unit.from_si(p.speed_m_per_s), y(p)),
                    label: format!(
                        "{what}: {} deg, {} g at {}",
                        sig(p.lean_rad * DEG, 3),
                        sig(p.lateral_acceleration_m_per_s2 / g, 2),
                        unit.fmt(p.speed_m_per_s)
                    ),
                    colour,
                });
            }
        };
        mark(&r.tip, "tip", 7);
        if y_label.contains("lean") {
            mark(
                &r.upright_part_max_stable_lean,
                "largest lean from upright",
                5,
            );
        } else {
            mark(
                &r.upright_part_max_stable_lateral_acceleration,
                "largest accel from upright",
                5,
            );
        }
        ChartPanel {
            x_label: format!("speed ({})", unit.label()),
            y_label: y_label.into(),
            curves,
            markers,
        }
    };
    bikestab_plot::Figure::Chart(bikestab_plot::Chart {
        title: format!(
            "Stable steady turns — {} — {}",
            r.bicycle,
            mode_word(r.speed_mode)
        ),
        panels: vec![
            panel("lean φ (deg)", &|p| p.lean_rad * DEG),
            panel("lateral acceleration (g)", &|p| {
                p.lateral_acceleration_m_per_s2 / g
            }),
        ],
        note: format!(
            "Nonlinear Whipple model, constant steer torque; right turns (left ones mirror them). The turns are stable between the weave boundary (slower: weave unstable) and the capsize boundary (faster: capsize unstable), up to the tip. g = {} m/s^2.",
            num(g)
        ),
    })
}

/// Steer torque (N·m) against lateral acceleration (g) at each speed of the handling sweep,
/// the sign changes marked.
pub fn torque_figure(r: &TurnsResult) -> bikestab_plot::Figure {
    use bikestab_plot::{ChartPanel, Curve, Marker};
    let unit = r.speed_unit();
    let g = r.handling.g_m_per_s2;
    let mut markers = Vec::new();
    let curves = r
        .handling
        .curves
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let colour = [0usize, 1, 2, 4, 5, 6, 3, 7][k % 8];
            for a in &c.sign_changes_m_per_s2 {
                markers.push(Marker {
                    at: (a / g, 0.0),
                    label: format!("sign change at {} g", sig(a / g, 2)),
                    colour,
                });
            }
            Curve {
                label: unit.fmt(c.speed_m_per_s),
                points: c
                    .lateral_acceleration_m_per_s2
                    .iter()
                    .zip(&c.steer_torque_n_m)
                    .map(|(a, t)| Some((a / g, *t)))
                    .collect(),
                colour,
                dashed: false,
            }
        })
        .collect();
    bikestab_plot::Figure::Chart(bikestab_plot::Chart {
        title: format!("Steer torque of steady turns — {}", r.bicycle),
        panels: vec![ChartPanel {
            x_label: "lateral acceleration (g)".into(),
            y_label: "steer torque (N*m)".into(),
            curves,
            markers,
        }],
        note: "Nonlinear Whipple model: the torque that holds a steady right turn at each lateral acceleration, positive steers right (negative: counter-steer torque). No drive torque is needed on a steady turn.".into(),
    })
}

// ------------------------------------------------------------------------ gains

/// The Whipple model's steady-state turn gains (Meijaard's axes, SI) for `gains`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TurnGains {
    /// Where they come from.
    pub source: String,
    /// δ/φ = −K00/K01 (rad/rad).
    pub steer_per_lean: f64,
    /// T/φ = K10 + K11 δ/φ (N·m/rad), positive steers right.
    pub torque_per_lean_n_m_per_rad: f64,
    /// ψ̇/δ = v cos λ / w ((rad/s)/rad).
    pub yaw_rate_per_steer: f64,
    /// a/δ = v² cos λ / w ((m/s²)/rad).
    pub lateral_acceleration_per_steer: f64,
    /// a/φ ((m/s²)/rad).
    pub lateral_acceleration_per_lean: f64,
    /// T/a (N·m per m/s²).
    pub torque_per_lateral_acceleration: Option<f64>,
    /// T per g of lateral acceleration (N·m/g, the bicycle's g).
    pub torque_per_g_n_m: Option<f64>,
}

/// The steady-state turn gains of a Whipple bicycle at speed `v` (m/s); `None` where the
/// lean equation does not involve the steer.
pub fn turn_gains(b: &WhippleBicycle, v: f64) -> Option<TurnGains> {
    let l = linear_turn(b, v)?;
    let a_per_lean = l.lateral_acceleration_per_steer * l.steer_per_lean;
    let t_per_a = (a_per_lean != 0.0).then(|| l.torque_per_lean / a_per_lean);
    Some(TurnGains {
        source: "Whipple model, s -> 0: (g K0 + v^2 K2) (phi, delta) = (0, T) and yaw rate = v delta cos(lambda) / w (Meijaard et al. 2007; Meijaard's axes: lean, steer and torque positive to the right)".into(),
        steer_per_lean: l.steer_per_lean,
        torque_per_lean_n_m_per_rad: l.torque_per_lean,
        yaw_rate_per_steer: l.yaw_rate_per_steer,
        lateral_acceleration_per_steer: l.lateral_acceleration_per_steer,
        lateral_acceleration_per_lean: a_per_lean,
        torque_per_lateral_acceleration: t_per_a,
        torque_per_g_n_m: t_per_a.map(|x| x * b.g),
    })
}

/// The CSV rows and table rows of [`TurnGains`]: (key, label, value, unit).
pub fn turn_gain_rows(
    t: &TurnGains,
) -> Vec<(&'static str, &'static str, Option<f64>, &'static str)> {
    vec![
        (
            "turn_steer_per_lean",
            "turn: steer per lean δ/φ",
            Some(t.steer_per_lean),
            "rad/rad",
        ),
        (
            "turn_torque_per_lean",
            "turn: steer torque per lean T/φ",
            Some(t.torque_per_lean_n_m_per_rad),
            "N*m/rad",
        ),
        (
            "turn_yaw_rate_per_steer",
            "turn: yaw rate per steer ψ̇/δ",
            Some(t.yaw_rate_per_steer),
            "(rad/s)/rad",
        ),
        (
            "turn_lateral_acceleration_per_steer",
            "turn: lateral acceleration per steer a/δ",
            Some(t.lateral_acceleration_per_steer),
            "(m/s^2)/rad",
        ),
        (
            "turn_lateral_acceleration_per_lean",
            "turn: lateral acceleration per lean a/φ",
            Some(t.lateral_acceleration_per_lean),
            "(m/s^2)/rad",
        ),
        (
            "turn_torque_per_g",
            "turn: steer torque per g of lateral acceleration",
            t.torque_per_g_n_m,
            "N*m/g",
        ),
    ]
}

//! Steady-state control gains (section 2.3, Tables 3 and 4).
//!
//! *Exact* gains are the s → 0 limits of the full model: `M(0) x = b` solved for the
//! steer-torque input `b = (0, 0, 0, V)`, the rider-lean input `b = (0, 0, M_R g k, 0)`,
//! and, for position control, the first three rows with δ prescribed. *Reduced* gains are
//! the report's closed forms with the sign reconciliation (A physical):
//!
//! ```text
//! δ/T = 1 / ( sin σ (V² i_F cos σ / (l R) − A) )      (negative below the inversion speed)
//! r/δ = V cos σ / l                                    r/T = (r/δ)(δ/T)
//! φ/δ = V² cos σ / (l g) − A / (M h g)                 φ/T = (φ/δ)(δ/T)
//! ```
//!
//! For rider lean the report states that in the steady state lean acts as an equivalent
//! steer torque, `T/φ_R = A M_R k / (M h)` in its printed sign convention. With A
//! physical, lean to the right (φ_R > 0) is equivalent to `T = −A M_R k/(M h) φ_R`; the
//! reduced δ/φ_R and r/φ_R are that factor times the torque gains. Roll is the exception:
//! the equivalence would put the zero of φ/φ_R at the torque-control speed V_Φ, but the
//! exact model (and the report's Table 3) put it elsewhere, so φ/φ_R uses Table 3's own
//! form ([`roll_per_lean_table3`]).

use crate::calspan::{equations_of_motion, CalspanBicycle};
use crate::linalg;
use crate::model::{check_speed, AnalysisError};

/// One steady-state gain: exact (full model) and the report's closed form, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gain {
    /// s → 0 limit of the full model; `None` exactly at a pole (infinite gain).
    pub exact: Option<f64>,
    /// The report's closed form; `None` where it is infinite or not given.
    pub reduced: Option<f64>,
    /// SI unit, e.g. `rad/(N*m)`.
    pub unit: &'static str,
}

/// Every steady-state gain of section 2.3 at one speed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyStateGains {
    /// Speed (m/s).
    pub speed: f64,
    /// δ/T, steer angle per steer torque.
    pub delta_per_torque: Gain,
    /// r/T, yaw rate per steer torque.
    pub yaw_rate_per_torque: Gain,
    /// φ/T, roll angle per steer torque.
    pub roll_per_torque: Gain,
    /// φ/δ, roll angle per steer angle (position control).
    pub roll_per_delta: Gain,
    /// r/δ, yaw rate per steer angle (position control).
    pub yaw_rate_per_delta: Gain,
    /// δ/φ_R, steer per rider lean; `None` without rider parameters.
    pub delta_per_lean: Option<Gain>,
    /// φ/φ_R, roll per rider lean.
    pub roll_per_lean: Option<Gain>,
    /// r/φ_R, yaw rate per rider lean.
    pub yaw_rate_per_lean: Option<Gain>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The report's closed-form δ/T (rad/(N·m)).
pub fn delta_per_torque_closed_form(bike: &CalspanBicycle, v: f64) -> Option<f64> {
    let (sin, cos) = bike.steer_axis_tilt.sin_cos();
    let den = sin
        * (v * v * bike.front_spin_inertia * cos / (bike.wheelbase * bike.wheel_radius)
            - bike.a_fork());
    (den != 0.0).then(|| 1.0 / den).and_then(finite)
}

/// The report's closed-form φ/δ (position control, rad/rad).
pub fn roll_per_delta_closed_form(bike: &CalspanBicycle, v: f64) -> f64 {
    let cos = bike.steer_axis_tilt.cos();
    v * v * cos / (bike.wheelbase * bike.gravity)
        - bike.a_fork() / (bike.total_mass * bike.cg_height * bike.gravity)
}

/// Exact position-control gains `(β/δ, r/δ, φ/δ)` at s = 0.
pub fn position_control_exact(bike: &CalspanBicycle, v: f64) -> Option<[f64; 3]> {
    let m = equations_of_motion(bike, v).eval(0.0);
    let a = [
        [m[0][0], m[0][1], m[0][2]],
        [m[1][0], m[1][1], m[1][2]],
        [m[2][0], m[2][1], m[2][2]],
    ];
    linalg::solve(a, [-m[0][3], -m[1][3], -m[2][3]])
}

/// Exact free-control response `x = M(0)⁻¹ b` for the right-hand side of the input.
fn free_control_exact(bike: &CalspanBicycle, v: f64, rhs: [f64; 4]) -> Option<[f64; 4]> {
    linalg::solve(equations_of_motion(bike, v).eval(0.0), rhs)
}

/// All steady-state gains at speed `v` (m/s).
pub fn steady_state_gains(
    bike: &CalspanBicycle,
    v: f64,
) -> Result<SteadyStateGains, AnalysisError> {
    check_speed(v)?;
    bike.validate()?;
    let cos = bike.steer_axis_tilt.cos();
    let l = bike.wheelbase;

    let torque = free_control_exact(bike, v, [0.0, 0.0, 0.0, v]);
    let position = position_control_exact(bike, v);

    let d_t = delta_per_torque_closed_form(bike, v);
    let r_d = v * cos / l;
    let p_d = roll_per_delta_closed_form(bike, v);

    let delta_per_torque = Gain {
        exact: torque.map(|x| x[3]).and_then(finite),
        reduced: d_t,
        unit: "rad/(N*m)",
    };
    let yaw_rate_per_torque = Gain {
        exact: torque.map(|x| x[1]).and_then(finite),
        reduced: d_t.map(|g| r_d * g),
        unit: "(rad/s)/(N*m)",
    };
    let roll_per_torque = Gain {
        exact: torque.map(|x| x[2]).and_then(finite),
        reduced: d_t.map(|g| p_d * g),
        unit: "rad/(N*m)",
    };
    let roll_per_delta = Gain {
        exact: position.map(|x| x[2]).and_then(finite),
        reduced: Some(p_d),
        unit: "rad/rad",
    };
    let yaw_rate_per_delta = Gain {
        exact: position.map(|x| x[1]).and_then(finite),
        reduced: Some(r_d),
        unit: "(rad/s)/rad",
    };

    let (delta_per_lean, roll_per_lean, yaw_rate_per_lean) = match bike.rider_lean {
        None => (None, None, None),
        Some(lean) => {
            let input = lean.upper_body_mass * bike.gravity * lean.cg_above_pivot;
            let x = free_control_exact(bike, v, [0.0, 0.0, input, 0.0]);
            let t_per_lean = torque_per_lean_equivalent(bike).unwrap_or(0.0);
            let g = |exact: Option<f64>, torque_gain: &Gain, unit| Gain {
                exact: exact.and_then(finite),
                reduced: torque_gain.reduced.map(|t| t * t_per_lean).and_then(finite),
                unit,
            };
            (
                Some(g(x.map(|x| x[3]), &delta_per_torque, "rad/rad")),
                Some(Gain {
                    exact: x.map(|x| x[2]).and_then(finite),
                    reduced: roll_per_lean_table3(bike, v),
                    unit: "rad/rad",
                }),
                Some(g(x.map(|x| x[1]), &yaw_rate_per_torque, "(rad/s)/rad")),
            )
        }
    };

    Ok(SteadyStateGains {
        speed: v,
        delta_per_torque,
        yaw_rate_per_torque,
        roll_per_torque,
        roll_per_delta,
        yaw_rate_per_delta,
        delta_per_lean,
        roll_per_lean,
        yaw_rate_per_lean,
    })
}

/// The steer torque equivalent to one radian of rider lean in the steady state
/// (section 2.3: `T/φ_R = A M_R k/(M h)` as printed), N·m/rad, with A physical:
/// `−A M_R k / (M h)`. `None` without rider parameters.
pub fn torque_per_lean_equivalent(bike: &CalspanBicycle) -> Option<f64> {
    bike.rider_lean.map(|lean| {
        -bike.a_fork() * lean.upper_body_mass * lean.cg_above_pivot
            / (bike.total_mass * bike.cg_height)
    })
}

/// Table 3's φ/φ_R, decoded from the scan and written with A physical:
///
/// ```text
/// φ/φ_R = (M_R k / (M h)) · [A sin σ − V² cos σ (M b t / l² + M_F f / l + i_F sin σ / (l R))]
///                           / (sin σ [V² i_F cos σ / (l R) − A])
/// ```
///
/// The scan prints the bracket's first two terms as `M_ẋ/l²` and `M_β/l`; `M b t/l²` and
/// `M_F f/l` are what the exact model's steady-state numerator reduces to under the
/// report's neutral-steer simplification (a C_αF = b C_αR), and its zero is then exactly
/// the printed rider-lean speed [`lean_free_control_speed_table3`]. The printed factor is
/// garbled; `M_R k/(M h)` is taken with the sign of the report's lean–torque equivalence,
/// which is the sign the exact gain has. `None` without rider parameters or at the pole.
pub fn roll_per_lean_table3(bike: &CalspanBicycle, v: f64) -> Option<f64> {
    let lean = bike.rider_lean?;
    let CalspanBicycle {
        wheelbase: l,
        steer_axis_tilt: sigma,
        trail: t,
        fork_cg_offset: f,
        cg_height: h,
        cg_ahead_of_rear_axle: b,
        wheel_radius: r,
        total_mass: m,
        fork_mass: m_f,
        front_spin_inertia: i_f,
        ..
    } = *bike;
    let (sin, cos) = sigma.sin_cos();
    let big_a = bike.a_fork();
    let v2 = v * v;
    let num = big_a * sin - v2 * cos * (m * b * t / (l * l) + m_f * f / l + i_f * sin / (l * r));
    let den = sin * (v2 * i_f * cos / (l * r) - big_a);
    let factor = lean.upper_body_mass * lean.cg_above_pivot / (m * h);
    (den != 0.0).then(|| factor * num / den).and_then(finite)
}

/// The report's minimum free-control speed for steer-torque (and position) control,
/// `V_Φ² = A l / (M h cos σ)` (section 2.3), m/s; `None` when A ≤ 0.
pub fn torque_free_control_speed_closed_form(bike: &CalspanBicycle) -> Option<f64> {
    let v2 = bike.a_fork() * bike.wheelbase
        / (bike.total_mass * bike.cg_height * bike.steer_axis_tilt.cos());
    (v2 > 0.0).then(|| v2.sqrt()).and_then(finite)
}

/// The report's minimum free-control speed for rider-lean control, decoded from the scan
/// (printed `g l tan σ / (1 + l i_F sin σ / (R (M_b l + M_f l)))`):
///
/// ```text
/// V_φR² = g l tan σ / (1 + l i_F sin σ / (R (M b t + M_F f l)))
/// ```
///
/// the zero of [`roll_per_lean_table3`]. m/s; `None` where V² ≤ 0.
pub fn lean_free_control_speed_table3(bike: &CalspanBicycle) -> Option<f64> {
    let CalspanBicycle {
        wheelbase: l,
        steer_axis_tilt: sigma,
        trail: t,
        fork_cg_offset: f,
        cg_ahead_of_rear_axle: b,
        wheel_radius: r,
        total_mass: m,
        fork_mass: m_f,
        front_spin_inertia: i_f,
        gravity: g,
        ..
    } = *bike;
    let den_inner = r * (m * b * t + m_f * f * l);
    if den_inner == 0.0 {
        return None;
    }
    let v2 = g * l * sigma.tan() / (1.0 + l * i_f * sigma.sin() / den_inner);
    (v2 > 0.0).then(|| v2.sqrt()).and_then(finite)
}

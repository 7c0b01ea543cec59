//! Transfer functions of the Calspan model (section 2.3, Tables 1 and 2).
//!
//! For the full model every output of `x = (β, r, φ, δ)` follows from
//! `M(s) x = (0, 0, M_R g k φ_R, V T)` by Cramer's rule: with `C_ij(s)` the cofactors of
//! `M(s)`, `x_j / T = V C_{4j}(s) / det M(s)` and `x_j / φ_R = M_R g k C_{3j}(s) / det M(s)`
//! (rows and columns counted from 1). The denominator is the characteristic polynomial, so
//! the poles are the model's roots.
//!
//! The reduced model provides only the report's Table 1, `δ/T = N_δ(s) / Δ_T(s)`.
//!
//! The Whipple model `A(s) q = (0, T)`, `A(s) = M s² + v C1 s + g K0 + v² K2`, gives
//! `δ/T = A_φφ(s)/det A`, `φ/T = −A_φδ(s)/det A`, and the yaw rate from the kinematic
//! relation `ψ̇ = (v δ + c δ̇) cos λ / w` (Meijaard et al. 2007, eq. 5.2).

use crate::calspan::{equations_of_motion, reduced_coefficients, CalspanBicycle};
use crate::model::{AnalysisError, Model, ModelId};
use crate::poly::Poly;
use crate::roots::{self, Roots};
use crate::whipple::{BenchmarkMatrices, WhippleBicycle};

/// A control input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Input {
    /// Steer torque T (N·m).
    SteerTorque,
    /// Rider upper-body lean angle φ_R relative to the frame (rad).
    RiderLean,
}

/// A motion output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Output {
    /// Steer angle δ (rad).
    Steer,
    /// Roll angle φ (rad).
    Roll,
    /// Yaw rate r (rad/s).
    YawRate,
    /// Sideslip angle β (rad).
    Sideslip,
}

impl Input {
    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Input::SteerTorque => "N*m",
            Input::RiderLean => "rad",
        }
    }
    /// Name used on the command line.
    pub fn key(self) -> &'static str {
        match self {
            Input::SteerTorque => "torque",
            Input::RiderLean => "lean",
        }
    }
}

impl Output {
    /// Column of the output in `x = (β, r, φ, δ)`.
    pub fn column(self) -> usize {
        match self {
            Output::Sideslip => 0,
            Output::YawRate => 1,
            Output::Roll => 2,
            Output::Steer => 3,
        }
    }
    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Output::YawRate => "rad/s",
            _ => "rad",
        }
    }
    /// Name used on the command line.
    pub fn key(self) -> &'static str {
        match self {
            Output::Steer => "steer",
            Output::Roll => "roll",
            Output::YawRate => "yaw",
            Output::Sideslip => "sideslip",
        }
    }
}

/// A transfer function `N(s) / D(s)` at one speed, with its poles and zeros.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    /// Model that produced it.
    pub model: ModelId,
    /// Speed (m/s).
    pub speed: f64,
    /// Input.
    pub input: Input,
    /// Output.
    pub output: Output,
    /// Numerator, ascending powers of s.
    pub numerator: Poly,
    /// Denominator (the characteristic polynomial), ascending powers of s.
    pub denominator: Poly,
    /// Roots of the denominator.
    pub poles: Roots,
    /// Roots of the numerator (empty when it is constant or zero).
    pub zeros: Roots,
}

impl TransferFunction {
    /// Value at s = 0 (the steady-state gain), `None` when the denominator vanishes there.
    pub fn dc_gain(&self) -> Option<f64> {
        let d = self.denominator.coeff(0);
        (d != 0.0).then(|| self.numerator.coeff(0) / d)
    }
}

/// The report's Table 1 numerator of `δ/T` (over Δ_T), at speed `v`:
/// `A_δ s⁴ + B_δ s³ + C_δ s² + D_δ s + E_δ`.
///
/// The printed D_δ is dimensionally inconsistent ("g (a² C_αF + b² C_αR)" lacks a mass ×
/// length); the s¹ coefficient of the position-control determinant (the minor of the
/// steer row and column under the report's neutral-steer simplification) has `M h g`
/// there, which is used here: `D_δ = M V [h (C_αF + C_αR)(g I_z − i_T V²/R) + M h g (a² C_αF + b² C_αR)]`.
pub fn table1_numerator(bike: &CalspanBicycle, v: f64) -> Poly {
    let CalspanBicycle {
        wheelbase: l,
        cg_height: h,
        cg_ahead_of_rear_axle: b,
        wheel_radius: r,
        front_cornering_stiffness: c_f,
        rear_cornering_stiffness: c_r,
        total_mass: m,
        roll_inertia: i_x,
        yaw_inertia: i_z,
        gravity: g,
        ..
    } = *bike;
    let a = bike.a();
    let i_t = bike.total_spin_inertia();
    let i_0 = bike.roll_inertia_about_ground();
    let a2b2 = a * a * c_f + b * b * c_r;
    let v2 = v * v;
    // A_δ = M I_x I_z V²
    let a_d = m * i_x * i_z * v2;
    // B_δ = −V [M I_x (a² C_αF + b² C_αR) + I_z (I_x + M h²)(C_αF + C_αR)]
    let b_d = -v * (m * i_x * a2b2 + i_z * i_0 * (c_f + c_r));
    // C_δ = (I_x + M h²) l² C_αF C_αR − M² h g I_z V²
    let c_d = i_0 * l * l * c_f * c_r - m * m * h * g * i_z * v2;
    // D_δ (corrected, see above)
    let d_d = m * v * (h * (c_f + c_r) * (g * i_z - i_t * v2 / r) + m * h * g * a2b2);
    // E_δ = −M h g l² C_αF C_αR
    let e_d = -m * h * g * l * l * c_f * c_r;
    Poly::from_ascending(&[e_d, d_d, c_d, b_d, a_d]).unwrap_or_default()
}

/// The transfer function from `input` to `output` at speed `v` (m/s).
pub fn transfer_function(
    model: &Model,
    v: f64,
    input: Input,
    output: Output,
) -> Result<TransferFunction, AnalysisError> {
    model.check_speed(v)?;
    let (numerator, denominator) = match (model.id(), model.calspan_bicycle(), model.whipple_bicycle()) {
        (ModelId::CalspanFull, Some(bike), _) => {
            let m = equations_of_motion(bike, v);
            let num = match input {
                Input::SteerTorque => m.cofactor(3, output.column()).scale(v),
                Input::RiderLean => {
                    let lean = bike.rider_lean.ok_or_else(|| {
                        AnalysisError::Unsupported(
                            "the rider-lean input needs rider_upper_body_weight (or _mass) and rider_upper_body_cg_above_pivot in the bicycle file".into(),
                        )
                    })?;
                    m.cofactor(2, output.column())
                        .scale(lean.upper_body_mass * bike.gravity * lean.cg_above_pivot)
                }
            };
            (num, m.det())
        }
        (ModelId::CalspanReduced, Some(bike), _) => match (input, output) {
            (Input::SteerTorque, Output::Steer) => {
                (table1_numerator(bike, v), reduced_coefficients(bike, v).poly())
            }
            _ => {
                return Err(AnalysisError::Unsupported(format!(
                    "the reduced expression (calspan-reduced) gives only the steer-angle response to steer torque (Table 1); {} to {} needs --model calspan-full",
                    input.key(),
                    output.key()
                )))
            }
        },
        (_, _, Some((b, mats))) => whipple_transfer(b, mats, v, input, output)?,
        _ => return Err(AnalysisError::Unsupported("no transfer function for this model".into())),
    };

    if !numerator.is_finite() {
        return Err(AnalysisError::Undefined {
            what: "the transfer function's numerator",
            speed: v,
            why: "a coefficient is not finite (the parameters overflow floating point)",
        });
    }
    let poles =
        roots::solve(&denominator).map_err(|source| AnalysisError::Roots { speed: v, source })?;
    let zeros = match numerator.degree() {
        None | Some(0) => Roots::default(),
        Some(_) => {
            roots::solve(&numerator).map_err(|source| AnalysisError::Roots { speed: v, source })?
        }
    };
    Ok(TransferFunction {
        model: model.id(),
        speed: v,
        input,
        output,
        numerator,
        denominator,
        poles,
        zeros,
    })
}

fn whipple_transfer(
    b: &WhippleBicycle,
    m: &BenchmarkMatrices,
    v: f64,
    input: Input,
    output: Output,
) -> Result<(Poly, Poly), AnalysisError> {
    if input != Input::SteerTorque {
        return Err(AnalysisError::Unsupported(
            "the whipple model has no rider-lean input (its rider is rigid); use the steer-torque input".into(),
        ));
    }
    let a = |i: usize, j: usize| {
        Poly::quadratic(
            b.g * m.k0[i][j] + v * v * m.k2[i][j],
            v * m.c1[i][j],
            m.m[i][j],
        )
    };
    let det = m.characteristic(b.g, v);
    let num = match output {
        Output::Steer => a(0, 0),
        Output::Roll => -a(0, 1),
        Output::YawRate => {
            let cl = b.lambda.cos();
            a(0, 0)
                .checked_mul(&Poly::quadratic(v * cl / b.w, b.c * cl / b.w, 0.0))
                .unwrap_or_default()
        }
        Output::Sideslip => {
            return Err(AnalysisError::Unsupported(
                "the whipple model has no sideslip: its wheels roll without slipping".into(),
            ))
        }
    };
    Ok((num, det))
}

//! The reduced characteristic expression Δ_T(s) of section 2.2.

use super::CalspanBicycle;
use crate::poly::Poly;

/// The seven coefficients of Δ_T(s) = A_Δ s⁶ + B_Δ s⁵ + C_Δ s⁴ + D_Δ s³ + E_Δ s² + F_Δ s + G_Δ.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub struct ReducedCoefficients {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
    pub f: f64,
    pub g: f64,
}

impl ReducedCoefficients {
    /// Δ_T as a polynomial in s.
    pub fn poly(&self) -> Poly {
        Poly::from_ascending(&[self.g, self.f, self.e, self.d, self.c, self.b, self.a])
            .unwrap_or_default()
    }
}

/// A_Δ … G_Δ at forward speed `v` (m/s), section 2.2 with the sign reconciliation of the
/// module documentation (A physical), the steer inertia I_3 wherever the scan prints a
/// steering inertia, `M_F f` for the scan's `M_F b` in E_Δ, I_z in the t-term and I_3 in
/// the l cos²σ term of F_Δ, and the section 2.2 sign of F_Δ's first term.
pub fn reduced_coefficients(bike: &CalspanBicycle, v: f64) -> ReducedCoefficients {
    let CalspanBicycle {
        wheelbase: l,
        steer_axis_tilt: sigma,
        trail: t,
        fork_cg_offset: f,
        cg_height: h,
        cg_ahead_of_rear_axle: b,
        wheel_radius: r,
        front_cornering_stiffness: c_f,
        rear_cornering_stiffness: c_r,
        total_mass: m,
        fork_mass: m_f,
        roll_inertia: i_x,
        yaw_inertia: i_z,
        steer_inertia: i_3,
        front_spin_inertia: i_f,
        gravity: g,
        ..
    } = *bike;
    let a = bike.a();
    let i_t = bike.total_spin_inertia();
    let i_0 = bike.roll_inertia_about_ground(); // I_x + M h²
    let big_a = bike.a_fork(); // A = Z_F t + M_F g f
    let (sin, cos) = sigma.sin_cos();
    let cc = c_f * c_r;
    let a2b2 = a * a * c_f + b * b * c_r; // a² C_αF + b² C_αR
    let v2 = v * v;

    // A_Δ = M I_x I_z I_3 V²
    let coef_a = m * i_x * i_z * i_3 * v2;
    // B_Δ = −V [M I_x I_z C_αF t² + M I_x I_3 (a² C_αF + b² C_αR) + I_z I_3 I_0 (C_αF + C_αR)]
    let coef_b =
        -v * (m * i_x * i_z * c_f * t * t + m * i_x * i_3 * a2b2 + i_z * i_3 * i_0 * (c_f + c_r));
    // C_Δ = C_αF C_αR [I_3 l² I_0 + I_z t² I_0 + M I_x b l t²] − V² M I_x I_z (A sin σ + t C_αF cos σ)
    let coef_c = cc * (i_3 * l * l * i_0 + i_z * t * t * i_0 + m * i_x * b * l * t * t)
        - v2 * m * i_x * i_z * (big_a * sin + t * c_f * cos);
    // D_Δ = V C_αF C_αR cos σ [I_z t I_0 + M I_x b l t]
    let coef_d = v * cc * cos * (i_z * t * i_0 + m * i_x * b * l * t);
    // E_Δ = −l² C_αF C_αR [M h g I_3 + A I_0 sin σ]
    //       + V² C_αF C_αR [M I_x t b cos σ + M h b l (i_F/R) cos²σ + l I_0 (M_F f + (i_F/R) sin σ)]
    let coef_e = -l * l * cc * (m * h * g * i_3 + big_a * i_0 * sin)
        + v2 * cc
            * (m * i_x * t * b * cos
                + m * h * b * l * (i_f / r) * cos * cos
                + l * i_0 * (m_f * f + (i_f / r) * sin));
    // F_Δ = V M² h g A sin σ (a² C_αF + b² C_αR)
    //       − V C_αF C_αR [M h t (g I_z − i_T V²/R) + M h l (g I_3 − i_F V²/R) cos²σ]
    let coef_f = v * m * m * h * g * big_a * sin * a2b2
        - v * cc
            * (m * h * t * (g * i_z - i_t * v2 / r)
                + m * h * l * (g * i_3 - i_f * v2 / r) * cos * cos);
    // G_Δ = M h g l² C_αF C_αR sin σ (A − V² i_F cos σ / (l R))
    let coef_g = m * h * g * l * l * cc * sin * (big_a - v2 * i_f * cos / (l * r));

    ReducedCoefficients {
        a: coef_a,
        b: coef_b,
        c: coef_c,
        d: coef_d,
        e: coef_e,
        f: coef_f,
        g: coef_g,
    }
}

//! The equations of motion of section 2.1 as a 4×4 polynomial matrix (Figure 2).

use super::CalspanBicycle;
use crate::poly::{Poly, PolyMatrix4};

/// `M(s)` at speed `v` (m/s): `M(s) x = (0, 0, M_R g k φ_R, V T)`.
///
/// Figure 2 with the sign reconciliation (A physical), the steering-assembly inertia I_3
/// wherever the scan prints a steering inertia, the steer damping K, and the roll row's
/// gyroscopic yaw-rate term `i_T V / R` that section 2.1 keeps (Figure 2 drops it under
/// simplification 2).
pub fn equations_of_motion(bike: &CalspanBicycle, v: f64) -> PolyMatrix4 {
    let CalspanBicycle {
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
        steer_damping: k_damp,
        gravity: g,
        ..
    } = *bike;
    let a = bike.a();
    let i_t = bike.total_spin_inertia();
    let big_a = bike.a_fork();
    let (sin, cos) = sigma.sin_cos();
    let v2 = v * v;
    let q = Poly::quadratic;

    // Side force × V.
    let side = [
        q(-v * (c_f + c_r), m * v2, 0.0),        // M V² s − V(C_αF + C_αR)
        q(m * v2 - a * c_f + b * c_r, 0.0, 0.0), // M V² − a C_αF + b C_αR
        q(0.0, 0.0, m * h * v),                  // M h V s²
        q(v * c_f * cos, t * c_f, m_f * f * v),  // M_F f V s² + t C_αF s + V C_αF cos σ
    ];
    // Yaw moment × V.
    let yaw = [
        q(v * (-a * c_f + b * c_r), 0.0, 0.0), // V(−a C_αF + b C_αR)
        q(-(a * a * c_f + b * b * c_r), v * i_z, 0.0), // V I_z s − (a² C_αF + b² C_αR)
        q(0.0, -v2 * i_t / r, 0.0),            // −(V² i_T / R) s
        q(
            v * a * c_f * cos,
            a * t * c_f - v2 * i_f * sin / r,
            v * i_3 * cos,
        ),
        // V I_3 cos σ s² + (a t C_αF − V² i_F sin σ / R) s + V a C_αF cos σ
    ];
    // Roll moment.
    let roll = [
        q(0.0, m * h * v, 0.0),                  // M h V s
        q(m * h * v + i_t * v / r, 0.0, 0.0),    // M h V + i_T V / R
        q(-m * h * g, 0.0, i_x + m * h * h),     // (I_x + M h²) s² − M h g
        q(-big_a, v * i_f * cos / r, i_3 * sin), // I_3 sin σ s² + (V i_F/R) cos σ s − A
    ];
    // Steer torque × V.
    let steer = [
        q(v * t * c_f, m_f * f * v2, 0.0), // M_F f V² s + V t C_αF
        q(
            v2 * (i_f * sin / r + m_f * f) + a * t * c_f,
            v * i_3 * cos,
            0.0,
        ),
        // V I_3 cos σ s + V²(i_F sin σ / R + M_F f) + a t C_αF
        q(-v * big_a, -v2 * i_f * cos / r, v * i_3 * sin), // V I_3 sin σ s² − (V² i_F/R) cos σ s − V A
        q(
            -big_a * v * sin - v * t * c_f * cos,
            k_damp * v - c_f * t * t,
            v * i_3,
        ),
        // V I_3 s² + (K V − C_αF t²) s − A V sin σ − V t C_αF cos σ
    ];
    PolyMatrix4 {
        m: [side, yaw, roll, steer],
    }
}

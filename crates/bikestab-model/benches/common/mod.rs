//! Shared by the bench binaries: the report's Table 6 baseline in SI (the same numbers as
//! the `baseline` preset, which `bikestab-input` tests against Table 6).

use bikestab_model::calspan::{CalspanBicycle, RiderLean, STANDARD_GRAVITY};

/// Table 6 of the report, in SI.
pub fn baseline() -> CalspanBicycle {
    let inch = 0.0254;
    let lbf = 4.448_221_615_260_5;
    let deg = std::f64::consts::PI / 180.0;
    let g = STANDARD_GRAVITY;
    CalspanBicycle {
        wheelbase: 41.5 * inch,
        steer_axis_tilt: 21.0 * deg,
        trail: 3.0 * inch,
        fork_cg_offset: 1.5 * inch,
        cg_height: 39.54 * inch,
        cg_ahead_of_rear_axle: 16.57 * inch,
        wheel_radius: 13.6 * inch,
        front_cornering_stiffness: -14.19 * lbf / deg,
        rear_cornering_stiffness: -18.46 * lbf / deg,
        total_mass: 200.8 * lbf / g,
        fork_mass: 11.4 * lbf / g,
        roll_inertia: 134.22 * lbf * inch,
        yaw_inertia: 42.39 * lbf * inch,
        steer_inertia: 1.86 * lbf * inch,
        front_spin_inertia: 1.76 * lbf * inch,
        rear_spin_inertia: 1.76 * lbf * inch,
        steer_damping: 0.0,
        gravity: g,
        rider_lean: Some(RiderLean {
            upper_body_mass: 90.0 * lbf / g,
            cg_above_pivot: 12.0 * inch,
        }),
    }
}

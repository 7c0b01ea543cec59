//! Table 6 of the report and the section 2.5 variants, converted to SI for the model's own
//! tests. (The user-facing presets live in `bikestab-input`, written with units; a test
//! there checks that both agree.)

use crate::calspan::{CalspanBicycle, RiderLean};

pub(crate) const IN: f64 = 0.0254;
pub(crate) const LBF: f64 = 4.448_221_615_260_5;
pub(crate) const G: f64 = 9.806_65;
pub(crate) const MPH: f64 = 0.447_04;
const DEG: f64 = std::f64::consts::PI / 180.0;
const LBF_IN_S2: f64 = LBF * IN;

/// Table 6: the 22 in Schwinn Suburban with a 160 lb rider (rider-lean parameters assumed,
/// as in the `baseline` preset).
pub(crate) fn baseline() -> CalspanBicycle {
    CalspanBicycle {
        wheelbase: 41.5 * IN,
        steer_axis_tilt: 21.0 * DEG,
        trail: 3.0 * IN,
        fork_cg_offset: 1.5 * IN,
        cg_height: 39.54 * IN,
        cg_ahead_of_rear_axle: 16.57 * IN,
        wheel_radius: 13.6 * IN,
        front_cornering_stiffness: -14.19 * LBF / DEG,
        rear_cornering_stiffness: -18.46 * LBF / DEG,
        total_mass: 200.8 * LBF / G,
        fork_mass: 11.4 * LBF / G,
        roll_inertia: 134.22 * LBF_IN_S2,
        yaw_inertia: 42.39 * LBF_IN_S2,
        steer_inertia: 1.86 * LBF_IN_S2,
        front_spin_inertia: 1.76 * LBF_IN_S2,
        rear_spin_inertia: 1.76 * LBF_IN_S2,
        steer_damping: 0.0,
        gravity: G,
        rider_lean: Some(RiderLean {
            upper_body_mass: 90.0 * LBF / G,
            cg_above_pivot: 12.0 * IN,
        }),
    }
}

/// Configurations 1–8 of section 2.5, in Table 7's column order.
pub(crate) fn configurations() -> [CalspanBicycle; 8] {
    let b = baseline();
    [
        b,
        CalspanBicycle {
            trail: 1.0 * IN,
            ..b
        },
        CalspanBicycle {
            trail: 4.0 * IN,
            ..b
        },
        CalspanBicycle {
            steer_axis_tilt: 16.0 * DEG,
            ..b
        },
        CalspanBicycle {
            steer_axis_tilt: 26.0 * DEG,
            ..b
        },
        CalspanBicycle {
            front_spin_inertia: 0.73 * LBF_IN_S2,
            rear_spin_inertia: 0.73 * LBF_IN_S2,
            ..b
        },
        CalspanBicycle {
            front_cornering_stiffness: -9.44 * LBF / DEG,
            rear_cornering_stiffness: -7.38 * LBF / DEG,
            ..b
        },
        CalspanBicycle {
            steer_inertia: 0.71 * LBF_IN_S2,
            ..b
        },
    ]
}

//! Table 6 of the report and the section 2.5 variants, converted to SI for the model's own
//! tests. (The user-facing presets live in `bikestab-input`, written with units; a test
//! there checks that both agree.)

use crate::calspan::CalspanBicycle;

pub(crate) const IN: f64 = 0.0254;
pub(crate) const LBF: f64 = 4.448_221_615_260_5;
pub(crate) const MPH: f64 = 0.447_04;
const DEG: f64 = std::f64::consts::PI / 180.0;
const LBF_IN_S2: f64 = LBF * IN;

/// Table 6: the 22 in Schwinn Suburban with a 160 lb rider (rider-lean parameters assumed,
/// as in the `baseline` preset).
pub(crate) fn baseline() -> CalspanBicycle {
    CalspanBicycle::TABLE6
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

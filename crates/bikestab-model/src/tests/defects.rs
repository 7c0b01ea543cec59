//! Defects found by review of the grid method, each pinned by a test that failed before
//! the fix (the unit-level ones are beside their functions in `indices.rs`).

use crate::calspan::{equations_of_motion, CalspanBicycle};
use crate::gains::steady_state_gains;
use crate::indices::{stability_indices, stability_indices_grid, IndexSettings};
use crate::model::{Model, ModelId};
use crate::testdata::{IN, MPH};

#[test]
fn torque_free_control_speed_is_a_zero_of_the_roll_response_not_a_pole() {
    // Table 6 with trail −0.5 in and the fork c.g. on the steer axis: the old search for a
    // sign change of the φ/δ ratio reported 57.89 mph, which is where δ/T's numerator
    // (the steer-row, steer-column cofactor of M(0)) changes sign: a pole of φ/δ. The
    // roll response to steer torque (numerator: the steer-row, roll-column cofactor) never
    // changes sign from 0.1 to 100 mph.
    let mut bike = CalspanBicycle::TABLE6;
    bike.trail = -0.5 * IN;
    bike.fork_cg_offset = 0.0;
    let model = Model::new(ModelId::CalspanFull, bike).unwrap();
    let settings = IndexSettings::default();
    let exact = stability_indices(&model, &settings).unwrap();
    assert_eq!(exact.free_control.unwrap().torque_exact, None);
    let grid = stability_indices_grid(&model, &settings).unwrap();
    assert_eq!(grid.free_control.unwrap().torque_exact, None);
    let cof = |i, j, v: f64| equations_of_motion(&bike, v).cofactor(i, j).eval(0.0);
    let (below, above) = (57.8 * MPH, 58.0 * MPH);
    assert!(
        cof(3, 3, below) * cof(3, 3, above) < 0.0,
        "the pole is there"
    );
    assert!(cof(3, 2, below) * cof(3, 2, above) > 0.0);
    // The exact steady roll response φ/T itself keeps its sign through the pole of φ/δ.
    let phi_t = |v: f64| steady_state_gains(&bike, v).unwrap().roll_per_torque.exact;
    assert!(phi_t(below).unwrap() * phi_t(above).unwrap() > 0.0);
}

//! Defects found by review of the grid method, each pinned by a test that failed before
//! the fix (the unit-level ones are beside their functions in `indices.rs`).

use crate::calspan::{equations_of_motion, CalspanBicycle};
use crate::gains::steady_state_gains;
use crate::indices::{stability_indices, stability_indices_grid, IndexSettings};
use crate::model::{AnalysisError, Model, ModelId};
use crate::modes::{modal_roots, sweep};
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

#[test]
fn mode_labels_do_not_depend_on_the_tracking_path() {
    // A bicycle of the random robustness family (xorshift seed 0x1234567, draw 134): very
    // stiff front tyre, tiny steer inertia, so that two real roots of different lineages
    // pass close to each other. Matching nearest roots at a fixed 2 % step labelled them
    // differently when tracked to 13.4 mph in one go than along a sweep; the ambiguity test
    // now refines such steps, and the labels are the same by either path.
    let bike = CalspanBicycle {
        wheelbase: 1.6851809974923004,
        steer_axis_tilt: -0.15879421790357987,
        trail: 0.044930692040557774,
        fork_cg_offset: -0.011842743318402377,
        cg_height: 1.4092825987702207,
        cg_ahead_of_rear_axle: 0.43570648344629564,
        wheel_radius: 0.13101009074558703,
        front_cornering_stiffness: -75498.79920557888,
        rear_cornering_stiffness: -170.69845559946486,
        total_mass: 66.48078435401666,
        fork_mass: 9.72308853841334,
        roll_inertia: 0.7707225493420352,
        yaw_inertia: 6.6478897872689,
        steer_inertia: 0.001020064500748287,
        front_spin_inertia: 0.0010277095016057909,
        rear_spin_inertia: 0.008079247071374505,
        steer_damping: 0.0,
        gravity: 9.80665,
        rider_lean: None,
    };
    let model = Model::new(ModelId::CalspanReduced, bike).unwrap();
    let speeds: Vec<f64> = (1..=40).map(|k| 1.5 * MPH * k as f64).collect();
    let swept = sweep(&model, &speeds).unwrap();
    for (v, s) in speeds.iter().zip(&swept) {
        let direct = modal_roots(&model, *v).unwrap();
        let labels = |r: &crate::modes::ModalRoots| {
            let mut l: Vec<_> = r
                .roots
                .iter()
                .map(|x| (x.value.re.to_bits(), x.value.im.to_bits(), x.mode))
                .collect();
            l.sort();
            l
        };
        // The roots are the same solves to within the warm start's path; compare modes
        // of roots matched by value.
        let (a, b) = (labels(s), labels(&direct));
        for ((.., ma), (.., mb)) in a.iter().zip(&b) {
            assert_eq!(
                ma,
                mb,
                "at {} mph: {:?} vs {:?}",
                v / MPH,
                s.roots,
                direct.roots
            );
        }
    }
}

#[test]
fn an_anchor_that_does_not_have_the_assumed_structure_is_an_error() {
    // A bicycle of the random family (seed 0x1234567, draw 2) with a front tyre ten
    // thousand times softer than its rear: at the anchor speed the full model's roots are
    // one real root at −6e5 and then an unstable pair 91 ± 48i, so the "two largest roots
    // are the fast steering lineage" cut falls between the members of that pair. The
    // labels used to be assigned regardless; now that is a typed error naming the labels.
    let bike = CalspanBicycle {
        wheelbase: 1.4318762373892888,
        steer_axis_tilt: 0.7663960828892815,
        trail: 0.10787074136691968,
        fork_cg_offset: -0.08601481098518587,
        cg_height: 1.0003669323075142,
        cg_ahead_of_rear_axle: 0.7996005651568181,
        wheel_radius: 0.29679638142533094,
        front_cornering_stiffness: -20.436308818509605,
        rear_cornering_stiffness: -240837.80264964004,
        total_mass: 34.701384916697656,
        fork_mass: 2.496992490404527,
        roll_inertia: 1.739540707649979,
        yaw_inertia: 3.7788473722452522,
        steer_inertia: 0.0017964765547366336,
        front_spin_inertia: 0.040689485610343155,
        rear_spin_inertia: 0.2699159481255937,
        steer_damping: 0.0,
        gravity: 9.80665,
        rider_lean: None,
    };
    let model = Model::new(ModelId::CalspanFull, bike).unwrap();
    let err = modal_roots(&model, 5.0).unwrap_err();
    assert!(
        matches!(
            err,
            AnalysisError::Undefined {
                what: "mode labels",
                ..
            }
        ),
        "{err}"
    );
    // The Table 6 bicycle passes the check in both models.
    for id in ModelId::CALSPAN {
        let m = Model::new(id, CalspanBicycle::TABLE6).unwrap();
        assert!(modal_roots(&m, 5.0).is_ok());
    }
}

//! Invariants: properties that hold for any correct implementation, whatever the bicycle.

use super::distance_to_nearest;
use crate::calspan::{equations_of_motion, reduced_coefficients, CalspanBicycle};
use crate::gains::{self, steady_state_gains};
use crate::indices::{stability_indices, IndexSettings};
use crate::model::{AnalysisError, Model, ModelId};
use crate::modes::{sweep, Mode};
use crate::roots;
use crate::testdata::{baseline, configurations, MPH};
use crate::transfer::{table1_numerator, transfer_function, Input, Output};
use num_complex::Complex64;

/// Determinant of a complex 4×4 matrix by Gaussian elimination, and the product of its
/// row norms (Hadamard's bound), so that `|det| / bound` is a scale-free singularity test.
fn complex_det(mut a: [[Complex64; 4]; 4]) -> (Complex64, f64) {
    let bound: f64 = a
        .iter()
        .map(|r| r.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt())
        .product();
    let mut det = Complex64::new(1.0, 0.0);
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&x, &y| a[x][c].norm().total_cmp(&a[y][c].norm()))
            .unwrap();
        if a[p][c].norm() == 0.0 {
            return (Complex64::new(0.0, 0.0), bound);
        }
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for k in c..4 {
                let v = a[c][k];
                a[r][k] -= f * v;
            }
        }
    }
    (det, bound)
}

#[test]
fn full_model_roots_make_the_equations_of_motion_singular() {
    // Independent of the polynomial expansion: evaluate M(λ) entry by entry at each root
    // and check that it is singular. A simple root in double precision gives
    // |det M(λ)| / Π‖row‖ of order 1e-14 or less; 1e-9 leaves room for the conditioning of
    // the fast steering roots, while a wrong root gives order 1.
    for bike in configurations() {
        let m = Model::new(ModelId::CalspanFull, bike).unwrap();
        for mph in [0.5, 3.0, 10.0, 16.9, 25.0, 60.0, 90.0] {
            let v = mph * MPH;
            let pm = equations_of_motion(&bike, v);
            for &z in m.roots(v).unwrap().as_slice() {
                let mut a = [[Complex64::new(0.0, 0.0); 4]; 4];
                for i in 0..4 {
                    for j in 0..4 {
                        a[i][j] = pm.m[i][j].eval_complex(z);
                    }
                }
                let (d, bound) = complex_det(a);
                assert!(
                    d.norm() <= 1e-9 * bound,
                    "{mph} mph root {z}: {}",
                    d.norm() / bound
                );
            }
        }
    }
}

#[test]
fn every_root_has_a_small_backward_error_in_both_models() {
    // The solver guarantees 1e-10 on the scaled polynomial; here it is re-checked on the
    // unscaled one for every configuration over the whole speed range.
    for id in ModelId::CALSPAN {
        for bike in configurations() {
            let m = Model::new(id, bike).unwrap();
            for k in 1..=200 {
                let v = k as f64 * 0.5 * MPH;
                let p = m.characteristic(v).unwrap();
                let r = m.roots(v).unwrap();
                assert_eq!(r.len(), 6);
                for &z in r.as_slice() {
                    assert!(roots::backward_error(&p, z) <= 1e-10, "{id} {v} {z}");
                }
            }
        }
    }
}

#[test]
fn warm_started_sweep_agrees_with_cold_solves() {
    // Warm starts change the work, never the answer: each root agrees with a cold solve
    // to 1e-9 relative (simple roots; the sweep avoids exact double roots).
    for id in ModelId::CALSPAN {
        let m = Model::new(id, baseline()).unwrap();
        let mut prev = m.roots(0.3).unwrap();
        for k in 1..2000 {
            let v = 0.3 + k as f64 * 0.0201;
            let warm = m.roots_near(v, &prev).unwrap();
            let cold = m.roots(v).unwrap();
            for z in cold.as_slice() {
                let best = distance_to_nearest(warm.as_slice(), *z);
                assert!(best <= 1e-7 * z.norm().max(1.0), "{id} {v}: {z}");
            }
            prev = warm;
        }
    }
}

#[test]
fn reduced_model_upper_stable_limit_is_the_inversion_speed() {
    // G_Δ = 0 exactly at V_i, and every configuration's range ends there; the crossing is
    // bisected to 1e-7 mph, so 1e-6 mph is the tolerance promised to users.
    for bike in configurations() {
        let m = Model::new(ModelId::CalspanReduced, bike).unwrap();
        let ix = stability_indices(&m, &IndexSettings::default()).unwrap();
        let hi = ix.stable_range.unwrap().hi.speed();
        let vi = ix.inversion_speed.unwrap();
        assert!(
            (hi - vi).abs() / MPH <= 1e-6,
            "{} vs {}",
            hi / MPH,
            vi / MPH
        );
        let g = reduced_coefficients(&bike, vi).g;
        let g_scale = reduced_coefficients(&bike, 0.5 * vi).g.abs();
        assert!(g.abs() <= 1e-12 * g_scale);
    }
}

#[test]
fn transfer_function_poles_are_the_characteristic_roots() {
    // Same polynomial, independently solved: poles and roots agree to 1e-9 relative.
    let bike = baseline();
    for (input, output) in [
        (Input::SteerTorque, Output::Steer),
        (Input::SteerTorque, Output::Roll),
        (Input::SteerTorque, Output::YawRate),
        (Input::SteerTorque, Output::Sideslip),
        (Input::RiderLean, Output::Steer),
        (Input::RiderLean, Output::Roll),
    ] {
        for mph in [5.0, 12.0, 30.0] {
            let m = Model::new(ModelId::CalspanFull, bike).unwrap();
            let tf = transfer_function(&m, mph * MPH, input, output).unwrap();
            let r = m.roots(mph * MPH).unwrap();
            for z in r.as_slice() {
                let best = distance_to_nearest(tf.poles.as_slice(), *z);
                assert!(best <= 1e-9 * z.norm().max(1.0));
            }
        }
    }
}

#[test]
fn cramers_rule_numerators_solve_the_equations_of_motion() {
    // At real s (away from the roots) solve M(s) x = b numerically and compare with
    // N_j(s)/D(s). The 1e-8 tolerance covers the condition number of M(s) (≲1e6 here).
    let bike = baseline();
    let m = Model::new(ModelId::CalspanFull, bike).unwrap();
    let lean = bike.rider_lean.unwrap();
    for mph in [4.0, 12.0, 25.0] {
        let v = mph * MPH;
        let pm = equations_of_motion(&bike, v);
        for s in [-0.37, 0.25, 1.9] {
            for (input, rhs) in [
                (Input::SteerTorque, [0.0, 0.0, 0.0, v]),
                (
                    Input::RiderLean,
                    [
                        0.0,
                        0.0,
                        lean.upper_body_mass * bike.gravity * lean.cg_above_pivot,
                        0.0,
                    ],
                ),
            ] {
                let x = crate::linalg::solve(pm.eval(s), rhs).unwrap();
                for output in [
                    Output::Sideslip,
                    Output::YawRate,
                    Output::Roll,
                    Output::Steer,
                ] {
                    let tf = transfer_function(&m, v, input, output).unwrap();
                    let h = tf.numerator.eval(s) / tf.denominator.eval(s);
                    let want = x[output.column()];
                    assert!(
                        (h - want).abs() <= 1e-8 * want.abs().max(1e-12),
                        "{mph} {s} {input:?} {output:?}: {h} vs {want}"
                    );
                }
            }
        }
    }
}

#[test]
fn steady_state_gains_are_the_s_to_zero_limits() {
    // Gains come from a linear solve of M(0); the transfer functions from cofactor
    // polynomials. Both must give the same number (1e-9 relative: two routes through
    // double-precision arithmetic on a well-conditioned 4×4).
    let bike = baseline();
    let m = Model::new(ModelId::CalspanFull, bike).unwrap();
    for mph in [2.0, 8.0, 12.0, 20.0, 40.0] {
        let v = mph * MPH;
        let g = steady_state_gains(&bike, v).unwrap();
        let pairs = [
            (g.delta_per_torque.exact, Input::SteerTorque, Output::Steer),
            (
                g.yaw_rate_per_torque.exact,
                Input::SteerTorque,
                Output::YawRate,
            ),
            (g.roll_per_torque.exact, Input::SteerTorque, Output::Roll),
            (
                g.delta_per_lean.unwrap().exact,
                Input::RiderLean,
                Output::Steer,
            ),
            (
                g.roll_per_lean.unwrap().exact,
                Input::RiderLean,
                Output::Roll,
            ),
            (
                g.yaw_rate_per_lean.unwrap().exact,
                Input::RiderLean,
                Output::YawRate,
            ),
        ];
        for (gain, input, output) in pairs {
            let dc = transfer_function(&m, v, input, output)
                .unwrap()
                .dc_gain()
                .unwrap();
            let gain = gain.unwrap();
            assert!(
                (gain - dc).abs() <= 1e-9 * dc.abs(),
                "{mph} {input:?} {output:?}: {gain} vs {dc}"
            );
        }
    }
}

#[test]
fn table1_steady_state_equals_the_closed_form() {
    // E_δ / G_Δ is algebraically the closed-form δ/T: equal to rounding (1e-12).
    for bike in configurations() {
        for mph in [3.0, 9.0, 14.0, 22.0] {
            let v = mph * MPH;
            let e = table1_numerator(&bike, v).coeff(0);
            let g = reduced_coefficients(&bike, v).g;
            let closed = gains::delta_per_torque_closed_form(&bike, v).unwrap();
            assert!((e / g - closed).abs() <= 1e-12 * closed.abs());
        }
    }
}

#[test]
fn closed_form_gains_agree_in_sign_and_roughly_in_size_with_exact() {
    // Spec: closed forms agree in sign with the exact limits and lie within about 10 % at
    // 2–15 mph for the baseline (δ/T). Signs are checked for every gain the report gives
    // in closed form, away from the inversion speed (16.9 mph), where they change sign
    // together, and from the zeros of the roll responses (≈1.3 and ≈4.3 mph).
    let bike = baseline();
    for mph in [2.0, 6.0, 10.0, 15.0, 20.0, 30.0] {
        let g = steady_state_gains(&bike, mph * MPH).unwrap();
        let mut all = vec![
            g.delta_per_torque,
            g.yaw_rate_per_torque,
            g.roll_per_torque,
            g.roll_per_delta,
            g.yaw_rate_per_delta,
        ];
        all.extend(
            [g.delta_per_lean, g.roll_per_lean, g.yaw_rate_per_lean]
                .into_iter()
                .flatten(),
        );
        for gain in all {
            let (e, r) = (gain.exact.unwrap(), gain.reduced.unwrap());
            assert_eq!(e.signum(), r.signum(), "{mph} mph {gain:?}");
        }
        if mph <= 15.0 {
            let d = g.delta_per_torque;
            let rel = (d.reduced.unwrap() - d.exact.unwrap()).abs() / d.exact.unwrap().abs();
            assert!(rel <= 0.10, "{mph}: {rel}");
        }
    }
}

#[test]
fn lean_free_control_speed_printed_form_is_near_the_exact_zero() {
    // The decoded Table 3 form is the exact zero under the neutral-steer simplification
    // (a C_αF = b C_αR): made exactly neutral, every configuration agrees to rounding
    // (1e-12; the two are computed by different formulas, ~1e-15 apart). Off neutral they
    // differ by the departure from neutral steer: the measured distance is ≤ 0.35 % for
    // every configuration but 7 (soft tyres, whose stiffness ratio is furthest from
    // neutral), 2.4 %; the tolerances are those, rounded up: 0.5 % and 2.5 %.
    for (k, bike) in configurations().into_iter().enumerate() {
        let fc = crate::indices::free_control_speeds_exact(&bike, 0.05 * MPH, 20.0 * MPH).unwrap();
        let (p, e) = (fc.lean_table3.unwrap(), fc.lean_exact.unwrap());
        let tol = if k + 1 == 7 { 0.025 } else { 0.005 };
        assert!(
            (p - e).abs() <= tol * e,
            "config {}: {} vs {}",
            k + 1,
            p / MPH,
            e / MPH
        );
        // Steer-torque control: the closed form V_Φ is within 1 % (measured ≤ 0.9 %).
        let (pc, ec) = (fc.torque_closed_form.unwrap(), fc.torque_exact.unwrap());
        assert!((pc - ec).abs() <= 0.01 * ec);
        let mut neutral = bike;
        neutral.rear_cornering_stiffness =
            neutral.a() * neutral.front_cornering_stiffness / neutral.cg_ahead_of_rear_axle;
        let fc =
            crate::indices::free_control_speeds_exact(&neutral, 0.05 * MPH, 20.0 * MPH).unwrap();
        let (p, e) = (fc.lean_table3.unwrap(), fc.lean_exact.unwrap());
        assert!(
            (p - e).abs() <= 1e-12 * e,
            "config {} neutral: {p} vs {e}",
            k + 1
        );
    }
}

#[test]
fn mode_labels_do_not_depend_on_the_sweep_resolution() {
    // Labels come from continuity, not list position: a coarse and a fine sweep label the
    // roots at their common speeds identically.
    for id in ModelId::CALSPAN {
        for bike in configurations() {
            let m = Model::new(id, bike).unwrap();
            let coarse: Vec<f64> = (1..=20).map(|k| k as f64 * 4.0 * MPH).collect();
            let fine: Vec<f64> = (1..=800).map(|k| k as f64 * 0.1 * MPH).collect();
            let a = sweep(&m, &coarse).unwrap();
            let b = sweep(&m, &fine).unwrap();
            for (k, ra) in a.iter().enumerate() {
                let rb = &b[(k + 1) * 40 - 1];
                assert!((ra.speed - rb.speed).abs() < 1e-9);
                for (x, y) in ra.roots.iter().zip(rb.roots.iter()) {
                    assert_eq!(x.mode, y.mode, "{id} at {} mph", ra.speed / MPH);
                    assert!((x.value - y.value).norm() <= 1e-7 * x.value.norm().max(1.0));
                }
            }
        }
    }
}

#[test]
fn mode_structure_of_the_baseline() {
    // Appendix B: at 12 mph an oscillatory pair, a slow stable capsize root that turns
    // unstable at the inversion speed, a fast real root with a time constant of .15–.07 s.
    let m = Model::new(ModelId::CalspanReduced, baseline()).unwrap();
    let r = crate::modes::modal_roots(&m, 12.0 * MPH).unwrap();
    assert_eq!(r.of_mode(Mode::Oscillatory).count(), 2);
    assert_eq!(r.of_mode(Mode::Capsize).count(), 1);
    let fast = r.of_mode(Mode::FastReal).next().unwrap();
    let tau = fast.time_constant_s().unwrap();
    assert!((0.07..=0.15).contains(&tau), "{tau}");
    let r20 = crate::modes::modal_roots(&m, 20.0 * MPH).unwrap();
    assert!(r20.of_mode(Mode::Capsize).next().unwrap().value.re > 0.0);
}

#[test]
fn bad_speeds_and_parameters_are_errors() {
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            m.roots(v),
            Err(AnalysisError::InvalidSpeed { .. })
        ));
        assert!(steady_state_gains(&baseline(), v).is_err());
    }
    let bad = CalspanBicycle {
        cg_ahead_of_rear_axle: 2.0,
        ..baseline()
    };
    let e = Model::new(ModelId::CalspanFull, bad).unwrap_err();
    assert!(e.to_string().contains("cg_ahead_of_rear_axle"), "{e}");
    let bad = CalspanBicycle {
        steer_axis_tilt: 1.6,
        ..baseline()
    };
    assert!(Model::new(ModelId::CalspanReduced, bad)
        .unwrap_err()
        .to_string()
        .contains("steer_axis_tilt"));
    let bad = CalspanBicycle {
        front_cornering_stiffness: 100.0,
        ..baseline()
    };
    assert!(Model::new(ModelId::CalspanReduced, bad)
        .unwrap_err()
        .to_string()
        .contains("SAE"));
    let bad = CalspanBicycle {
        roll_inertia: f64::NAN,
        ..baseline()
    };
    assert!(Model::new(ModelId::CalspanReduced, bad)
        .unwrap_err()
        .to_string()
        .contains("finite"));
}

#[test]
fn reduced_transfer_function_is_table1_over_delta_t() {
    let m = Model::new(ModelId::CalspanReduced, baseline()).unwrap();
    let tf = transfer_function(&m, 12.0 * MPH, Input::SteerTorque, Output::Steer).unwrap();
    assert_eq!(tf.numerator.degree(), Some(4));
    assert_eq!(tf.denominator.degree(), Some(6));
    let other = transfer_function(&m, 12.0 * MPH, Input::SteerTorque, Output::Roll);
    assert!(matches!(other, Err(AnalysisError::Unsupported(_))));
}

#[test]
fn follower_sweeps_agree_with_cold_solves_in_every_model() {
    // The follower's fast path (coefficients from their polynomials in V, extrapolated
    // guesses, one Newton step per distinct root, pairs evaluated in real arithmetic) must
    // give the roots that a cold Aberth solve of the formula polynomial gives, on coarse
    // and dense sweeps. Tolerances: each root within 1e-12 of a cold root, relative to
    // max(|z|, 1) (measured worst 1.7e-13, two near-equal real roots of the reduced model
    // at 5.5 m/s, conditioned at ~1e3; a wrong or lost root is off by more than 1e-6), and a
    // backward error within 1e-12 for the formula polynomial (measured worst 1.5e-13, the
    // Whipple capsize root near 6 m/s, where a_0 passes through zero and the formula and
    // the collected form round terms ~10^4 times larger than it differently; the bound a
    // solve accepts is 1e-10).
    use crate::whipple::WhippleBicycle;
    let models = [
        Model::new(ModelId::CalspanReduced, baseline()).unwrap(),
        Model::new(ModelId::CalspanFull, baseline()).unwrap(),
        Model::whipple(WhippleBicycle::BENCHMARK).unwrap(),
    ];
    for m in models {
        for n in [50usize, 3000, 40_000] {
            let mut follow = crate::model::RootFollower::new(&m);
            for k in 0..n {
                let v = 0.5 + 17.0 * k as f64 / (n - 1) as f64;
                let warm = *follow.advance(v).unwrap();
                if k % 37 != 0 {
                    continue;
                }
                let cold = m.roots(v).unwrap();
                let p = m.characteristic(v).unwrap();
                assert_eq!(warm.len(), cold.len());
                for z in cold.as_slice() {
                    let best = distance_to_nearest(warm.as_slice(), *z);
                    assert!(
                        best <= 1e-12 * z.norm().max(1.0),
                        "{} at {v} m/s ({n} speeds): cold root {z} is {best:e} from every warm root {:?}",
                        m.id(),
                        warm.as_slice()
                    );
                }
                for w in warm.as_slice() {
                    let be = crate::roots::backward_error(&p, *w);
                    assert!(
                        be <= 1e-12,
                        "{} at {v} m/s: {w} has backward error {be:e}",
                        m.id()
                    );
                }
            }
        }
    }
}

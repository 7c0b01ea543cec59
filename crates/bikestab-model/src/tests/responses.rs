//! Time and frequency responses against their invariants.

use crate::model::{Model, ModelId};
use crate::response::{frequency_response, Excitation, ModalResponse};
use crate::testdata::{baseline, MPH};
use crate::transfer::{transfer_function, Input, Output};

#[test]
fn step_starts_at_zero_and_settles_at_the_steady_state_gain() {
    // 14 mph is inside the full model's stable range (10.90–17.02 mph).
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    for output in [
        Output::Steer,
        Output::Roll,
        Output::YawRate,
        Output::Sideslip,
    ] {
        let h = transfer_function(&m, 14.0 * MPH, Input::SteerTorque, output).unwrap();
        let r = ModalResponse::new(&h).unwrap();
        let dc = h.dc_gain().unwrap();
        assert_eq!(r.steady_state(), Some(dc));
        let y = r.evaluate(Excitation::Step, &[0.0, 200.0]).unwrap();
        // At t = 0 the partial fractions cancel to rounding (relative to the gain).
        assert!(y[0].abs() <= 1e-9 * dc.abs(), "{output:?}: y(0) = {}", y[0]);
        // The slowest mode at 14 mph decays with τ ≈ 3 s: after 200 s it is gone.
        assert!(
            (y[1] - dc).abs() <= 1e-9 * dc.abs(),
            "{output:?}: {} vs {dc}",
            y[1]
        );
    }
}

#[test]
fn the_impulse_response_is_the_derivative_of_the_step_response() {
    // Central differences of the step response, h = 1e-5 s: truncation error ~h²|y'''|,
    // far below the 1e-6 relative tolerance.
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    let h = transfer_function(&m, 12.0 * MPH, Input::SteerTorque, Output::Roll).unwrap();
    let r = ModalResponse::new(&h).unwrap();
    for t in [0.05, 0.3, 1.0, 4.0] {
        let dt = 1e-5;
        let s = r.evaluate(Excitation::Step, &[t - dt, t + dt]).unwrap();
        let imp = r.evaluate(Excitation::Impulse, &[t]).unwrap()[0];
        let fd = (s[1] - s[0]) / (2.0 * dt);
        assert!(
            (fd - imp).abs() <= 1e-6 * imp.abs().max(1e-3),
            "t = {t}: {fd} vs {imp}"
        );
    }
    // A pulse equals the step until its end.
    let p = r.evaluate(Excitation::Pulse(0.5), &[0.2, 0.7]).unwrap();
    let s = r.evaluate(Excitation::Step, &[0.2, 0.7, 0.2]).unwrap();
    assert_eq!(p[0], s[0]);
    assert!((p[1] - (s[1] - s[2])).abs() < 1e-12 * s[1].abs().max(1.0));
}

#[test]
fn frequency_response_tends_to_the_steady_state_gain() {
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    let h = transfer_function(&m, 14.0 * MPH, Input::SteerTorque, Output::Steer).unwrap();
    let f = frequency_response(&h, &[1e-6, 0.1, 1.0, 10.0]).unwrap();
    let dc = h.dc_gain().unwrap();
    assert!((f[0].magnitude - dc.abs()).abs() <= 1e-6 * dc.abs());
    // δ/T is negative below the inversion speed: phase ±180° at low frequency, less the
    // lag ω/|p| of the slow capsize pole (|p| ≈ 0.06/s at 14 mph: ~0.006° at 1e-6 Hz).
    assert!(
        (f[0].phase_deg.abs() - 180.0).abs() < 1e-2,
        "{}",
        f[0].phase_deg
    );
    // High frequency: δ/T → 1/(I_3 s²), falling 40 dB a decade.
    let g = frequency_response(&h, &[1000.0, 10000.0]).unwrap();
    assert!((g[0].magnitude_db - g[1].magnitude_db - 40.0).abs() < 0.1);
}

#[test]
fn bad_times_are_errors() {
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    let h = transfer_function(&m, 14.0 * MPH, Input::SteerTorque, Output::Steer).unwrap();
    let r = ModalResponse::new(&h).unwrap();
    assert!(r.evaluate(Excitation::Step, &[-1.0]).is_err());
    assert!(r.evaluate(Excitation::Pulse(0.0), &[1.0]).is_err());
    // An unstable mode at 30 mph grows; far enough out it overflows: an error, not inf.
    let h = transfer_function(&m, 30.0 * MPH, Input::SteerTorque, Output::Steer).unwrap();
    let r = ModalResponse::new(&h).unwrap();
    assert!(r.steady_state().is_none());
    assert!(r.evaluate(Excitation::Step, &[1e5]).is_err());
}

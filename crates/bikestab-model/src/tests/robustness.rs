//! Random valid bicycles: every analysis returns a result free of NaN, or an error; none
//! panics or hangs.

use crate::calspan::{CalspanBicycle, RiderLean};
use crate::gains::steady_state_gains;
use crate::indices::{stability_indices, IndexSettings};
use crate::model::{Model, ModelId};
use crate::modes::modal_roots;
use crate::transfer::{transfer_function, Input, Output};

pub(super) struct XorShift(pub(super) u64);

impl XorShift {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn log_range(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }
}

pub(super) fn random_bike(r: &mut XorShift) -> CalspanBicycle {
    let l = r.range(0.5, 2.0);
    let m = r.range(10.0, 200.0);
    CalspanBicycle {
        wheelbase: l,
        steer_axis_tilt: r.range(-30.0, 60.0).to_radians(),
        trail: r.range(-0.1, 0.25),
        fork_cg_offset: r.range(-0.1, 0.1),
        cg_height: r.range(0.2, 1.6),
        cg_ahead_of_rear_axle: l * r.range(0.05, 0.95),
        wheel_radius: r.range(0.1, 0.5),
        front_cornering_stiffness: -r.log_range(10.0, 1e6),
        rear_cornering_stiffness: -r.log_range(10.0, 1e6),
        total_mass: m,
        fork_mass: m * r.range(0.0, 0.3),
        roll_inertia: r.log_range(0.1, 100.0),
        yaw_inertia: r.log_range(0.1, 100.0),
        steer_inertia: r.log_range(1e-3, 2.0),
        front_spin_inertia: r.log_range(1e-3, 1.0) * r.range(0.0, 1.0).round(),
        rear_spin_inertia: r.log_range(1e-3, 1.0),
        steer_damping: r.range(0.0, 5.0) * r.range(0.0, 1.0).round(),
        gravity: 9.80665,
        rider_lean: Some(RiderLean {
            upper_body_mass: m * r.range(0.05, 0.6),
            cg_above_pivot: r.range(0.05, 0.6),
        }),
    }
}

#[test]
fn random_bicycles_never_panic_and_never_give_nan() {
    let mut r = XorShift(0x2545F4914F6CDD1D);
    let settings = IndexSettings {
        max_speed: 60.0 * 0.44704,
        grid_step: 0.5 * 0.44704,
        ..IndexSettings::default()
    };
    let (mut ok, mut err) = (0, 0);
    for _ in 0..60 {
        let bike = random_bike(&mut r);
        bike.validate()
            .expect("generator stays inside the valid domain");
        for id in ModelId::CALSPAN {
            let m = Model::new(id, bike).unwrap();
            match stability_indices(&m, &settings) {
                Ok(ix) => {
                    ok += 1;
                    for i in &ix.stable_intervals {
                        assert!(i.lo.speed().is_finite() && i.hi.speed().is_finite());
                    }
                    for v in [ix.inversion_speed, ix.vg_speed, ix.capsize_time_constant]
                        .into_iter()
                        .flatten()
                    {
                        assert!(v.is_finite());
                    }
                    if let Some(o) = ix.oscillatory_at_eval {
                        assert!(o.natural_frequency_hz.is_finite() && o.damping_ratio.is_finite());
                    }
                }
                Err(e) => {
                    err += 1;
                    assert!(!e.to_string().is_empty());
                }
            }
            for v in [0.3, 5.0, 25.0] {
                if let Ok(mr) = modal_roots(&m, v) {
                    assert!(mr
                        .roots
                        .iter()
                        .all(|z| z.value.re.is_finite() && z.value.im.is_finite()));
                }
            }
            if let Ok(tf) = transfer_function(&m, 5.0, Input::SteerTorque, Output::Steer) {
                assert!(tf.numerator.is_finite() && tf.denominator.is_finite());
            }
        }
        if let Ok(g) = steady_state_gains(&bike, 5.0) {
            for v in [g.delta_per_torque.exact, g.roll_per_torque.reduced]
                .into_iter()
                .flatten()
            {
                assert!(v.is_finite());
            }
        }
    }
    eprintln!("random bicycles: {ok} analysed, {err} errors");
    // The generator covers far more than real bicycles; most must still be analysable.
    assert!(ok > 3 * err, "ok {ok}, errors {err}");
}

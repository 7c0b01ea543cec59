//! Random valid bicycles: every analysis returns a result free of NaN, or an error; none
//! panics or hangs.

use crate::calspan::{CalspanBicycle, RiderLean};
use crate::gains::steady_state_gains;
use crate::indices::StabilityIndices;
use crate::indices::{stability_indices, IndexSettings};
use crate::model::{AnalysisError, Model, ModelId};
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
                    check_indices(&m, &settings, &ix);
                }
                Err(e) => {
                    err += 1;
                    // Only the typed failures of an analysis of a valid bicycle: a
                    // certification, root or labelling failure, each naming its speed.
                    match &e {
                        AnalysisError::Boundary(_)
                        | AnalysisError::Roots { .. }
                        | AnalysisError::Undefined { .. } => {}
                        other => panic!("unexpected error kind for a valid bicycle: {other:?}"),
                    }
                    assert!(e.to_string().contains("m/s"), "{e}");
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

/// What any successful analysis must satisfy.
pub(super) fn check_indices(m: &Model, settings: &IndexSettings, ix: &StabilityIndices) {
    let (lo, hi) = (settings.min_speed, settings.max_speed);
    // Windows: inside the range, each non-empty, in increasing order and disjoint; only
    // the last may be open at the top.
    let w = &ix.stable_speed_windows;
    for (k, win) in w.iter().enumerate() {
        let top = win.hi.unwrap_or(hi);
        assert!(
            win.lo.speed() >= lo && top <= hi && win.lo.speed() < top,
            "{w:?}"
        );
        if win.hi.is_none() {
            assert_eq!(k + 1, w.len());
        }
        if k > 0 {
            assert!(w[k - 1].hi.is_some_and(|h| h < win.lo.speed()), "{w:?}");
        }
    }
    assert_eq!(ix.stable_intervals.len(), w.len());
    // The report's range is the widest window.
    let widest = ix
        .stable_intervals
        .iter()
        .map(|i| i.width())
        .fold(0.0, f64::max);
    assert_eq!(ix.stable_range.map(|r| r.width()).unwrap_or(0.0), widest);
    // Independently of the method: at sample speeds, all roots are in the left half-plane
    // exactly when the speed is inside a window (speeds within 1e-9 of a window end are
    // skipped: there the sign of the crossing root's real part is at rounding level).
    for k in 0..40 {
        let v = lo + (hi - lo) * (k as f64 + 0.37) / 40.0;
        let near_end = w.iter().any(|win| {
            let ends = [Some(win.lo.speed()), win.hi];
            ends.iter().flatten().any(|&e| (v - e).abs() <= 1e-9 * e)
        });
        if near_end {
            continue;
        }
        let inside = w
            .iter()
            .any(|win| v > win.lo.speed() && win.hi.is_none_or(|h| v < h));
        if let Ok(r) = m.roots(v) {
            assert_eq!(r.max_real() < 0.0, inside, "at {v} m/s, windows {w:?}");
        }
    }
    // Crossings: in range, increasing, each inside its certified enclosure; the weave and
    // capsize speeds are among them; pairs cross at a non-zero frequency.
    for c in &ix.crossings {
        let c = c.crossing;
        assert!(c.speed >= lo && c.speed <= hi);
        assert!(c.enclosure.0 <= c.speed && c.speed <= c.enclosure.1);
        if let Some(f) = c.frequency_hz() {
            assert!(f > 0.0 && f.is_finite());
        }
    }
    for pair in ix.crossings.windows(2) {
        assert!(pair[0].crossing.speed < pair[1].crossing.speed);
    }
    for v in [ix.weave_speed, ix.capsize_speed].into_iter().flatten() {
        assert!(ix.crossings.iter().any(|c| c.crossing.speed == v));
    }
    if let (Some(o), Some(r)) = (ix.oscillatory_onset, ix.stable_range) {
        assert!(o.speed > r.lo.speed() && o.frequency_hz > 0.0);
    }
    for v in [ix.inversion_speed, ix.vg_speed, ix.capsize_time_constant]
        .into_iter()
        .flatten()
    {
        assert!(v.is_finite() && v > 0.0);
    }
    if let Some(o) = ix.oscillatory_at_eval {
        assert!(o.natural_frequency_hz.is_finite() && o.natural_frequency_hz > 0.0);
        assert!(o.damping_ratio.is_finite() && o.damping_ratio.abs() <= 1.0);
    }
    if let Some(fc) = ix.free_control {
        for v in [fc.torque_exact, fc.lean_exact].into_iter().flatten() {
            assert!(v >= lo && v <= hi);
        }
    }
}

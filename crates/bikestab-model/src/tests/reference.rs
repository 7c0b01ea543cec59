//! Published and reconstructed numbers.

use crate::gains::steady_state_gains;
use crate::indices::{stability_indices, IndexSettings, Limit};
use crate::model::{Model, ModelId};
use crate::testdata::{baseline, configurations, IN, LBF, MPH};

/// One column of Table 7 as the spec's reading reconstructs it (reduced expression).
struct Table7Column {
    range_mph: (f64, f64),
    onset_mph: f64,
    freq_12_hz: f64,
    damping_12: f64,
    /// (value, half a unit in its last printed digit)
    capsize_tau_20_s: Option<(f64, f64)>,
    freq_onset_hz: f64,
    /// The report's printed Table 7 column (the spec's brackets).
    printed: Printed,
}

/// One column of Table 7 as the report prints it.
struct Printed {
    range_mph: (f64, f64),
    onset_mph: f64,
    freq_12_hz: f64,
    damping_12: f64,
    capsize_tau_20_s: Option<f64>,
    freq_onset_hz: f64,
}

/// `shared/spec/calspan-model.md`, "What reproduces what", configurations 1–8.
const TABLE7: [Table7Column; 8] = [
    Table7Column {
        range_mph: (10.72, 16.90),
        onset_mph: 35.01,
        freq_12_hz: 0.57,
        damping_12: 0.33,
        capsize_tau_20_s: Some((8.57, 0.005)),
        freq_onset_hz: 3.80,
        printed: Printed {
            range_mph: (10.5, 17.0),
            onset_mph: 36.0,
            freq_12_hz: 0.59,
            damping_12: 0.34,
            capsize_tau_20_s: Some(9.0),
            freq_onset_hz: 3.8,
        },
    },
    Table7Column {
        range_mph: (8.74, 10.39),
        onset_mph: 14.05,
        freq_12_hz: 1.24,
        damping_12: 0.03,
        capsize_tau_20_s: Some((3.32, 0.005)),
        freq_onset_hz: 1.54,
        printed: Printed {
            range_mph: (9.0, 10.5),
            onset_mph: 14.5,
            freq_12_hz: 1.24,
            damping_12: 0.03,
            capsize_tau_20_s: Some(3.5),
            freq_onset_hz: 1.6,
        },
    },
    Table7Column {
        range_mph: (11.61, 19.35),
        onset_mph: 44.15,
        freq_12_hz: 0.46,
        damping_12: 0.09,
        capsize_tau_20_s: Some((38.5, 0.05)),
        freq_onset_hz: 4.24,
        printed: Printed {
            range_mph: (11.5, 20.0),
            onset_mph: 46.0,
            freq_12_hz: 0.46,
            damping_12: 0.12,
            capsize_tau_20_s: Some(38.0),
            freq_onset_hz: 4.3,
        },
    },
    Table7Column {
        range_mph: (10.05, 16.66),
        onset_mph: 35.86,
        freq_12_hz: 0.63,
        damping_12: 0.42,
        capsize_tau_20_s: Some((10.7, 0.05)),
        freq_onset_hz: 3.79,
        printed: Printed {
            range_mph: (10.0, 16.5),
            onset_mph: 37.0,
            freq_12_hz: 0.65,
            damping_12: 0.42,
            capsize_tau_20_s: Some(11.0),
            freq_onset_hz: 3.7,
        },
    },
    Table7Column {
        range_mph: (11.33, 17.23),
        onset_mph: 34.11,
        freq_12_hz: 0.53,
        damping_12: 0.19,
        capsize_tau_20_s: Some((7.48, 0.005)),
        freq_onset_hz: 3.79,
        printed: Printed {
            range_mph: (11.0, 17.5),
            onset_mph: 35.0,
            freq_12_hz: 0.54,
            damping_12: 0.22,
            capsize_tau_20_s: Some(7.5),
            freq_onset_hz: 3.8,
        },
    },
    Table7Column {
        range_mph: (14.28, 26.24),
        onset_mph: 45.55,
        freq_12_hz: 0.38,
        damping_12: -0.34,
        capsize_tau_20_s: None,
        freq_onset_hz: 4.11,
        printed: Printed {
            range_mph: (14.0, 26.0),
            onset_mph: 47.0,
            freq_12_hz: 0.37,
            damping_12: -0.16,
            capsize_tau_20_s: None,
            freq_onset_hz: 4.1,
        },
    },
    Table7Column {
        range_mph: (10.88, 16.90),
        onset_mph: 26.36,
        freq_12_hz: 0.52,
        damping_12: 0.35,
        capsize_tau_20_s: Some((8.30, 0.005)),
        freq_onset_hz: 2.53,
        printed: Printed {
            range_mph: (11.0, 17.0),
            onset_mph: 27.0,
            freq_12_hz: 0.54,
            damping_12: 0.38,
            capsize_tau_20_s: Some(9.0),
            freq_onset_hz: 2.5,
        },
    },
    Table7Column {
        range_mph: (10.25, 16.90),
        onset_mph: 54.33,
        freq_12_hz: 0.57,
        damping_12: 0.43,
        capsize_tau_20_s: Some((8.80, 0.005)),
        freq_onset_hz: 5.62,
        printed: Printed {
            range_mph: (10.0, 17.0),
            onset_mph: 57.0,
            freq_12_hz: 0.58,
            damping_12: 0.44,
            capsize_tau_20_s: Some(9.0),
            freq_onset_hz: 5.4,
        },
    },
];

fn close(name: &str, cfg: usize, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "config {cfg} {name}: got {got}, want {want} ± {tol}"
    );
}

/// Every entry is rounded in the spec to the digits shown, so a correct computation lies
/// within half a unit of the last digit (0.005, or 0.05 for 38.5 and 10.7 s) and nothing
/// looser is allowed.
#[test]
fn table7_all_48_entries_reduced_expression() {
    for (k, (bike, want)) in configurations().iter().zip(TABLE7.iter()).enumerate() {
        let cfg = k + 1;
        let m = Model::new(ModelId::CalspanReduced, *bike).unwrap();
        let ix = stability_indices(&m, &IndexSettings::default()).unwrap();
        let r = ix.stable_range.expect("stable range");
        assert!(matches!(r.lo, Limit::Crossing(_)) && matches!(r.hi, Limit::Crossing(_)));
        close(
            "range lo",
            cfg,
            r.lo.speed() / MPH,
            want.range_mph.0,
            0.005 + 1e-9,
        );
        close(
            "range hi",
            cfg,
            r.hi.speed() / MPH,
            want.range_mph.1,
            0.005 + 1e-9,
        );
        let onset = ix.oscillatory_onset.expect("onset");
        close(
            "onset",
            cfg,
            onset.speed / MPH,
            want.onset_mph,
            0.005 + 1e-9,
        );
        close(
            "freq at onset",
            cfg,
            onset.frequency_hz,
            want.freq_onset_hz,
            0.005 + 1e-9,
        );
        let osc = ix.oscillatory_at_eval.expect("oscillatory mode at 12 mph");
        close(
            "freq 12",
            cfg,
            osc.natural_frequency_hz,
            want.freq_12_hz,
            0.005 + 1e-9,
        );
        close(
            "damping 12",
            cfg,
            osc.damping_ratio,
            want.damping_12,
            0.005 + 1e-9,
        );
        match (ix.capsize_time_constant, want.capsize_tau_20_s) {
            (Some(got), Some((w, tol))) => close("capsize tau", cfg, got, w, tol + 1e-9),
            (None, None) => {}
            (g, w) => panic!("config {cfg} capsize tau: got {g:?}, want {w:?}"),
        }
    }
}

/// The report's printed Table 7, against the same computation. The printed values are not
/// this reading rounded: the report's own computation differs from the reconstruction by
/// up to a few per cent, systematically in places (every printed onset is 2–5 % above it).
/// The spec documents those distances (its "What reproduces what" table), so each column's
/// tolerance is the largest distance the spec shows between its reconstruction and the
/// print in that column, rounded up; the computation may not stray from the print further
/// than the spec's own reading does:
///
/// * range ends: 0.7 mph (largest: configuration 3's upper limit, 19.35 against 20);
/// * onset speed: 5 % (configuration 8, 54.33 against 57: 4.7 %);
/// * frequency at 12 mph: 0.025 Hz (0.02 in configurations 1, 4 and 7);
/// * damping at 12 mph: 0.035 (0.03 in configurations 3, 5 and 7), except configuration 6,
///   where the spec's −0.34 stands against a printed −0.16 (the report's largest
///   disagreement with this reading): there only the sign (unstable, below the range) is
///   asserted;
/// * capsize time constant at 20 mph: 8 % (configuration 7, 8.30 against 9: 7.8 %), and
///   "---" exactly where no real root is positive;
/// * frequency at the onset: 5 % (configuration 8, 5.62 against 5.4: 4.1 %).
#[test]
fn table7_as_printed_within_the_specs_documented_distances() {
    for (k, (bike, col)) in configurations().iter().zip(TABLE7.iter()).enumerate() {
        let cfg = k + 1;
        let p = &col.printed;
        let m = Model::new(ModelId::CalspanReduced, *bike).unwrap();
        let ix = stability_indices(&m, &IndexSettings::default()).unwrap();
        let r = ix.stable_range.expect("stable range");
        close(
            "printed range lo",
            cfg,
            r.lo.speed() / MPH,
            p.range_mph.0,
            0.7,
        );
        close(
            "printed range hi",
            cfg,
            r.hi.speed() / MPH,
            p.range_mph.1,
            0.7,
        );
        let onset = ix.oscillatory_onset.expect("onset");
        close(
            "printed onset",
            cfg,
            onset.speed / MPH,
            p.onset_mph,
            0.05 * p.onset_mph,
        );
        close(
            "printed freq at onset",
            cfg,
            onset.frequency_hz,
            p.freq_onset_hz,
            0.05 * p.freq_onset_hz,
        );
        let osc = ix.oscillatory_at_eval.expect("oscillatory mode at 12 mph");
        close(
            "printed freq 12",
            cfg,
            osc.natural_frequency_hz,
            p.freq_12_hz,
            0.025,
        );
        if cfg == 6 {
            assert!(osc.damping_ratio < 0.0 && p.damping_12 < 0.0);
        } else {
            close(
                "printed damping 12",
                cfg,
                osc.damping_ratio,
                p.damping_12,
                0.035,
            );
        }
        match (ix.capsize_time_constant, p.capsize_tau_20_s) {
            (Some(got), Some(w)) => close("printed capsize tau", cfg, got, w, 0.08 * w),
            (None, None) => {}
            (g, w) => panic!("config {cfg} printed capsize tau: got {g:?}, printed {w:?}"),
        }
        // The reconstruction itself lies within the same distances of the print (the
        // tolerances are the spec's own, not chosen to fit the computation).
        close("spec lo", cfg, col.range_mph.0, p.range_mph.0, 0.7);
        close("spec hi", cfg, col.range_mph.1, p.range_mph.1, 0.7);
        close(
            "spec onset",
            cfg,
            col.onset_mph,
            p.onset_mph,
            0.05 * p.onset_mph,
        );
    }
}

#[test]
fn table5_vg_of_the_suburban() {
    // Spec: 6.66 mph (report prints 6.7). Two decimals, so ± 0.005.
    let vg = crate::indices::vg_speed(&baseline()).unwrap() / MPH;
    assert!((vg - 6.66).abs() <= 0.005, "{vg}");
}

#[test]
fn full_model_baseline_as_in_the_spec() {
    // Spec: stable range 10.90–17.02 mph, capsize τ at 20 mph 10.1 s, 12-mph mode 0.65 Hz
    // with damping 0.17, first oscillatory onset 63.4 mph at 5.33 Hz. Tolerances are half a
    // unit in the last digit given.
    let m = Model::new(ModelId::CalspanFull, baseline()).unwrap();
    let ix = stability_indices(&m, &IndexSettings::default()).unwrap();
    let r = ix.stable_range.unwrap();
    close("lo", 1, r.lo.speed() / MPH, 10.90, 0.005);
    close("hi", 1, r.hi.speed() / MPH, 17.02, 0.005);
    close("tau", 1, ix.capsize_time_constant.unwrap(), 10.1, 0.05);
    let osc = ix.oscillatory_at_eval.unwrap();
    close("freq", 1, osc.natural_frequency_hz, 0.65, 0.005);
    close("damping", 1, osc.damping_ratio, 0.17, 0.005);
    let onset = ix.oscillatory_onset.unwrap();
    close("onset", 1, onset.speed / MPH, 63.4, 0.05);
    close("onset freq", 1, onset.frequency_hz, 5.33, 0.005);
}

#[test]
fn steady_state_steer_per_torque_at_10_mph() {
    // Spec: δ/T at 10 mph is −0.0176 rad/(lb·in) exact and −0.0167 closed form (three
    // significant digits, so ± 0.00005).
    let g = steady_state_gains(&baseline(), 10.0 * MPH).unwrap();
    let per_lb_in = LBF * IN;
    let exact = g.delta_per_torque.exact.unwrap() * per_lb_in;
    let reduced = g.delta_per_torque.reduced.unwrap() * per_lb_in;
    assert!((exact + 0.0176).abs() <= 0.00005, "{exact}");
    assert!((reduced + 0.0167).abs() <= 0.00005, "{reduced}");
}

#[test]
fn yaw_rate_per_torque_misses_the_reports_tentative_range() {
    // Spec: at 10 mph |r/T| ≈ 45 deg/s per ft·lb closed form and ≈ 50 exact, far above the
    // report's tentative 0.5–1.0. Checked to ± 1 deg/s per ft·lb (the spec's rounding).
    let g = steady_state_gains(&baseline(), 10.0 * MPH).unwrap();
    let per_ft_lb = (180.0 / std::f64::consts::PI) * LBF * 12.0 * IN;
    let exact = g.yaw_rate_per_torque.exact.unwrap().abs() * per_ft_lb;
    let reduced = g.yaw_rate_per_torque.reduced.unwrap().abs() * per_ft_lb;
    assert!((exact - 50.0).abs() <= 1.0, "{exact}");
    assert!((reduced - 45.0).abs() <= 1.0, "{reduced}");
}

#[test]
fn minimum_free_control_speed_torque_closed_form() {
    // Spec: V_Φ = 1.34 mph for the baseline.
    let v = crate::gains::torque_free_control_speed_closed_form(&baseline()).unwrap() / MPH;
    assert!((v - 1.34).abs() <= 0.005, "{v}");
}

#[test]
fn table1_d_delta_is_the_position_control_determinants_s1_term() {
    // The README's reading of Table 1's D_δ: under the report's neutral-steer
    // simplification (a C_αF = b C_αR) the s¹ coefficient of the position-control
    // determinant (the steer-row, steer-column cofactor of M(s), whose rows carry one
    // factor V) is M V [h (C_αF + C_αR)(g I_z − i_T V²/R) + M h g (a² C_αF + b² C_αR)]
    // apart from a dropped −V³ i_T² (C_αF + C_αR)/R² term. Checked to 1e-10 of D_δ: the
    // two sides are the same sum of products in different order (rounding ~1e-15), with
    // cancellation between terms of about 10⁴ times the result at most.
    use crate::calspan::{equations_of_motion, CalspanBicycle};
    use crate::transfer::table1_numerator;
    let mut b = CalspanBicycle::TABLE6;
    b.rear_cornering_stiffness = b.a() * b.front_cornering_stiffness / b.cg_ahead_of_rear_axle;
    let (m, h, g, i_z, r) = (
        b.total_mass,
        b.cg_height,
        b.gravity,
        b.yaw_inertia,
        b.wheel_radius,
    );
    let (c_f, c_r) = (b.front_cornering_stiffness, b.rear_cornering_stiffness);
    let i_t = b.total_spin_inertia();
    let a2b2 = b.a().powi(2) * c_f + b.cg_ahead_of_rear_axle.powi(2) * c_r;
    for mph in [2.0, 8.0, 15.0, 30.0] {
        let v = mph * MPH;
        let exact = equations_of_motion(&b, v).cofactor(3, 3).coeff(1) / v;
        let d_delta = table1_numerator(&b, v).coeff(1);
        let dropped = -v.powi(3) * i_t * i_t * (c_f + c_r) / (r * r);
        assert!(
            (exact - (d_delta + dropped)).abs() <= 1e-10 * d_delta.abs(),
            "{mph} mph: exact {exact}, D_δ {d_delta} + dropped {dropped}"
        );
        // The printed form, g (a² C_αF + b² C_αR) in place of M h g (…), is not it: off
        // by far more than the dropped term (it lacks a mass × length).
        let printed = m * v * (h * (c_f + c_r) * (g * i_z - i_t * v * v / r) + g * a2b2);
        assert!((printed - exact).abs() > 0.1 * exact.abs(), "{mph} mph");
    }
}

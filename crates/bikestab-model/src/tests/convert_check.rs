//! The same bicycle in both models: benchmark → Calspan conversion and the stiff-tyre limit.

use crate::calspan::CalspanBicycle;
use crate::model::{Model, ModelId};
use crate::whipple::{to_calspan, WhippleBicycle};

fn no_products() -> WhippleBicycle {
    WhippleBicycle {
        i_bxz: 0.0,
        i_hxz: 0.0,
        ..WhippleBicycle::BENCHMARK
    }
}

fn stiff(b: &WhippleBicycle, c: f64) -> CalspanBicycle {
    to_calspan(b, Some(-c), Some(-c)).bike
}

fn sorted_slow(m: &Model, v: f64) -> Vec<num_complex::Complex64> {
    let mut r: Vec<_> = m.roots(v).unwrap().as_slice().to_vec();
    r.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    r.truncate(4);
    r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    r
}

fn close(got: &[num_complex::Complex64], want: &[(f64, f64)], tol: f64) {
    for &(re, im) in want {
        let w = num_complex::Complex64::new(re, im);
        let best = super::distance_to_nearest(got, w);
        assert!(best <= tol, "{w} not in {got:?}");
    }
}

#[test]
fn stiff_tyre_limit_approaches_the_whipple_model() {
    // The spec's independent check of the matrix's signs: with products of inertia zero and
    // C_α → −∞, the full Calspan model's four slow roots at 1 m/s are −7.13, −3.12,
    // 3.50 ± 0.97i against Whipple's −7.17, −3.12, 3.38 ± 0.94i (two decimals: ± 0.005).
    let wb = no_products();
    let w = Model::whipple(wb).unwrap();
    close(
        &sorted_slow(&w, 1.0),
        &[(-7.17, 0.0), (-3.12, 0.0), (3.38, 0.94), (3.38, -0.94)],
        0.005 * 2f64.sqrt(),
    );
    let m = Model::new(ModelId::CalspanFull, stiff(&wb, 1e8)).unwrap();
    close(
        &sorted_slow(&m, 1.0),
        &[(-7.13, 0.0), (-3.12, 0.0), (3.50, 0.97), (3.50, -0.97)],
        0.005 * 2f64.sqrt(),
    );
    // Stiffer tyres converge: 1e6 and 1e8 N/rad agree to 1e-3 1/s.
    let m6 = Model::new(ModelId::CalspanFull, stiff(&wb, 1e6)).unwrap();
    for (a, b) in sorted_slow(&m6, 1.0)
        .iter()
        .zip(sorted_slow(&m, 1.0).iter())
    {
        assert!((a - b).norm() < 1e-3);
    }
    // The capsize root crosses zero near 6.0 m/s in both (spec).
    let settings = crate::indices::IndexSettings {
        max_speed: 12.0,
        ..Default::default()
    };
    let cw = crate::indices::stability_indices(&w, &settings)
        .unwrap()
        .capsize_speed
        .unwrap();
    let cc = crate::indices::stability_indices(&m, &settings)
        .unwrap()
        .capsize_speed
        .unwrap();
    assert!(
        (cw - 6.0).abs() < 0.1 && (cc - 6.0).abs() < 0.1,
        "{cw} {cc}"
    );
}

#[test]
fn conversion_reports_what_it_loses() {
    let c = to_calspan(&WhippleBicycle::BENCHMARK, None, None);
    let text: Vec<String> = c.losses.iter().map(|l| l.to_string()).collect();
    assert!(
        text.iter().any(|t| t.contains("r_R = 0.3 m, r_F = 0.35 m")),
        "{text:?}"
    );
    assert!(text.iter().any(|t| t.contains("products of inertia")));
    assert!(text.iter().any(|t| t.contains("default C")));
    // Geometry: t = c cos λ, h = −z_T, b = x_T, R = r_F, and spin inertias keep i/R.
    let b = c.bike;
    let wb = WhippleBicycle::BENCHMARK;
    assert!((b.trail - 0.08 * (std::f64::consts::PI / 10.0).cos()).abs() < 1e-15);
    assert!((b.rear_spin_inertia / b.wheel_radius - wb.i_ryy / wb.r_r).abs() < 1e-15);
    assert!((b.total_mass - 94.0).abs() < 1e-12);
    b.validate().unwrap();
}

#[test]
fn capsize_speeds_across_the_models() {
    // Findings documented in the README, kept true by this test:
    // (1) with neutral-steer tyres (C_α proportional to the static wheel load, so that
    //     a C_αF = b C_αR) the full Calspan model's capsize speed *is* the Whipple model's,
    //     at any tyre stiffness: agreement to rounding (1e-11 relative);
    // (2) with other tyres it approaches it as 1/C;
    // (3) the reduced expression's inversion speed V_i (G_Δ = 0) is the Whipple capsize
    //     speed without the rear wheel's spin inertia: G_Δ keeps only i_F.
    let settings = crate::indices::IndexSettings {
        max_speed: 12.0,
        ..Default::default()
    };
    let capsize = |m: &Model| {
        crate::indices::stability_indices(m, &settings)
            .unwrap()
            .capsize_speed
            .unwrap()
    };
    let wb = WhippleBicycle::BENCHMARK;
    let vw = capsize(&Model::whipple(wb).unwrap());
    let neutral = to_calspan(&wb, None, None).bike;
    for k in [0.1, 1.0, 10.0] {
        let b = CalspanBicycle {
            front_cornering_stiffness: neutral.front_cornering_stiffness * k,
            rear_cornering_stiffness: neutral.rear_cornering_stiffness * k,
            ..neutral
        };
        let v = capsize(&Model::new(ModelId::CalspanFull, b).unwrap());
        assert!((v - vw).abs() <= 1e-11 * vw, "k = {k}: {v} vs {vw}");
    }
    // Equal front and rear stiffness is not neutral steer: the error falls as 1/C
    // (3.3e-5 m/s at 1e8 N/rad, 3.3e-7 m/s at 1e10 N/rad).
    let e8 = (capsize(&Model::new(ModelId::CalspanFull, stiff(&wb, 1e8)).unwrap()) - vw).abs();
    let e10 = (capsize(&Model::new(ModelId::CalspanFull, stiff(&wb, 1e10)).unwrap()) - vw).abs();
    assert!(e10 < 2e-2 * e8 && e10 <= 1e-7 * vw, "{e8} {e10}");

    let no_rear_spin = WhippleBicycle { i_ryy: 1e-15, ..wb };
    let v0 = capsize(&Model::whipple(no_rear_spin).unwrap());
    let vi = crate::indices::inversion_speed(&to_calspan(&no_rear_spin, None, None).bike).unwrap();
    assert!((v0 - vi).abs() <= 1e-9 * vi, "{v0} vs {vi}");
    // …and with the rear wheel's spin restored the two differ by about 3 %.
    let vi_real = crate::indices::inversion_speed(&neutral).unwrap();
    assert!((vw - vi_real) / vw > 0.02, "{vw} vs {vi_real}");
}

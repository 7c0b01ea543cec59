//! The exact stability boundaries against the grid method they replace, and what only the
//! exact method can find.

use crate::boundaries::{stability_boundaries, CrossingKind, Direction};
use crate::calspan::{CalspanBicycle, CalspanParameter};
use crate::indices::{
    map_cell, map_cell_grid, map_settings, stability_indices, stability_indices_grid, IndexKind,
    IndexSettings, StabilityIndices,
};
use crate::model::{Model, ModelId};
use crate::testdata::{configurations, IN, MPH};
use crate::whipple::WhippleBicycle;

/// Both methods solve every crossing on the same polynomial criterion to adjacent doubles;
/// they differ only in how that criterion is rounded (evaluated per speed from the
/// coefficients in s, or as a polynomial in V), which moves a simple zero by ~1e-14
/// relative. 1e-9 is the agreement bound, with room for the worst-conditioned
/// zero (the full model's onset, certified enclosure ~1e-8 m/s wide at 94 mph).
const AGREE: f64 = 1e-9;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

fn agree(what: &str, a: Option<f64>, b: Option<f64>, tol: f64) {
    match (a, b) {
        (Some(a), Some(b)) => assert!(rel(a, b) <= tol, "{what}: exact {a} vs grid {b}"),
        (None, None) => {}
        _ => panic!("{what}: exact {a:?} vs grid {b:?}"),
    }
}

fn compare(model: &Model, settings: &IndexSettings) -> (StabilityIndices, StabilityIndices) {
    let e = stability_indices(model, settings).unwrap();
    let g = stability_indices_grid(model, settings).unwrap();
    let name = model.id().name();
    assert_eq!(
        e.stable_speed_windows.len(),
        g.stable_speed_windows.len(),
        "{name}: windows {:?} vs {:?}",
        e.stable_speed_windows,
        g.stable_speed_windows
    );
    for (a, b) in e.stable_speed_windows.iter().zip(&g.stable_speed_windows) {
        agree("window low", Some(a.lo.speed()), Some(b.lo.speed()), AGREE);
        agree("window high", a.hi, b.hi, AGREE);
    }
    assert_eq!(e.stable_intervals.len(), g.stable_intervals.len());
    // The maps' fast path gives the same windows, bit for bit.
    assert_eq!(
        crate::boundaries::stable_windows(model, settings.min_speed, settings.max_speed).unwrap(),
        e.stable_speed_windows
    );
    agree("weave", e.weave_speed, g.weave_speed, AGREE);
    agree("capsize", e.capsize_speed, g.capsize_speed, AGREE);
    assert_eq!(e.capsize_crossing_mode, g.capsize_crossing_mode, "{name}");
    let onset = |i: &StabilityIndices| i.oscillatory_onset.map(|o| o.speed);
    agree("onset", onset(&e), onset(&g), AGREE);
    // The onset frequency: the grid method reads it from the roots at its crossing speed,
    // the exact method from the roots at its own; the two speeds agree to AGREE, and the
    // frequency moves with speed at a rate of order one, so the same bound.
    let f = |i: &StabilityIndices| i.oscillatory_onset.map(|o| o.frequency_hz);
    agree("onset frequency", f(&e), f(&g), AGREE);
    assert_eq!(
        e.oscillatory_onset.map(|o| o.mode),
        g.oscillatory_onset.map(|o| o.mode)
    );
    // Both bifurcations are Newton solutions of the same system to its rounding floor.
    let bif = |i: &StabilityIndices| i.oscillatory_bifurcation.map(|b| b.speed);
    agree("bifurcation", bif(&e), bif(&g), AGREE);
    // The same residual-checked solve of the same polynomial, reached from different warm
    // starts (the exact method reads the evaluation speeds off its one tracked pass): simple
    // roots agree to rounding, 1e-12 relative.
    let (a, b) = (
        e.oscillatory_at_eval.unwrap(),
        g.oscillatory_at_eval.unwrap(),
    );
    assert_eq!(a.mode, b.mode);
    assert!(
        (a.root - b.root).norm() <= 1e-12 * b.root.norm(),
        "{a:?} {b:?}"
    );
    agree(
        "frequency",
        Some(a.natural_frequency_hz),
        Some(b.natural_frequency_hz),
        1e-12,
    );
    agree(
        "damping",
        Some(a.damping_ratio),
        Some(b.damping_ratio),
        1e-12,
    );
    agree(
        "capsize tau",
        e.capsize_time_constant,
        g.capsize_time_constant,
        1e-12,
    );
    assert_eq!(e.inversion_speed, g.inversion_speed);
    assert_eq!(e.vg_speed, g.vg_speed);
    // Free-control speeds: the grid method bisects a sign change to the settings'
    // tolerance (1e-7 mph), so that is the bound against it.
    if let (Some(a), Some(b)) = (e.free_control, g.free_control) {
        let tol = |x: Option<f64>| x.map(|v| settings.tolerance / v).unwrap_or(0.0);
        agree(
            "torque free",
            a.torque_exact,
            b.torque_exact,
            tol(b.torque_exact),
        );
        agree("lean free", a.lean_exact, b.lean_exact, tol(b.lean_exact));
        assert_eq!(a.torque_closed_form, b.torque_closed_form);
        assert_eq!(a.lean_table3, b.lean_table3);
    }
    (e, g)
}

#[test]
fn exact_and_grid_methods_agree_on_every_preset_and_the_benchmark() {
    let settings = IndexSettings::default();
    // The eight configurations, and the benchmark bicycle converted to Calspan parameters
    // (default cornering stiffnesses), in both Calspan models.
    let converted = crate::whipple::to_calspan(&WhippleBicycle::BENCHMARK, None, None);
    let calspan_bikes = configurations().into_iter().chain([converted.bike]);
    for bike in calspan_bikes {
        for id in ModelId::CALSPAN {
            compare(&Model::new(id, bike).unwrap(), &settings);
        }
    }
    let (e, _) = compare(
        &Model::whipple(WhippleBicycle::BENCHMARK).unwrap(),
        &IndexSettings {
            max_speed: 10.0,
            ..IndexSettings::default()
        },
    );
    // The exact method enumerates the crossings: for the benchmark up to 10 m/s, the weave
    // pair becoming stable and then the capsize root becoming unstable (Meijaard et al.'s
    // v_w and v_c), and nothing else.
    let kinds: Vec<_> = e
        .crossings
        .iter()
        .map(|c| (c.crossing.kind, c.crossing.direction))
        .collect();
    assert_eq!(
        kinds,
        [
            (CrossingKind::ComplexPair, Direction::ToStable),
            (CrossingKind::RealRoot, Direction::ToUnstable)
        ]
    );
}

#[test]
fn map_cells_agree_with_the_grid_method() {
    // A coarse sweep of the benchmark map's axes: wherever the grid sees the window, the
    // widths agree to AGREE.
    let settings = map_settings(60.0 * MPH);
    let base = CalspanBicycle::TABLE6;
    for k in 0..6 {
        for j in 0..4 {
            let x = (CalspanParameter::Trail, IN * (0.5 + 0.9 * k as f64));
            let y = (
                CalspanParameter::HeadAngle,
                (62.0 + 5.0 * j as f64).to_radians(),
            );
            for kind in [IndexKind::StableRangeWidth, IndexKind::StableRangeLow] {
                let id = ModelId::CalspanReduced;
                let e = map_cell(&base, id, x, y, kind, &settings);
                let g = map_cell_grid(&base, id, x, y, kind, &settings);
                match (e, g) {
                    (Some(a), Some(b)) if b > 0.0 => {
                        assert!(rel(a, b) <= AGREE, "{k},{j} {kind:?}: {a} vs {b}")
                    }
                    (a, b) => assert_eq!(a, b, "{k},{j} {kind:?}"),
                }
            }
        }
    }
}

#[test]
fn a_window_narrower_than_the_grid_is_found() {
    // Table 6 with its trail reduced to 0.865 in: under the reduced model the only stable
    // window is a few thousandths of a mph wide, below the grid's 0.05 mph step.
    let mut bike = CalspanBicycle::TABLE6;
    bike.trail = 0.865 * IN;
    let model = Model::new(ModelId::CalspanReduced, bike).unwrap();
    let settings = IndexSettings::default();
    let grid = stability_indices_grid(&model, &settings).unwrap();
    assert!(grid.stable_range.is_none(), "the grid now sees it");
    let exact = stability_indices(&model, &settings).unwrap();
    assert_eq!(exact.stable_speed_windows.len(), 1);
    let w = exact.stable_speed_windows[0];
    let (lo, hi) = (w.lo.speed(), w.hi.unwrap());
    assert!(hi - lo < settings.grid_step, "{} mph wide", (hi - lo) / MPH);
    assert!(hi > lo);
    // It is real: stable inside, unstable just outside (1e-6 of the speed is far beyond
    // the crossings' rounding and far inside the window's width).
    let max_re = |v: f64| model.roots(v).unwrap().max_real();
    assert!(max_re(0.5 * (lo + hi)) < 0.0);
    assert!(max_re(lo * (1.0 - 1e-6)) > 0.0);
    assert!(max_re(hi * (1.0 + 1e-6)) > 0.0);
    // The report's stable range is that window.
    let r = exact.stable_range.unwrap();
    assert_eq!((r.lo.speed(), r.hi.speed()), (lo, hi));
    // Its ends are a pair becoming stable and the capsize root becoming unstable.
    let b = stability_boundaries(&model, settings.min_speed, settings.max_speed).unwrap();
    let at = |v: f64| b.crossings.iter().find(|c| c.speed == v).unwrap();
    assert_eq!(at(lo).kind, CrossingKind::ComplexPair);
    assert_eq!(at(lo).direction, Direction::ToStable);
    assert_eq!(at(hi).kind, CrossingKind::RealRoot);
    assert_eq!(at(hi).direction, Direction::ToUnstable);
}

#[test]
fn every_window_is_reported_in_order_with_an_open_top() {
    // Whipple benchmark searched to 5 m/s: stable from the weave speed to the top of the
    // range, so the window is open there (hi = None) and the interval ends at the bound.
    let model = Model::whipple(WhippleBicycle::BENCHMARK).unwrap();
    let settings = IndexSettings {
        max_speed: 5.0,
        ..IndexSettings::default()
    };
    let ix = stability_indices(&model, &settings).unwrap();
    assert_eq!(ix.stable_speed_windows.len(), 1);
    assert_eq!(ix.stable_speed_windows[0].hi, None);
    assert_eq!(
        ix.stable_intervals[0].hi,
        crate::indices::Limit::SearchBound(5.0)
    );
    // Segments cover the range with no gap and alternate only at crossings.
    let b = stability_boundaries(&model, settings.min_speed, 5.0).unwrap();
    assert_eq!(b.segments.first().unwrap().lo, settings.min_speed);
    assert_eq!(b.segments.last().unwrap().hi, 5.0);
    for w in b.segments.windows(2) {
        assert_eq!(w[0].hi, w[1].lo);
    }
}

#[test]
fn a_hurwitz_zero_with_no_root_on_the_axis_is_rejected() {
    // Configuration 2 (trail 1 in), reduced model: Δ₅ vanishes near 0.75 m/s because two
    // real roots are ±3.27 there (Orlando: Δ_{n−1} ∝ Π(λ_i + λ_j)), not because a pair
    // crosses. The zero is kept as a non-crossing, and stability does not change across it.
    let bike = configurations()[1];
    let model = Model::new(ModelId::CalspanReduced, bike).unwrap();
    let b = stability_boundaries(&model, 0.1 * MPH, 100.0 * MPH).unwrap();
    assert_eq!(b.non_crossings.len(), 1, "{:?}", b.non_crossings);
    let n = b.non_crossings[0];
    assert!((n.speed - 0.7547).abs() < 1e-3, "{}", n.speed);
    let (p, q) = n.roots;
    assert!(p.im == 0.0 && q.im == 0.0);
    // The two roots sum to zero to rounding (1e-12 of their size).
    assert!((p + q).norm() <= 1e-12 * (p.norm() + q.norm()), "{p} {q}");
    assert!(b.crossings.iter().all(|c| c.speed != n.speed));
    let k = b.segments.iter().position(|s| s.hi == n.speed).unwrap();
    assert_eq!(
        b.segments[k].unstable_roots,
        b.segments[k + 1].unstable_roots
    );
}

//! Tests against the report's tables (as reconstructed in `shared/spec/calspan-model.md`)
//! and against invariants that any correct implementation satisfies.
mod convert_check;
mod defects;
mod exact;
mod invariants;
mod reference;
mod responses;
mod robustness;
mod whipple;

/// Distance from `z` to the nearest member of `set` (∞ for an empty set).
pub(crate) fn distance_to_nearest(
    set: &[num_complex::Complex64],
    z: num_complex::Complex64,
) -> f64 {
    set.iter()
        .map(|w| (w - z).norm())
        .fold(f64::INFINITY, f64::min)
}

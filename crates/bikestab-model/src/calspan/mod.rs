//! The Calspan 4-degree-of-freedom model (Rice, Calspan report ZN-5921-V-2, 1976), as
//! reconciled in `shared/spec/calspan-model.md`.
//!
//! Unknowns `x = (β, r, φ, δ)`: sideslip, yaw rate, roll, steer; SAE axes (x forward,
//! y right, z down). Cornering stiffnesses are negative (SAE practice, Appendix A).
//!
//! **The one sign reconciliation.** In every printed formula of the report the symbol A
//! stands for −(Z_F t + M_F g f). Here `A` always means the physical, positive
//! `A = Z_F t + M_F g f = (M g b / l) t + W_F f` ([`CalspanBicycle::a_fork`]), and the
//! formulas are written with that substitution made.

mod full;
mod params;
mod reduced;

pub use full::equations_of_motion;
pub use params::{
    compact, interval, short, CalspanBicycle, CalspanParameter, ParameterDimension, ParameterError,
    PlausibleRange, RiderLean, CALSPAN_PLAUSIBLE, STANDARD_GRAVITY,
};
pub use reduced::{reduced_coefficients, ReducedCoefficients};

use crate::poly::Poly;

/// Which form of the Calspan characteristic expression to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CalspanForm {
    /// The report's reduced sixth-order expression Δ_T(s) of section 2.2 (the coefficients
    /// A_Δ … G_Δ). This is what the report's Tables 5 and 7 were computed from.
    Reduced,
    /// The exact determinant of the 4×4 polynomial matrix of the equations of motion
    /// (Figure 2 with the section 2.1 terms).
    Full,
}

/// The characteristic polynomial of the chosen form at forward speed `v` (m/s, > 0).
///
/// For [`CalspanForm::Full`] this is `det M(s)`, of degree 6, whose leading coefficient is
/// about `M I_x I_z I_3 V⁴`; for [`CalspanForm::Reduced`] it is Δ_T(s), leading
/// coefficient `M I_x I_z I_3 V²`. Only the roots matter for stability, not this scale.
pub fn characteristic(bike: &CalspanBicycle, form: CalspanForm, v: f64) -> Poly {
    match form {
        CalspanForm::Reduced => reduced_coefficients(bike, v).poly(),
        CalspanForm::Full => equations_of_motion(bike, v).det(),
    }
}

//! Exact stability boundaries: every speed in a range where a root crosses the imaginary
//! axis, from the characteristic coefficients as polynomials in the speed V — no grid.
//!
//! # Method
//!
//! 1. **Coefficients in V.** For each model the coefficients `a_k` of the characteristic
//!    polynomial `Σ a_k s^k` are built as exact polynomials in V ([`SpeedCharacteristic`]):
//!    the reduced expression's A_Δ … G_Δ term by term (section 2.2), the full model's
//!    `det M(s)` by Laplace expansion of the 4×4 matrix whose entries are polynomials in s
//!    with coefficients polynomial in V (the rows the tyre forces divide by V are written
//!    "× V", Figure 2), and the Whipple quartic `det(M s² + V C1 s + g K0 + V² K2)`.
//!    Arithmetic is on [`SpeedPoly`], whose coefficients carry rigorous rounding radii.
//! 2. **Criteria.** A real root crosses zero where the constant coefficient `a_0(V)`
//!    vanishes; a complex pair crosses the imaginary axis where the Hurwitz determinant
//!    `Δ_{n−1}(V)` vanishes (Orlando's formula: `Δ_{n−1} = ± a_n^{n−1} Π_{i<j}(λ_i + λ_j)`).
//!    Both are polynomials in V, formed exactly; so is the leading coefficient `a_n(V)`,
//!    whose zeros (a root escaping to infinity) are refused with
//!    [`BoundaryError::LeadingCoefficientVanishes`].
//! 3. **Isolation.** All real roots of both criteria in the range are isolated with
//!    certainty ([`SpeedPoly::isolate_roots`]: Descartes' rule in the Bernstein basis with
//!    rounding radii) and refined to adjacent doubles.
//! 4. **Classification.** At each zero of `Δ_{n−1}` the roots are solved: the zero is an
//!    imaginary-axis crossing when the two roots whose sum vanishes are a conjugate pair,
//!    and is recorded as a [`NonCrossing`] otherwise (two real roots ±r, or two pairs
//!    mirrored in the imaginary axis). Between consecutive zeros no root can reach the
//!    axis, so the number of roots with Re λ ≥ 0 is constant on each [`Segment`]; it is
//!    counted at the segment's midpoint by the Routh array of the coefficients in ball
//!    arithmetic (certified: every first-column entry certainly non-zero), or by a root
//!    solve where that cannot be certified. A crossing's direction is the change
//!    of that count, which must be ±1 for a real root, ±2 for a pair and 0 for a
//!    non-crossing; anything else (two crossings at one speed, a tangency) is
//!    [`BoundaryError::Inconsistent`], never a guess. Zeros of the two criteria that fall
//!    within each other's certified enclosures are [`BoundaryError::SimultaneousZeros`].
//! 5. **Windows.** Stable segments, merged across non-crossings, are the stability windows.
//!
//! Cost: building the polynomials and isolating their roots is about the work of a few
//! root solves; the segment counts are a few dozen operations each; then one root solve
//! per zero (to classify it). [`stable_windows`], for maps, skips the classification: for
//! the Table 6 family it costs about seven cold root solves per design in all
//! (`benches/map.rs`), against about a thousand solves for a 0.1 mph grid.

use crate::calspan::{compact, CalspanBicycle};
use crate::indices::Limit;
use crate::model::{AnalysisError, Model, ModelId};
use crate::poly::Poly;
use crate::speed_poly::{det, det_with, Ball, IsolatedRoot, IsolationError, SpeedPoly};
use crate::whipple::BenchmarkMatrices;
use num_complex::Complex64;

/// Which polynomial in V a boundary computation was working on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Criterion {
    /// The constant coefficient `a_0(V)` (a real root at s = 0).
    ConstantCoefficient,
    /// The penultimate Hurwitz determinant `Δ_{n−1}(V)` (a pair at s = ±iω).
    HurwitzDeterminant,
    /// The leading coefficient `a_n(V)` (a root at infinity).
    LeadingCoefficient,
    /// The numerator of the steady roll response to steer torque (the cofactor of the
    /// steer row and roll column of M(0)).
    TorqueRollNumerator,
    /// The numerator of the steady roll response to rider lean (the cofactor of the roll
    /// row and column of M(0)).
    LeanRollNumerator,
}

impl Criterion {
    /// What it is, in words.
    pub fn describe(self) -> &'static str {
        match self {
            Criterion::ConstantCoefficient => "the characteristic constant coefficient a_0(V)",
            Criterion::HurwitzDeterminant => "the Hurwitz determinant Δ_{n−1}(V)",
            Criterion::LeadingCoefficient => "the characteristic leading coefficient a_n(V)",
            Criterion::TorqueRollNumerator => {
                "the numerator of the steady roll response to steer torque"
            }
            Criterion::LeanRollNumerator => {
                "the numerator of the steady roll response to rider lean"
            }
        }
    }
}

/// Why exact boundaries could not be given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BoundaryError {
    /// The roots of a criterion could not be isolated with certainty.
    #[error("{}: {source}", .criterion.describe())]
    Isolation {
        /// Which polynomial.
        criterion: Criterion,
        /// Why.
        source: IsolationError,
    },
    /// The characteristic polynomial loses degree at this speed: a root passes through
    /// infinity, where stability can change without an imaginary-axis crossing.
    #[error("the characteristic leading coefficient vanishes at {} m/s (a root passes through infinity); exact boundaries are not defined across it", compact(*speed))]
    LeadingCoefficientVanishes {
        /// Speed (m/s).
        speed: f64,
    },
    /// The constant coefficient vanishes identically (for example a vertical steer axis in
    /// the Calspan models, where every term of G_Δ carries sin σ): a root sits at s = 0 at
    /// every speed, so no speed is asymptotically stable and there is no boundary to find.
    #[error("the characteristic constant coefficient is identically zero: a root is at s = 0 at every speed, so no speed is asymptotically stable")]
    ZeroRootAtEverySpeed,
    /// Zeros of the two criteria coincide within their certified enclosures: a real root
    /// and a pair (or two events) at one speed.
    #[error("two stability events coincide at {} m/s (zeros of a_0 and Δ_(n−1) within rounding of each other)", compact(*speed))]
    SimultaneousZeros {
        /// Speed (m/s).
        speed: f64,
    },
    /// The number of unstable roots changes across a zero by an amount its classification
    /// does not allow (a tangency, or two crossings at one speed).
    #[error("at {} m/s the number of unstable roots changes by {found}, but a {what} allows {allowed}", compact(*speed))]
    Inconsistent {
        /// Speed (m/s).
        speed: f64,
        /// What the zero was classified as.
        what: &'static str,
        /// The change it allows (its magnitude).
        allowed: &'static str,
        /// The change found.
        found: i64,
    },
    /// A bisection was given a bracket whose ends do not differ.
    #[error("no change to bisect between {} and {} m/s: both ends give the same answer", compact(*lo), compact(*hi))]
    NoChangeInBracket {
        /// Lower end (m/s).
        lo: f64,
        /// Upper end (m/s).
        hi: f64,
    },
    /// An iteration for a quantity did not converge inside the bracket where it must lie.
    #[error(
        "{what}: the iteration did not converge to a verified solution between {} and {} m/s", compact(*lo), compact(*hi)
    )]
    NoConvergence {
        /// The quantity.
        what: &'static str,
        /// Lower end of the bracket (m/s).
        lo: f64,
        /// Upper end (m/s).
        hi: f64,
    },
    /// A quantity that must be finite is not.
    #[error("{what} is not finite at {} m/s", compact(*speed))]
    NonFinite {
        /// The quantity.
        what: &'static str,
        /// Speed (m/s).
        speed: f64,
    },
}

/// The characteristic coefficients of a model as polynomials in V: `a_k(V)` multiplies
/// `s^k`.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedCharacteristic {
    model: ModelId,
    a: Vec<SpeedPoly>,
}

impl SpeedCharacteristic {
    /// Builds the coefficients for a model.
    pub fn new(model: &Model) -> Result<SpeedCharacteristic, AnalysisError> {
        let a = match (model.calspan_bicycle(), model.whipple_bicycle()) {
            (Some(b), _) if model.id() == ModelId::CalspanReduced => reduced_in_speed(b),
            (Some(b), _) => full_in_speed(b)?,
            (None, Some((b, m))) => whipple_in_speed(m, b.g),
            (None, None) => {
                return Err(AnalysisError::Unsupported(
                    "no parameters for the model".into(),
                ))
            }
        };
        Ok(SpeedCharacteristic {
            model: model.id(),
            a,
        })
    }

    /// The model.
    pub fn model(&self) -> ModelId {
        self.model
    }

    /// Degree in s.
    pub fn degree(&self) -> usize {
        self.a.len() - 1
    }

    /// `a_k(V)`, the coefficient of `s^k`.
    pub fn coefficient(&self, k: usize) -> SpeedPoly {
        self.a.get(k).copied().unwrap_or_default()
    }

    /// The characteristic polynomial in s at speed `v`, evaluated from the polynomials in
    /// V (equal to [`Model::characteristic`] up to rounding).
    pub fn at(&self, v: f64) -> Poly {
        let c: Vec<f64> = self.a.iter().map(|p| p.eval(v)).collect();
        Poly::from_ascending(&c).unwrap_or_default()
    }

    /// The penultimate Hurwitz determinant `Δ_{n−1}(V)`, formed exactly from the
    /// coefficients (Hurwitz matrix `H_ij = c_{2j−i}` with `c_k = a_{n−k}`, 1-based).
    pub fn hurwitz(&self) -> Result<SpeedPoly, BoundaryError> {
        let n = self.degree();
        let m = n - 1;
        let c = |k: i64| -> Option<SpeedPoly> {
            (0..=n as i64)
                .contains(&k)
                .then(|| self.a[n - k as usize])
                .filter(|p| p.degree().is_some())
        };
        let h: Vec<Vec<Option<SpeedPoly>>> = (1..=m as i64)
            .map(|i| (1..=m as i64).map(|j| c(2 * j - i)).collect())
            .collect();
        det(&h).map_err(|source| BoundaryError::Isolation {
            criterion: Criterion::HurwitzDeterminant,
            source,
        })
    }
}

fn b(x: f64) -> Ball {
    Ball::exact(x)
}

fn vp(terms: &[(usize, Ball)]) -> SpeedPoly {
    SpeedPoly::from_terms(terms)
}

/// Derived Calspan quantities as balls (parameters exact; sin, cos within 2 ulps).
struct Derived {
    a: Ball,
    big_a: Ball,
    i_0: Ball,
    sin: Ball,
    cos: Ball,
    if_r: Ball,
    it_r: Ball,
}

fn derived(bike: &CalspanBicycle) -> Derived {
    let (sin, cos) = bike.steer_axis_tilt.sin_cos();
    let (l, bb, m, g, h) = (
        b(bike.wheelbase),
        b(bike.cg_ahead_of_rear_axle),
        b(bike.total_mass),
        b(bike.gravity),
        b(bike.cg_height),
    );
    let i_t = b(bike.front_spin_inertia) + b(bike.rear_spin_inertia);
    Derived {
        a: l - bb,
        // A = Z_F t + M_F g f, Z_F = M g b / l
        big_a: m * g * bb / l * b(bike.trail) + b(bike.fork_mass) * g * b(bike.fork_cg_offset),
        i_0: b(bike.roll_inertia) + m * h * h,
        sin: Ball::approx(sin, 2.0),
        cos: Ball::approx(cos, 2.0),
        if_r: b(bike.front_spin_inertia) / b(bike.wheel_radius),
        it_r: i_t / b(bike.wheel_radius),
    }
}

/// A_Δ … G_Δ of section 2.2 as polynomials in V (the formulas of
/// [`crate::calspan::reduced_coefficients`], collected by power of V).
fn reduced_in_speed(bike: &CalspanBicycle) -> Vec<SpeedPoly> {
    let d = derived(bike);
    let Derived {
        a,
        big_a,
        i_0,
        sin,
        cos,
        if_r,
        it_r,
        ..
    } = d;
    let l = b(bike.wheelbase);
    let t = b(bike.trail);
    let f = b(bike.fork_cg_offset);
    let h = b(bike.cg_height);
    let bb = b(bike.cg_ahead_of_rear_axle);
    let c_f = b(bike.front_cornering_stiffness);
    let c_r = b(bike.rear_cornering_stiffness);
    let m = b(bike.total_mass);
    let m_f = b(bike.fork_mass);
    let i_x = b(bike.roll_inertia);
    let i_z = b(bike.yaw_inertia);
    let i_3 = b(bike.steer_inertia);
    let g = b(bike.gravity);
    let cc = c_f * c_r;
    let a2b2 = a * a * c_f + bb * bb * c_r;
    let cos2 = cos * cos;
    // A_Δ = M I_x I_z I_3 V²
    let coef_a = vp(&[(2, m * i_x * i_z * i_3)]);
    // B_Δ = −V [M I_x I_z C_αF t² + M I_x I_3 (a² C_αF + b² C_αR) + I_z I_3 I_0 (C_αF + C_αR)]
    let coef_b = vp(&[(
        1,
        -(m * i_x * i_z * c_f * t * t + m * i_x * i_3 * a2b2 + i_z * i_3 * i_0 * (c_f + c_r)),
    )]);
    // C_Δ = C_αF C_αR [I_3 l² I_0 + I_z t² I_0 + M I_x b l t²] − V² M I_x I_z (A sin σ + t C_αF cos σ)
    let coef_c = vp(&[
        (
            0,
            cc * (i_3 * l * l * i_0 + i_z * t * t * i_0 + m * i_x * bb * l * t * t),
        ),
        (2, -(m * i_x * i_z * (big_a * sin + t * c_f * cos))),
    ]);
    // D_Δ = V C_αF C_αR cos σ [I_z t I_0 + M I_x b l t]
    let coef_d = vp(&[(1, cc * cos * (i_z * t * i_0 + m * i_x * bb * l * t))]);
    // E_Δ = −l² C_αF C_αR [M h g I_3 + A I_0 sin σ]
    //       + V² C_αF C_αR [M I_x t b cos σ + M h b l (i_F/R) cos²σ + l I_0 (M_F f + (i_F/R) sin σ)]
    let coef_e = vp(&[
        (0, -(l * l * cc * (m * h * g * i_3 + big_a * i_0 * sin))),
        (
            2,
            cc * (m * i_x * t * bb * cos
                + m * h * bb * l * if_r * cos2
                + l * i_0 * (m_f * f + if_r * sin)),
        ),
    ]);
    // F_Δ = V M² h g A sin σ (a² C_αF + b² C_αR)
    //       − V C_αF C_αR [M h t (g I_z − i_T V²/R) + M h l (g I_3 − i_F V²/R) cos²σ]
    let coef_f = vp(&[
        (
            1,
            m * m * h * g * big_a * sin * a2b2
                - cc * (m * h * t * g * i_z + m * h * l * g * i_3 * cos2),
        ),
        (3, cc * (m * h * t * it_r + m * h * l * if_r * cos2)),
    ]);
    // G_Δ = M h g l² C_αF C_αR sin σ (A − V² i_F cos σ / (l R))
    let k_g = m * h * g * l * l * cc * sin;
    let coef_g = vp(&[(0, k_g * big_a), (2, -(k_g * if_r * cos / l))]);
    vec![coef_g, coef_f, coef_e, coef_d, coef_c, coef_b, coef_a]
}

/// One entry of the equations of motion: coefficients of s⁰, s¹, s², each a polynomial
/// in V.
type Entry = [SpeedPoly; 3];

/// The matrix of [`crate::calspan::equations_of_motion`] with each entry's coefficients
/// as polynomials in V (the same lines, collected by power of V).
pub(crate) fn equations_in_speed(bike: &CalspanBicycle) -> [[Entry; 4]; 4] {
    let Derived {
        a,
        big_a,
        sin,
        cos,
        if_r,
        it_r,
        ..
    } = derived(bike);
    let t = b(bike.trail);
    let f = b(bike.fork_cg_offset);
    let h = b(bike.cg_height);
    let bb = b(bike.cg_ahead_of_rear_axle);
    let c_f = b(bike.front_cornering_stiffness);
    let c_r = b(bike.rear_cornering_stiffness);
    let m = b(bike.total_mass);
    let m_f = b(bike.fork_mass);
    let i_x = b(bike.roll_inertia);
    let i_z = b(bike.yaw_inertia);
    let i_3 = b(bike.steer_inertia);
    let k_damp = b(bike.steer_damping);
    let g = b(bike.gravity);
    let z = SpeedPoly::zero();
    let e = |c0: SpeedPoly, c1: SpeedPoly, c2: SpeedPoly| [c0, c1, c2];
    // Side force × V.
    let side = [
        e(vp(&[(1, -(c_f + c_r))]), vp(&[(2, m)]), z), // M V² s − V(C_αF + C_αR)
        e(vp(&[(0, -(a * c_f) + bb * c_r), (2, m)]), z, z), // M V² − a C_αF + b C_αR
        e(z, z, vp(&[(1, m * h)])),                    // M h V s²
        e(
            vp(&[(1, c_f * cos)]),
            vp(&[(0, t * c_f)]),
            vp(&[(1, m_f * f)]),
        ),
        // M_F f V s² + t C_αF s + V C_αF cos σ
    ];
    // Yaw moment × V.
    let yaw = [
        e(vp(&[(1, -(a * c_f) + bb * c_r)]), z, z), // V(−a C_αF + b C_αR)
        e(
            vp(&[(0, -(a * a * c_f + bb * bb * c_r))]),
            vp(&[(1, i_z)]),
            z,
        ), // V I_z s − (a² C_αF + b² C_αR)
        e(z, vp(&[(2, -it_r)]), z),                 // −(V² i_T / R) s
        e(
            vp(&[(1, a * c_f * cos)]),
            vp(&[(0, a * t * c_f), (2, -(if_r * sin))]),
            vp(&[(1, i_3 * cos)]),
        ),
        // V I_3 cos σ s² + (a t C_αF − V² i_F sin σ / R) s + V a C_αF cos σ
    ];
    // Roll moment.
    let roll = [
        e(z, vp(&[(1, m * h)]), z),                                  // M h V s
        e(vp(&[(1, m * h + it_r)]), z, z),                           // M h V + i_T V / R
        e(vp(&[(0, -(m * h * g))]), z, vp(&[(0, i_x + m * h * h)])), // (I_x + M h²) s² − M h g
        e(
            vp(&[(0, -big_a)]),
            vp(&[(1, if_r * cos)]),
            vp(&[(0, i_3 * sin)]),
        ), // I_3 sin σ s² + (V i_F/R) cos σ s − A
    ];
    // Steer torque × V.
    let steer = [
        e(vp(&[(1, t * c_f)]), vp(&[(2, m_f * f)]), z), // M_F f V² s + V t C_αF
        e(
            vp(&[(0, a * t * c_f), (2, if_r * sin + m_f * f)]),
            vp(&[(1, i_3 * cos)]),
            z,
        ),
        // V I_3 cos σ s + V²(i_F sin σ / R + M_F f) + a t C_αF
        e(
            vp(&[(1, -big_a)]),
            vp(&[(2, -(if_r * cos))]),
            vp(&[(1, i_3 * sin)]),
        ),
        // V I_3 sin σ s² − (V² i_F/R) cos σ s − V A
        e(
            vp(&[(1, -(big_a * sin) - t * c_f * cos)]),
            vp(&[(0, -(c_f * t * t)), (1, k_damp)]),
            vp(&[(1, i_3)]),
        ),
        // V I_3 s² + (K V − C_αF t²) s − A V sin σ − V t C_αF cos σ
    ];
    [side, yaw, roll, steer]
}

/// A polynomial in s whose coefficients are polynomials in V (ascending in s).
type SpeedSPoly = Vec<SpeedPoly>;

fn mul_s(x: &SpeedSPoly, y: &SpeedSPoly) -> Result<SpeedSPoly, IsolationError> {
    if x.is_empty() || y.is_empty() {
        return Ok(Vec::new());
    }
    let mut out = vec![SpeedPoly::zero(); x.len() + y.len() - 1];
    for (i, p) in x.iter().enumerate() {
        if p.degree().is_none() {
            continue;
        }
        for (j, q) in y.iter().enumerate() {
            if q.degree().is_none() {
                continue;
            }
            out[i + j] = out[i + j] + p.checked_mul(q).ok_or(IsolationError::Capacity)?;
        }
    }
    Ok(out)
}

fn add_s(x: &SpeedSPoly, y: &SpeedSPoly) -> SpeedSPoly {
    let n = x.len().max(y.len());
    (0..n)
        .map(|k| x.get(k).copied().unwrap_or_default() + y.get(k).copied().unwrap_or_default())
        .collect()
}

fn entry_s(e: &Entry) -> Option<SpeedSPoly> {
    e.iter().any(|p| p.degree().is_some()).then(|| e.to_vec())
}

/// Determinant of a square block of the equations of motion (rows and columns given), as
/// a polynomial in s with coefficients in V.
pub(crate) fn minor_in_speed(
    m: &[[Entry; 4]; 4],
    rows: &[usize],
    cols: &[usize],
) -> Result<SpeedSPoly, IsolationError> {
    let mat: Vec<Vec<Option<SpeedSPoly>>> = rows
        .iter()
        .map(|&i| cols.iter().map(|&j| entry_s(&m[i][j])).collect())
        .collect();
    let one = vec![SpeedPoly::monomial(b(1.0), 0)];
    Ok(det_with(&mat, one, mul_s, add_s, |x| x.iter().map(|p| -*p).collect())?.unwrap_or_default())
}

/// `det M(s)` of the full model with coefficients in V.
fn full_in_speed(bike: &CalspanBicycle) -> Result<Vec<SpeedPoly>, BoundaryError> {
    let m = equations_in_speed(bike);
    let mut d = minor_in_speed(&m, &[0, 1, 2, 3], &[0, 1, 2, 3]).map_err(|source| {
        BoundaryError::Isolation {
            criterion: Criterion::LeadingCoefficient,
            source,
        }
    })?;
    d.resize(7, SpeedPoly::zero());
    d.truncate(7);
    Ok(d)
}

/// The Whipple quartic `det(M s² + V C1 s + g K0 + V² K2)` with coefficients in V. The
/// benchmark matrices are taken as given (certification is relative to them).
fn whipple_in_speed(mx: &BenchmarkMatrices, g: f64) -> Vec<SpeedPoly> {
    let ball = |a: [[f64; 2]; 2]| a.map(|r| r.map(b));
    let (m, c, k0, k2) = (ball(mx.m), ball(mx.c1), ball(mx.k0), ball(mx.k2));
    let g = b(g);
    let det2 = |a: [[Ball; 2]; 2]| a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let mix = |a: [[Ball; 2]; 2], c: [[Ball; 2]; 2]| {
        a[0][0] * c[1][1] + c[0][0] * a[1][1] - a[0][1] * c[1][0] - c[0][1] * a[1][0]
    };
    vec![
        vp(&[(0, g * g * det2(k0)), (2, g * mix(k0, k2)), (4, det2(k2))]),
        vp(&[(1, g * mix(c, k0)), (3, mix(c, k2))]),
        vp(&[(0, g * mix(m, k0)), (2, mix(m, k2) + det2(c))]),
        vp(&[(1, mix(m, c))]),
        vp(&[(0, det2(m))]),
    ]
}

/// The kind of an imaginary-axis crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CrossingKind {
    /// A real root through s = 0 (a zero of `a_0(V)`).
    RealRoot,
    /// A complex pair through s = ±iω (a zero of `Δ_{n−1}(V)`).
    ComplexPair,
}

/// Which way a crossing goes as speed rises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Into the right half-plane.
    ToUnstable,
    /// Into the left half-plane.
    ToStable,
}

/// A speed where a root crosses the imaginary axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// Speed (m/s), refined to adjacent doubles.
    pub speed: f64,
    /// An interval (m/s) certain to contain the zero of the criterion.
    pub enclosure: (f64, f64),
    /// A bound on the error of `speed` (m/s) from the criterion polynomial's conditioning
    /// ([`SpeedPoly::root_error_bound`]).
    pub error_bound: f64,
    /// Real root or pair.
    pub kind: CrossingKind,
    /// Direction as speed rises.
    pub direction: Direction,
    /// The crossing root at that speed (the member with Im ≥ 0; ≈ 0 or ≈ iω).
    pub root: Complex64,
}

impl Crossing {
    /// ω/2π at the crossing (Hz), for a pair.
    pub fn frequency_hz(&self) -> Option<f64> {
        (self.kind == CrossingKind::ComplexPair).then(|| self.root.im.abs() / std::f64::consts::TAU)
    }
}

/// A zero of `Δ_{n−1}(V)` that is not an imaginary-axis crossing: two roots sum to zero
/// but neither is on the axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonCrossing {
    /// Speed (m/s).
    pub speed: f64,
    /// The two roots whose sum vanishes.
    pub roots: (Complex64, Complex64),
}

/// A speed interval between consecutive zeros, with its (constant) count of roots with
/// Re λ ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Lower end (m/s).
    pub lo: f64,
    /// Upper end (m/s).
    pub hi: f64,
    /// Number of roots with Re λ ≥ 0 (0: stable).
    pub unstable_roots: usize,
}

/// A window of unconditional stability.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StableWindow {
    /// Lower end: a crossing, or the bottom of the searched range when stable there.
    pub lo: Limit,
    /// Upper end (m/s); `None` when still stable at the top of the searched range.
    pub hi: Option<f64>,
}

impl StableWindow {
    /// As a [`crate::indices::SpeedInterval`], the top of the range standing for an open
    /// upper end.
    pub fn interval(&self, max_speed: f64) -> crate::indices::SpeedInterval {
        crate::indices::SpeedInterval {
            lo: self.lo,
            hi: match self.hi {
                Some(v) => Limit::Crossing(v),
                None => Limit::SearchBound(max_speed),
            },
        }
    }
}

/// Every stability boundary of a model in a speed range.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityBoundaries {
    /// The model.
    pub model: ModelId,
    /// The searched range (m/s).
    pub range: (f64, f64),
    /// Every imaginary-axis crossing, in increasing speed.
    pub crossings: Vec<Crossing>,
    /// Zeros of `Δ_{n−1}` rejected as crossings.
    pub non_crossings: Vec<NonCrossing>,
    /// The segments between consecutive zeros, covering the range.
    pub segments: Vec<Segment>,
    /// Every stable window, in increasing speed.
    pub windows: Vec<StableWindow>,
    /// Root solves spent: one per zero of `Δ_{n−1}` or `a_0` (to classify it), and one per
    /// segment whose Routh array could not be certified.
    pub root_solves: usize,
}

/// Zeros of a criterion in `[lo, hi]`.
fn zeros(
    p: &SpeedPoly,
    criterion: Criterion,
    lo: f64,
    hi: f64,
) -> Result<Vec<IsolatedRoot>, BoundaryError> {
    p.isolate_roots(lo, hi)
        .map_err(|source| BoundaryError::Isolation { criterion, source })
}

/// Validates a search range.
fn check_range(model: &Model, lo: f64, hi: f64) -> Result<(), AnalysisError> {
    model.check_speed(lo)?;
    model.check_speed(hi)?;
    if !(lo > 0.0 && hi > lo) {
        return Err(AnalysisError::InvalidArgument(format!(
            "search range {lo}–{hi} m/s must be increasing and above zero"
        )));
    }
    Ok(())
}

/// The number of roots with Re λ > 0 at `v` from the Routh array of the coefficients
/// evaluated there in ball arithmetic (sign changes down its first column); `None` when a
/// first-column entry is not certainly non-zero (then a root solve decides).
fn routh_count(ch: &SpeedCharacteristic, v: f64) -> Option<usize> {
    let n = ch.degree();
    let desc: Vec<Ball> = (0..=n)
        .map(|k| ch.coefficient(n - k).eval_ball(v))
        .collect();
    let w = n / 2 + 1;
    let row = |start: usize| -> Vec<Ball> {
        (0..w)
            .map(|j| desc.get(start + 2 * j).copied().unwrap_or(Ball::exact(0.0)))
            .collect()
    };
    let (mut r0, mut r1) = (row(0), row(1));
    let mut first = vec![r0[0], r1[0]];
    for _ in 0..n.saturating_sub(1) {
        if !r1[0].certain() {
            return None;
        }
        let next: Vec<Ball> = (0..w)
            .map(|j| {
                let a = r0.get(j + 1).copied().unwrap_or(Ball::exact(0.0));
                let b = r1.get(j + 1).copied().unwrap_or(Ball::exact(0.0));
                (r1[0] * a - r0[0] * b) / r1[0]
            })
            .collect();
        first.push(next[0]);
        r0 = r1;
        r1 = next;
    }
    if !first.iter().all(|b| b.certain() && b.v.is_finite()) {
        return None;
    }
    Some(
        first
            .windows(2)
            .filter(|p| (p[0].v < 0.0) != (p[1].v < 0.0))
            .count(),
    )
}

fn unstable_count(
    model: &Model,
    ch: &SpeedCharacteristic,
    v: f64,
    solves: &mut usize,
) -> Result<usize, AnalysisError> {
    if let Some(k) = routh_count(ch, v) {
        return Ok(k);
    }
    *solves += 1;
    let r = model.roots(v)?;
    if !r.as_slice().iter().all(|z| z.is_finite()) {
        return Err(BoundaryError::NonFinite {
            what: "a characteristic root",
            speed: v,
        }
        .into());
    }
    Ok(r.as_slice().iter().filter(|z| z.re >= 0.0).count())
}

/// Zeros of both criteria in the range, sorted, with the criterion of each; checks the
/// leading coefficient and that no two zeros coincide.
#[allow(clippy::type_complexity)]
fn all_zeros(
    model: &Model,
    lo: f64,
    hi: f64,
) -> Result<(SpeedCharacteristic, Vec<(IsolatedRoot, Criterion)>), AnalysisError> {
    let ch = SpeedCharacteristic::new(model)?;
    let n = ch.degree();
    if let Some(z) = zeros(&ch.coefficient(n), Criterion::LeadingCoefficient, lo, hi)?.first() {
        return Err(BoundaryError::LeadingCoefficientVanishes { speed: z.value }.into());
    }
    let a0 = ch.coefficient(0);
    if a0.degree().is_none() {
        return Err(BoundaryError::ZeroRootAtEverySpeed.into());
    }
    let mut all: Vec<(IsolatedRoot, Criterion)> = Vec::new();
    for z in zeros(&a0, Criterion::ConstantCoefficient, lo, hi)? {
        all.push((z, Criterion::ConstantCoefficient));
    }
    for z in zeros(&ch.hurwitz()?, Criterion::HurwitzDeterminant, lo, hi)? {
        all.push((z, Criterion::HurwitzDeterminant));
    }
    all.sort_by(|a, b| a.0.value.total_cmp(&b.0.value));
    for w in all.windows(2) {
        let (a, b) = (&w[0].0, &w[1].0);
        if b.enclosure.0 <= a.enclosure.1 || b.value <= a.value {
            return Err(BoundaryError::SimultaneousZeros { speed: a.value }.into());
        }
    }
    Ok((ch, all))
}

/// The segments between consecutive zeros and their unstable-root counts, each taken at
/// the segment's midpoint from the Routh array in ball arithmetic (certified), or from a
/// root solve where the Routh array cannot be certified.
fn segments_of(
    model: &Model,
    ch: &SpeedCharacteristic,
    lo: f64,
    hi: f64,
    zeros: &[(IsolatedRoot, Criterion)],
    solves: &mut usize,
) -> Result<Vec<Segment>, AnalysisError> {
    let mut ends = vec![lo];
    ends.extend(zeros.iter().map(|z| z.0.value));
    ends.push(hi);
    let mut out = Vec::with_capacity(ends.len() - 1);
    for w in ends.windows(2) {
        let (a, b) = (w[0], w[1]);
        out.push(Segment {
            lo: a,
            hi: b,
            unstable_roots: unstable_count(model, ch, 0.5 * (a + b), solves)?,
        });
    }
    Ok(out)
}

fn windows_of(segments: &[Segment], lo: f64) -> Vec<StableWindow> {
    let mut out: Vec<StableWindow> = Vec::new();
    let mut open: Option<Limit> = None;
    for s in segments {
        if s.unstable_roots == 0 {
            if open.is_none() {
                open = Some(if s.lo == lo {
                    Limit::SearchBound(lo)
                } else {
                    Limit::Crossing(s.lo)
                });
            }
        } else if let Some(l) = open.take() {
            out.push(StableWindow {
                lo: l,
                hi: Some(s.lo),
            });
        }
    }
    if let Some(l) = open {
        out.push(StableWindow { lo: l, hi: None });
    }
    out
}

/// Every stable window of a model in `[lo, hi]` (m/s), without classifying the crossings:
/// the fast path for design-space maps (the windows equal those of
/// [`stability_boundaries`]).
pub fn stable_windows(model: &Model, lo: f64, hi: f64) -> Result<Vec<StableWindow>, AnalysisError> {
    check_range(model, lo, hi)?;
    let (ch, z) = all_zeros(model, lo, hi)?;
    let segments = segments_of(model, &ch, lo, hi, &z, &mut 0)?;
    Ok(windows_of(&segments, lo))
}

/// Every stability boundary of a model in `[lo, hi]` (m/s): see the module documentation.
pub fn stability_boundaries(
    model: &Model,
    lo: f64,
    hi: f64,
) -> Result<StabilityBoundaries, AnalysisError> {
    check_range(model, lo, hi)?;
    let (ch, z) = all_zeros(model, lo, hi)?;
    let mut root_solves = 0;
    let segments = segments_of(model, &ch, lo, hi, &z, &mut root_solves)?;
    let mut crossings = Vec::new();
    let mut non_crossings = Vec::new();
    for (k, (zero, criterion)) in z.iter().enumerate() {
        let v = zero.value;
        let change = segments[k + 1].unstable_roots as i64 - segments[k].unstable_roots as i64;
        let roots = model.roots(v)?;
        root_solves += 1;
        let zs = roots.as_slice();
        let direction = if change > 0 {
            Direction::ToUnstable
        } else {
            Direction::ToStable
        };
        match criterion {
            Criterion::ConstantCoefficient => {
                if change.abs() != 1 {
                    return Err(BoundaryError::Inconsistent {
                        speed: v,
                        what: "real root through zero",
                        allowed: "±1",
                        found: change,
                    }
                    .into());
                }
                let root = zs
                    .iter()
                    .copied()
                    .filter(|z| z.im == 0.0)
                    .min_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .unwrap_or_default();
                crossings.push(Crossing {
                    speed: v,
                    enclosure: zero.enclosure,
                    error_bound: zero.error_bound,
                    kind: CrossingKind::RealRoot,
                    direction,
                    root,
                });
            }
            _ => {
                // The two roots whose sum is nearest zero (relative to their size).
                let mut best = (f64::INFINITY, 0, 0);
                for i in 0..zs.len() {
                    for j in i + 1..zs.len() {
                        let size = zs[i].norm() + zs[j].norm();
                        let rel = if size == 0.0 {
                            0.0
                        } else {
                            (zs[i] + zs[j]).norm() / size
                        };
                        if rel < best.0 {
                            best = (rel, i, j);
                        }
                    }
                }
                let (_, i, j) = best;
                let is_pair = zs[i].im != 0.0 && zs[j] == zs[i].conj();
                if is_pair {
                    if change.abs() != 2 {
                        return Err(BoundaryError::Inconsistent {
                            speed: v,
                            what: "complex pair through the imaginary axis",
                            allowed: "±2",
                            found: change,
                        }
                        .into());
                    }
                    let root = if zs[i].im > 0.0 { zs[i] } else { zs[j] };
                    crossings.push(Crossing {
                        speed: v,
                        enclosure: zero.enclosure,
                        error_bound: zero.error_bound,
                        kind: CrossingKind::ComplexPair,
                        direction,
                        root,
                    });
                } else {
                    if change != 0 {
                        return Err(BoundaryError::Inconsistent {
                            speed: v,
                            what: "zero of Δ_(n−1) with no root on the axis",
                            allowed: "0",
                            found: change,
                        }
                        .into());
                    }
                    non_crossings.push(NonCrossing {
                        speed: v,
                        roots: (zs[i], zs[j]),
                    });
                }
            }
        }
    }
    let windows = windows_of(&segments, lo);
    Ok(StabilityBoundaries {
        model: model.id(),
        range: (lo, hi),
        crossings,
        non_crossings,
        segments,
        windows,
        root_solves,
    })
}

/// The lowest speed in `[lo, hi]` where the steady-state roll response of a Calspan
/// bicycle to a control changes sign: the lowest zero of its numerator (a cofactor of
/// M(0), exact in V). `None` when the numerator keeps its sign.
pub fn lowest_numerator_zero(
    bike: &CalspanBicycle,
    criterion: Criterion,
    lo: f64,
    hi: f64,
) -> Result<Option<f64>, BoundaryError> {
    let m = equations_in_speed(bike);
    // φ/T numerator: cofactor of the steer row (3) and roll column (2); φ/φ_R numerator:
    // cofactor of the roll row and column (2, 2). At s = 0: the constant term in s.
    let (rows, cols): (&[usize], &[usize]) = match criterion {
        Criterion::LeanRollNumerator => (&[0, 1, 3], &[0, 1, 3]),
        _ => (&[0, 1, 2], &[0, 1, 3]),
    };
    let minor = minor_in_speed(&m, rows, cols)
        .map_err(|source| BoundaryError::Isolation { criterion, source })?;
    let n0 = minor.first().copied().unwrap_or_default();
    Ok(zeros(&n0, criterion, lo, hi)?.first().map(|z| z.value))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calspan::{equations_of_motion, CalspanBicycle};

    fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * scale
    }

    #[test]
    fn coefficients_in_speed_equal_the_models_coefficients() {
        // The polynomials in V, evaluated, equal the per-speed coefficients of every model
        // to rounding: 1e-12 of the largest coefficient's magnitude allows for the few
        // dozen roundings of either side (each ~1e-16 relative), with cancellation.
        let bike = CalspanBicycle::TABLE6;
        let models = [
            Model::new(ModelId::CalspanReduced, bike).unwrap(),
            Model::new(ModelId::CalspanFull, bike).unwrap(),
            Model::whipple(crate::whipple::WhippleBicycle::BENCHMARK).unwrap(),
        ];
        for model in models {
            let ch = SpeedCharacteristic::new(&model).unwrap();
            for v in [0.3, 2.0, 5.3645, 11.0, 30.0] {
                let want = model.characteristic(v).unwrap();
                let got = ch.at(v);
                let scale = want.coeffs().iter().fold(0.0f64, |m, c| m.max(c.abs()));
                for k in 0..=ch.degree() {
                    assert!(
                        close(got.coeff(k), want.coeff(k), scale, 1e-12),
                        "{} v={v} s^{k}: {} vs {}",
                        model.id(),
                        got.coeff(k),
                        want.coeff(k)
                    );
                }
            }
        }
    }

    #[test]
    fn a_root_at_zero_at_every_speed_is_named() {
        // A vertical steer axis: G_Δ carries sin σ in every term, so it is exactly zero.
        let mut bike = CalspanBicycle::TABLE6;
        bike.steer_axis_tilt = 0.0;
        let model = Model::new(ModelId::CalspanReduced, bike).unwrap();
        assert_eq!(
            stability_boundaries(&model, 0.1, 40.0),
            Err(AnalysisError::Boundary(BoundaryError::ZeroRootAtEverySpeed))
        );
        // And it is what the roots say: one root exactly at zero.
        assert!(model
            .roots(5.0)
            .unwrap()
            .as_slice()
            .iter()
            .any(|z| z.norm() == 0.0));
    }

    #[test]
    fn matrix_in_speed_equals_the_equations_of_motion() {
        let bike = CalspanBicycle::TABLE6;
        let m = equations_in_speed(&bike);
        for v in [0.5, 7.0, 25.0] {
            let want = equations_of_motion(&bike, v);
            for i in 0..4 {
                for j in 0..4 {
                    for k in 0..3 {
                        let (g, w) = (m[i][j][k].eval(v), want.m[i][j].coeff(k));
                        assert!(
                            close(g, w, w.abs().max(1e-300), 1e-14),
                            "{i}{j} s^{k} v={v}"
                        );
                    }
                }
            }
        }
    }
}

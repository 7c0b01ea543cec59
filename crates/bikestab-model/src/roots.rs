//! Roots of real polynomials of degree ≤ 8: bounded, scaled, residual-checked.
//!
//! # Method
//!
//! The characteristic polynomials of the bicycle models have coefficients spanning many
//! orders of magnitude (in SI the Calspan baseline's run from about 10⁻¹ to 10⁸). Before
//! iterating, the polynomial `p(s) = Σ a_k s^k` is rescaled to `q(z) = p(ρ z) / m`, with
//! `ρ = (|a_0| / |a_n|)^{1/n}` and `m` the largest scaled coefficient, so that the
//! geometric mean of the root moduli is one.
//!
//! * **Cold start** — the Aberth–Ehrlich simultaneous iteration, with initial points on the
//!   circles given by the Newton polygon of `q` (the upper convex hull of `(k, log|q_k|)`),
//!   at most [`MAX_ABERTH_ITERATIONS`] sweeps.
//! * **Warm start** ([`solve_near`]) — roots move continuously with speed, so each previous
//!   root is polished by Newton's method: real roots by Horner's rule, one member `w` of
//!   each conjugate pair by division by the real quadratic `(x − w)(x − w̄)` (Knuth's
//!   method: real arithmetic, half the operations of complex Horner), at most
//!   [`MAX_NEWTON_ITERATIONS`] steps. The result is accepted only when every root
//!   converged, the roots are distinct, and their sum equals `−a_{n−1}/a_n` (Vieta);
//!   otherwise the solve falls back to Aberth started from the previous roots, then to a
//!   cold start. A sweep ([`crate::model::RootFollower`]) runs the same polish on the
//!   distinct roots only, with the degree and the number of pairs fixed at compile time.
//!
//! Every accepted root has a backward error `|q(z)| / Σ|q_k||z|^k` below
//! [`BACKWARD_ERROR_TOLERANCE`]; a solve that cannot reach it returns
//! [`RootError::NoConvergence`] instead of a wrong answer. Near a double root (two real
//! roots meeting to form a pair) the roots themselves are only determined to about the
//! square root of machine precision (~1e-8 relative), whatever the method.
//!
//! Results are conjugate-symmetric: a root is made exactly real when it is nearer to its
//! own conjugate than to any other root, and the rest are paired with their nearest
//! conjugate and averaged.

use crate::poly::Poly;
use num_complex::Complex64;

/// Bound on Aberth sweeps for one solve.
pub const MAX_ABERTH_ITERATIONS: usize = 500;
/// Bound on Newton steps per root in a warm-started solve.
pub const MAX_NEWTON_ITERATIONS: usize = 12;
/// Largest accepted backward error of a root of the scaled polynomial. A simple root
/// found in double precision has a backward error of a few ulps (≈1e-16); 1e-10 leaves
/// room for clusters while rejecting anything that is not a root.
pub const BACKWARD_ERROR_TOLERANCE: f64 = 1e-10;

/// Why a root solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError {
    /// The polynomial is identically zero, or constant: it has no roots to find.
    #[error("the polynomial has degree {degree}: there are no roots to solve for")]
    Degenerate {
        /// Degree found (0 for a non-zero constant; 0 also for the zero polynomial).
        degree: usize,
    },
    /// A coefficient is NaN or infinite.
    #[error("polynomial coefficient of s^{index} is not finite ({value})")]
    NonFinite {
        /// Power of `s` whose coefficient is bad.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The iteration did not reach the residual tolerance within its bound.
    #[error(
        "root solve did not converge in {iterations} iterations (worst backward error {backward_error:.3e}, tolerance {BACKWARD_ERROR_TOLERANCE:e})"
    )]
    NoConvergence {
        /// Iterations spent.
        iterations: usize,
        /// Worst backward error reached.
        backward_error: f64,
    },
}

/// Up to eight roots, conjugate-symmetric, stored inline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Roots {
    z: [Complex64; 8],
    n: usize,
}

impl Default for Roots {
    fn default() -> Self {
        Roots::new()
    }
}

impl Roots {
    const EMPTY: Complex64 = Complex64::new(0.0, 0.0);

    fn new() -> Self {
        Roots {
            z: [Self::EMPTY; 8],
            n: 0,
        }
    }

    fn push(&mut self, z: Complex64) {
        // The count never exceeds the polynomial degree, which is at most 8.
        if self.n < self.z.len() {
            self.z[self.n] = z;
            self.n += 1;
        }
    }

    /// The roots, reals exactly real and complex ones in exact conjugate pairs.
    pub fn as_slice(&self) -> &[Complex64] {
        &self.z[..self.n]
    }

    /// Number of roots (the polynomial's degree).
    pub fn len(&self) -> usize {
        self.n
    }

    /// `true` when there are no roots.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Largest real part (−∞ for no roots).
    pub fn max_real(&self) -> f64 {
        // The roots are finite (every solve checks them), so a plain comparison does.
        let mut m = f64::NEG_INFINITY;
        for z in self.as_slice() {
            if z.re > m {
                m = z.re;
            }
        }
        m
    }
}

/// Solves `p(s) = 0` from scratch.
pub fn solve(p: &Poly) -> Result<Roots, RootError> {
    solve_impl(p, None)
}

/// Solves `p(s) = 0` starting from `previous`, the roots of a nearby polynomial (the same
/// model at a nearby speed). The order of the result follows the order of `previous`
/// wherever the warm start succeeds, which is what lets a sweep follow each root.
pub fn solve_near(p: &Poly, previous: &Roots) -> Result<Roots, RootError> {
    solve_impl(p, Some(previous))
}

impl Roots {
    /// A signature of the structure: for each root, whether it is real, the upper or the
    /// lower member of a pair. Two root sets with equal signatures can be extrapolated
    /// root by root.
    pub fn structure(&self) -> u32 {
        let mut sig = self.n as u32;
        for z in self.as_slice() {
            let code = if z.im == 0.0 {
                0
            } else if z.im > 0.0 {
                1
            } else {
                2
            };
            sig = sig * 3 + code;
        }
        sig
    }
}

/// Lagrange extrapolation to speed `v` of root sets known at earlier speeds (`history`,
/// oldest first, each with its [`Roots::structure`]): quadratic through the last three,
/// linear through the last two, over those that share the most recent set's structure;
/// with fewer than two, the most recent set itself. The result is only a starting guess
/// for a warm-started solve.
#[inline]
pub fn extrapolate(history: &[&(f64, Roots, u32)], v: f64) -> Roots {
    let Some(&&(v2, last, sig)) = history.last() else {
        return Roots::new();
    };
    let len = history.len();
    let usable = history
        .iter()
        .rev()
        .take(3)
        .take_while(|h| h.2 == sig)
        .count();
    let out = match usable {
        3 => {
            let (v0, r0) = (history[len - 3].0, &history[len - 3].1);
            let (v1, r1) = (history[len - 2].0, &history[len - 2].1);
            let (d01, d02, d12) = (v0 - v1, v0 - v2, v1 - v2);
            if d01 == 0.0 || d02 == 0.0 || d12 == 0.0 {
                return last;
            }
            let w0 = (v - v1) * (v - v2) / (d01 * d02);
            let w1 = -(v - v0) * (v - v2) / (d01 * d12);
            let w2 = (v - v0) * (v - v1) / (d02 * d12);
            if !(w0.is_finite() && w1.is_finite() && w2.is_finite()) {
                return last;
            }
            let mut out = last;
            for i in 0..last.n {
                out.z[i] = r0.z[i] * w0 + r1.z[i] * w1 + last.z[i] * w2;
            }
            out
        }
        2 => {
            let (v1, r1) = (history[len - 2].0, &history[len - 2].1);
            if v1 == v2 {
                return last;
            }
            let t = (v - v2) / (v2 - v1);
            if !t.is_finite() {
                return last;
            }
            let mut out = last;
            for i in 0..last.n {
                out.z[i] = last.z[i] + (last.z[i] - r1.z[i]) * t;
            }
            out
        }
        _ => return last,
    };
    // Real weights keep the structure exactly: combinations of exactly real roots stay
    // exactly real, and of exact conjugate pairs stay exact conjugates, bit for bit.
    // (Coincident guesses are harmless: the Newton path rejects them and the Aberth path
    // separates them.)
    out
}

/// Backward error of `z` as a root of `p`: `|p(z)| / Σ|a_k||z|^k`.
pub fn backward_error(p: &Poly, z: Complex64) -> f64 {
    let r = z.norm();
    let bound = p
        .coeffs()
        .iter()
        .rev()
        .fold(0.0, |acc: f64, &a| acc * r + a.abs());
    if bound == 0.0 {
        return 0.0;
    }
    p.eval_complex(z).norm() / bound
}

struct Scaled {
    /// Ascending coefficients of q(z) = p(ρ z)/m, degree n.
    q: [f64; 9],
    n: usize,
    rho: f64,
}

fn validate(p: &Poly) -> Result<(usize, usize), RootError> {
    for (index, &value) in p.coeffs().iter().enumerate() {
        if !value.is_finite() {
            return Err(RootError::NonFinite { index, value });
        }
    }
    let degree = p.degree().unwrap_or(0);
    let zeros = p.coeffs().iter().position(|&v| v != 0.0).unwrap_or(0);
    if degree == 0 {
        return Err(RootError::Degenerate { degree });
    }
    Ok((degree, zeros))
}

fn scale(p: &Poly, lo: usize, hi: usize) -> Scaled {
    let n = hi - lo;
    let a = p.coeffs();
    let rho = (a[lo].abs() / a[hi].abs()).powf(1.0 / n as f64);
    let rho = if rho.is_finite() && rho > 0.0 {
        rho
    } else {
        1.0
    };
    let mut q = [0.0; 9];
    let mut pw = 1.0;
    for k in 0..=n {
        q[k] = a[lo + k] * pw;
        pw *= rho;
    }
    let m = q[..=n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for v in &mut q[..=n] {
        *v /= m;
    }
    Scaled { q, n, rho }
}

/// `(q(z), q'(z), Σ|q_k||z|^k)` by Horner.
#[inline]
fn horner(q: &[f64], z: Complex64) -> (Complex64, Complex64, f64) {
    let n = q.len() - 1;
    let mut p = Complex64::new(q[n], 0.0);
    let mut d = Complex64::new(0.0, 0.0);
    // |z| without hypot: the magnitudes here are far from overflow.
    let r = z.norm_sqr().sqrt();
    let mut b = q[n].abs();
    for k in (0..n).rev() {
        d = d * z + p;
        p = p * z + q[k];
        b = b * r + q[k].abs();
    }
    (p, d, b)
}

/// The warm path for the common case, without the general preamble: the previous roots
/// have the polynomial's degree (4 or 6), none is zero, and the coefficients are finite
/// with non-zero ends.
#[inline]
fn solve_warm_fast(p: &Poly, prev: &Roots) -> Option<Roots> {
    let mut out = Roots::new();
    solve_warm_into(p, prev, &mut out).then_some(out)
}

/// [`solve_warm_fast`] into `out`: `true` when it succeeded (`out` then holds the roots,
/// in the order of `prev`); `false` leaves `out` unspecified.
#[inline]
pub(crate) fn solve_warm_into(p: &Poly, prev: &Roots, out: &mut Roots) -> bool {
    let c = p.coeffs();
    let n = prev.n;
    if !(n == 4 || n == 6) || c[0] == 0.0 || c[n] == 0.0 {
        return false;
    }
    if !c[..=n].iter().all(|v| v.is_finite()) || c[n + 1..].iter().any(|&v| v != 0.0) {
        return false;
    }
    out.n = n;
    newton_polish(&c[..=n], &prev.z[..n], &mut out.z[..n])
}

fn solve_impl(p: &Poly, previous: Option<&Roots>) -> Result<Roots, RootError> {
    if let Some(prev) = previous {
        if let Some(r) = solve_warm_fast(p, prev) {
            return Ok(r);
        }
    }
    solve_general(p, previous)
}

/// [`solve_impl`] past its fast warm path (for a caller that has just tried it: the
/// general warm path, then Aberth).
pub(crate) fn solve_general(p: &Poly, previous: Option<&Roots>) -> Result<Roots, RootError> {
    let (degree, zeros) = validate(p)?;
    let mut out = Roots::new();
    for _ in 0..zeros {
        out.push(Complex64::new(0.0, 0.0));
    }
    if zeros == degree {
        return Ok(out);
    }
    let n = degree - zeros;

    // Previous roots without the exact zeros (they are added back above).
    let mut guess = [Complex64::new(0.0, 0.0); 8];
    let mut ng = 0;
    if let Some(prev) = previous {
        for z in prev.as_slice().iter().filter(|z| z.norm_sqr() != 0.0) {
            if ng < n {
                guess[ng] = *z;
                ng += 1;
            }
        }
    }
    let warm = ng == n;

    // Warm path: Newton on the unscaled coefficients (Newton's steps and the backward
    // error are both invariant under the scaling, and the magnitudes here are far from
    // overflow); its result is already conjugate-symmetric and residual-checked.
    if warm && n > 2 {
        let q = &p.coeffs()[zeros..=degree];
        let mut z = [Complex64::new(0.0, 0.0); 8];
        if newton_polish(q, &guess[..n], &mut z[..n]) {
            for zi in &z[..n] {
                out.push(*zi);
            }
            return Ok(out);
        }
    }

    let sc = scale(p, zeros, degree);
    let q = &sc.q[..=sc.n];
    let mut z = [Complex64::new(0.0, 0.0); 8];
    if sc.n <= 2 {
        small_degree(q, &mut z[..sc.n]);
    } else {
        let first = if warm {
            for (zi, g) in z[..sc.n].iter_mut().zip(&guess[..sc.n]) {
                *zi = g / sc.rho;
            }
            separate(&mut z[..sc.n]);
            aberth(q, &mut z[..sc.n])
        } else {
            Err(RootError::NoConvergence {
                iterations: 0,
                backward_error: f64::INFINITY,
            })
        };
        if first.is_err() {
            newton_polygon_start(q, &mut z[..sc.n]);
            aberth(q, &mut z[..sc.n])?;
        }
    }
    symmetrize(&mut z[..sc.n]);
    let worst = z[..sc.n]
        .iter()
        .map(|&zi| {
            let (v, _, b) = horner(q, zi);
            if b == 0.0 {
                0.0
            } else {
                v.norm() / b
            }
        })
        .fold(0.0, f64::max);
    // NaN-safe: a NaN backward error is a failure too.
    if worst.is_nan() || worst > BACKWARD_ERROR_TOLERANCE {
        return Err(RootError::NoConvergence {
            iterations: MAX_ABERTH_ITERATIONS,
            backward_error: worst,
        });
    }
    for zi in &z[..sc.n] {
        out.push(zi * sc.rho);
    }
    Ok(out)
}

/// Degree 1 and 2, in closed form (the quadratic without cancellation).
fn small_degree(q: &[f64], z: &mut [Complex64]) {
    if q.len() == 2 {
        z[0] = Complex64::new(-q[0] / q[1], 0.0);
        return;
    }
    let (a, b, c) = (q[2], q[1], q[0]);
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let t = -0.5 * (b + b.signum() * disc.sqrt());
        let t = if t == 0.0 { -0.5 * disc.sqrt() } else { t };
        z[0] = Complex64::new(t / a, 0.0);
        z[1] = Complex64::new(if t != 0.0 { c / t } else { 0.0 }, 0.0);
    } else {
        let re = -b / (2.0 * a);
        let im = (-disc).sqrt() / (2.0 * a);
        z[0] = Complex64::new(re, im.abs());
        z[1] = Complex64::new(re, -im.abs());
    }
}

/// Convergence: a residual within a few ulps of its bound needs no further step.
const NEWTON_TOL: f64 = 16.0 * f64::EPSILON;
/// A Newton step this small (relative) from a point within the residual bound ends it.
const NEWTON_FINAL_STEP: f64 = 1e-8;

/// `Σ |q_k| r^k` from the absolute coefficients `qa`: the denominator of the backward error.
#[inline(always)]
fn magnitude_bound(qa: &[f64], deg: usize, r: f64) -> f64 {
    let mut b = qa[deg];
    for k in (0..deg).rev() {
        b = b * r + qa[k];
    }
    b
}

/// Newton's method in real arithmetic from the real guess `x0`: the root when it converged
/// to the residual bound and stayed within 1e-3 (relative) of its start.
#[inline(always)]
fn polish_real(q: &[f64], qa: &[f64], deg: usize, x0: f64, extra: &mut bool) -> Option<f64> {
    // The first evaluation computes the bound alongside (the same loop, independent
    // chains).
    // (Horner's first step is written out: it would multiply a zero derivative.)
    let r0 = x0.abs();
    let (mut p, mut d, mut b) = (q[deg] * x0 + q[deg - 1], q[deg], qa[deg] * r0 + qa[deg - 1]);
    for k in (0..deg - 1).rev() {
        d = d * x0 + p;
        p = p * x0 + q[k];
        b = b * r0 + qa[k];
    }
    let mut x = x0;
    let mut ok = false;
    for it in 0..MAX_NEWTON_ITERATIONS {
        if it > 0 {
            *extra = true;
            (p, d) = (q[deg] * x + q[deg - 1], q[deg]);
            for k in (0..deg - 1).rev() {
                d = d * x + p;
                p = p * x + q[k];
            }
        }
        // At the rounding floor the point is accepted, after one more step when that step
        // is small (it can only sharpen the root; near a double root, where q' is tiny, a
        // step from rounding noise could be large, and is not taken).
        let floor = p.abs() <= NEWTON_TOL * b;
        if d == 0.0 {
            ok = floor;
            break;
        }
        let dx = p / d;
        let small = dx.abs() <= NEWTON_FINAL_STEP * x.abs();
        if floor {
            if small {
                x -= dx;
            }
            ok = true;
            break;
        }
        x -= dx;
        let within = p.abs() <= BACKWARD_ERROR_TOLERANCE * b;
        if (within && small) || dx.abs() <= NEWTON_TOL * x.abs() {
            ok = within;
            break;
        }
    }
    (ok && x.is_finite() && (x - x0).abs() <= 1e-3 * x0.abs()).then_some(x)
}

/// Newton's method on the member with Im > 0 of a conjugate pair, from `g` (either
/// member): that member when it converged to the residual bound, stayed within 1e-3
/// (relative) of its start and is clearly not real.
#[inline(always)]
fn polish_pair(
    q: &[f64],
    qa: &[f64],
    deg: usize,
    g: Complex64,
    extra: &mut bool,
) -> Option<Complex64> {
    let w0 = Complex64::new(g.re, g.im.abs());
    let b = magnitude_bound(qa, deg, w0.norm_sqr().sqrt());
    let (mut wr, mut wi) = (w0.re, w0.im);
    let mut ok = false;
    for it in 0..MAX_NEWTON_ITERATIONS {
        if it > 0 {
            *extra = true;
        }
        // q(w) and q'(w) in real arithmetic, by division by the real quadratic
        // D(x) = x² − r x − t = (x − w)(x − w̄) (Knuth, TAOCP 4.6.4): with
        // b_k = q_k + r b_{k+1} + t b_{k+2}, q(x) = D(x) Q(x) + b_1 (x − r) + b_0,
        // Q(x) = Σ_{k≥2} b_k x^{k−2}, so q(w) = b_0 − b_1 w̄, and
        // q'(w) = D'(w) Q(w) + b_1 = 2i Im(w) Q(w) + b_1, with Q(w) from the same
        // recurrence on the b_k (c_k). The rounding errors of a second-order recurrence
        // are amplified by |sin kθ / sin θ| ≤ k at most, so the evaluation is as accurate
        // as complex Horner's to a factor of the degree.
        let (r, t) = (2.0 * wr, -(wr * wr + wi * wi));
        // The first two steps written out (they would multiply zeros): b_n = c_n = q_n,
        // b_{n−1} = q_{n−1} + r q_n, c_{n−1} = b_{n−1} + r q_n.
        let b2 = q[deg];
        let b1 = q[deg - 1] + r * b2;
        let (mut b1, mut b2, mut c1, mut c2) = (b1, b2, b1 + r * b2, b2);
        for k in (2..deg - 1).rev() {
            let bk = q[k] + t * b2 + r * b1;
            let ck = bk + t * c2 + r * c1;
            b2 = b1;
            b1 = bk;
            c2 = c1;
            c1 = ck;
        }
        // b1 = b_2, b2 = b_3, c1 = c_2, c2 = c_3.
        let bq1 = q[1] + t * b2 + r * b1;
        let bq0 = q[0] + t * b1 + r * bq1;
        let (pr, pi) = (bq0 - bq1 * wr, bq1 * wi);
        let (dr, di) = (bq1 - 2.0 * wi * wi * c2, 2.0 * wi * (c1 - c2 * wr));
        let v2 = pr * pr + pi * pi;
        let d2 = dr * dr + di * di;
        // At the rounding floor: accepted, after one more step when it is small (as for a
        // real root).
        let floor = v2 <= (NEWTON_TOL * b) * (NEWTON_TOL * b);
        if d2 == 0.0 {
            ok = floor;
            break;
        }
        // (pr + i pi) / (dr + i di)
        let inv = 1.0 / d2;
        let sr = (pr * dr + pi * di) * inv;
        let si = (pi * dr - pr * di) * inv;
        let (step2, size2) = (sr * sr + si * si, wr * wr + wi * wi);
        let small = step2 <= NEWTON_FINAL_STEP * NEWTON_FINAL_STEP * size2;
        if floor {
            if small {
                wr -= sr;
                wi -= si;
            }
            ok = true;
            break;
        }
        wr -= sr;
        wi -= si;
        let tol = BACKWARD_ERROR_TOLERANCE * b;
        let within = v2 <= tol * tol;
        if (within && small) || step2 <= NEWTON_TOL * NEWTON_TOL * (wr * wr + wi * wi) {
            ok = within;
            break;
        }
    }
    let w = Complex64::new(wr, wi.abs());
    (ok && w.is_finite()
        && w.im * w.im > 1e-12 * w.norm_sqr()
        && (w - w0).norm_sqr() <= 1e-6 * w0.norm_sqr())
    .then_some(w)
}

/// Newton polishing, in place, of the distinct roots `z` of a conjugate-symmetric set of
/// the polynomial `q` (`q[k]` multiplies `s^k`) of degree `deg`: the first `reals` real,
/// each of the rest one member of a pair (returned as its member with Im > 0). `Some` (the
/// smallest squared distance between two roots of the whole set, see
/// [`distinct_and_complete`]) when the result is trustworthy: every root converged to the
/// residual bound and stayed near its start, the roots (conjugates included) are distinct,
/// and their sum is Vieta's; `None` leaves the roots polished so far and the guesses of the
/// rest. `extra` is set when some root needed more than one evaluation. The caller has
/// checked that the reals and pairs number `deg`. Inlined where it is called with a
/// constant degree and count, so that the recurrences and loops unroll.
#[inline(always)]
fn polish_distinct(
    q: &[f64],
    deg: usize,
    z: &mut [Complex64],
    reals: usize,
    extra: &mut bool,
) -> Option<f64> {
    // (Degree 3 at least: the pair evaluation writes out its first two steps.)
    if deg < 3 || q.len() <= deg || reals > z.len() {
        return None;
    }
    let q = &q[..deg + 1];
    let mut qa = [0.0; 9];
    for (a, c) in qa.iter_mut().zip(q) {
        *a = c.abs();
    }
    let qa = &qa[..deg + 1];
    for x in &mut z[..reals] {
        *x = Complex64::new(polish_real(q, qa, deg, x.re, extra)?, 0.0);
    }
    for w in &mut z[reals..] {
        *w = polish_pair(q, qa, deg, *w, extra)?;
    }
    distinct_and_complete(q, z, reals)
}

/// The polished roots are distinct, and none is lost: their sum is −q_{n−1}/q_n (Vieta).
/// `z` lists the `reals` real roots, then one member of each pair; a pair's members are
/// apart by construction (|Im| is checked), a real root is as far from a pair's two members,
/// and two pairs need both `|z_a − z_b|` and `|z_a − z̄_b|`. `Some` holds the smallest
/// squared distance between two roots of the whole set (a pair's members are 2 |Im w|
/// apart); a caller that drops it does not pay for it once inlined.
#[inline(always)]
fn distinct_and_complete(q: &[f64], z: &[Complex64], reals: usize) -> Option<f64> {
    let n = q.len() - 1;
    let m = z.len();
    let mut sep2 = f64::INFINITY;
    for w in &z[reals..] {
        let d2 = 4.0 * w.im * w.im;
        if d2 < sep2 {
            sep2 = d2;
        }
    }
    // `|z_a − z_b|² ≤ 1e-12 max(|z_a|², |z_b|²)` fails, with the squared moduli computed
    // once (the roots are finite here).
    let mut norm = [0.0f64; 8];
    for (r, w) in norm.iter_mut().zip(z) {
        *r = w.re * w.re + w.im * w.im;
    }
    for a in 0..m {
        for b in a + 1..m {
            let scale = 1e-12 * if norm[a] > norm[b] { norm[a] } else { norm[b] };
            let dr = z[a].re - z[b].re;
            let d2 = if b < reals {
                // Two reals.
                dr * dr
            } else if a < reals {
                // A real and a pair: as far from both members.
                dr * dr + z[b].im * z[b].im
            } else {
                let (di, dc) = (z[a].im - z[b].im, z[a].im + z[b].im);
                (dr * dr + di * di).min(dr * dr + dc * dc)
            };
            if d2 <= scale {
                return None;
            }
            if d2 < sep2 {
                sep2 = d2;
            }
        }
    }
    // A pair contributes 2 Re w (the imaginary parts cancel exactly); Σ|z| is bounded by
    // the 1-norm (no square roots).
    let (mut sum, mut abs_sum) = (0.0, 0.0);
    for w in &z[..reals] {
        sum += w.re;
        abs_sum += w.re.abs();
    }
    for w in &z[reals..] {
        sum += 2.0 * w.re;
        abs_sum += 2.0 * (w.re.abs() + w.im.abs());
    }
    let expected = -q[n - 1] / q[n];
    ((sum - expected).abs() <= 1e-9 * abs_sum.max(expected.abs())).then_some(sep2)
}

/// Newton polishing of every previous root of `q` of degree `deg` (see
/// [`polish_distinct`]): `guess` holds reals and adjacent conjugate pairs, and so does the
/// result in `z`, each pair as `(w, w̄)` with Im w > 0.
#[inline(always)]
fn newton_core(q: &[f64], deg: usize, guess: &[Complex64], z: &mut [Complex64]) -> bool {
    // (Degree 3 at least: the pair evaluation writes out its first two steps.)
    if guess.len() != deg || z.len() != deg || q.len() <= deg || !(3..=8).contains(&deg) {
        return false;
    }
    // The distinct roots, the reals first (as `polish_distinct` takes them), and where
    // each sits in the set.
    let (mut reals, mut pairs) = ([0usize; 8], [0usize; 4]);
    let (mut nr, mut np) = (0, 0);
    let mut i = 0;
    while i < deg {
        let gi = guess[i];
        if gi.im == 0.0 {
            reals[nr] = i;
            nr += 1;
            i += 1;
        } else {
            if i + 1 >= deg || guess[i + 1] != gi.conj() || np == pairs.len() {
                return false;
            }
            pairs[np] = i;
            np += 1;
            i += 2;
        }
    }
    let mut at = [0usize; 8];
    at[..nr].copy_from_slice(&reals[..nr]);
    at[nr..nr + np].copy_from_slice(&pairs[..np]);
    let m = nr + np;
    let mut w = [Complex64::new(0.0, 0.0); 8];
    for (wu, &a) in w.iter_mut().zip(&at[..m]) {
        *wu = guess[a];
    }
    if polish_distinct(q, deg, &mut w[..m], nr, &mut false).is_none() {
        return false;
    }
    for (u, &a) in at[..m].iter().enumerate() {
        z[a] = w[u];
        if u >= nr {
            z[a + 1] = w[u].conj();
        }
    }
    true
}

/// Where the distinct roots of a root set sit, for the warm step of a sweep
/// ([`warm_step`]): each real root, then the member with Im > 0 of each pair (whose
/// conjugate follows it in the set).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Shape {
    /// Index in the set of each distinct root: the reals first, then the pairs.
    at: [usize; 8],
    /// Number of real roots.
    reals: usize,
    /// Number of pairs.
    pairs: usize,
    /// Number of roots (the degree).
    n: usize,
}

impl Shape {
    /// The shape of `r` when the warm step can follow it: degree 4 or 6 (the models'), no
    /// root exactly zero, each pair adjacent as `(w, w̄)` with Im w > 0.
    pub(crate) fn of(r: &Roots) -> Option<Shape> {
        let n = r.n;
        if n != 4 && n != 6 {
            return None;
        }
        let mut shape = Shape {
            n,
            ..Shape::default()
        };
        let mut pair_at = [0usize; 4];
        let mut i = 0;
        while i < n {
            let z = r.z[i];
            if z.norm_sqr() == 0.0 || !z.is_finite() {
                return None;
            }
            if z.im == 0.0 {
                shape.at[shape.reals] = i;
                shape.reals += 1;
                i += 1;
            } else if z.im > 0.0 && i + 1 < n && r.z[i + 1] == z.conj() {
                pair_at[shape.pairs] = i;
                shape.pairs += 1;
                i += 2;
            } else {
                return None;
            }
        }
        for (u, &i) in pair_at[..shape.pairs].iter().enumerate() {
            shape.at[shape.reals + u] = i;
        }
        Some(shape)
    }

    /// The full root set of distinct roots `w` (in the shape's order).
    pub(crate) fn expand(&self, w: &[Complex64; 8]) -> Roots {
        let mut out = Roots::new();
        self.write(w, &mut out);
        out
    }

    /// Writes the distinct roots `w` (in the shape's order, as [`warm_step`] leaves them)
    /// into `out` as a full set.
    #[inline(always)]
    pub(crate) fn write(&self, w: &[Complex64; 8], out: &mut Roots) {
        out.n = self.n;
        for u in 0..self.reals.min(8) {
            out.z[self.at[u].min(7)] = Complex64::new(w[u].re, 0.0);
        }
        for u in self.reals..(self.reals + self.pairs).min(8) {
            let i = self.at[u].min(6);
            out.z[i] = w[u];
            out.z[i + 1] = w[u].conj();
        }
    }
}

/// Lagrange weights at `v` for the last `usable` (1 to 4) sets of `speeds` (oldest first):
/// cubic through four, quadratic through three, linear through two, the newest alone for
/// one or when the speeds do not allow the others.
#[inline(always)]
pub(crate) fn extrapolation_weights(speeds: [f64; 4], usable: usize, v: f64) -> [f64; 4] {
    let [va, v0, v1, v2] = speeds;
    let w = match usable {
        4.. => {
            // Each weight is Π_{k≠j} (v − v_k)/(v_j − v_k).
            let (ea, e0, e1, e2) = (v - va, v - v0, v - v1, v - v2);
            [
                e0 * e1 * e2 / ((va - v0) * (va - v1) * (va - v2)),
                ea * e1 * e2 / ((v0 - va) * (v0 - v1) * (v0 - v2)),
                ea * e0 * e2 / ((v1 - va) * (v1 - v0) * (v1 - v2)),
                ea * e0 * e1 / ((v2 - va) * (v2 - v0) * (v2 - v1)),
            ]
        }
        3 => {
            let (d01, d02, d12) = (v0 - v1, v0 - v2, v1 - v2);
            let inv = 1.0 / (d01 * d02 * d12);
            [
                0.0,
                (v - v1) * (v - v2) * d12 * inv,
                -(v - v0) * (v - v2) * d02 * inv,
                (v - v0) * (v - v1) * d01 * inv,
            ]
        }
        2 => {
            let t = (v - v2) / (v2 - v1);
            [0.0, 0.0, -t, 1.0 + t]
        }
        _ => [0.0, 0.0, 0.0, 1.0],
    };
    if w.iter().all(|x| x.is_finite()) {
        w
    } else {
        [0.0, 0.0, 0.0, 1.0]
    }
}

/// One warm step of a sweep: guesses for the distinct roots of `shape` at a new speed,
/// `Σ weights[j] history[j]` over the earlier sets of that shape (oldest first; see
/// [`extrapolation_weights`]), polished by Newton's method on `p` (see
/// [`polish_distinct`]), into `w` in the shape's order (see [`Shape::expand`]), with what
/// the step learnt in `report` (valid when it succeeded; the spacing only with `spacing`). `true` when every root was
/// accepted; `false` leaves starting points for a general solve in
/// `w` (the roots polished so far and the guesses of the rest). `p` must have the shape's
/// degree, with non-zero, finite end coefficients, or the step fails.
#[inline]
pub(crate) fn warm_step(
    p: &Poly,
    shape: &Shape,
    history: [&Roots; 4],
    weights: [f64; 4],
    w: &mut [Complex64; 8],
    spacing: bool,
    report: &mut WarmReport,
) -> bool {
    // The spacing only when asked for (a tracker asks; a plain sweep does not pay).
    match (shape.n, shape.pairs, spacing) {
        (4, 0, false) => warm_kernel::<4, 0, false>(p, shape, history, weights, w, report),
        (4, 1, false) => warm_kernel::<4, 1, false>(p, shape, history, weights, w, report),
        (4, 2, false) => warm_kernel::<4, 2, false>(p, shape, history, weights, w, report),
        (6, 0, false) => warm_kernel::<6, 0, false>(p, shape, history, weights, w, report),
        (6, 1, false) => warm_kernel::<6, 1, false>(p, shape, history, weights, w, report),
        (6, 2, false) => warm_kernel::<6, 2, false>(p, shape, history, weights, w, report),
        (6, 3, false) => warm_kernel::<6, 3, false>(p, shape, history, weights, w, report),
        (4, 0, true) => warm_kernel::<4, 0, true>(p, shape, history, weights, w, report),
        (4, 1, true) => warm_kernel::<4, 1, true>(p, shape, history, weights, w, report),
        (4, 2, true) => warm_kernel::<4, 2, true>(p, shape, history, weights, w, report),
        (6, 0, true) => warm_kernel::<6, 0, true>(p, shape, history, weights, w, report),
        (6, 1, true) => warm_kernel::<6, 1, true>(p, shape, history, weights, w, report),
        (6, 2, true) => warm_kernel::<6, 2, true>(p, shape, history, weights, w, report),
        (6, 3, true) => warm_kernel::<6, 3, true>(p, shape, history, weights, w, report),
        _ => {
            warm_guess(shape, history, weights, 8, w);
            false
        }
    }
}

/// How far apart the roots of a set are and how far they moved from the set before, in
/// squared distances: enough for a tracker to know that matching each root to its own
/// continuation is unambiguous (see [`crate::modes::Tracker`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spacing {
    /// Smallest |z_a − z_b|² over two roots of the set (the two members of a pair
    /// included).
    pub separation2: f64,
    /// Largest |z − z_prev|² of a root from the root in its place in the set before.
    pub motion2: f64,
}

/// What a successful [`warm_step`] learnt besides the roots.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct WarmReport {
    /// Some root needed more than one evaluation (its guess was outside the residual
    /// bound, or its first Newton step was not small): a cue to extrapolate from more sets.
    pub(crate) extra: bool,
    /// The new roots' spacing, and their motion from the newest earlier set.
    pub(crate) spacing: Spacing,
}

/// The guesses of [`warm_step`] for the first `m` distinct roots (a constant where the
/// kernel inlines it), into `g`: the sets of zero weight are not read.
#[inline(always)]
fn warm_guess(
    shape: &Shape,
    history: [&Roots; 4],
    weights: [f64; 4],
    m: usize,
    g: &mut [Complex64; 8],
) {
    let [ha, h0, h1, h2] = history;
    let [wa, w0, w1, w2] = weights;
    for u in 0..m.min(8) {
        let i = shape.at[u].min(7);
        g[u] = if w0 != 0.0 {
            let q = h0.z[i] * w0 + h1.z[i] * w1 + h2.z[i] * w2;
            if wa != 0.0 {
                q + ha.z[i] * wa
            } else {
                q
            }
        } else if w1 != 0.0 {
            h1.z[i] * w1 + h2.z[i] * w2
        } else {
            h2.z[i]
        };
    }
}

/// [`warm_step`] for degree `N` with `P` pairs (the reals first), every loop of a fixed
/// length: the guesses polished by [`polish_distinct`], and with `S` their motion.
#[inline(always)]
fn warm_kernel<const N: usize, const P: usize, const S: bool>(
    p: &Poly,
    shape: &Shape,
    history: [&Roots; 4],
    weights: [f64; 4],
    w: &mut [Complex64; 8],
    report: &mut WarmReport,
) -> bool {
    let r = N - 2 * P;
    warm_guess(shape, history, weights, r + P, w);
    let c = p.coeffs();
    if shape.reals != r || c[0] == 0.0 || c[N] == 0.0 {
        return false;
    }
    if !c[..N + 1].iter().all(|v| v.is_finite()) || c[N + 1..].iter().any(|&v| v != 0.0) {
        return false;
    }
    let Some(sep2) = polish_distinct(c, N, &mut w[..r + P], r, &mut report.extra) else {
        return false;
    };
    if !S {
        return true;
    }
    // Motion from the newest earlier set (a pair's members move alike).
    let mut motion2 = 0.0f64;
    for (u, z) in w[..r + P].iter().enumerate() {
        let d2 = (z - history[3].z[shape.at[u].min(7)]).norm_sqr();
        if d2 > motion2 {
            motion2 = d2;
        }
    }
    report.spacing = Spacing {
        separation2: sep2,
        motion2,
    };
    true
}

/// Newton polishing of every previous root (see [`newton_core`]), with the degree made a
/// compile-time constant for the Whipple (4) and Calspan (6) polynomials.
fn newton_polish(q: &[f64], guess: &[Complex64], z: &mut [Complex64]) -> bool {
    match q.len().wrapping_sub(1) {
        4 => newton_core(q, 4, guess, z),
        6 => newton_core(q, 6, guess, z),
        d => newton_core(q, d, guess, z),
    }
}

/// Nudges coincident starting points apart (Aberth divides by their differences).
fn separate(z: &mut [Complex64]) {
    let n = z.len();
    for a in 0..n {
        for b in a + 1..n {
            let scale = z[a].norm().max(z[b].norm()).max(1e-3);
            if (z[a] - z[b]).norm() <= 1e-7 * scale {
                let k = (b + 1) as f64;
                z[b] += Complex64::new(1e-4 * scale * k.cos(), 1e-4 * scale * k.sin());
            }
        }
    }
}

/// Initial points on the circles of the Newton polygon of `q`.
fn newton_polygon_start(q: &[f64], z: &mut [Complex64]) {
    let n = q.len() - 1;
    // Upper convex hull of (k, log|q_k|) over non-zero coefficients.
    let pts: Vec<(usize, f64)> = q
        .iter()
        .enumerate()
        .filter(|(_, v)| **v != 0.0)
        .map(|(k, v)| (k, v.abs().ln()))
        .collect();
    let mut hull: Vec<(usize, f64)> = Vec::with_capacity(pts.len());
    for &p in &pts {
        while hull.len() >= 2 {
            let (k1, y1) = hull[hull.len() - 2];
            let (k2, y2) = hull[hull.len() - 1];
            // Remove the middle point when it lies on or below the chord.
            let cross = (k2 as f64 - k1 as f64) * (p.1 - y1) - (y2 - y1) * (p.0 as f64 - k1 as f64);
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let mut idx = 0;
    for w in hull.windows(2) {
        let (k1, y1) = w[0];
        let (k2, y2) = w[1];
        let m = k2 - k1;
        let r = ((y1 - y2) / m as f64).exp();
        for j in 0..m {
            let angle =
                std::f64::consts::TAU * j as f64 / m as f64 + 0.4 + 0.7 * idx as f64 / n as f64;
            if idx < z.len() {
                z[idx] = Complex64::from_polar(r, angle);
                idx += 1;
            }
        }
    }
    // Zero coefficients at the ends cannot occur here (exact zero roots were removed and the
    // leading coefficient is non-zero), but fill any gap on the unit circle regardless.
    while idx < z.len() {
        z[idx] = Complex64::from_polar(1.0, 0.4 + idx as f64);
        idx += 1;
    }
}

/// Aberth–Ehrlich iteration (Gauss–Seidel style), bounded.
fn aberth(q: &[f64], z: &mut [Complex64]) -> Result<(), RootError> {
    let n = z.len();
    let mut done = [false; 8];
    let mut worst = f64::INFINITY;
    for iter in 0..MAX_ABERTH_ITERATIONS {
        let mut all = true;
        worst = 0.0f64;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let (v, d, b) = horner(q, z[i]);
            let be = if b == 0.0 { 0.0 } else { v.norm() / b };
            worst = worst.max(be);
            if be <= 2.0 * f64::EPSILON {
                done[i] = true;
                continue;
            }
            let w = v / d;
            let mut s = Complex64::new(0.0, 0.0);
            for j in 0..n {
                if j != i {
                    s += (z[i] - z[j]).inv();
                }
            }
            let step = w / (Complex64::new(1.0, 0.0) - w * s);
            if !step.is_finite() {
                // Perturb and carry on; the bound on sweeps still applies.
                z[i] += Complex64::new(1e-3 * (1.0 + z[i].norm()), 1e-3);
                all = false;
                continue;
            }
            z[i] -= step;
            if step.norm() <= 2.0 * f64::EPSILON * z[i].norm() {
                done[i] = true;
            } else {
                all = false;
            }
        }
        if all && iter > 0 {
            return Ok(());
        }
    }
    let worst_now = z
        .iter()
        .map(|&zi| {
            let (v, _, b) = horner(q, zi);
            if b == 0.0 {
                0.0
            } else {
                v.norm() / b
            }
        })
        .fold(0.0, f64::max);
    if worst_now <= BACKWARD_ERROR_TOLERANCE {
        // Stalled at the rounding floor (clusters do this); accepted on the residual.
        return Ok(());
    }
    Err(RootError::NoConvergence {
        iterations: MAX_ABERTH_ITERATIONS,
        backward_error: worst.min(worst_now),
    })
}

/// Makes the set exactly conjugate-symmetric and orders it: real roots as found, each
/// complex pair as `(z, z̄)` with `Im z > 0`, adjacent.
fn symmetrize(z: &mut [Complex64]) {
    let n = z.len();
    let mut is_real = [false; 8];
    for i in 0..n {
        let zc = z[i].conj();
        let nearest_other = (0..n)
            .filter(|&j| j != i)
            .map(|j| (z[j] - zc).norm())
            .fold(f64::INFINITY, f64::min);
        is_real[i] = 2.0 * z[i].im.abs() <= nearest_other;
    }
    let mut out = [Complex64::new(0.0, 0.0); 8];
    let mut used = [false; 8];
    let mut k = 0;
    for i in 0..n {
        if used[i] {
            continue;
        }
        if is_real[i] {
            out[k] = Complex64::new(z[i].re, 0.0);
            used[i] = true;
            k += 1;
            continue;
        }
        // Pair with the nearest unused non-real root to the conjugate.
        let zc = z[i].conj();
        let partner = (0..n)
            .filter(|&j| j != i && !used[j] && !is_real[j])
            .min_by(|&a, &b| (z[a] - zc).norm().total_cmp(&(z[b] - zc).norm()));
        used[i] = true;
        match partner {
            Some(j) => {
                used[j] = true;
                let re = 0.5 * (z[i].re + z[j].re);
                let im = 0.5 * (z[i].im.abs() + z[j].im.abs());
                out[k] = Complex64::new(re, im);
                out[k + 1] = Complex64::new(re, -im);
                k += 2;
            }
            None => {
                // No partner: rounding put a real root slightly off the axis.
                out[k] = Complex64::new(z[i].re, 0.0);
                k += 1;
            }
        }
    }
    z.copy_from_slice(&out[..n]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly_from_roots(reals: &[f64], pairs: &[(f64, f64)]) -> Poly {
        let mut p = Poly::constant(1.0);
        for &r in reals {
            p = p.checked_mul(&Poly::quadratic(-r, 1.0, 0.0)).unwrap();
        }
        for &(re, im) in pairs {
            p = p
                .checked_mul(&Poly::quadratic(re * re + im * im, -2.0 * re, 1.0))
                .unwrap();
        }
        p
    }

    fn assert_has_root(r: &Roots, want: Complex64, tol: f64) {
        let best = r
            .as_slice()
            .iter()
            .map(|z| (z - want).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            best <= tol * want.norm().max(1.0),
            "missing {want}: {:?}",
            r.as_slice()
        );
    }

    #[test]
    fn widely_spread_roots_are_found() {
        // Root moduli from 1e-2 to 1e3, like a bicycle's capsize and fast real modes.
        let p = poly_from_roots(&[-1200.0, 0.013, -7.5], &[(-0.4, 3.7), (-15.0, 80.0)]);
        let p = p.scale(3.0e7);
        let r = solve(&p).unwrap();
        assert_eq!(r.len(), 7);
        // Simple, well-separated roots: relative accuracy near machine precision; 1e-10
        // allows for the conditioning of the product form.
        for want in [
            Complex64::new(-1200.0, 0.0),
            Complex64::new(0.013, 0.0),
            Complex64::new(-7.5, 0.0),
            Complex64::new(-0.4, 3.7),
            Complex64::new(-0.4, -3.7),
            Complex64::new(-15.0, 80.0),
        ] {
            assert_has_root(&r, want, 1e-10);
        }
        // reals exactly real, pairs exactly conjugate
        let nreal = r.as_slice().iter().filter(|z| z.im == 0.0).count();
        assert_eq!(nreal, 3);
    }

    #[test]
    fn warm_start_follows_and_agrees_with_cold() {
        let p1 = poly_from_roots(&[-20.0, -0.5], &[(-1.0, 4.0), (-3.0, 30.0)]);
        let p2 = poly_from_roots(&[-20.5, -0.45], &[(-1.1, 4.1), (-3.0, 31.0)]);
        let r1 = solve(&p1).unwrap();
        let r2w = solve_near(&p2, &r1).unwrap();
        let r2c = solve(&p2).unwrap();
        for z in r2c.as_slice() {
            assert_has_root(&r2w, *z, 1e-12);
        }
        // order follows the previous roots
        for (a, b) in r1.as_slice().iter().zip(r2w.as_slice()) {
            assert!((a - b).norm() < 2.0, "{a} -> {b}");
        }
    }

    #[test]
    fn two_guesses_converging_to_one_root_are_detected() {
        // Warm start with two guesses either side of the same real root (−2) and none
        // near another (5): Newton takes both to −2. The warm path must see the duplicate
        // (and the wrong Vieta sum) and fall back, so that every root is still found.
        let p = poly_from_roots(&[-2.0, 5.0, -30.0], &[(-1.0, 3.0)]);
        let mut guess = solve(&p).unwrap();
        for z in guess.z[..guess.n].iter_mut() {
            if (z.re - 5.0).abs() < 1e-9 {
                *z = Complex64::new(-2.000_001, 0.0);
            } else if (z.re + 2.0).abs() < 1e-9 {
                *z = Complex64::new(-1.999_999, 0.0);
            }
        }
        let r = solve_near(&p, &guess).unwrap();
        for want in [-2.0, 5.0, -30.0] {
            assert_has_root(&r, Complex64::new(want, 0.0), 1e-12);
        }
        assert_has_root(&r, Complex64::new(-1.0, 3.0), 1e-12);
        // The Newton polish itself reports failure for those guesses.
        let mut z = [Complex64::new(0.0, 0.0); 8];
        let q = &p.coeffs()[..=5];
        assert!(!newton_polish(q, &guess.z[..5], &mut z[..5]));
    }

    #[test]
    fn double_root_is_handled_within_sqrt_eps() {
        let p = poly_from_roots(&[-2.0, -2.0, 5.0], &[(1.0, 1.0)]);
        let r = solve(&p).unwrap();
        // a double root is determined only to ~sqrt(eps) ≈ 1.5e-8
        assert_has_root(&r, Complex64::new(-2.0, 0.0), 1e-7);
        assert_has_root(&r, Complex64::new(5.0, 0.0), 1e-12);
    }

    #[test]
    fn zero_roots_and_low_degrees() {
        let p = Poly::from_ascending(&[0.0, 0.0, 2.0, -1.0]).unwrap();
        let r = solve(&p).unwrap();
        assert_eq!(r.len(), 3);
        assert_has_root(&r, Complex64::new(2.0, 0.0), 1e-14);
        assert_eq!(r.as_slice().iter().filter(|z| z.norm() == 0.0).count(), 2);
        let q = Poly::quadratic(5.0, 2.0, 1.0);
        let r = solve(&q).unwrap();
        assert_has_root(&r, Complex64::new(-1.0, 2.0), 1e-14);
    }

    #[test]
    fn bad_polynomials_are_errors() {
        assert!(matches!(
            solve(&Poly::constant(3.0)),
            Err(RootError::Degenerate { .. })
        ));
        assert!(matches!(
            solve(&Poly::quadratic(1.0, f64::NAN, 1.0)),
            Err(RootError::NonFinite { index: 1, .. })
        ));
    }

    #[test]
    fn every_root_has_small_residual_on_random_polynomials() {
        // A deterministic pseudo-random family (xorshift) of degree-6 polynomials with
        // coefficients over 12 decades; each root must satisfy the backward-error bound.
        let mut s: u64 = 0x9E3779B97F4A7C15;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..2000 {
            let mut c = [0.0; 7];
            for v in &mut c {
                let mag = 10f64.powf(12.0 * next() - 6.0);
                *v = if next() < 0.5 { -mag } else { mag };
            }
            let p = Poly::from_ascending(&c).unwrap();
            let r = solve(&p).unwrap();
            assert_eq!(r.len(), 6);
            for z in r.as_slice() {
                assert!(backward_error(&p, *z) <= 1e-10, "{z} of {c:?}");
            }
        }
    }
}

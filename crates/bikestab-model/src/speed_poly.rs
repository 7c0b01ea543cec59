//! Polynomials in the forward speed V with rigorous rounding-error radii, and the certified
//! isolation of their real roots.
//!
//! Every characteristic coefficient of the models is a polynomial in V once the powers of V
//! that the tyre terms divide by are cleared (the Calspan equations of motion are written
//! "× V" for that reason). [`SpeedPoly`] holds such a polynomial as ascending coefficients,
//! each with an absolute error radius: the coefficient computed in floating point differs
//! from the exact value of the same formula, on the same (exactly represented) parameters,
//! by at most its radius. Radii follow the standard a-priori bounds of IEEE round-to-nearest
//! arithmetic (unit roundoff u = 2⁻⁵³: a sum or product is off by at most u times its
//! magnitude; a dot product of m terms by γ_m = m u / (1 − m u) times the sum of the
//! magnitudes), and are themselves inflated by a relative 2⁻⁴⁰ at each operation, which
//! covers the rounding of the radius arithmetic.
//!
//! # Root isolation
//!
//! [`SpeedPoly::isolate_roots`] finds every real root in a speed range by Descartes' rule of
//! signs in the Bernstein basis (the Vincent–Collins–Akritas method in its Bernstein form):
//! on an interval, the number of sign variations of the Bernstein coefficients bounds the
//! number of roots there and has the same parity. A coefficient is *certain* when its
//! magnitude exceeds its radius; an uncertain one may take either sign, so the count is
//! taken both ways (the fewest and the most variations possible). An interval is discarded
//! when even the most is zero, accepted as holding exactly one root when both are one, and
//! split otherwise (de Casteljau, which only forms convex combinations, so radii grow by a
//! few u per level).
//! Nothing is ever discarded on an uncertain count, so no root can be missed; when an
//! interval cannot be resolved by [`MAX_DEPTH`] splits (a double root, a tangency, two
//! roots closer than the rounding allows, or a polynomial that rounding makes
//! indistinguishable from zero) the isolation returns [`IsolationError::Uncertified`]
//! rather than a guess.
//!
//! Each isolated root is then refined on its bracket: first by bisection on signs that the
//! Horner running-error bound certifies (giving an *enclosure* that certainly contains the
//! root), then on computed signs down to adjacent doubles (the reported value).

/// Most coefficients a [`SpeedPoly`] holds (degree ≤ 47). The largest polynomial formed
/// is the full Calspan model's Hurwitz determinant Δ₅: five coefficients of V-degree ≤ 8.
pub const CAPACITY: usize = 48;
/// Most halvings of the search range in [`SpeedPoly::isolate_roots`].
pub const MAX_DEPTH: usize = 60;
/// Most intervals examined by one isolation.
pub const MAX_INTERVALS: usize = 20_000;

const U: f64 = f64::EPSILON * 0.5;
const INFLATE: f64 = 1.0 + 1.0 / (1u64 << 40) as f64;

fn gamma(m: usize) -> f64 {
    let mu = m as f64 * U;
    mu / (1.0 - mu)
}

/// A real number with an absolute error radius: the exact value lies in `[v − r, v + r]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// Computed value.
    pub v: f64,
    /// Radius (≥ 0).
    pub r: f64,
}

impl Ball {
    /// An exactly known number (a parameter as given).
    pub const fn exact(v: f64) -> Ball {
        Ball { v, r: 0.0 }
    }
    /// A number computed to within `ulps` units of roundoff of its magnitude (e.g. a library
    /// sine or cosine, correct to about one unit in the last place).
    pub fn approx(v: f64, ulps: f64) -> Ball {
        Ball {
            v,
            r: ulps * U * v.abs(),
        }
    }
    /// The sign is certain: the ball excludes zero.
    pub fn certain(&self) -> bool {
        self.v.abs() > self.r
    }
}

impl std::ops::Add for Ball {
    type Output = Ball;
    fn add(self, o: Ball) -> Ball {
        let v = self.v + o.v;
        Ball {
            v,
            r: (self.r + o.r + U * v.abs()) * INFLATE,
        }
    }
}
impl std::ops::Sub for Ball {
    type Output = Ball;
    fn sub(self, o: Ball) -> Ball {
        self + (-o)
    }
}
impl std::ops::Neg for Ball {
    type Output = Ball;
    fn neg(self) -> Ball {
        Ball {
            v: -self.v,
            r: self.r,
        }
    }
}
impl std::ops::Mul for Ball {
    type Output = Ball;
    fn mul(self, o: Ball) -> Ball {
        let v = self.v * o.v;
        Ball {
            v,
            r: (self.v.abs() * o.r + self.r * o.v.abs() + self.r * o.r + U * v.abs()) * INFLATE,
        }
    }
}
impl std::ops::Div for Ball {
    type Output = Ball;
    /// Valid while the divisor's radius is small against its value (it always is here:
    /// divisors are exact parameters or wheel radii).
    fn div(self, o: Ball) -> Ball {
        let v = self.v / o.v;
        let d = o.v.abs() - o.r;
        let r = if d > 0.0 {
            (self.r + v.abs() * o.r) / d
        } else {
            f64::INFINITY
        };
        Ball {
            v,
            r: (r + U * v.abs()) * INFLATE,
        }
    }
}

/// A real polynomial in V, `c[0] + c[1] V + …`, each coefficient with an error radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedPoly {
    c: [f64; CAPACITY],
    r: [f64; CAPACITY],
    len: usize,
}

impl Default for SpeedPoly {
    fn default() -> Self {
        SpeedPoly::zero()
    }
}

/// Why a root isolation failed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum IsolationError {
    /// Every coefficient is zero, or within its rounding radius of zero: the polynomial is
    /// (or cannot be told from) zero on the whole range.
    #[error("the polynomial is zero to within its rounding error")]
    IdenticallyZero,
    /// The roots in `[lo, hi]` (m/s) cannot be counted with certainty: a double root or a
    /// tangency there, or roots closer than the rounding error resolves.
    #[error("the roots {} cannot be separated with certainty (a double root or tangency, or roots closer than rounding resolves)", crate::calspan::interval(*lo, *hi, "m/s"))]
    Uncertified {
        /// Lower end (m/s).
        lo: f64,
        /// Upper end (m/s).
        hi: f64,
    },
    /// A coefficient or radius is not finite.
    #[error("a coefficient is not finite")]
    NonFinite,
    /// A product would exceed [`CAPACITY`] coefficients.
    #[error("polynomial degree exceeds the capacity of {CAPACITY} coefficients")]
    Capacity,
}

/// One real root: the reported value and an interval that contains it (its ends' signs
/// certified on the Bernstein coefficients, and narrowed only on signs that Horner's
/// running-error bound certifies).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IsolatedRoot {
    /// The root refined to adjacent doubles on computed signs (m/s).
    pub value: f64,
    /// An interval whose ends have certified opposite signs (m/s). Its ends are computed
    /// split points, good to a few ulps.
    pub enclosure: (f64, f64),
    /// A bound on the error of `value` (m/s) from the polynomial's conditioning at the
    /// root: see [`SpeedPoly::root_error_bound`]. Near a double root (a tangency, two
    /// windows that nearly touch) it is far above an ulp.
    pub error_bound: f64,
}

impl SpeedPoly {
    /// The zero polynomial.
    pub const fn zero() -> SpeedPoly {
        SpeedPoly {
            c: [0.0; CAPACITY],
            r: [0.0; CAPACITY],
            len: 0,
        }
    }

    /// `b · V^k`.
    pub fn monomial(b: Ball, k: usize) -> SpeedPoly {
        let mut p = SpeedPoly::zero();
        if k < CAPACITY {
            p.c[k] = b.v;
            p.r[k] = b.r;
            p.len = k + 1;
        }
        p.trim();
        p
    }

    /// From `(power, coefficient)` terms (powers below [`CAPACITY`]).
    pub fn from_terms(terms: &[(usize, Ball)]) -> SpeedPoly {
        terms.iter().fold(SpeedPoly::zero(), |acc, &(k, b)| {
            acc + SpeedPoly::monomial(b, k)
        })
    }

    fn trim(&mut self) {
        while self.len > 0 && self.c[self.len - 1] == 0.0 && self.r[self.len - 1] == 0.0 {
            self.len -= 1;
        }
    }

    /// Degree (`None` for the exact zero polynomial).
    pub fn degree(&self) -> Option<usize> {
        self.len.checked_sub(1)
    }

    /// Coefficient of V^k with its radius.
    pub fn coeff(&self, k: usize) -> Ball {
        if k < self.len {
            Ball {
                v: self.c[k],
                r: self.r[k],
            }
        } else {
            Ball::exact(0.0)
        }
    }

    /// `true` when every coefficient and radius is finite.
    pub fn is_finite(&self) -> bool {
        self.c[..self.len]
            .iter()
            .chain(&self.r[..self.len])
            .all(|x| x.is_finite())
    }

    /// Product; `None` when the degree would exceed [`CAPACITY`] − 1.
    pub fn checked_mul(&self, o: &SpeedPoly) -> Option<SpeedPoly> {
        if self.len == 0 || o.len == 0 {
            return Some(SpeedPoly::zero());
        }
        let len = self.len + o.len - 1;
        if len > CAPACITY {
            return None;
        }
        let mut out = SpeedPoly::zero();
        let mut mag = [0.0; CAPACITY];
        let mut cnt = [0usize; CAPACITY];
        for i in 0..self.len {
            let (a, ra) = (self.c[i], self.r[i]);
            if a == 0.0 && ra == 0.0 {
                continue;
            }
            for j in 0..o.len {
                let (b, rb) = (o.c[j], o.r[j]);
                if b == 0.0 && rb == 0.0 {
                    continue;
                }
                let k = i + j;
                out.c[k] += a * b;
                mag[k] += (a * b).abs();
                out.r[k] += a.abs() * rb + ra * b.abs() + ra * rb;
                cnt[k] += 1;
            }
        }
        for k in 0..len {
            out.r[k] = (out.r[k] + gamma(cnt[k] + 1) * mag[k]) * INFLATE;
        }
        out.len = len;
        out.trim();
        Some(out)
    }

    /// Multiplies by a number.
    pub fn scale(&self, b: Ball) -> SpeedPoly {
        let mut out = *self;
        for k in 0..self.len {
            let x = Ball {
                v: self.c[k],
                r: self.r[k],
            } * b;
            out.c[k] = x.v;
            out.r[k] = x.r;
        }
        out.trim();
        out
    }

    /// Derivative with respect to V.
    pub fn derivative(&self) -> SpeedPoly {
        let mut out = SpeedPoly::zero();
        for k in 1..self.len {
            let x = Ball {
                v: self.c[k],
                r: self.r[k],
            } * Ball::exact(k as f64);
            out.c[k - 1] = x.v;
            out.r[k - 1] = x.r;
        }
        out.len = self.len.saturating_sub(1);
        out.trim();
        out
    }

    /// Value at `v` (Horner).
    pub fn eval(&self, v: f64) -> f64 {
        self.c[..self.len]
            .iter()
            .rev()
            .fold(0.0, |acc, &a| acc * v + a)
    }

    /// Value at `v` with a bound on its distance from the exact polynomial's value there:
    /// Horner's running error γ_{2n} Σ|c_k||v|^k plus the coefficients' radii Σ r_k |v|^k.
    pub fn eval_ball(&self, v: f64) -> Ball {
        let x = v.abs();
        let (mut p, mut m, mut r) = (0.0, 0.0, 0.0);
        for k in (0..self.len).rev() {
            p = p * v + self.c[k];
            m = m * x + self.c[k].abs();
            r = r * x + self.r[k];
        }
        Ball {
            v: p,
            r: (r + gamma(2 * self.len + 1) * m) * INFLATE,
        }
    }

    /// Every real root in `[lo, hi]` (0 < lo < hi), in increasing order, isolated with
    /// certainty and refined (see the module documentation).
    pub fn isolate_roots(&self, lo: f64, hi: f64) -> Result<Vec<IsolatedRoot>, IsolationError> {
        let (stripped, intervals) = self.isolating_intervals(lo, hi)?;
        let mut out = Vec::new();
        for (a, b, neg_at_a) in intervals {
            out.push(stripped.refine(a, b, neg_at_a));
        }
        // Roots refined onto the ends of the range belong to it; one refined just outside
        // (it was in an interval straddling an end) does not.
        out.retain(|r| r.value >= lo && r.value <= hi);
        Ok(out)
    }

    /// The polynomial without its structural factor V^k, and intervals of V, each holding
    /// exactly one of its roots (with the sign at the lower end: `true` for negative),
    /// covering every root in `[lo, hi]`.
    #[allow(clippy::type_complexity)]
    fn isolating_intervals(
        &self,
        lo: f64,
        hi: f64,
    ) -> Result<(SpeedPoly, Vec<(f64, f64, bool)>), IsolationError> {
        if !self.is_finite() {
            return Err(IsolationError::NonFinite);
        }
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(IsolationError::Uncertified { lo, hi });
        }
        // Structural zeros at the low end (exactly zero, radius zero) are a factor V^k: roots
        // at V = 0, outside every search range.
        let z = (0..self.len)
            .find(|&k| self.c[k] != 0.0 || self.r[k] != 0.0)
            .unwrap_or(self.len);
        let n = self.len - z;
        if n == 0 {
            return Err(IsolationError::IdenticallyZero);
        }
        if (z..self.len).all(|k| self.c[k].abs() <= self.r[k]) {
            return Err(IsolationError::IdenticallyZero);
        }
        let mut stripped = SpeedPoly::zero();
        stripped.c[..n].copy_from_slice(&self.c[z..self.len]);
        stripped.r[..n].copy_from_slice(&self.r[z..self.len]);
        stripped.len = n;
        let deg = n - 1;
        if deg == 0 {
            return Ok((stripped, Vec::new()));
        }
        // q(t) = p(hi t) / hi^z, t ∈ [0, 1]: coefficients d_j = c_{z+j} hi^j.
        let mut d = [0.0; CAPACITY];
        let mut dr = [0.0; CAPACITY];
        let mut pw = 1.0;
        for j in 0..=deg {
            d[j] = self.c[z + j] * pw;
            dr[j] = (self.r[z + j] * pw + 2.0 * U * d[j].abs() * (j as f64 + 1.0)) * INFLATE;
            pw *= hi;
        }
        // Bernstein coefficients on [0, 1]: b_i = Σ_{j ≤ i} C(i, j)/C(n, j) d_j, with
        // non-negative weights (each computed to a few ulps).
        let mut b = [0.0; CAPACITY];
        let mut br = [0.0; CAPACITY];
        for i in 0..=deg {
            let (mut s, mut m, mut r) = (0.0, 0.0, 0.0);
            for j in 0..=i {
                let w = binom_ratio(i, j, deg);
                s += w * d[j];
                m += (w * d[j]).abs();
                r += w * dr[j];
            }
            b[i] = s;
            br[i] = (r * (1.0 + gamma(4)) + gamma(i + 2 * deg + 4) * m) * INFLATE;
        }
        let t_lo = lo / hi;
        let mut stack: Vec<(f64, f64, usize, [f64; CAPACITY], [f64; CAPACITY])> =
            vec![(0.0, 1.0, 0, b, br)];
        let mut found: Vec<(f64, f64, bool)> = Vec::new();
        let mut examined = 0;
        while let Some((t0, t1, depth, b, br)) = stack.pop() {
            examined += 1;
            if examined > MAX_INTERVALS {
                return Err(IsolationError::Uncertified {
                    lo: t0 * hi,
                    hi: t1 * hi,
                });
            }
            if t1 < t_lo {
                continue;
            }
            let (vmin, vmax) = variations(&b[..=deg], &br[..=deg]);
            if vmax == 0 {
                continue;
            }
            if vmin == 1 && vmax == 1 {
                // One certain variation and no uncertain coefficient able to add one: the
                // end coefficients (the values at the ends) are certain and opposite, bar
                // exact zeros, which are skipped; take the first certain sign.
                let neg = b[..=deg]
                    .iter()
                    .zip(&br[..=deg])
                    .find(|(x, e)| x.abs() > **e)
                    .is_some_and(|(x, _)| *x < 0.0);
                found.push((t0 * hi, t1 * hi, neg));
                continue;
            }
            if depth >= MAX_DEPTH {
                return Err(IsolationError::Uncertified {
                    lo: (t0 * hi).max(lo),
                    hi: t1 * hi,
                });
            }
            let (left, right) = de_casteljau(&b[..=deg], &br[..=deg]);
            let tm = t0 + SPLIT * (t1 - t0);
            stack.push((tm, t1, depth + 1, right.0, right.1));
            stack.push((t0, tm, depth + 1, left.0, left.1));
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok((stripped, found))
    }

    /// Refines the single root of `[a, b]`, where the sign at `a` is negative when
    /// `neg_at_a`.
    fn refine(&self, a: f64, b: f64, neg_at_a: bool) -> IsolatedRoot {
        let (mut l, mut h) = (a, b);
        let mut enclosure = (a, b);
        // The ends' signs were certified on the Bernstein coefficients; the enclosure is
        // narrowed only while Horner's bound also certifies them.
        let (fa, fb) = (self.eval_ball(a), self.eval_ball(b));
        let mut certified =
            fa.certain() && fb.certain() && (fa.v < 0.0) == neg_at_a && (fb.v < 0.0) != neg_at_a;
        for _ in 0..200 {
            let mid = 0.5 * (l + h);
            if mid <= l || mid >= h {
                break;
            }
            let f = self.eval_ball(mid);
            if f.v == 0.0 {
                l = mid;
                h = mid;
                break;
            }
            if (f.v < 0.0) == neg_at_a {
                l = mid;
            } else {
                h = mid;
            }
            if certified {
                if f.certain() {
                    enclosure = (l, h);
                } else {
                    certified = false;
                }
            }
        }
        let value = 0.5 * (l + h);
        IsolatedRoot {
            value,
            enclosure,
            error_bound: self.root_error_bound(value, enclosure),
        }
    }

    /// How far the root `x` (with its certified `enclosure`) may be from the root of the
    /// exact polynomial, or of one whose coefficients differ by their rounding radii
    /// (about what a 1-ulp change of the parameters does). Near `x` the polynomial is
    /// uncertain by ρ = the radius of [`SpeedPoly::eval_ball`] (coefficient radii and
    /// Horner's rounding), and a root moves by δ where |p′| δ + |p″| δ²/2 = ρ:
    /// δ = 2ρ / (|p′| + √(p′² + 2 |p″| ρ)), which is ρ/|p′| at a simple root and
    /// √(2ρ/|p″|) at a double one. The bound is the largest of δ, the distance from `x` to
    /// the enclosure's ends and one ulp of `x`; infinite when p′ and p″ both vanish.
    pub fn root_error_bound(&self, x: f64, enclosure: (f64, f64)) -> f64 {
        let d1 = self.derivative();
        let rho = self.eval_ball(x).r;
        let p1 = d1.eval(x).abs();
        let p2 = d1.derivative().eval(x).abs();
        let delta = if rho == 0.0 {
            0.0
        } else {
            let q = p1 + (p1 * p1 + 2.0 * p2 * rho).sqrt();
            if q > 0.0 {
                2.0 * rho / q
            } else {
                f64::INFINITY
            }
        };
        let ulp = f64::from_bits(x.abs().to_bits() + 1) - x.abs();
        let delta = if delta.is_nan() { f64::INFINITY } else { delta };
        delta.max(x - enclosure.0).max(enclosure.1 - x).max(ulp)
    }
}

/// `C(i, j) / C(n, j)` for `j ≤ i ≤ n`.
fn binom_ratio(i: usize, j: usize, n: usize) -> f64 {
    // Π_{k=0}^{j−1} (i − k)/(n − k)
    let mut w = 1.0;
    for k in 0..j {
        w *= (i - k) as f64 / (n - k) as f64;
    }
    w
}

/// The fewest and the most sign variations the coefficient balls allow (an exact zero is
/// skipped, as in Descartes' rule; an uncertain coefficient may take either sign).
fn variations(b: &[f64], r: &[f64]) -> (usize, usize) {
    // Fewest: certain signs only.
    let mut last = 0i8;
    let mut fewest = 0;
    for (&x, &e) in b.iter().zip(r) {
        if x.abs() > e {
            let s = if x > 0.0 { 1 } else { -1 };
            if last != 0 && s != last {
                fewest += 1;
            }
            last = s;
        }
    }
    // Most: dynamic programme over the last sign (+ or −).
    let mut best: [Option<usize>; 2] = [None, None]; // [ending +, ending −]
    for (&x, &e) in b.iter().zip(r) {
        if x == 0.0 && e == 0.0 {
            continue;
        }
        let can_pos = x > 0.0 || x.abs() <= e;
        let can_neg = x < 0.0 || x.abs() <= e;
        let prev = best;
        let from = |target: usize| -> Option<usize> {
            let same = prev[target];
            let other = prev[1 - target].map(|v| v + 1);
            match (same, other) {
                (None, None) => Some(0),
                (a, b) => a.max(b),
            }
        };
        best = [
            if can_pos { from(0) } else { None },
            if can_neg { from(1) } else { None },
        ];
    }
    let most = best[0].max(best[1]).unwrap_or(0);
    (fewest, most.max(fewest))
}

type Halves = (
    ([f64; CAPACITY], [f64; CAPACITY]),
    ([f64; CAPACITY], [f64; CAPACITY]),
);

/// Where an interval is split (as a fraction of it): not one half, so that round speeds
/// (a root at exactly 5 m/s in a range to 10 m/s) do not fall on a split point, where the
/// end coefficient of both parts would be zero within rounding and never certain.
/// Dyadic (249/512), so that `1 − SPLIT` is exact and the two weights sum to exactly one.
const SPLIT: f64 = 249.0 / 512.0;

/// Splits Bernstein coefficients on an interval into those of its two parts (at
/// [`SPLIT`]).
fn de_casteljau(b: &[f64], r: &[f64]) -> Halves {
    let n = b.len();
    let mut w = [0.0; CAPACITY];
    let mut wr = [0.0; CAPACITY];
    w[..n].copy_from_slice(b);
    wr[..n].copy_from_slice(r);
    let mut left = ([0.0; CAPACITY], [0.0; CAPACITY]);
    let mut right = ([0.0; CAPACITY], [0.0; CAPACITY]);
    left.0[0] = w[0];
    left.1[0] = wr[0];
    right.0[n - 1] = w[n - 1];
    right.1[n - 1] = wr[n - 1];
    for level in 1..n {
        for k in 0..n - level {
            let (x, y) = ((1.0 - SPLIT) * w[k], SPLIT * w[k + 1]);
            let v = x + y;
            // Two products and a sum: at most 2u (|x| + |y|) off (not u |v|: x and y can
            // cancel), plus the propagated radii.
            wr[k] = ((1.0 - SPLIT) * wr[k] + SPLIT * wr[k + 1] + 3.0 * U * (x.abs() + y.abs()))
                * INFLATE;
            w[k] = v;
        }
        left.0[level] = w[0];
        left.1[level] = wr[0];
        right.0[n - 1 - level] = w[n - 1 - level];
        right.1[n - 1 - level] = wr[n - 1 - level];
    }
    (left, right)
}

impl std::ops::Add for SpeedPoly {
    type Output = SpeedPoly;
    fn add(self, o: SpeedPoly) -> SpeedPoly {
        let mut out = SpeedPoly::zero();
        out.len = self.len.max(o.len);
        for k in 0..out.len {
            let x = self.coeff(k) + o.coeff(k);
            out.c[k] = x.v;
            out.r[k] = if self.coeff(k).r == 0.0 && o.coeff(k).r == 0.0 && x.v == 0.0 {
                0.0
            } else {
                x.r
            };
        }
        out.trim();
        out
    }
}

impl std::ops::Sub for SpeedPoly {
    type Output = SpeedPoly;
    fn sub(self, o: SpeedPoly) -> SpeedPoly {
        self + (-o)
    }
}

impl std::ops::Neg for SpeedPoly {
    type Output = SpeedPoly;
    fn neg(self) -> SpeedPoly {
        let mut out = self;
        for k in 0..self.len {
            out.c[k] = -self.c[k];
        }
        out
    }
}

/// Determinant of a k×k matrix (k ≤ 6) of speed polynomials by Laplace expansion over
/// column subsets (a sum of signed products, no division): row by row, `f[S]` is the
/// determinant of the first |S| rows on the columns S. `None` entries are exact zeros.
pub fn det(m: &[Vec<Option<SpeedPoly>>]) -> Result<SpeedPoly, IsolationError> {
    Ok(det_with(
        m,
        SpeedPoly::monomial(Ball::exact(1.0), 0),
        |a, b| a.checked_mul(b).ok_or(IsolationError::Capacity),
        |a, b| *a + *b,
        |a| -*a,
    )?
    .unwrap_or_default())
}

/// [`det`] over any ring given by its unit and operations (used for matrices of
/// polynomials in s whose coefficients are speed polynomials). `None` for a structurally
/// zero determinant.
pub(crate) fn det_with<T: Clone>(
    m: &[Vec<Option<T>>],
    one: T,
    mul: impl Fn(&T, &T) -> Result<T, IsolationError>,
    add: impl Fn(&T, &T) -> T,
    neg: impl Fn(&T) -> T,
) -> Result<Option<T>, IsolationError> {
    let k = m.len();
    let full = (1usize << k) - 1;
    let mut f: Vec<Option<T>> = vec![None; 1 << k];
    f[0] = Some(one);
    for mask in 0..full {
        let row = mask.count_ones() as usize;
        let Some(acc) = f[mask].clone() else { continue };
        for col in 0..k {
            if mask & (1 << col) != 0 {
                continue;
            }
            let Some(e) = &m[row][col] else { continue };
            // Sign: the number of chosen columns to the right of `col`.
            let above = (mask >> (col + 1)).count_ones();
            let term = mul(&acc, e)?;
            let term = if above % 2 == 1 { neg(&term) } else { term };
            let next = mask | (1 << col);
            f[next] = Some(match &f[next] {
                Some(x) => add(x, &term),
                None => term,
            });
        }
    }
    Ok(f[full].take())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from(c: &[f64]) -> SpeedPoly {
        SpeedPoly::from_terms(
            &c.iter()
                .enumerate()
                .map(|(k, &x)| (k, Ball::exact(x)))
                .collect::<Vec<_>>(),
        )
    }

    fn product_of_roots(roots: &[f64]) -> SpeedPoly {
        roots.iter().fold(from(&[1.0]), |p, &r| {
            p.checked_mul(&from(&[-r, 1.0])).unwrap()
        })
    }

    #[test]
    fn finds_every_root_including_close_ones() {
        // Roots 0.02 apart, like the narrow stable window of a short-trail bicycle, among
        // well-separated ones, and one outside the range.
        let roots = [0.3, 4.79, 4.81, 11.0, 30.0, 70.0];
        let p = product_of_roots(&roots);
        let got = p.isolate_roots(0.1, 50.0).unwrap();
        let want = [0.3, 4.79, 4.81, 11.0, 30.0];
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (g, w) in got.iter().zip(want) {
            // Simple roots of a well-conditioned product: refined to ~1e-13 relative.
            assert!((g.value - w).abs() <= 1e-12 * w, "{} vs {w}", g.value);
            assert!(g.enclosure.0 <= w && w <= g.enclosure.1);
        }
    }

    #[test]
    fn a_near_double_root_gets_an_error_bound_from_its_conditioning() {
        // Issue 25, item 14: two stable windows nearly touching are a near-double root of
        // a criterion; its roots were reported as if to machine precision while a 1-ulp
        // change of the inputs moved them by ~1e-9. Here two roots 1e-6 m/s apart beside a
        // simple one: a 1-ulp change of the constant coefficient moves the close pair by
        // ρ/|p′| ≈ 1e-9, the simple root by ~1e-15.
        let (a, eps) = (2.6222454165599, 1e-5);
        let p = product_of_roots(&[a, a + eps, 5.0]);
        let got = p.isolate_roots(0.1, 10.0).unwrap();
        assert_eq!(got.len(), 3, "{got:?}");
        let mut q = p;
        q.c[0] = f64::from_bits(q.c[0].to_bits() + 1);
        let moved = q.isolate_roots(0.1, 10.0).unwrap();
        for (g, m) in got.iter().zip(&moved) {
            let shift = (g.value - m.value).abs();
            // The bound covers what a 1-ulp change does (first order, so within a factor 4
            // of ρ/|p′|: ρ sums a few ulps of every coefficient).
            assert!(shift <= g.error_bound, "{g:?} moved {shift:e}");
        }
        let (close, simple) = (&got[0], &got[2]);
        // The close pair is not good to machine precision (1e-12 relative, the analysis
        // layer's threshold), and says so; the simple root is (its bound is its certified
        // enclosure, ~1.5e-13 relative: Horner's running-error bound is pessimistic).
        assert!(close.error_bound > 1e-12 * close.value, "{close:?}");
        assert!(close.error_bound < 1e-7, "a bound, not a shrug: {close:?}");
        assert!(simple.error_bound < 1e-12 * simple.value, "{simple:?}");
        assert!((simple.value - 5.0).abs() <= simple.error_bound);
        // At an exact double root the bound is the square-root one: √(2ρ/|p″|).
        let d = product_of_roots(&[a, a, 5.0]);
        let rho = d.eval_ball(a).r;
        let p2 = d.derivative().derivative().eval(a).abs();
        let b = d.root_error_bound(a, (a, a));
        assert!((b / (2.0 * rho / p2).sqrt() - 1.0).abs() < 0.5, "{b:e}");
    }

    #[test]
    fn a_double_root_is_an_error_not_a_guess() {
        let p = product_of_roots(&[2.0, 2.0, 5.0]);
        assert!(matches!(
            p.isolate_roots(0.1, 10.0),
            Err(IsolationError::Uncertified { .. })
        ));
        // The same polynomial on a range that excludes the double root is fine.
        assert_eq!(p.isolate_roots(3.0, 10.0).unwrap().len(), 1);
    }

    #[test]
    fn a_zero_polynomial_is_an_error() {
        assert_eq!(
            SpeedPoly::zero().isolate_roots(0.1, 1.0),
            Err(IsolationError::IdenticallyZero)
        );
    }

    #[test]
    fn no_root_means_an_empty_list() {
        // (V − 1)² + 0.01 has no real root: a certified empty answer.
        let p = from(&[1.01, -2.0, 1.0]);
        assert!(p.isolate_roots(0.1, 10.0).unwrap().is_empty());
    }

    #[test]
    fn determinant_of_a_polynomial_matrix() {
        // [[V, 1], [2, V]] → V² − 2.
        let v = from(&[0.0, 1.0]);
        let m = vec![
            vec![Some(v), Some(from(&[1.0]))],
            vec![Some(from(&[2.0])), Some(v)],
        ];
        let d = det(&m).unwrap();
        assert_eq!(d.coeff(0).v, -2.0);
        assert_eq!(d.coeff(2).v, 1.0);
        assert_eq!(d.coeff(1).v, 0.0);
    }

    #[test]
    fn radii_bound_the_error_of_a_cancelling_sum() {
        // (1e8 + 1) − 1e8 computed with balls carries a radius at least the rounding of
        // the first sum.
        let a = Ball::exact(1e8) + Ball::exact(1e-9);
        let d = a - Ball::exact(1e8);
        assert!((d.v - 1e-9).abs() <= d.r);
    }
}

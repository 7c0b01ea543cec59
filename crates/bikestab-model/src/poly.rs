//! Real polynomials of small, fixed capacity.
//!
//! The equations of motion of the Calspan model are a 4×4 matrix whose entries are
//! polynomials of degree ≤ 2 in the derivative operator `s`; every product that the
//! determinant expansion forms has degree ≤ 8. [`Poly`] therefore stores up to
//! [`Poly::CAPACITY`] coefficients inline (no allocation), in ascending order:
//! `c[k]` multiplies `s^k`.

use num_complex::Complex64;

/// A real polynomial `c[0] + c[1] s + … + c[8] s^8` with inline storage.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poly {
    c: [f64; Poly::CAPACITY],
}

impl Default for Poly {
    fn default() -> Self {
        Self::zero()
    }
}

impl Poly {
    /// Number of coefficients stored (degree ≤ 8).
    pub const CAPACITY: usize = 9;

    /// The zero polynomial.
    pub const fn zero() -> Self {
        Poly {
            c: [0.0; Self::CAPACITY],
        }
    }

    /// A polynomial from ascending coefficients (`coeffs[k]` multiplies `s^k`).
    ///
    /// Coefficients beyond the capacity must be zero; they are what a caller would lose, so
    /// this returns `None` rather than truncating.
    pub fn from_ascending(coeffs: &[f64]) -> Option<Self> {
        let mut p = Self::zero();
        for (k, &v) in coeffs.iter().enumerate() {
            if k < Self::CAPACITY {
                p.c[k] = v;
            } else if v != 0.0 {
                return None;
            }
        }
        Some(p)
    }

    /// A polynomial from all its ascending coefficients.
    pub const fn from_array(c: [f64; Self::CAPACITY]) -> Self {
        Poly { c }
    }

    /// `c0 + c1 s + c2 s²`: the shape of every entry of the equations of motion.
    pub const fn quadratic(c0: f64, c1: f64, c2: f64) -> Self {
        let mut c = [0.0; Self::CAPACITY];
        c[0] = c0;
        c[1] = c1;
        c[2] = c2;
        Poly { c }
    }

    /// The constant polynomial `c0`.
    pub const fn constant(c0: f64) -> Self {
        Self::quadratic(c0, 0.0, 0.0)
    }

    /// All stored coefficients, ascending.
    pub fn coeffs(&self) -> &[f64; Self::CAPACITY] {
        &self.c
    }

    /// Coefficient of `s^k` (zero beyond the capacity).
    pub fn coeff(&self, k: usize) -> f64 {
        self.c.get(k).copied().unwrap_or(0.0)
    }

    /// The coefficients up to and including the degree, ascending (empty for zero).
    pub fn trimmed(&self) -> &[f64] {
        match self.degree() {
            Some(d) => &self.c[..=d],
            None => &[],
        }
    }

    /// Degree, or `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.c.iter().rposition(|&v| v != 0.0)
    }

    /// `true` when every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|v| v.is_finite())
    }

    /// Value at a real argument (Horner).
    pub fn eval(&self, x: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, &a| acc * x + a)
    }

    /// Value at a complex argument (Horner).
    pub fn eval_complex(&self, z: Complex64) -> Complex64 {
        self.c
            .iter()
            .rev()
            .fold(Complex64::new(0.0, 0.0), |acc, &a| acc * z + a)
    }

    /// Product. Returns `None` when the product's degree would exceed the capacity.
    pub fn checked_mul(&self, other: &Poly) -> Option<Poly> {
        let (Some(da), Some(db)) = (self.degree(), other.degree()) else {
            return Some(Poly::zero());
        };
        if da + db >= Self::CAPACITY {
            return None;
        }
        let mut out = Poly::zero();
        for i in 0..=da {
            for j in 0..=db {
                out.c[i + j] += self.c[i] * other.c[j];
            }
        }
        Some(out)
    }

    /// Product of polynomials whose degrees are known to sum to at most 8.
    ///
    /// Used inside the determinant expansion, where every entry is quadratic and at most
    /// four entries multiply; terms beyond the capacity cannot arise there, and are dropped
    /// (with a debug assertion) rather than panicking in release builds.
    pub(crate) fn mul_small(&self, other: &Poly) -> Poly {
        let mut out = Poly::zero();
        for i in 0..Self::CAPACITY {
            if self.c[i] == 0.0 {
                continue;
            }
            for j in 0..Self::CAPACITY - i {
                out.c[i + j] += self.c[i] * other.c[j];
            }
        }
        debug_assert!(
            self.degree().unwrap_or(0) + other.degree().unwrap_or(0) < Self::CAPACITY,
            "polynomial product exceeds capacity"
        );
        out
    }

    /// Scales every coefficient.
    pub fn scale(&self, k: f64) -> Poly {
        let mut out = *self;
        out.c.iter_mut().for_each(|v| *v *= k);
        out
    }

    /// Derivative with respect to `s`.
    pub fn derivative(&self) -> Poly {
        let mut out = Poly::zero();
        for k in 1..Self::CAPACITY {
            out.c[k - 1] = self.c[k] * k as f64;
        }
        out
    }
}

impl std::ops::Add for Poly {
    type Output = Poly;
    fn add(self, rhs: Poly) -> Poly {
        let mut out = self;
        for (a, b) in out.c.iter_mut().zip(rhs.c) {
            *a += b;
        }
        out
    }
}

impl std::ops::Sub for Poly {
    type Output = Poly;
    fn sub(self, rhs: Poly) -> Poly {
        let mut out = self;
        for (a, b) in out.c.iter_mut().zip(rhs.c) {
            *a -= b;
        }
        out
    }
}

impl std::ops::Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

/// A 4×4 matrix of polynomials in `s`, with an exact determinant and cofactors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolyMatrix4 {
    /// Row-major entries.
    pub m: [[Poly; 4]; 4],
}

impl PolyMatrix4 {
    /// Determinant by cofactor expansion along the first row: exact polynomial algebra
    /// (sums of products of the entries), no numerical fitting.
    pub fn det(&self) -> Poly {
        if let Some(q) = self.quadratic_entries() {
            return det_quadratic(&q);
        }
        let mut acc = Poly::zero();
        for j in 0..4 {
            let term = self.m[0][j].mul_small(&self.minor(0, j));
            acc = if j % 2 == 0 { acc + term } else { acc - term };
        }
        acc
    }

    /// The entries as `[c0, c1, c2]` when every entry has degree ≤ 2.
    fn quadratic_entries(&self) -> Option<[[[f64; 3]; 4]; 4]> {
        let mut q = [[[0.0; 3]; 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                let c = self.m[i][j].coeffs();
                if c[3..].iter().any(|&v| v != 0.0) {
                    return None;
                }
                q[i][j] = [c[0], c[1], c[2]];
            }
        }
        Some(q)
    }

    /// The (i, j) minor: determinant of the 3×3 matrix left after deleting row `i` and
    /// column `j`.
    pub fn minor(&self, i: usize, j: usize) -> Poly {
        let rows: [usize; 3] = others(i);
        let cols: [usize; 3] = others(j);
        let e = |r: usize, c: usize| &self.m[rows[r]][cols[c]];
        let m2 = |r0: usize, r1: usize, c0: usize, c1: usize| {
            e(r0, c0).mul_small(e(r1, c1)) - e(r0, c1).mul_small(e(r1, c0))
        };
        e(0, 0).mul_small(&m2(1, 2, 1, 2)) - e(0, 1).mul_small(&m2(1, 2, 0, 2))
            + e(0, 2).mul_small(&m2(1, 2, 0, 1))
    }

    /// The (i, j) cofactor `(−1)^{i+j} minor(i, j)`.
    pub fn cofactor(&self, i: usize, j: usize) -> Poly {
        let m = self.minor(i, j);
        if (i + j) % 2 == 0 {
            m
        } else {
            -m
        }
    }

    /// Evaluates every entry at a real `s`, giving a numeric matrix.
    pub fn eval(&self, s: f64) -> [[f64; 4]; 4] {
        let mut out = [[0.0; 4]; 4];
        for (i, row) in self.m.iter().enumerate() {
            for (j, p) in row.iter().enumerate() {
                out[i][j] = p.eval(s);
            }
        }
        out
    }
}

/// Laplace expansion along rows (0, 1) by complementary 2×2 minors:
/// `det = Σ_{j<k} (−1)^{j+k+1} det[rows 0,1; cols j,k] · det[rows 2,3; the other cols]`,
/// with fixed-degree products (quadratic × quadratic → quartic, quartic × quartic → octic).
/// The same exact sum of products as the cofactor expansion, in about a third of the work.
fn det_quadratic(q: &[[[f64; 3]; 4]; 4]) -> Poly {
    fn mul2(a: &[f64; 3], b: &[f64; 3]) -> [f64; 5] {
        [
            a[0] * b[0],
            a[0] * b[1] + a[1] * b[0],
            a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
            a[1] * b[2] + a[2] * b[1],
            a[2] * b[2],
        ]
    }
    fn minor2(q: &[[[f64; 3]; 4]; 4], r: usize, j: usize, k: usize) -> [f64; 5] {
        let x = mul2(&q[r][j], &q[r + 1][k]);
        let y = mul2(&q[r][k], &q[r + 1][j]);
        [
            x[0] - y[0],
            x[1] - y[1],
            x[2] - y[2],
            x[3] - y[3],
            x[4] - y[4],
        ]
    }
    // Column pairs (j, k) and their complements, with the sign (−1)^{0+1+j+k+1}.
    type ColumnPair = (usize, usize);
    const PAIRS: [(ColumnPair, ColumnPair, f64); 6] = [
        ((0, 1), (2, 3), 1.0),
        ((0, 2), (1, 3), -1.0),
        ((0, 3), (1, 2), 1.0),
        ((1, 2), (0, 3), 1.0),
        ((1, 3), (0, 2), -1.0),
        ((2, 3), (0, 1), 1.0),
    ];
    let mut c = [0.0; Poly::CAPACITY];
    for ((j, k), (l, m), sign) in PAIRS {
        let top = minor2(q, 0, j, k);
        let bottom = minor2(q, 2, l, m);
        for (a, &ta) in top.iter().enumerate() {
            if ta == 0.0 {
                continue;
            }
            for (b, &tb) in bottom.iter().enumerate() {
                c[a + b] += sign * ta * tb;
            }
        }
    }
    Poly { c }
}

fn others(k: usize) -> [usize; 3] {
    let mut out = [0; 3];
    let mut n = 0;
    for i in 0..4 {
        if i != k {
            out[n] = i;
            n += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_and_eval_agree() {
        let a = Poly::quadratic(1.0, -2.0, 3.0);
        let b = Poly::quadratic(-4.0, 0.5, 2.0);
        let p = a.checked_mul(&b).unwrap();
        for x in [-2.0, -0.3, 0.0, 1.7] {
            // exact in binary for these small values up to rounding of a few ulps
            assert!((p.eval(x) - a.eval(x) * b.eval(x)).abs() < 1e-12);
        }
        assert_eq!(p.degree(), Some(4));
    }

    #[test]
    fn determinant_matches_numeric_determinant() {
        // Entries with distinct coefficients; compare det(M(s)) with the numeric
        // determinant of M evaluated at s, by Gaussian elimination.
        let mut m = PolyMatrix4 {
            m: [[Poly::zero(); 4]; 4],
        };
        for i in 0..4 {
            for j in 0..4 {
                let k = (i * 4 + j) as f64;
                m.m[i][j] = Poly::quadratic(1.0 + k, (k * 0.37).sin(), 0.1 * k - 0.5);
            }
        }
        let d = m.det();
        // The fast (complementary-minor) and the general (cofactor) expansions agree.
        let mut general = Poly::zero();
        for j in 0..4 {
            let term = m.m[0][j].mul_small(&m.minor(0, j));
            general = if j % 2 == 0 {
                general + term
            } else {
                general - term
            };
        }
        for k in 0..Poly::CAPACITY {
            assert!(
                (d.coeff(k) - general.coeff(k)).abs() <= 1e-12 * general.coeff(k).abs().max(1.0)
            );
        }
        for s in [-1.3, 0.0, 0.4, 2.2] {
            let num = numeric_det(m.eval(s));
            assert!((d.eval(s) - num).abs() <= 1e-9 * num.abs().max(1.0), "{s}");
        }
    }

    fn numeric_det(mut a: [[f64; 4]; 4]) -> f64 {
        let mut det = 1.0;
        for c in 0..4 {
            let p = (c..4)
                .max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs()))
                .unwrap();
            if a[p][c] == 0.0 {
                return 0.0;
            }
            if p != c {
                a.swap(p, c);
                det = -det;
            }
            det *= a[c][c];
            for r in c + 1..4 {
                let f = a[r][c] / a[c][c];
                for k in c..4 {
                    a[r][k] -= f * a[c][k];
                }
            }
        }
        det
    }
}

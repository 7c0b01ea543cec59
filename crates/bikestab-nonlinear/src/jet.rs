//! Truncated Taylor series in time ("jets"): a quantity with its first and second time
//! derivatives, propagated through arithmetic by the product and chain rules. The kinematics
//! of `super::kinematics` are written once, for positions and rotations; evaluated on jets
//! of the coordinates they give velocities and accelerations exactly (no differencing).

use std::ops::{Add, AddAssign, Mul, Neg, Sub};

/// `v`, `dv/dt`, `d²v/dt²`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Jet {
    pub v: f64,
    pub d: f64,
    pub dd: f64,
}

impl Jet {
    pub const ZERO: Jet = Jet {
        v: 0.0,
        d: 0.0,
        dd: 0.0,
    };

    /// A constant (no time variation).
    pub const fn c(v: f64) -> Jet {
        Jet { v, d: 0.0, dd: 0.0 }
    }

    /// A coordinate with its rate and acceleration.
    pub const fn new(v: f64, d: f64, dd: f64) -> Jet {
        Jet { v, d, dd }
    }

    /// `(sin x, cos x)`: `(sin x)' = cos x · x'`, `(sin x)'' = cos x · x'' − sin x · x'²`.
    pub fn sin_cos(self) -> (Jet, Jet) {
        let (s, c) = self.v.sin_cos();
        let d2 = self.d * self.d;
        (
            Jet {
                v: s,
                d: c * self.d,
                dd: c * self.dd - s * d2,
            },
            Jet {
                v: c,
                d: -s * self.d,
                dd: -s * self.dd - c * d2,
            },
        )
    }

    /// `√x` for `x > 0`: `(√x)' = x'/(2√x)`, `(√x)'' = x''/(2√x) − x'²/(4 x√x)`.
    pub fn sqrt(self) -> Jet {
        let r = self.v.sqrt();
        let h = 0.5 / r;
        Jet {
            v: r,
            d: self.d * h,
            dd: self.dd * h - self.d * self.d * h / (2.0 * self.v),
        }
    }

    /// `1/x` for `x ≠ 0`: `(1/x)' = −x'/x²`, `(1/x)'' = −x''/x² + 2x'²/x³`.
    pub fn recip(self) -> Jet {
        let r = 1.0 / self.v;
        let r2 = r * r;
        Jet {
            v: r,
            d: -self.d * r2,
            dd: -self.dd * r2 + 2.0 * self.d * self.d * r2 * r,
        }
    }

    /// Times a constant.
    pub fn scale(self, k: f64) -> Jet {
        Jet {
            v: self.v * k,
            d: self.d * k,
            dd: self.dd * k,
        }
    }
}

impl Add for Jet {
    type Output = Jet;
    fn add(self, o: Jet) -> Jet {
        Jet {
            v: self.v + o.v,
            d: self.d + o.d,
            dd: self.dd + o.dd,
        }
    }
}

impl AddAssign for Jet {
    fn add_assign(&mut self, o: Jet) {
        *self = *self + o;
    }
}

impl Sub for Jet {
    type Output = Jet;
    fn sub(self, o: Jet) -> Jet {
        Jet {
            v: self.v - o.v,
            d: self.d - o.d,
            dd: self.dd - o.dd,
        }
    }
}

impl Neg for Jet {
    type Output = Jet;
    fn neg(self) -> Jet {
        Jet {
            v: -self.v,
            d: -self.d,
            dd: -self.dd,
        }
    }
}

impl Mul for Jet {
    type Output = Jet;
    /// Leibniz: `(ab)'' = a''b + 2a'b' + ab''`.
    fn mul(self, o: Jet) -> Jet {
        Jet {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
            dd: self.dd * o.v + 2.0 * self.d * o.d + self.v * o.dd,
        }
    }
}

/// A vector of jets.
pub(crate) type V3 = [Jet; 3];
/// A 3 × 3 matrix of jets (row-major).
pub(crate) type M3 = [[Jet; 3]; 3];

pub(crate) fn vadd(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn vscale(a: V3, k: Jet) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// `m a` for a constant vector `a`.
pub(crate) fn mvc(m: &M3, a: [f64; 3]) -> V3 {
    let mut out = [Jet::ZERO; 3];
    for i in 0..3 {
        out[i] = m[i][0].scale(a[0]) + m[i][1].scale(a[1]) + m[i][2].scale(a[2]);
    }
    out
}

/// `a b` for jet matrices.
pub(crate) fn mm(a: &M3, b: &M3) -> M3 {
    let mut out = [[Jet::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

/// Values of a jet vector.
pub(crate) fn val(a: &V3) -> [f64; 3] {
    [a[0].v, a[1].v, a[2].v]
}

/// First derivatives of a jet vector.
pub(crate) fn dot1(a: &V3) -> [f64; 3] {
    [a[0].d, a[1].d, a[2].d]
}

/// Second derivatives of a jet vector.
pub(crate) fn dot2(a: &V3) -> [f64; 3] {
    [a[0].dd, a[1].dd, a[2].dd]
}

/// Angular velocity and acceleration (world frame) of a rotation `R(t)` mapping body to
/// world: `ω̃ = Ṙ Rᵀ`, `α̃ = d/dt ω̃ = R̈ Rᵀ + Ṙ Ṙᵀ` (both skew), read off as axial vectors.
pub(crate) fn angular(r: &M3) -> ([f64; 3], [f64; 3]) {
    let rt = |i: usize, j: usize, f: &dyn Fn(&Jet) -> f64, g: &dyn Fn(&Jet) -> f64| {
        (0..3).map(|k| f(&r[i][k]) * g(&r[j][k])).sum::<f64>()
    };
    let d = |x: &Jet| x.d;
    let dd = |x: &Jet| x.dd;
    let v = |x: &Jet| x.v;
    // ω̃[i][j] = Σ_k Ṙ[i][k] R[j][k]; ω = (ω̃[2][1], ω̃[0][2], ω̃[1][0]).
    let w = [rt(2, 1, &d, &v), rt(0, 2, &d, &v), rt(1, 0, &d, &v)];
    let a = [
        rt(2, 1, &dd, &v) + rt(2, 1, &d, &d),
        rt(0, 2, &dd, &v) + rt(0, 2, &d, &d),
        rt(1, 0, &dd, &v) + rt(1, 0, &d, &d),
    ];
    (w, a)
}

/// Plain 3-vector helpers.
pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// `m a` for plain matrices.
pub(crate) fn matvec(m: &[[f64; 3]; 3], a: [f64; 3]) -> [f64; 3] {
    [dot(m[0], a), dot(m[1], a), dot(m[2], a)]
}

/// `R I Rᵀ`: a body-frame inertia tensor in world axes.
pub(crate) fn rotate_inertia(r: &[[f64; 3]; 3], i: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let rv = |a: usize, b: usize| r[a][b];
    let mut ri = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            ri[a][b] = (0..3).map(|k| rv(a, k) * i[k][b]).sum();
        }
    }
    let mut out = [[0.0; 3]; 3];
    for a in 0..3 {
        for b in 0..3 {
            out[a][b] = (0..3).map(|k| ri[a][k] * rv(b, k)).sum();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jet of `f(t) = sin(t²) / √(1 + t)` at t = 0.7 against its derivatives written
    /// out by hand: agreement to rounding (1e-14) is the product, chain and quotient rules.
    #[test]
    fn jets_differentiate_a_composite_exactly() {
        let t0 = 0.7;
        let t = Jet::new(t0, 1.0, 0.0);
        let (s, _) = (t * t).sin_cos();
        let f = s * (Jet::c(1.0) + t).sqrt().recip();
        let g = |t: f64| (t * t).sin() / (1.0 + t).sqrt();
        let gp = |t: f64| {
            2.0 * t * (t * t).cos() / (1.0 + t).sqrt() - 0.5 * (t * t).sin() * (1.0 + t).powf(-1.5)
        };
        let gpp = |t: f64| {
            let (s, c) = (t * t).sin_cos();
            let u = (1.0 + t).sqrt();
            (2.0 * c - 4.0 * t * t * s) / u - 2.0 * t * c * (1.0 + t).powf(-1.5)
                + 0.75 * s * (1.0 + t).powf(-2.5)
        };
        assert!((f.v - g(t0)).abs() < 1e-15);
        assert!((f.d - gp(t0)).abs() < 1e-14, "{} vs {}", f.d, gp(t0));
        assert!((f.dd - gpp(t0)).abs() < 1e-14, "{} vs {}", f.dd, gpp(t0));
    }
}

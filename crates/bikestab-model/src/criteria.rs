//! Polynomial stability criteria whose zeros are exactly the speeds where a root crosses
//! the imaginary axis.
//!
//! * a real root crosses zero where the constant coefficient `a_0` vanishes;
//! * a complex pair crosses where the penultimate Hurwitz determinant `Δ_{n−1}` vanishes
//!   (Routh–Hurwitz; for a quartic `Δ_3 = a_3 a_2 a_1 − a_4 a_1² − a_3² a_0`).
//!
//! Both are evaluated on the polynomial scaled to unit geometric-mean root modulus and unit
//! largest coefficient, with a positive leading coefficient; these change the criteria only
//! by positive factors, so their signs, and so the crossing speeds, are unchanged.

use crate::poly::Poly;

fn normalised(p: &Poly) -> Option<(Vec<f64>, usize)> {
    let n = p.degree()?;
    if n == 0 {
        return None;
    }
    let a = p.coeffs();
    let sign = a[n].signum();
    let rho = if a[0] != 0.0 {
        (a[0].abs() / a[n].abs()).powf(1.0 / n as f64)
    } else {
        1.0
    };
    let rho = if rho.is_finite() && rho > 0.0 {
        rho
    } else {
        1.0
    };
    let mut b: Vec<f64> = Vec::with_capacity(n + 1);
    let mut pw = 1.0;
    for &ak in &a[..=n] {
        b.push(sign * ak * pw);
        pw *= rho;
    }
    let m = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m == 0.0 || !m.is_finite() {
        return None;
    }
    b.iter_mut().for_each(|v| *v /= m);
    Some((b, n))
}

/// `a_0 / a_n` up to a positive factor: changes sign where a real root crosses zero.
pub fn real_crossing(p: &Poly) -> Option<f64> {
    normalised(p).map(|(b, _)| b[0])
}

/// The penultimate Hurwitz determinant `Δ_{n−1}` up to a positive factor: changes sign
/// where a complex pair crosses the imaginary axis.
pub fn complex_crossing(p: &Poly) -> Option<f64> {
    let (b, n) = normalised(p)?;
    if n < 2 {
        return None;
    }
    // Descending coefficients c_k = b_{n−k}; Hurwitz matrix H_ij = c_{2j−i} (1-based).
    let c = |k: i64| -> f64 {
        if k < 0 || k > n as i64 {
            0.0
        } else {
            b[n - k as usize]
        }
    };
    let m = n - 1;
    let mut h = vec![vec![0.0; m]; m];
    for i in 0..m {
        for j in 0..m {
            h[i][j] = c(2 * (j as i64 + 1) - (i as i64 + 1));
        }
    }
    // Determinant by Gaussian elimination with partial pivoting.
    let mut det = 1.0;
    for col in 0..m {
        let piv = (col..m).max_by(|&x, &y| h[x][col].abs().total_cmp(&h[y][col].abs()))?;
        if h[piv][col] == 0.0 {
            return Some(0.0);
        }
        if piv != col {
            h.swap(piv, col);
            det = -det;
        }
        det *= h[col][col];
        for r in col + 1..m {
            let f = h[r][col] / h[col][col];
            for k in col..m {
                h[r][k] -= f * h[col][k];
            }
        }
    }
    Some(det)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartic_hurwitz_matches_the_closed_form() {
        let p = Poly::from_ascending(&[2.0, 3.0, 5.0, 7.0, 1.0]).unwrap();
        let (a0, a1, a2, a3, a4) = (2.0, 3.0, 5.0, 7.0, 1.0);
        let closed: f64 = a3 * a2 * a1 - a4 * a1 * a1 - a3 * a3 * a0;
        let got = complex_crossing(&p).unwrap();
        assert_eq!(got.signum(), closed.signum());
    }

    #[test]
    fn vanishes_for_an_imaginary_pair() {
        // (s² + 4)(s + 1)(s + 3): a pair on the imaginary axis.
        let p = Poly::quadratic(4.0, 0.0, 1.0)
            .checked_mul(&Poly::quadratic(3.0, 4.0, 1.0))
            .unwrap();
        assert!(complex_crossing(&p).unwrap().abs() < 1e-14);
        // Shifted slightly stable / unstable: opposite signs.
        let stable = Poly::quadratic(4.0, 0.01, 1.0)
            .checked_mul(&Poly::quadratic(3.0, 4.0, 1.0))
            .unwrap();
        let unstable = Poly::quadratic(4.0, -0.01, 1.0)
            .checked_mul(&Poly::quadratic(3.0, 4.0, 1.0))
            .unwrap();
        assert!(complex_crossing(&stable).unwrap() * complex_crossing(&unstable).unwrap() < 0.0);
    }
}

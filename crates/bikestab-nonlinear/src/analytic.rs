//! The kinematics in closed form: the same quantities as the jet derivation, from the
//! rotation axes of each coordinate (the fast path of `NonlinearWhipple::evaluate`).
//!
//! Each coordinate rotates a set of bodies about a fixed line: yaw ψ everything about the
//! vertical `ẑ` through the rear contact P; lean φ everything about the ground line
//! `x̂_ψ = Rz(ψ) x̂` through P; pitch θ the frames about the rear axle `ŷ_L = L ŷ` through the
//! rear wheel centre C_R (with the rear contact rolling `t = −r_R (cos ψ, sin ψ, 0)` per unit
//! rate); steer δ the front frame and wheel about `ŝ_w = R_B ŝ` through A. So per unit rate a
//! point r moves at `ω × (r − pivot)` (+ t), and the partial velocities need no
//! differentiation. At `q̈ = 0` the axes still turn: `d x̂_ψ/dt = ψ̇ ẑ × x̂_ψ`,
//! `d ŷ_L/dt = ω_L × ŷ_L`, `d ŝ_w/dt = ω_B × ŝ_w`, `d ŷ_H/dt = ω_H × ŷ_H`, whence
//!
//! ```text
//! ω_L = ψ̇ ẑ + φ̇ x̂_ψ,  ω_B = ω_L + θ̇ ŷ_L,  ω_H = ω_B + δ̇ ŝ_w,
//! α_L = φ̇ ψ̇ ẑ × x̂_ψ,   α_B = α_L + θ̇ ω_L × ŷ_L,  α_H = α_B + δ̇ ω_B × ŝ_w,
//! a(r) = a(o) + α × (r − o) + ω × (ω × (r − o))   for r, o in one body,
//! ```
//!
//! from `a(P) = (θ̇ + θ̇_R) ψ̇ ẑ × t` along the chain P → C_R → (B, A) → (H, C_F).

use super::jet::{add, cross, dot, scale, sub};
use super::kinematics::Geometry;
use super::{Column, Motion, Place, Rates, State, F, FRONT, LEAN, PITCH, R, REAR, STEER, YAW};

type M = [[f64; 3]; 3];

fn mul(a: &M, b: &M) -> M {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j])
    })
}

fn apply(m: &M, v: [f64; 3]) -> [f64; 3] {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

fn col(m: &M, j: usize) -> [f64; 3] {
    [m[0][j], m[1][j], m[2][j]]
}

/// Rodrigues: `S = cos δ I + sin δ [ŝ]× + (1 − cos δ) ŝ ŝᵀ`.
pub(crate) fn steer_rotation(s: [f64; 3], delta: f64) -> M {
    let (sd, cd) = delta.sin_cos();
    let k = [[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]];
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let eye = if i == j { cd } else { 0.0 };
            eye + sd * k[i][j] + (1.0 - cd) * s[i] * s[j]
        })
    })
}

/// The holonomic constraint from the third rows of the frames alone: `z(P_F)` and
/// `∂z(P_F)/∂θ` (`R_B`'s third row is `(−cos φ sin θ, sin φ, cos φ cos θ)`), and `1 − a_z²`.
#[cfg(test)]
pub(crate) fn contact_z(g: &Geometry, lean: f64, pitch: f64, steer: f64) -> (f64, f64, f64) {
    contact_z_with(g, lean.sin_cos(), pitch, &steer_rotation(g.s_hat, steer))
}

/// [`contact_z`] with the lean's sine and cosine and the steer rotation already formed
/// (they are fixed while Newton's method varies the pitch).
pub(crate) fn contact_z_with(
    g: &Geometry,
    (sl, cl): (f64, f64),
    pitch: f64,
    s: &M,
) -> (f64, f64, f64) {
    let (sp, cp) = pitch.sin_cos();
    let rb = [-cl * sp, sl, cl * cp];
    let drb = [-cl * cp, 0.0, -cl * sp];
    let row = |r: [f64; 3]| -> [f64; 3] {
        std::array::from_fn(|j| r[0] * s[0][j] + r[1] * s[1][j] + r[2] * s[2][j])
    };
    let (rh, drh) = (row(rb), row(drb));
    let az = rh[1];
    let flat = 1.0 - az * az;
    if flat <= 0.0 {
        return (0.0, 0.0, flat);
    }
    let root = flat.sqrt();
    let z = -g.r_r * cl + dot(rb, g.a_b) + dot(rh, g.f_h) + g.r_f * root;
    let dz = dot(drb, g.a_b) + dot(drh, g.f_h) - g.r_f * az * drh[1] / root;
    (z, dz, flat)
}

/// Positions and the per-unit-rate columns (see the module docs).
pub(crate) fn columns(
    g: &Geometry,
    st: &State,
    pitch: f64,
    (sl, cl): (f64, f64),
    steer_rot: &M,
) -> ([Column; 6], Place) {
    let (sy, cy) = st.yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let l: M = [
        [cy, -sy * cl, sy * sl],
        [sy, cy * cl, -cy * sl],
        [0.0, sl, cl],
    ];
    let ry: M = [[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]];
    let rot_b = mul(&l, &ry);
    let rot_h = mul(&rot_b, steer_rot);
    let p = [st.x, st.y, 0.0];
    let z_l = col(&l, 2);
    let c_r = sub(p, scale(z_l, g.r_r));
    let r_b = add(c_r, apply(&rot_b, g.b_b));
    let a = add(c_r, apply(&rot_b, g.a_b));
    let r_h = add(a, apply(&rot_h, g.h_h));
    let c_f = add(a, apply(&rot_h, g.f_h));
    let y_h = col(&rot_h, 1);
    let az = y_h[2];
    let n = [-az * y_h[0], -az * y_h[1], 1.0 - az * y_h[2]];
    let d_f = scale(n, g.r_f / (1.0 - az * az).sqrt());
    let p_f = add(c_f, d_f);
    let centres = [c_r, r_b, r_h, c_f];

    let z = [0.0, 0.0, 1.0];
    let x_psi = [cy, sy, 0.0];
    let y_l = col(&l, 1);
    let s_w = apply(&rot_b, g.s_hat);
    let t = [-g.r_r * cy, -g.r_r * sy, 0.0];
    let about = |w: [f64; 3], o: [f64; 3]| -> [[f64; 3]; 4] {
        std::array::from_fn(|i| cross(w, sub(centres[i], o)))
    };
    let mut cols = [Column::default(); 6];
    cols[YAW] = Column {
        v: about(z, p),
        w: [z; 4],
        contact: cross(z, sub(p_f, p)),
    };
    cols[LEAN] = Column {
        v: about(x_psi, p),
        w: [x_psi; 4],
        contact: cross(x_psi, sub(p_f, p)),
    };
    let mut vp = about(y_l, c_r);
    for v in &mut vp {
        *v = add(*v, t);
    }
    cols[PITCH] = Column {
        v: vp,
        w: [y_l; 4],
        contact: add(cross(y_l, sub(p_f, c_r)), t),
    };
    let zero = [0.0; 3];
    cols[STEER] = Column {
        v: [zero, zero, cross(s_w, sub(r_h, a)), cross(s_w, sub(c_f, a))],
        w: [zero, zero, s_w, s_w],
        contact: cross(s_w, sub(p_f, a)),
    };
    let mut wf = [zero; 4];
    wf[F] = y_h;
    cols[FRONT] = Column {
        v: [zero; 4],
        w: wf,
        contact: cross(y_h, d_f),
    };
    let mut wr = [zero; 4];
    wr[R] = y_l;
    cols[REAR] = Column {
        v: [t; 4],
        w: wr,
        contact: t,
    };
    (
        cols,
        Place {
            rot_b,
            rot_h,
            centres,
            d_f,
            p,
            a,
            heading: x_psi,
        },
    )
}

/// The motion at `u̇ = 0` with the dependent accelerations zero (module docs).
pub(crate) fn motion(g: &Geometry, pl: &Place, r: &Rates) -> Motion {
    let z = [0.0, 0.0, 1.0];
    let x_psi = pl.heading;
    let y_l = col(&pl.rot_b, 1);
    let s_w = apply(&pl.rot_b, g.s_hat);
    let y_h = col(&pl.rot_h, 1);
    let w_l = add(scale(z, r.yaw), scale(x_psi, r.lean));
    let w_b = add(w_l, scale(y_l, r.pitch));
    let w_h = add(w_b, scale(s_w, r.steer));
    let w_r = add(w_b, scale(y_l, r.rear));
    let w_f = add(w_h, scale(y_h, r.front));
    let a_l = scale(cross(z, x_psi), r.lean * r.yaw);
    let wl_yl = cross(w_l, y_l);
    let a_b = add(a_l, scale(wl_yl, r.pitch));
    let a_h = add(a_b, scale(cross(w_b, s_w), r.steer));
    let a_r = add(a_b, scale(wl_yl, r.rear));
    let a_f = add(a_h, scale(cross(w_h, y_h), r.front));

    let spin = r.pitch + r.rear;
    let t = [-g.r_r * x_psi[0], -g.r_r * x_psi[1], 0.0];
    let v_p = scale(t, spin);
    let acc_p = scale(cross(z, t), spin * r.yaw);
    // v(r) = v(o) + ω × ρ, a(r) = a(o) + α × ρ + ω × (ω × ρ), ρ = r − o.
    let carry = |vo: [f64; 3], ao: [f64; 3], w: [f64; 3], al: [f64; 3], rho: [f64; 3]| {
        let wr = cross(w, rho);
        (add(vo, wr), add(add(ao, cross(al, rho)), cross(w, wr)))
    };
    let [c_r, r_b, r_h, c_f] = pl.centres;
    let (v_cr, a_cr) = carry(v_p, acc_p, w_l, a_l, sub(c_r, pl.p));
    let (v_b, a_bb) = carry(v_cr, a_cr, w_b, a_b, sub(r_b, c_r));
    let (v_a, a_a) = carry(v_cr, a_cr, w_b, a_b, sub(pl.a, c_r));
    let (v_h, a_hh) = carry(v_a, a_a, w_h, a_h, sub(r_h, pl.a));
    let (v_cf, a_cf) = carry(v_a, a_a, w_h, a_h, sub(c_f, pl.a));

    // ḋ for d = r_F n/|n|, n = ẑ − a_z ŷ_H, with d ŷ_H/dt = ω_H × ŷ_H.
    let e = cross(w_h, y_h);
    let az = y_h[2];
    let n = [-az * y_h[0], -az * y_h[1], 1.0 - az * y_h[2]];
    let norm = (1.0 - az * az).sqrt();
    let dn = sub(scale(y_h, -e[2]), scale(e, az));
    let d_dot = scale(sub(dn, scale(n, dot(n, dn) / (norm * norm))), g.r_f / norm);
    let contact_acc = add(add(a_cf, cross(a_f, pl.d_f)), cross(w_f, d_dot));
    Motion {
        omega: [w_r, w_b, w_h, w_f],
        alpha: [a_r, a_b, a_h, a_f],
        vel: [v_cr, v_b, v_h, v_cf],
        acc: [a_cr, a_bb, a_hh, a_cf],
        contact_acc,
    }
}

//! Positions and orientations of the four bodies as functions of the coordinates, written
//! once and evaluated on [`Jet`]s (so the same lines give velocities and accelerations).
//!
//! Frames (Meijaard et al. 2007, §2 and their nonlinear appendix; x forward, y right, z
//! down): the yaw–lean frame `L = Rz(ψ) Rx(φ)`; the rear frame `B = L Ry(θ)` (θ pitch,
//! positive nose up); the front frame `H = B S(δ)`, `S` the rotation by δ about the steer
//! axis `ŝ = (sin λ, 0, cos λ)` (pointing down, so positive δ steers right). In the upright
//! reference configuration every body frame is aligned with the ground frame and the rear
//! contact point is at the origin, so the benchmark's coordinates of a point are its
//! reference-configuration coordinates.
//!
//! Points: the rear wheel centre `C_R = P_R − r_R ẑ_L` (`P_R = (x, y, 0)` the rear contact
//! point, `ẑ_L` the wheel plane's downward direction); the steer-axis point `A`, reference
//! `(w + c, 0, 0)` (where the axis meets the ground); the rear-frame mass centre
//! `C_R + B (x_B, 0, z_B + r_R)`; the front-frame mass centre `A + H (x_H − w − c, 0, z_H)`;
//! the front wheel centre `C_F = A + H (−c, 0, −r_F)`. The front contact point is the rim
//! point lowest in the wheel plane: with `â = H ŷ` the front axle,
//! `P_F = C_F + r_F (ẑ − a_z â) / √(1 − a_z²)`.

use super::jet::{mm, mvc, vadd, vscale, Jet, M3, V3};

/// The benchmark geometry in the body-fixed form the kinematics use.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Geometry {
    pub r_r: f64,
    pub r_f: f64,
    /// Steer axis, rear-frame coordinates.
    pub s_hat: [f64; 3],
    /// Steer-axis point A from the rear wheel centre, rear-frame coordinates.
    pub a_b: [f64; 3],
    /// Rear-frame mass centre from the rear wheel centre.
    pub b_b: [f64; 3],
    /// Front-frame mass centre from A, front-frame coordinates.
    pub h_h: [f64; 3],
    /// Front wheel centre from A, front-frame coordinates.
    pub f_h: [f64; 3],
}

impl Geometry {
    pub fn new(b: &bikestab_model::whipple::WhippleBicycle) -> Geometry {
        let (sl, cl) = b.lambda.sin_cos();
        let ax = b.w + b.c;
        Geometry {
            r_r: b.r_r,
            r_f: b.r_f,
            s_hat: [sl, 0.0, cl],
            a_b: [ax, 0.0, b.r_r],
            b_b: [b.x_b, 0.0, b.z_b + b.r_r],
            h_h: [b.x_h - ax, 0.0, b.z_h],
            f_h: [-b.c, 0.0, -b.r_f],
        }
    }
}

/// The coordinates that place the bodies (the wheel rotation angles do not: the wheels are
/// axisymmetric).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Coords {
    pub x: Jet,
    pub y: Jet,
    pub yaw: Jet,
    pub lean: Jet,
    pub pitch: Jet,
    pub steer: Jet,
}

/// Where everything is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Kin {
    /// Rear wheel centre.
    pub c_r: V3,
    /// Rear-frame mass centre.
    pub r_b: V3,
    /// Front-frame mass centre.
    pub r_h: V3,
    /// Front wheel centre.
    pub c_f: V3,
    /// Rear frame orientation (body to ground).
    pub rot_b: M3,
    /// Front frame orientation.
    pub rot_h: M3,
    /// Front contact point minus front wheel centre.
    pub d_f: V3,
}

fn rotations(g: &Geometry, yaw: Jet, lean: Jet, pitch: Jet, steer: Jet) -> (M3, M3, M3) {
    let (o, z) = (Jet::c(1.0), Jet::ZERO);
    let (sy, cy) = yaw.sin_cos();
    let (sl, cl) = lean.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let rz = [[cy, -sy, z], [sy, cy, z], [z, z, o]];
    let rx = [[o, z, z], [z, cl, -sl], [z, sl, cl]];
    let ry = [[cp, z, sp], [z, o, z], [-sp, z, cp]];
    let l = mm(&rz, &rx);
    let rot_b = mm(&l, &ry);
    // Rodrigues: S = cos δ I + sin δ [ŝ]× + (1 − cos δ) ŝ ŝᵀ.
    let (sd, cd) = steer.sin_cos();
    let s = g.s_hat;
    let k = [[0.0, -s[2], s[1]], [s[2], 0.0, -s[0]], [-s[1], s[0], 0.0]];
    let mut rs = [[Jet::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let eye = if i == j { cd } else { Jet::ZERO };
            rs[i][j] = eye + sd.scale(k[i][j]) + (o - cd).scale(s[i] * s[j]);
        }
    }
    let rot_h = mm(&rot_b, &rs);
    (l, rot_b, rot_h)
}

/// Front wheel centre and the contact offset, given the rear wheel centre and the frames.
fn front(g: &Geometry, c_r: V3, rot_b: &M3, rot_h: &M3) -> (V3, V3) {
    let a = vadd(c_r, mvc(rot_b, g.a_b));
    let c_f = vadd(a, mvc(rot_h, g.f_h));
    let axle = [rot_h[0][1], rot_h[1][1], rot_h[2][1]];
    let az = axle[2];
    // n = ẑ − a_z â, |n| = √(1 − a_z²); d = r_F n / |n|.
    let n = [-(az * axle[0]), -(az * axle[1]), Jet::c(1.0) - az * axle[2]];
    let inv = (Jet::c(1.0) - az * az).sqrt().recip().scale(g.r_f);
    (c_f, vscale(n, inv))
}

fn rear_centre(g: &Geometry, x: Jet, y: Jet, l: &M3) -> V3 {
    [
        x - l[0][2].scale(g.r_r),
        y - l[1][2].scale(g.r_r),
        -l[2][2].scale(g.r_r),
    ]
}

pub(crate) fn kinematics(g: &Geometry, q: &Coords) -> Kin {
    let (l, rot_b, rot_h) = rotations(g, q.yaw, q.lean, q.pitch, q.steer);
    let c_r = rear_centre(g, q.x, q.y, &l);
    let r_b = vadd(c_r, mvc(&rot_b, g.b_b));
    let a = vadd(c_r, mvc(&rot_b, g.a_b));
    let r_h = vadd(a, mvc(&rot_h, g.h_h));
    let (c_f, d_f) = front(g, c_r, &rot_b, &rot_h);
    Kin {
        c_r,
        r_b,
        r_h,
        c_f,
        rot_b,
        rot_h,
        d_f,
    }
}

/// The holonomic constraint: the front contact point's z coordinate (z down), zero when the front wheel touches. Its `d` is ∂/∂θ when `pitch.d = 1`. Also
/// returns `1 − a_z²` (zero when the front wheel lies flat).
#[cfg(test)]
pub(crate) fn front_contact_z(g: &Geometry, lean: f64, pitch: Jet, steer: f64) -> (Jet, f64) {
    let (_, rot_b, rot_h) = rotations(g, Jet::ZERO, Jet::c(lean), pitch, Jet::c(steer));
    let c_r = [Jet::ZERO, Jet::ZERO, Jet::c(-g.r_r * lean.cos())];
    let axz = rot_h[2][1].v;
    let flat = 1.0 - axz * axz;
    if flat <= 0.0 {
        return (Jet::ZERO, flat);
    }
    let (c_f, d_f) = front(g, c_r, &rot_b, &rot_h);
    (c_f[2] + d_f[2], flat)
}

//! The models a bicycle can be analysed with, behind one interface.

use crate::calspan::{self, CalspanBicycle, CalspanForm};
use crate::poly::Poly;
use crate::whipple::{BenchmarkMatrices, WhippleBicycle, WhippleParameterError};

/// Identifies a model in every output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelId {
    /// The report's reduced sixth-order characteristic expression (section 2.2).
    CalspanReduced,
    /// The exact determinant of the report's 4×4 equations of motion (section 2.1).
    CalspanFull,
    /// The linearised Carvallo–Whipple benchmark of Meijaard et al. (2007): no tyre slip.
    Whipple,
}

impl ModelId {
    /// Every model, in the order the tool lists them.
    pub const ALL: [ModelId; 3] = [
        ModelId::CalspanReduced,
        ModelId::CalspanFull,
        ModelId::Whipple,
    ];
    /// The two Calspan models.
    pub const CALSPAN: [ModelId; 2] = [ModelId::CalspanReduced, ModelId::CalspanFull];

    /// The model's name on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            ModelId::CalspanReduced => "calspan-reduced",
            ModelId::CalspanFull => "calspan-full",
            ModelId::Whipple => "whipple",
        }
    }

    /// One line saying what the model is.
    pub fn description(self) -> &'static str {
        match self {
            ModelId::CalspanReduced => {
                "Calspan 1976 reduced 6th-order characteristic expression (section 2.2; the report's Table 7)"
            }
            ModelId::CalspanFull => {
                "Calspan 1976 4-DOF equations of motion, exact 4x4 polynomial determinant (section 2.1)"
            }
            ModelId::Whipple => {
                "Carvallo-Whipple benchmark, Meijaard et al. 2007 (knife-edge wheels, no tyre slip)"
            }
        }
    }

    /// `true` for the two Calspan models.
    pub fn is_calspan(self) -> bool {
        matches!(self, ModelId::CalspanReduced | ModelId::CalspanFull)
    }

    /// Parses a name given by [`ModelId::name`].
    pub fn from_name(name: &str) -> Option<ModelId> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

impl std::fmt::Display for ModelId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A bicycle together with the model that analyses it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    id: ModelId,
    params: Params,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Params {
    Calspan(CalspanBicycle),
    Whipple(WhippleBicycle, BenchmarkMatrices),
}

/// Why an analysis could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The linear models divide by the forward speed: V must be positive and finite.
    #[error("speed {} m/s is not allowed: the models are singular at zero speed; give a finite speed greater than zero", calspan::compact(*value))]
    InvalidSpeed {
        /// The speed given (m/s).
        value: f64,
    },
    /// A bicycle parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] calspan::ParameterError),
    /// A benchmark parameter is out of range.
    #[error(transparent)]
    WhippleParameter(#[from] WhippleParameterError),
    /// The roots could not be found to the required accuracy.
    #[error("at {} m/s: {source}", calspan::compact(*speed))]
    Roots {
        /// Speed of the failed solve (m/s).
        speed: f64,
        /// What the solver reported.
        source: crate::roots::RootError,
    },
    /// A quantity is undefined for this bicycle (for example a steady-state gain exactly
    /// at the inversion speed, where it is infinite).
    #[error("{what} is undefined at {} m/s: {why}", calspan::compact(*speed))]
    Undefined {
        /// The quantity.
        what: &'static str,
        /// The speed (m/s).
        speed: f64,
        /// Why.
        why: &'static str,
    },
    /// A request that the model cannot answer (for example a transfer function that the
    /// reduced expression does not provide).
    #[error("{0}")]
    Unsupported(String),
    /// An argument out of range (empty sweep, reversed range, …).
    #[error("{0}")]
    InvalidArgument(String),
    /// The exact stability boundaries could not be certified (see
    /// [`crate::boundaries`]).
    #[error(transparent)]
    Boundary(#[from] crate::boundaries::BoundaryError),
}

impl Model {
    /// A validated Calspan model (`id` must be one of [`ModelId::CALSPAN`]).
    pub fn new(id: ModelId, bike: CalspanBicycle) -> Result<Model, AnalysisError> {
        if !id.is_calspan() {
            return Err(AnalysisError::Unsupported(format!(
                "the {} model needs a bicycle in the benchmark parameterisation (Meijaard et al. 2007); a Calspan bicycle file does not hold its inertia tensors",
                id.name()
            )));
        }
        bike.validate()?;
        Ok(Model {
            id,
            params: Params::Calspan(bike),
        })
    }

    /// A validated Whipple (benchmark) model.
    pub fn whipple(bike: WhippleBicycle) -> Result<Model, AnalysisError> {
        bike.validate()?;
        Ok(Model {
            id: ModelId::Whipple,
            params: Params::Whipple(bike, BenchmarkMatrices::from_bicycle(&bike)),
        })
    }

    /// Which model.
    pub fn id(&self) -> ModelId {
        self.id
    }

    /// The Calspan parameters, for the Calspan models.
    pub fn calspan_bicycle(&self) -> Option<&CalspanBicycle> {
        match &self.params {
            Params::Calspan(b) => Some(b),
            Params::Whipple(..) => None,
        }
    }

    /// The benchmark parameters and matrices, for the Whipple model.
    pub fn whipple_bicycle(&self) -> Option<(&WhippleBicycle, &BenchmarkMatrices)> {
        match &self.params {
            Params::Whipple(b, m) => Some((b, m)),
            Params::Calspan(_) => None,
        }
    }

    /// Degree of the characteristic polynomial (number of roots).
    pub fn order(&self) -> usize {
        match self.params {
            Params::Calspan(_) => 6,
            Params::Whipple(..) => 4,
        }
    }

    /// Rejects speeds at which this model is undefined: the Calspan models divide by V
    /// (V > 0); the Whipple model is defined at rest (V ≥ 0).
    pub fn check_speed(&self, v: f64) -> Result<(), AnalysisError> {
        match self.params {
            Params::Calspan(_) => check_speed(v),
            Params::Whipple(..) if v.is_finite() && v >= 0.0 => Ok(()),
            Params::Whipple(..) => Err(AnalysisError::InvalidArgument(format!(
                "speed {} m/s is not allowed for the whipple model: give a finite speed of zero or more",
                calspan::compact(v)
            ))),
        }
    }

    /// The characteristic polynomial at speed `v` (m/s).
    pub fn characteristic(&self, v: f64) -> Result<Poly, AnalysisError> {
        self.check_speed(v)?;
        Ok(match (&self.params, self.id) {
            (Params::Calspan(b), ModelId::CalspanReduced) => {
                calspan::characteristic(b, CalspanForm::Reduced, v)
            }
            (Params::Calspan(b), _) => calspan::characteristic(b, CalspanForm::Full, v),
            (Params::Whipple(b, m), _) => m.characteristic(b.g, v),
        })
    }

    /// ∂/∂v of the characteristic polynomial's coefficients: exact for the Whipple model
    /// (its coefficients are polynomials in v), a central difference for the Calspan
    /// models (step 1e-6 v; used only for Newton steps, whose result does not depend on it).
    pub fn characteristic_dv(&self, v: f64) -> Result<Poly, AnalysisError> {
        self.check_speed(v)?;
        match &self.params {
            Params::Whipple(b, m) => {
                // a_k(v) = Σ_j α_kj v^j with j ≤ 4: differentiate by sampling the exact
                // polynomial in v at five points (exact up to rounding for degree ≤ 4).
                let h = 1e-3 * v.max(1.0);
                let p = |x: f64| m.characteristic(b.g, x);
                let (pm2, pm1, pp1, pp2) = (p(v - 2.0 * h), p(v - h), p(v + h), p(v + 2.0 * h));
                let d = (pm2 - pp2 + (pp1 - pm1).scale(8.0)).scale(1.0 / (12.0 * h));
                Ok(d)
            }
            Params::Calspan(_) => {
                let h = 1e-6 * v;
                let lo = self.characteristic((v - h).max(0.5 * v))?;
                let hi = self.characteristic(v + h)?;
                let span = v + h - (v - h).max(0.5 * v);
                Ok((hi - lo).scale(1.0 / span))
            }
        }
    }

    /// The roots at speed `v` (m/s), unlabelled.
    pub fn roots(&self, v: f64) -> Result<crate::roots::Roots, AnalysisError> {
        let p = self.characteristic(v)?;
        crate::roots::solve(&p).map_err(|source| AnalysisError::Roots { speed: v, source })
    }

    /// The roots at `v`, warm-started from the roots at a nearby speed.
    pub fn roots_near(
        &self,
        v: f64,
        previous: &crate::roots::Roots,
    ) -> Result<crate::roots::Roots, AnalysisError> {
        let p = self.characteristic(v)?;
        crate::roots::solve_near(&p, previous)
            .map_err(|source| AnalysisError::Roots { speed: v, source })
    }
}

/// Follows the roots of a model along a sequence of speeds, starting each solve from the
/// Lagrange extrapolation of the last three sets of the same structure (four after a step
/// whose guesses needed a second Newton evaluation), polished by the warm step of
/// [`crate::roots`] (or, for a set it cannot follow, from [`crate::roots::extrapolate`] by
/// the general solve). The answer does not depend on the starting point (every root is
/// residual-checked), only the work does.
///
/// For the reduced Calspan and the Whipple models the polynomial at each speed is
/// evaluated from its coefficients collected by power of V (no trigonometry per speed;
/// equal to [`Model::characteristic`] up to rounding, which near a speed where a
/// coefficient passes through zero is the rounding of the terms that cancel there).
#[derive(Clone, Debug)]
pub struct RootFollower {
    model: Model,
    /// The characteristic coefficients collected by power of V, for the models where
    /// evaluating them is cheaper than the formulas (see [`SpeedForm`]).
    speed_form: Option<SpeedForm>,
    /// The last four solved speeds, their roots and root structure, in a ring (the
    /// newest at `head`).
    ring: [(f64, crate::roots::Roots, u32); RING],
    head: usize,
    len: usize,
    /// How many of the newest sets share the newest's structure (1 to `len`): the sets
    /// the next guess can be extrapolated from.
    run: usize,
    /// Where the newest set's distinct roots are, when the warm step can follow them.
    shape: Option<crate::roots::Shape>,
    /// The newest set's spacing when it came from the warm step (see
    /// [`RootFollower::last_spacing`]).
    warm: Option<crate::roots::Spacing>,
    /// Extrapolate from four sets rather than three: set when a root of the last warm
    /// step needed a second Newton evaluation (steps that are coarse for the roots'
    /// curvature), cleared when none did. Dense sweeps stay quadratic, which is cheaper.
    cubic: bool,
    /// Whether the warm step reports the spacing of its roots (see
    /// [`RootFollower::with_spacing`]).
    spacing: bool,
}

/// Sets kept by a [`RootFollower`].
const RING: usize = 4;

impl RootFollower {
    /// A follower with no history.
    pub fn new(model: &Model) -> RootFollower {
        RootFollower {
            model: *model,
            speed_form: SpeedForm::new(model),
            ring: [(0.0, crate::roots::Roots::default(), 0); RING],
            head: 0,
            len: 0,
            run: 0,
            shape: None,
            warm: None,
            cubic: false,
            spacing: false,
        }
    }

    /// Starts the history at `v` with known roots (e.g. from a cold solve).
    pub fn with_start(model: &Model, v: f64, roots: crate::roots::Roots) -> RootFollower {
        let mut f = RootFollower::new(model);
        f.push(v, roots);
        f
    }

    /// The follower, with [`RootFollower::last_spacing`] reported after each warm step
    /// (what a tracker needs; it costs a sweep a few per cent, so it is not the default).
    pub fn with_spacing(mut self) -> RootFollower {
        self.spacing = true;
        self
    }

    /// Forgets the history and starts it again at `v` with known roots, keeping what was
    /// precomputed for the model.
    pub fn restart(&mut self, v: f64, roots: crate::roots::Roots) {
        self.len = 0;
        self.push(v, roots);
    }

    /// Index of the set `k` places older than the newest (`k` < [`RING`]).
    #[inline(always)]
    fn back(&self, k: usize) -> usize {
        (self.head + RING - k) % RING
    }

    fn push(&mut self, v: f64, roots: crate::roots::Roots) {
        let sig = roots.structure();
        self.run = if self.len > 0 && self.ring[self.head].2 == sig {
            (self.run + 1).min(RING)
        } else {
            1
        };
        self.head = (self.head + 1) % RING;
        self.ring[self.head] = (v, roots, sig);
        self.len = (self.len + 1).min(RING);
        self.shape = crate::roots::Shape::of(&roots);
        self.warm = None;
    }

    /// After a successful [`RootFollower::advance`] of a follower made
    /// [`RootFollower::with_spacing`]: `Some` when its roots came from the warm step, each
    /// the continuation of the root in the same place of the set before (same structure),
    /// with their [`crate::roots::Spacing`]. `None` after a general solve (whose order need
    /// not follow the previous set's), after a failed advance, and always for a follower
    /// not made `with_spacing`.
    pub fn last_spacing(&self) -> Option<crate::roots::Spacing> {
        self.warm
    }

    /// The newest roots (those the last [`RootFollower::advance`] returned, or the start).
    pub fn newest(&self) -> &crate::roots::Roots {
        &self.ring[self.head].1
    }

    /// The roots at `v`, in the order of the previous call's roots wherever the warm start
    /// holds.
    pub fn next(&mut self, v: f64) -> Result<crate::roots::Roots, AnalysisError> {
        self.advance(v).copied()
    }

    /// [`RootFollower::next`] without copying the roots out: a reference to them, kept
    /// until the next call.
    pub fn advance(&mut self, v: f64) -> Result<&crate::roots::Roots, AnalysisError> {
        self.warm = None;
        if self.len == 0 {
            let roots = self.model.roots(v)?;
            self.push(v, roots);
            return Ok(&self.ring[self.head].1);
        }
        let p = match &self.speed_form {
            Some(form) => {
                self.model.check_speed(v)?;
                form.at(v)
            }
            None => self.model.characteristic(v)?,
        };
        // Oldest first; the slot after the newest (the oldest set, or a free one) takes
        // the result.
        let (ia, i0, i1, i2) = (self.back(3), self.back(2), self.back(1), self.head);
        let usable = if self.cubic {
            self.run
        } else {
            self.run.min(3)
        };
        let weights = crate::roots::extrapolation_weights(
            [
                self.ring[ia].0,
                self.ring[i0].0,
                self.ring[i1].0,
                self.ring[i2].0,
            ],
            usable,
            v,
        );
        let history = [
            &self.ring[ia].1,
            &self.ring[i0].1,
            &self.ring[i1].1,
            &self.ring[i2].1,
        ];
        let guess = match &self.shape {
            Some(shape) => {
                let mut w = [num_complex::Complex64::new(0.0, 0.0); 8];
                let mut report = crate::roots::WarmReport::default();
                let spacing = self.spacing;
                if crate::roots::warm_step(
                    &p,
                    shape,
                    history,
                    weights,
                    &mut w,
                    spacing,
                    &mut report,
                ) {
                    self.warm = Some(report.spacing).filter(|_| spacing);
                    self.cubic = report.extra;
                    // The common case: Newton's method accepts the guesses; the roots go
                    // into the slot after the newest with the newest set's structure
                    // (reals stay real, pairs stay pairs, in place).
                    let slot = (self.head + 1) % RING;
                    shape.write(&w, &mut self.ring[slot].1);
                    self.ring[slot].0 = v;
                    self.ring[slot].2 = self.ring[i2].2;
                    self.head = slot;
                    self.len = (self.len + 1).min(RING);
                    self.run = (self.run + 1).min(RING);
                    return Ok(&self.ring[slot].1);
                }
                shape.expand(&w)
            }
            None => self.guess(v),
        };
        let roots = crate::roots::solve_general(&p, Some(&guess))
            .map_err(|source| AnalysisError::Roots { speed: v, source })?;
        self.push(v, roots);
        Ok(&self.ring[self.head].1)
    }

    /// The extrapolated starting guess at `v` (at least one set known): oldest first, as
    /// `extrapolate` expects.
    #[inline]
    fn guess(&self, v: f64) -> crate::roots::Roots {
        let at = |k: usize| &self.ring[self.back(k)];
        match self.len {
            1 => at(0).1,
            2 => crate::roots::extrapolate(&[at(1), at(0)], v),
            _ => crate::roots::extrapolate(&[at(2), at(1), at(0)], v),
        }
    }
}

/// The characteristic coefficients as polynomials in V, `a_k(V) = Σ_j c[k][j] V^j`, taken
/// from [`crate::boundaries::SpeedCharacteristic`] (the formulas collected by power of V;
/// equal to [`Model::characteristic`] up to rounding). For the reduced Calspan model and
/// the Whipple model, evaluating these is several times cheaper than the formulas (no
/// sine or cosine per speed), which matters in a sweep.
///
/// Each coefficient of those two models is even or odd in V with at most three terms
/// (section 2.2's A_Δ … G_Δ; the benchmark's `det(M s² + V C1 s + g K0 + V² K2)`), so it is
/// evaluated as a polynomial in u = V², times V when odd: [`SpeedForm::PATTERN`] lists the
/// powers each may hold, checked when the form is built (any other term keeps the dense
/// Horner form).
#[derive(Clone, Copy, Debug)]
struct SpeedForm {
    c: [[f64; SpeedForm::TERMS]; 7],
    /// Degree in s.
    n: usize,
    /// `Some(p)` when coefficient k is `V^{p_k} (c[k][0] + c[k][1] u + c[k][2] u²)`, the
    /// even-or-odd form (then `c[k]` holds those three numbers).
    parity: Option<[usize; 7]>,
}

impl SpeedForm {
    /// Powers of V per coefficient (V⁰ … V⁴: the Whipple a_0 has V⁴, the reduced F_Δ V³).
    const TERMS: usize = 5;

    /// The form for the reduced Calspan and Whipple models; `None` for the full Calspan
    /// model (its collection takes longer than most sweeps) or when the coefficients do not
    /// fit.
    fn new(model: &Model) -> Option<SpeedForm> {
        if model.id() == ModelId::CalspanFull {
            return None;
        }
        let ch = crate::boundaries::SpeedCharacteristic::new(model).ok()?;
        let n = ch.degree();
        if n >= 7 {
            return None;
        }
        let mut c = [[0.0; Self::TERMS]; 7];
        for (k, row) in c.iter_mut().enumerate().take(n + 1) {
            let a = ch.coefficient(k);
            if a.degree().is_some_and(|d| d >= Self::TERMS) || !a.is_finite() {
                return None;
            }
            for (j, x) in row.iter_mut().enumerate() {
                *x = a.coeff(j).v;
            }
        }
        // Even or odd in V, coefficient by coefficient: then c[k] becomes the coefficients
        // of u = V² (at most three: V⁰, V², V⁴ or V¹, V³).
        let mut parity = [0usize; 7];
        let mut split = c;
        for k in 0..=n {
            let odd = c[k].iter().skip(1).step_by(2).any(|&x| x != 0.0);
            let even = c[k].iter().step_by(2).any(|&x| x != 0.0);
            if odd && even {
                return Some(SpeedForm { c, n, parity: None });
            }
            let p = usize::from(odd);
            parity[k] = p;
            split[k] = [0.0; Self::TERMS];
            for (i, j) in (p..Self::TERMS).step_by(2).enumerate() {
                split[k][i] = c[k][j];
            }
        }
        Some(SpeedForm {
            c: split,
            n,
            parity: Some(parity),
        })
    }

    /// The characteristic polynomial at `v`.
    #[inline]
    fn at(&self, v: f64) -> Poly {
        // The degree as a constant for the models' (4 and 6), so that the loop unrolls.
        match (self.n, &self.parity) {
            (4, Some(p)) => Self::eval_parity(&self.c, p, 4, v),
            (6, Some(p)) => Self::eval_parity(&self.c, p, 6, v),
            (n, Some(p)) => Self::eval_parity(&self.c, p, n, v),
            (n, None) => Self::eval(&self.c, n, v),
        }
    }

    #[inline(always)]
    fn eval_parity(c: &[[f64; Self::TERMS]; 7], parity: &[usize; 7], n: usize, v: f64) -> Poly {
        let u = v * v;
        let scale = [1.0, v];
        let mut out = [0.0; Poly::CAPACITY];
        for ((o, row), &p) in out.iter_mut().zip(c).zip(parity).take(n + 1) {
            *o = ((row[2] * u + row[1]) * u + row[0]) * scale[p & 1];
        }
        Poly::from_array(out)
    }

    #[inline(always)]
    fn eval(c: &[[f64; Self::TERMS]; 7], n: usize, v: f64) -> Poly {
        let mut out = [0.0; Poly::CAPACITY];
        for (o, row) in out.iter_mut().zip(c).take(n + 1) {
            *o = (((row[4] * v + row[3]) * v + row[2]) * v + row[1]) * v + row[0];
        }
        Poly::from_array(out)
    }
}

/// Rejects speeds at which the models are undefined.
pub fn check_speed(v: f64) -> Result<(), AnalysisError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::InvalidSpeed { value: v })
    }
}

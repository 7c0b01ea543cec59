//! Modes: roots labelled by classification and continuity across speed.
//!
//! A root's mode is never read off its position in a root list. Labels are assigned once,
//! at a low anchor speed ([`ANCHOR_SPEED`]) where the structure is unambiguous, and carried
//! to every other speed by following each root continuously (warm-started solves over
//! small speed steps, then matching each root to its nearest successor).
//!
//! At the anchor speed the six Calspan roots are: the two of largest modulus, the fast
//! steering pair (its frequency grows like 1/V as V → 0); the two most positive of the
//! remaining four, the real roots that merge into the **oscillatory** pair as speed rises
//! (Figure B-1's loop); the next, the **capsize** root, which "decreases with increasing
//! speed and moves into the right half plane at the inversion speed" (Appendix B); and the
//! most negative, the **fast real** root ("time constant in the range of .15 to .07 s").
//! A pair formed from roots of different lineages takes the lineage that ranks first in
//! Weave > Steer > Capsize > Castor.

use crate::model::{AnalysisError, Model, ModelId};
use crate::roots::Roots;
use num_complex::Complex64;

/// Speed at which lineages are first assigned (m/s).
pub const ANCHOR_SPEED: f64 = 0.05;
/// Largest ratio between consecutive tracked speeds.
pub const MAX_STEP_RATIO: f64 = 1.02;
/// Most halvings of one tracked step when the match of old to new roots is ambiguous.
pub const MAX_STEP_REFINEMENTS: usize = 8;
/// A tracked step needs no matching when its roots kept their places and are this many
/// squared motions apart (9 would do in exact arithmetic; see `Tracker::step_refined`).
const SHORTCUT_SEPARATION2: f64 = 10.0;
/// Most refined sub-steps one [`Tracker`] spends in all (a bound on the work that
/// persistent ambiguity, such as two roots of different lineages meeting, can cost).
pub const MAX_REFINED_STEPS: usize = 4096;
/// At the anchor speed the two largest roots (the fast steering lineage) must exceed the
/// modulus of every slow root by at least this factor for the lineages to be assigned by
/// modulus rather than by rounding (at 0.05 m/s the report's bicycles have a ratio in the
/// hundreds).
pub const ANCHOR_SEPARATION: f64 = 1.01;

/// The lineage of a root: which family it belongs to as speed varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Lineage {
    Weave,
    Steer,
    Capsize,
    Castor,
}

/// The mode of a root at one speed, as a user reads it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Mode {
    /// The oscillatory (weave) pair of the report.
    Oscillatory,
    /// The two real roots that become the oscillatory pair at higher speed (or that it
    /// splits into).
    OscillatoryReal,
    /// The slow real capsize root.
    Capsize,
    /// Fast, stable real roots (the report's root with a time constant of .15–.07 s, and
    /// the steering pair where it splits into two real roots).
    FastReal,
    /// Any other complex pair: the fast steering pair of the Calspan model.
    SecondOscillatory,
}

impl Mode {
    /// Machine-readable name (JSON, CSV).
    pub fn key(self) -> &'static str {
        match self {
            Mode::Oscillatory => "oscillatory",
            Mode::OscillatoryReal => "oscillatory-real",
            Mode::Capsize => "capsize",
            Mode::FastReal => "fast-real",
            Mode::SecondOscillatory => "second-oscillatory",
        }
    }

    /// Machine-readable name in the vocabulary of a model: the Whipple model's modes are
    /// the benchmark's weave, capsize and castering.
    pub fn key_for(self, model: ModelId) -> &'static str {
        match (model, self) {
            (ModelId::Whipple, Mode::Oscillatory) => "weave",
            (ModelId::Whipple, Mode::OscillatoryReal) => "weave-real",
            (ModelId::Whipple, Mode::FastReal) => "castering",
            _ => self.key(),
        }
    }

    /// Human-readable name in the vocabulary of a model.
    pub fn label_for(self, model: ModelId) -> &'static str {
        match (model, self) {
            (ModelId::Whipple, Mode::Oscillatory) => "weave",
            (ModelId::Whipple, Mode::OscillatoryReal) => "weave (as two real roots)",
            (ModelId::Whipple, Mode::FastReal) => "castering",
            _ => self.label(),
        }
    }

    /// Human-readable name.
    pub fn label(self) -> &'static str {
        match self {
            Mode::Oscillatory => "oscillatory",
            Mode::OscillatoryReal => "oscillatory (as two real roots)",
            Mode::Capsize => "capsize",
            Mode::FastReal => "fast real",
            Mode::SecondOscillatory => "second oscillatory",
        }
    }
}

/// Stability of one root.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RootStability {
    /// Re λ < 0.
    Stable,
    /// Re λ = 0.
    Neutral,
    /// Re λ > 0.
    Unstable,
}

/// One root with its mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalRoot {
    /// The root λ (1/s).
    pub value: Complex64,
    /// Its mode.
    pub mode: Mode,
    /// Which continuous root track this is (0-based, stable across a sweep): tracks are
    /// numbered at the anchor speed, oscillatory lineage first, and followed by continuity.
    pub track: usize,
}

impl ModalRoot {
    /// `true` for a member of a complex pair.
    pub fn is_complex(&self) -> bool {
        self.value.im != 0.0
    }
    /// Natural frequency |λ|/2π (Hz), for complex roots.
    pub fn natural_frequency_hz(&self) -> Option<f64> {
        self.is_complex()
            .then(|| self.value.norm() / std::f64::consts::TAU)
    }
    /// Damped frequency |Im λ|/2π (Hz), for complex roots.
    pub fn damped_frequency_hz(&self) -> Option<f64> {
        self.is_complex()
            .then(|| self.value.im.abs() / std::f64::consts::TAU)
    }
    /// Damping ratio −Re λ / |λ|, for complex roots.
    pub fn damping_ratio(&self) -> Option<f64> {
        self.is_complex()
            .then(|| -self.value.re / self.value.norm())
    }
    /// Time constant 1/|λ| (s), for real non-zero roots: the e-folding time of decay
    /// (stable) or of growth (unstable).
    pub fn time_constant_s(&self) -> Option<f64> {
        (!self.is_complex() && self.value.re != 0.0).then(|| 1.0 / self.value.re.abs())
    }
    /// Sign of the real part.
    pub fn stability(&self) -> RootStability {
        if self.value.re < 0.0 {
            RootStability::Stable
        } else if self.value.re > 0.0 {
            RootStability::Unstable
        } else {
            RootStability::Neutral
        }
    }
}

/// All roots at one speed, with modes, ordered by mode.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalRoots {
    /// Forward speed (m/s).
    pub speed: f64,
    /// The roots: oscillatory pair first, then real roots, then other pairs.
    pub roots: Vec<ModalRoot>,
}

impl ModalRoots {
    /// Largest real part.
    pub fn max_real(&self) -> f64 {
        self.roots
            .iter()
            .map(|r| r.value.re)
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// The roots of a mode (both members of a pair; both real roots of
    /// [`Mode::OscillatoryReal`]).
    pub fn of_mode(&self, mode: Mode) -> impl Iterator<Item = &ModalRoot> {
        self.roots.iter().filter(move |r| r.mode == mode)
    }
    /// Upper member (Im > 0) of the complex pair of lowest natural frequency: the
    /// oscillatory mode as the report's Table 7 evaluates it.
    pub fn lowest_frequency_pair(&self) -> Option<&ModalRoot> {
        self.roots
            .iter()
            .filter(|r| r.value.im > 0.0)
            .min_by(|a, b| a.value.norm().total_cmp(&b.value.norm()))
    }
    /// Every root is in the open left half plane.
    pub fn is_stable(&self) -> bool {
        self.max_real() < 0.0
    }
}

/// Follows every root of a model continuously in speed, keeping its lineage.
#[derive(Clone, Debug)]
pub struct Tracker {
    model: Model,
    follower: crate::model::RootFollower,
    speed: f64,
    roots: Roots,
    lineage: [Lineage; 8],
    track: [usize; 8],
    refined: usize,
    /// Whether a step whose roots kept their places and spacing skips the matching (off
    /// only in the test that shows the shortcut changes nothing).
    shortcut: bool,
}

impl Tracker {
    /// Starts at [`ANCHOR_SPEED`] with lineages assigned there.
    pub fn new(model: &Model) -> Result<Tracker, AnalysisError> {
        let roots = model.roots(ANCHOR_SPEED)?;
        check_anchor(&roots)?;
        let lineage = anchor_lineages(&roots);
        let z = roots.as_slice();
        let mut order: Vec<usize> = (0..z.len()).collect();
        order.sort_by(|&a, &b| {
            lineage[a]
                .cmp(&lineage[b])
                .then(z[b].re.total_cmp(&z[a].re))
                .then(z[b].im.total_cmp(&z[a].im))
        });
        let mut track = [0usize; 8];
        for (id, &i) in order.iter().enumerate() {
            track[i] = id;
        }
        Ok(Tracker {
            model: *model,
            follower: crate::model::RootFollower::with_start(model, ANCHOR_SPEED, roots)
                .with_spacing(),
            speed: ANCHOR_SPEED,
            roots,
            lineage,
            track,
            refined: 0,
            shortcut: true,
        })
    }

    /// Sub-steps spent so far refining ambiguous steps (bounded by
    /// [`MAX_REFINED_STEPS`]).
    pub fn refined_steps(&self) -> usize {
        self.refined
    }

    /// Current speed (m/s).
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Moves to speed `v` (m/s) in steps no larger than [`MAX_STEP_RATIO`], and returns
    /// the labelled roots there.
    pub fn advance_to(&mut self, v: f64) -> Result<ModalRoots, AnalysisError> {
        self.move_to(v)?;
        Ok(self.current())
    }

    /// [`Tracker::advance_to`] without building the labelled roots: read them with
    /// [`Tracker::current`] or, by track, [`Tracker::write_by_track`].
    pub fn move_to(&mut self, v: f64) -> Result<(), AnalysisError> {
        self.model.check_speed(v)?;
        if v == 0.0 {
            // Only the Whipple model is defined at rest: approach it, then take the last
            // small step in one go (the roots are continuous in v there).
            self.move_to(1e-3 * ANCHOR_SPEED)?;
            return self.step(0.0);
        }
        if self.speed == 0.0 {
            self.step(1e-3 * ANCHOR_SPEED)?;
        }
        let ratio = v / self.speed;
        if ratio > 1.0 / MAX_STEP_RATIO && ratio < MAX_STEP_RATIO {
            // One step: what the general formula below gives here, without a logarithm.
            return self.step(v);
        }
        let steps = (ratio.ln().abs() / MAX_STEP_RATIO.ln()).ceil().max(1.0);
        // Bounded: a finite positive v gives a finite number of steps; cap it regardless.
        let steps = steps.min(1.0e6) as usize;
        let start = self.speed;
        for k in 1..=steps {
            let vk = if k == steps {
                v
            } else {
                start * ratio.powf(k as f64 / steps as f64)
            };
            self.step(vk)?;
        }
        Ok(())
    }

    /// The roots at the current speed into `row`, the root of track `k` in `row[k]`:
    /// `false` (with `row` unspecified) when `row` is not one slot per root.
    pub fn write_by_track(&self, row: &mut [Complex64]) -> bool {
        let z = self.roots.as_slice();
        if row.len() != z.len() {
            return false;
        }
        for (&value, &track) in z.iter().zip(&self.track) {
            match row.get_mut(track) {
                Some(slot) => *slot = value,
                None => return false,
            }
        }
        true
    }

    fn step(&mut self, v: f64) -> Result<(), AnalysisError> {
        self.step_refined(v, 0)
    }

    /// One step to `v`; when the match of old to new roots is ambiguous (a root of one
    /// lineage nearly as near to another lineage's successor as to its own), the step is
    /// halved (geometrically), at most [`MAX_STEP_REFINEMENTS`] times and
    /// [`MAX_REFINED_STEPS`] sub-steps per tracker; past those bounds the least-distance
    /// match is kept.
    fn step_refined(&mut self, v: f64, depth: usize) -> Result<(), AnalysisError> {
        self.follower.advance(v)?;
        // When the warm step continued every root in place, the match is the identity,
        // and unambiguous, as soon as the new roots are at least three times the largest
        // motion apart: then |new_k − old_i| ≥ |new_k − new_i| − |new_i − old_i| ≥ 2·motion
        // for every k ≠ i (conjugates included), which is what `match_roots` picks and
        // what `ambiguous` asks. The test asks √10 ≈ 3.16 times, so that the rounding of
        // the squared distances cannot tip a boundary case. Lineages and tracks stay in
        // place; `reconcile` has nothing to change on an unchanged structure.
        if let Some(s) = self.follower.last_spacing().filter(|_| self.shortcut) {
            if self.follower.newest().len() == self.roots.len()
                && s.separation2 >= SHORTCUT_SEPARATION2 * s.motion2
            {
                self.roots = *self.follower.newest();
                self.speed = v;
                return Ok(());
            }
        }
        let new = *self.follower.newest();
        let d2 = distances(self.roots.as_slice(), new.as_slice());
        let perm = match_roots(self.roots.as_slice(), new.as_slice(), &d2);
        if depth < MAX_STEP_REFINEMENTS
            && self.refined < MAX_REFINED_STEPS
            && self.speed > 0.0
            && v > 0.0
            && ambiguous(
                self.roots.as_slice(),
                new.as_slice(),
                &perm,
                &self.lineage,
                &d2,
            )
        {
            self.refined += 2;
            let mid = (self.speed * v).sqrt();
            // Restart the warm-start history from the current roots (the follower has
            // already moved to v).
            self.follower.restart(self.speed, self.roots);
            self.step_refined(mid, depth + 1)?;
            return self.step_refined(v, depth + 1);
        }
        let mut lineage = [Lineage::Castor; 8];
        let mut track = [0usize; 8];
        for (i, &j) in perm.iter().enumerate().take(new.len()) {
            lineage[j] = self.lineage[i];
            track[j] = self.track[i];
        }
        reconcile(new.as_slice(), &mut lineage);
        self.roots = new;
        self.lineage = lineage;
        self.track = track;
        self.speed = v;
        Ok(())
    }

    /// Labelled roots at the current speed.
    pub fn current(&self) -> ModalRoots {
        let mut roots: Vec<ModalRoot> = self
            .roots
            .as_slice()
            .iter()
            .zip(self.lineage.iter().zip(self.track.iter()))
            .map(|(&value, (&l, &track))| ModalRoot {
                value,
                mode: display_mode(l, value),
                track,
            })
            .collect();
        roots.sort_by(|a, b| {
            a.mode
                .cmp(&b.mode)
                .then(b.value.re.total_cmp(&a.value.re))
                .then(b.value.im.total_cmp(&a.value.im))
        });
        ModalRoots {
            speed: self.speed,
            roots,
        }
    }
}

/// Labelled roots at one speed, tracked from the anchor speed.
pub fn modal_roots(model: &Model, v: f64) -> Result<ModalRoots, AnalysisError> {
    Tracker::new(model)?.advance_to(v)
}

/// Labelled roots at each speed, in the order given, tracked continuously between them.
pub fn sweep(model: &Model, speeds: &[f64]) -> Result<Vec<ModalRoots>, AnalysisError> {
    let mut t = Tracker::new(model)?;
    speeds.iter().map(|&v| t.advance_to(v)).collect()
}

fn display_mode(l: Lineage, z: Complex64) -> Mode {
    match (l, z.im != 0.0) {
        (Lineage::Weave, true) => Mode::Oscillatory,
        (Lineage::Weave, false) => Mode::OscillatoryReal,
        (_, true) => Mode::SecondOscillatory,
        (Lineage::Capsize, false) => Mode::Capsize,
        (_, false) => Mode::FastReal,
    }
}

fn anchor_lineages(roots: &Roots) -> [Lineage; 8] {
    let z = roots.as_slice();
    let n = z.len();
    let mut lineage = [Lineage::Castor; 8];
    let mut idx: Vec<usize> = (0..n).collect();
    // Largest modulus first.
    idx.sort_by(|&a, &b| z[b].norm().total_cmp(&z[a].norm()));
    let fast = n.saturating_sub(4);
    for &i in &idx[..fast] {
        lineage[i] = Lineage::Steer;
    }
    let slow = &idx[fast..];
    let (complex, mut real): (Vec<usize>, Vec<usize>) = slow.iter().partition(|&&i| z[i].im != 0.0);
    real.sort_by(|&a, &b| z[b].re.total_cmp(&z[a].re)); // most positive first
    let mut real = real.into_iter();
    if complex.is_empty() {
        for i in real.by_ref().take(2) {
            lineage[i] = Lineage::Weave;
        }
    } else {
        // The slowest pair is the weave; any other slow pair is steer-like.
        let mut pairs = complex.clone();
        pairs.sort_by(|&a, &b| z[a].norm().total_cmp(&z[b].norm()));
        for (k, &i) in pairs.iter().enumerate() {
            lineage[i] = if k < 2 {
                Lineage::Weave
            } else {
                Lineage::Steer
            };
        }
    }
    if let Some(i) = real.next() {
        lineage[i] = Lineage::Capsize;
    }
    for i in real {
        lineage[i] = Lineage::Castor;
    }
    lineage
}

/// The anchor structure the labels assume: for a sextic, the two largest roots (the fast
/// steering lineage) separated in modulus from the four slow ones by
/// [`ANCHOR_SEPARATION`], which also keeps the two members of a conjugate pair on the same
/// side of the cut.
fn check_anchor(roots: &Roots) -> Result<(), AnalysisError> {
    let z = roots.as_slice();
    if z.len() != 6 {
        return Ok(());
    }
    let mut m: Vec<f64> = z.iter().map(|w| w.norm()).collect();
    m.sort_by(|a, b| b.total_cmp(a));
    if m[1] < ANCHOR_SEPARATION * m[2] {
        return Err(AnalysisError::Undefined {
            what: "mode labels",
            speed: ANCHOR_SPEED,
            why: "at the anchor speed the second-largest root is not separated in modulus from the slow roots (a conjugate pair straddles the cut, or two moduli tie), so the lineages cannot be assigned",
        });
    }
    Ok(())
}

/// `d2[i][j]` = |new_j − old_i|², for the roots of one step (computed once, used by
/// [`match_roots`] and [`ambiguous`]).
fn distances(old: &[Complex64], new: &[Complex64]) -> [[f64; 8]; 8] {
    let n = old.len().min(new.len()).min(8);
    let mut d2 = [[0.0f64; 8]; 8];
    for (i, row) in d2.iter_mut().enumerate().take(n) {
        for (j, d) in row.iter_mut().enumerate().take(n) {
            *d = (new[j] - old[i]).norm_sqr();
        }
    }
    d2
}

/// The match `perm` is ambiguous when some old root of one lineage is within twice the
/// larger of the two steps' motions of the successor of an old root of another lineage
/// (the successor's conjugate, of the same pair, excluded).
fn ambiguous(
    old: &[Complex64],
    new: &[Complex64],
    perm: &[usize; 8],
    lineage: &[Lineage; 8],
    d2: &[[f64; 8]; 8],
) -> bool {
    let n = old.len().min(new.len());
    // Squared motions of each root over the step.
    let mut motion2 = [0.0f64; 8];
    for i in 0..n {
        motion2[i] = d2[i][perm[i]];
    }
    for i in 0..n {
        for k in 0..n {
            if k == i || lineage[k] == lineage[i] {
                continue;
            }
            let other = new[perm[k]];
            if other == new[perm[i]].conj() {
                continue;
            }
            // |other − old_i| < 2 max(motion_i, motion_k), squared.
            if d2[i][perm[k]] < 4.0 * motion2[i].max(motion2[k]) {
                return true;
            }
        }
    }
    false
}

/// `perm[i]` = index in `new` of the continuation of `old[i]`: nearest neighbours when
/// they form a permutation, otherwise the assignment of least total distance.
fn match_roots(old: &[Complex64], new: &[Complex64], d2: &[[f64; 8]; 8]) -> [usize; 8] {
    let n = old.len().min(new.len());
    let mut perm = [0usize; 8];
    let mut taken = [false; 8];
    let mut ok = true;
    for i in 0..n {
        // Squared distances order the same as distances (no square roots).
        let j = (0..n)
            .min_by(|&a, &b| d2[i][a].total_cmp(&d2[i][b]))
            .unwrap_or(i);
        if taken[j] {
            ok = false;
            break;
        }
        taken[j] = true;
        perm[i] = j;
    }
    if ok {
        return perm;
    }
    // Exhaustive search over permutations (n ≤ 8; in practice 6: 720 candidates).
    let mut best = f64::INFINITY;
    let mut cur: Vec<usize> = (0..n).collect();
    permute(&mut cur, 0, &mut |p| {
        let cost: f64 = (0..n).map(|i| (new[p[i]] - old[i]).norm()).sum();
        if cost < best {
            best = cost;
            perm[..n].copy_from_slice(p);
        }
    });
    perm
}

fn permute(a: &mut [usize], k: usize, f: &mut dyn FnMut(&[usize])) {
    if k == a.len() {
        f(a);
        return;
    }
    for i in k..a.len() {
        a.swap(k, i);
        permute(a, k + 1, f);
        a.swap(k, i);
    }
}

/// Makes lineages consistent with the structure: both members of a pair share the
/// higher-ranked lineage, and at most one real root is the capsize root (the slowest
/// divergence, i.e. the one with the largest real part, keeps it).
fn reconcile(z: &[Complex64], lineage: &mut [Lineage; 8]) {
    let n = z.len();
    let mut i = 0;
    while i < n {
        if z[i].im != 0.0 && i + 1 < n && z[i + 1] == z[i].conj() {
            let l = lineage[i].min(lineage[i + 1]);
            lineage[i] = l;
            lineage[i + 1] = l;
            i += 2;
        } else {
            i += 1;
        }
    }
    // The real capsize roots, in a fixed array (no allocation per step).
    let mut capsize = [0usize; 8];
    let mut m = 0;
    for i in 0..n.min(8) {
        if z[i].im == 0.0 && lineage[i] == Lineage::Capsize {
            capsize[m] = i;
            m += 1;
        }
    }
    let capsize = &capsize[..m];
    if capsize.len() > 1 {
        let keep = capsize
            .iter()
            .copied()
            .max_by(|&a, &b| z[a].re.total_cmp(&z[b].re))
            .unwrap_or(capsize[0]);
        for &i in capsize {
            if i != keep {
                lineage[i] = Lineage::Castor;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calspan::CalspanBicycle;

    #[test]
    fn the_matching_shortcut_changes_no_root_track_or_label() {
        // The shortcut skips matching when the identity is provably what matching and the
        // ambiguity test would give (the triangle inequality in `step_refined`); run the
        // same sweeps with it off and require the same roots, tracks and lineages bit for
        // bit, over coarse and dense speed grids. This guards the wiring (history, restart,
        // the spacing reported); on these bicycles matching agrees with the identity
        // wherever a warm step succeeded, so the inequality itself is argued, not tested.
        let models = [
            Model::new(ModelId::CalspanReduced, CalspanBicycle::TABLE6).unwrap(),
            Model::new(ModelId::CalspanFull, CalspanBicycle::TABLE6).unwrap(),
            Model::whipple(crate::whipple::WhippleBicycle::BENCHMARK).unwrap(),
        ];
        for m in models {
            for n in [40usize, 700, 20_000] {
                let mut fast = Tracker::new(&m).unwrap();
                let mut slow = Tracker::new(&m).unwrap();
                slow.shortcut = false;
                let mut shortcuts = 0;
                for k in 0..n {
                    let v = 0.2 + 19.8 * k as f64 / (n - 1) as f64;
                    fast.move_to(v).unwrap();
                    slow.move_to(v).unwrap();
                    shortcuts += usize::from(
                        fast.follower
                            .last_spacing()
                            .is_some_and(|s| s.separation2 >= SHORTCUT_SEPARATION2 * s.motion2),
                    );
                    assert_eq!(fast.roots, slow.roots, "{} at {v} m/s", m.id());
                    assert_eq!(fast.track, slow.track, "{} at {v} m/s", m.id());
                    assert_eq!(fast.lineage, slow.lineage, "{} at {v} m/s", m.id());
                }
                // The dense sweeps do take the shortcut (else this test shows nothing).
                if n == 20_000 {
                    assert!(shortcuts > n / 2, "{}: {shortcuts} shortcuts", m.id());
                }
            }
        }
    }
}

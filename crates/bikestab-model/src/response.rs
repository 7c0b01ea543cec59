//! Time and frequency responses of a transfer function, computed exactly.
//!
//! For `H(s) = N(s)/D(s)` with simple poles `p_i`, the partial-fraction (modal) solution is
//! exact (no time stepping, no drift):
//!
//! * impulse: `y(t) = Σ_i N(p_i)/D'(p_i) e^{p_i t}`;
//! * step: `y(t) = N(0)/D(0) + Σ_i N(p_i)/(p_i D'(p_i)) e^{p_i t}`;
//! * pulse of length T: `step(t) − step(t − T)` for `t ≥ T`.
//!
//! Where two poles nearly coincide the residues grow large and cancel; the solution is
//! refused ([`AnalysisError::Undefined`]) when that cancellation would cost more than six of
//! the sixteen digits, rather than returned inaccurate.

use crate::model::AnalysisError;
use crate::transfer::TransferFunction;
use num_complex::Complex64;

/// An input history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Excitation {
    /// A unit step at t = 0.
    Step,
    /// A unit impulse at t = 0 (a Dirac delta of unit area).
    Impulse,
    /// A unit pulse of the given length (s).
    Pulse(f64),
}

/// The modal form of a strictly proper transfer function.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalResponse {
    /// Speed of the transfer function (m/s), for messages.
    speed: f64,
    poles: Vec<Complex64>,
    /// N(p_i)/D'(p_i): impulse residues.
    residues: Vec<Complex64>,
    /// N(0)/D(0), when D(0) ≠ 0.
    dc_gain: Option<f64>,
}

/// Largest accepted ratio of Σ|residue/pole| to |steady state| (or to the largest residue
/// term when the steady state is zero): beyond 1e6 the modal sum loses more than six digits.
pub const MAX_CANCELLATION: f64 = 1e6;

impl ModalResponse {
    /// The modal form of `h`, or an error when it is not strictly proper, has repeated
    /// poles, or would lose more than six digits to cancellation.
    pub fn new(h: &TransferFunction) -> Result<ModalResponse, AnalysisError> {
        let undefined = |why: &'static str| AnalysisError::Undefined {
            what: "the time response",
            speed: h.speed,
            why,
        };
        let nd = h.numerator.degree().unwrap_or(0);
        let dd = h.denominator.degree().unwrap_or(0);
        if h.numerator.degree().is_some() && nd >= dd {
            return Err(undefined("the transfer function is not strictly proper"));
        }
        let poles: Vec<Complex64> = h.poles.as_slice().to_vec();
        let dprime = h.denominator.derivative();
        let mut residues = Vec::with_capacity(poles.len());
        for (i, &p) in poles.iter().enumerate() {
            for q in &poles[i + 1..] {
                if (p - q).norm() <= 1e-9 * p.norm().max(q.norm()).max(1.0) {
                    return Err(undefined("two poles coincide (a repeated root)"));
                }
            }
            let d = dprime.eval_complex(p);
            if d.norm() == 0.0 {
                return Err(undefined("a repeated pole"));
            }
            residues.push(h.numerator.eval_complex(p) / d);
        }
        let dc_gain = h.dc_gain();
        let r = ModalResponse {
            speed: h.speed,
            poles,
            residues,
            dc_gain,
        };
        // Cancellation check on the step response at t = 0, which must vanish.
        let scale: f64 = r.step_terms().map(|c| c.norm()).sum();
        let reference = dc_gain.map(f64::abs).unwrap_or(0.0);
        let reference = if reference > 0.0 {
            reference
        } else {
            r.residues.iter().map(|c| c.norm()).fold(0.0, f64::max)
        };
        if reference > 0.0 && scale > MAX_CANCELLATION * reference {
            return Err(undefined(
                "poles are so close that the modal solution would lose more than six digits",
            ));
        }
        Ok(r)
    }

    fn step_terms(&self) -> impl Iterator<Item = Complex64> + '_ {
        self.poles.iter().zip(&self.residues).map(|(p, r)| {
            if p.norm() == 0.0 {
                Complex64::new(0.0, 0.0)
            } else {
                r / p
            }
        })
    }

    /// The steady state of the step response, `N(0)/D(0)`, when every pole is stable.
    pub fn steady_state(&self) -> Option<f64> {
        self.poles
            .iter()
            .all(|p| p.re < 0.0)
            .then_some(self.dc_gain)
            .flatten()
    }

    fn impulse_at(&self, t: f64) -> f64 {
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(p, r)| (r * (p * t).exp()).re)
            .sum()
    }

    fn step_at(&self, t: f64) -> Option<f64> {
        let dc = self.dc_gain?;
        if self.poles.iter().any(|p| p.norm() == 0.0) {
            return None;
        }
        let transient: f64 = self
            .poles
            .iter()
            .zip(self.step_terms())
            .map(|(p, c)| (c * (p * t).exp()).re)
            .sum();
        Some(dc + transient)
    }

    /// The response to `input` (unit amplitude) at each time `t ≥ 0` (s). Non-finite values
    /// (a growing mode overflowing at long times) are an error, never returned.
    pub fn evaluate(&self, input: Excitation, times: &[f64]) -> Result<Vec<f64>, AnalysisError> {
        let undefined = |why: &'static str| AnalysisError::Undefined {
            what: "the time response",
            speed: self.speed,
            why,
        };
        let mut out = Vec::with_capacity(times.len());
        for &t in times {
            if !(t.is_finite() && t >= 0.0) {
                return Err(AnalysisError::InvalidArgument(format!(
                    "time {t} s: times must be finite and not negative"
                )));
            }
            let y = match input {
                Excitation::Impulse => self.impulse_at(t),
                Excitation::Step => self.step_at(t).ok_or_else(|| {
                    undefined("a pole at s = 0: the step response has no closed form here")
                })?,
                Excitation::Pulse(width) => {
                    if !(width > 0.0 && width.is_finite()) {
                        return Err(AnalysisError::InvalidArgument(format!(
                            "pulse length {width} s must be finite and greater than zero"
                        )));
                    }
                    let a = self
                        .step_at(t)
                        .ok_or_else(|| undefined("a pole at s = 0"))?;
                    if t >= width {
                        a - self
                            .step_at(t - width)
                            .ok_or_else(|| undefined("a pole at s = 0"))?
                    } else {
                        a
                    }
                }
            };
            if !y.is_finite() {
                return Err(undefined("an unstable mode grows beyond floating-point range in this time span; shorten it"));
            }
            out.push(y);
        }
        Ok(out)
    }
}

/// One point of a frequency response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrequencyPoint {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// |H(iω)|.
    pub magnitude: f64,
    /// 20 log10 |H(iω)| (dB).
    pub magnitude_db: f64,
    /// arg H(iω) (degrees), unwrapped continuously from the lowest frequency.
    pub phase_deg: f64,
}

/// `H(i 2π f)` at each frequency (Hz, > 0), the phase unwrapped along the list.
pub fn frequency_response(
    h: &TransferFunction,
    frequencies_hz: &[f64],
) -> Result<Vec<FrequencyPoint>, AnalysisError> {
    let mut out = Vec::with_capacity(frequencies_hz.len());
    let mut prev_phase: Option<f64> = None;
    for &f in frequencies_hz {
        if !(f.is_finite() && f > 0.0) {
            return Err(AnalysisError::InvalidArgument(format!(
                "frequency {} Hz must be finite and greater than zero",
                crate::calspan::compact(f)
            )));
        }
        let s = Complex64::new(0.0, std::f64::consts::TAU * f);
        let d = h.denominator.eval_complex(s);
        if d.norm() == 0.0 {
            return Err(AnalysisError::Undefined {
                what: "the frequency response",
                speed: h.speed,
                why: "a pole on the imaginary axis at this frequency",
            });
        }
        let v = h.numerator.eval_complex(s) / d;
        let mag = v.norm();
        let mut phase = v.arg().to_degrees();
        if let Some(p) = prev_phase {
            while phase - p > 180.0 {
                phase -= 360.0;
            }
            while phase - p < -180.0 {
                phase += 360.0;
            }
        }
        prev_phase = Some(phase);
        if !mag.is_finite() {
            return Err(AnalysisError::Undefined {
                what: "the frequency response",
                speed: h.speed,
                why: "not finite",
            });
        }
        out.push(FrequencyPoint {
            frequency_hz: f,
            magnitude: mag,
            magnitude_db: if mag > 0.0 {
                20.0 * mag.log10()
            } else {
                -400.0
            },
            phase_deg: phase,
        });
    }
    Ok(out)
}

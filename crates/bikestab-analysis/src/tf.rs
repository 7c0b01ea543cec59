//! `tf`: a transfer function — coefficients, poles, zeros, steady-state gain — and the
//! report's Table 1 numerator beside it.

use crate::error::{Error, Result};
use crate::export::{Format, Output};
use crate::fmt::{opt, push_num, sig, table};
use crate::options::Speed;
use crate::roots::{heading, Target};
use bikestab_model::model::ModelId;
use bikestab_model::transfer::{table1_numerator, transfer_function, Input, Output as Motion};
use num_complex::Complex64;
use serde::Serialize;

/// A complex number in JSON.
#[derive(Clone, Copy, Debug, Serialize, schemars::JsonSchema)]
pub struct ComplexValue {
    /// Real part (1/s).
    pub re: f64,
    /// Imaginary part (1/s).
    pub im: f64,
}

fn complex_list(z: &[Complex64]) -> Vec<ComplexValue> {
    z.iter()
        .map(|c| ComplexValue { re: c.re, im: c.im })
        .collect()
}

/// `tf`: the request.
#[derive(Clone, Debug)]
pub struct TfRequest {
    /// Bicycle, model, unit.
    pub target: Target,
    /// The speed.
    pub speed: Speed,
    /// The input.
    pub input: Input,
    /// The output.
    pub output: Motion,
}

/// `tf`: the result.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct TfResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// The model.
    pub model: String,
    /// The speed (m/s).
    pub speed_m_per_s: f64,
    /// `torque` or `lean`.
    pub input: String,
    /// `steer`, `roll`, `yaw` or `sideslip`.
    pub output: String,
    /// SI unit of the gain.
    pub gain_unit: String,
    /// How the coefficients are ordered and scaled.
    pub coefficient_order: String,
    /// Numerator coefficients.
    pub numerator: Vec<f64>,
    /// Denominator coefficients.
    pub denominator: Vec<f64>,
    /// Poles (1/s).
    pub poles: Vec<ComplexValue>,
    /// Zeros (1/s).
    pub zeros: Vec<ComplexValue>,
    /// Steady-state gain (the s → 0 limit), when finite.
    pub dc_gain: Option<f64>,
    /// The report's Table 1 numerator (δ/T of the Calspan models).
    pub table1_numerator: Option<Vec<f64>>,
    /// Δ_T, the reduced denominator, on the same scaling.
    pub table1_denominator_reduced: Option<Vec<f64>>,
    /// Zeros of the Table 1 numerator.
    pub table1_zeros: Option<Vec<ComplexValue>>,
    /// What building the model converted or assumed.
    pub notes: Vec<String>,
    #[serde(skip)]
    heading: String,
    #[serde(skip)]
    model_id: Option<ModelId>,
}

fn descending_monic(num: &[f64], den: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let lead = den.last().copied().unwrap_or(1.0);
    let n: Vec<f64> = num.iter().rev().map(|c| c / lead).collect();
    let d: Vec<f64> = den.iter().rev().map(|c| c / lead).collect();
    (n, d)
}

fn finite(what: &str, v: f64, xs: impl IntoIterator<Item = f64>) -> Result<()> {
    if xs.into_iter().all(f64::is_finite) {
        Ok(())
    } else {
        Err(Error::Unsupported(format!(
            "the transfer function's {what} at {} m/s is not finite: the bicycle's parameters are outside what the model's arithmetic can represent",
            bikestab_model::calspan::compact(v)
        )))
    }
}

/// `tf`: one transfer function.
pub fn tf(req: &TfRequest) -> Result<TfResult> {
    let (subject, built, unit) = req.target.load()?;
    let model = &built.model;
    let v = req.speed.si;
    let (input, output) = (req.input, req.output);
    let h = transfer_function(model, v, input, output)?;
    let (num, den) = descending_monic(h.numerator.trimmed(), h.denominator.trimmed());
    finite("numerator", v, num.iter().copied())?;
    finite("denominator", v, den.iter().copied())?;
    finite(
        "poles",
        v,
        h.poles.as_slice().iter().flat_map(|z| [z.re, z.im]),
    )?;
    finite(
        "zeros",
        v,
        h.zeros.as_slice().iter().flat_map(|z| [z.re, z.im]),
    )?;
    let table1 = model
        .calspan_bicycle()
        .filter(|_| input == Input::SteerTorque && output == Motion::Steer)
        .map(|bike| {
            let n1 = table1_numerator(bike, v);
            let d1 = bikestab_model::calspan::reduced_coefficients(bike, v).poly();
            let zeros = bikestab_model::roots::solve(&n1).ok();
            (descending_monic(n1.trimmed(), d1.trimmed()), zeros)
        });
    let what = format!("{} / {} at {}", output.key(), input.key(), unit.fmt(v));
    Ok(TfResult {
        bicycle: subject.name().to_string(),
        model: model.id().name().to_string(),
        speed_m_per_s: v,
        input: input.key().to_string(),
        output: output.key().to_string(),
        gain_unit: format!("{}/{}", output.unit(), input.unit()),
        coefficient_order: "descending powers of s; numerator and denominator divided by the denominator's leading coefficient".into(),
        numerator: num,
        denominator: den,
        poles: complex_list(h.poles.as_slice()),
        zeros: complex_list(h.zeros.as_slice()),
        dc_gain: h.dc_gain().filter(|g| g.is_finite()),
        table1_numerator: table1.as_ref().map(|((n, _), _)| n.clone()),
        table1_denominator_reduced: table1.as_ref().map(|((_, d), _)| d.clone()),
        table1_zeros: table1.as_ref().and_then(|(_, z)| z.as_ref().map(|z| complex_list(z.as_slice()))),
        notes: built.notes.clone(),
        heading: heading(&subject, model.id(), &what),
        model_id: Some(model.id()),
    })
}

fn poly_text(c: &[f64]) -> String {
    let n = c.len();
    c.iter()
        .enumerate()
        .map(|(k, v)| {
            let p = n - 1 - k;
            match p {
                0 => sig(*v, 6),
                1 => format!("{} s", sig(*v, 6)),
                _ => format!("{} s^{p}", sig(*v, 6)),
            }
        })
        .collect::<Vec<_>>()
        .join(" + ")
        .replace("+ -", "- ")
}

fn roots_text(z: &[ComplexValue]) -> String {
    if z.is_empty() {
        return "none".into();
    }
    z.iter()
        .map(|c| {
            if c.im == 0.0 {
                sig(c.re, 5)
            } else {
                format!(
                    "{} {} {}i",
                    sig(c.re, 5),
                    if c.im < 0.0 { "-" } else { "+" },
                    sig(c.im.abs(), 5)
                )
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl Output for TfResult {
    const COMMAND: &'static str = "tf";
    const FORMATS: &'static [Format] = &[Format::Table, Format::Json, Format::Csv];
    fn table(&self) -> String {
        let id = self.model_id.unwrap_or(ModelId::CalspanFull);
        let mut t = table(vec!["".into(), "".into()]);
        t.add_row(vec!["numerator".into(), poly_text(&self.numerator)]);
        t.add_row(vec!["denominator".into(), poly_text(&self.denominator)]);
        t.add_row(vec!["poles (1/s)".into(), roots_text(&self.poles)]);
        t.add_row(vec!["zeros (1/s)".into(), roots_text(&self.zeros)]);
        t.add_row(vec![
            format!("steady-state gain ({})", self.gain_unit),
            opt(self.dc_gain, |g| sig(g, 6)),
        ]);
        if id == ModelId::CalspanFull {
            if let (Some(n1), Some(d1)) = (&self.table1_numerator, &self.table1_denominator_reduced)
            {
                t.add_row(vec!["Table 1 numerator (over Δ_T)".into(), poly_text(n1)]);
                t.add_row(vec!["Δ_T (reduced, monic)".into(), poly_text(d1)]);
                t.add_row(vec![
                    "Table 1 zeros (1/s)".into(),
                    self.table1_zeros
                        .as_ref()
                        .map(|z| roots_text(z))
                        .unwrap_or_else(|| "—".into()),
                ]);
            }
        }
        let note = match id {
            ModelId::CalspanFull => "Cramer's rule on the 4x4 equations of motion; coefficients divided by the denominator's leading one.",
            ModelId::CalspanReduced => "The report's Table 1 numerator over the reduced Δ_T (its D_δ read with M h g, the dimensionally consistent reading); coefficients divided by Δ_T's leading one.",
            ModelId::Whipple => "Cramer's rule on M s² + v C1 s + g K0 + v² K2 (Meijaard et al. 2007); the yaw rate from ψ̇ = (v δ + c δ̇) cos λ / w. Coefficients divided by the denominator's leading one.",
        };
        let mut blank = String::new();
        if self.dc_gain.is_none() {
            blank += "The steady-state gain is blank (—): the denominator's constant coefficient is zero at this speed (a root at s = 0).\n";
        }
        format!(
            "{}\n{t}\n{note}\n{blank}{}",
            self.heading,
            crate::fmt::notes_text(&self.notes)
        )
    }
    fn csv(&self) -> String {
        let mut out = String::from("part,power_of_s,coefficient\n");
        for (name, c) in [
            ("numerator", &self.numerator),
            ("denominator", &self.denominator),
        ] {
            for (k, x) in c.iter().enumerate() {
                out += &format!("{name},{},", c.len() - 1 - k);
                push_num(&mut out, *x);
                out.push('\n');
            }
        }
        out
    }
}

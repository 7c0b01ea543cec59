//! `simulate`: the exact time response to a steer-torque or rider-lean input (partial
//! fractions of the transfer functions; no time stepping).

use crate::error::{Error, Result};
use crate::export::{Format, Output};
use crate::fmt::push_num;
use crate::options::Speed;
use crate::roots::Target;
use crate::subject::Built;
use bikestab_model::model::ModelId;
use bikestab_model::response::{Excitation, ModalResponse};
use bikestab_model::transfer::{transfer_function, Input, Output as Motion};
use serde::Serialize;

/// The input history.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum ExcitationKind {
    /// A step.
    Step,
    /// A pulse of `pulse_length`.
    Pulse,
    /// An impulse of unit area per second of amplitude.
    Impulse,
}

/// What to apply and for how long (SI).
#[derive(Clone, Debug)]
pub struct ResponseOptions {
    /// Steer torque or rider lean.
    pub input: Input,
    /// The input history.
    pub excitation: ExcitationKind,
    /// Input size (N·m or rad) and how the user wrote it; default 1 N·m or 1 deg.
    pub amplitude: Option<(f64, String)>,
    /// Length of a pulse (s).
    pub pulse_length: f64,
    /// Time span (s).
    pub duration: f64,
    /// Number of time points.
    pub samples: usize,
}

impl Default for ResponseOptions {
    fn default() -> Self {
        ResponseOptions {
            input: Input::SteerTorque,
            excitation: ExcitationKind::Step,
            amplitude: None,
            pulse_length: 0.5,
            duration: 10.0,
            samples: 1001,
        }
    }
}

/// Most time points of one response.
pub const MAX_SAMPLES: usize = 1_000_000;

/// One output of a response, SI.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct ResponseSeries {
    /// Which output (`steer`, `roll`, `yaw`, `sideslip`).
    pub output: String,
    /// SI unit (`rad`, `rad/s`).
    pub unit: String,
    /// The values at `time_s`.
    pub values: Vec<f64>,
    /// The steady state of a step response, when the bicycle is stable.
    pub steady_state: Option<f64>,
    #[serde(skip)]
    pub(crate) motion: Option<Motion>,
}

/// `simulate`: the result.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SimulateResult {
    /// The bicycle's name.
    pub bicycle: String,
    /// The model.
    pub model: String,
    /// The speed (m/s).
    pub speed_m_per_s: f64,
    /// What was applied.
    pub input: String,
    /// The times (s).
    pub time_s: Vec<f64>,
    /// One series per output the model has.
    pub outputs: Vec<ResponseSeries>,
    /// How it was computed, and what it could not give.
    pub notes: Vec<String>,
}

/// `simulate`: the request.
#[derive(Clone, Debug)]
pub struct SimulateRequest {
    /// Bicycle, model, unit.
    pub target: Target,
    /// The speed.
    pub speed: Speed,
    /// The input.
    pub response: ResponseOptions,
}

/// A computed response: times (s), one series per output, what was applied, notes.
pub type ResponseParts = (Vec<f64>, Vec<ResponseSeries>, String, Vec<String>);

/// The response of a built model at speed `v`.
pub fn response_of(built: &Built, v: f64, opts: &ResponseOptions) -> Result<ResponseParts> {
    let input = opts.input;
    if !(opts.duration > 0.0 && opts.duration <= 1e4) {
        return Err(Error::option_number(
            "--duration",
            format!("{} s", opts.duration),
            "must be greater than zero and at most 10000 s",
        ));
    }
    if !(2..=MAX_SAMPLES).contains(&opts.samples) {
        return Err(Error::option_number(
            "--samples",
            opts.samples,
            format!("must be from 2 to {MAX_SAMPLES}"),
        ));
    }
    let (amplitude, amp_text) = match (input, &opts.amplitude) {
        (_, Some((a, t))) => (*a, t.clone()),
        (Input::SteerTorque, None) => (1.0, "1 N*m".to_string()),
        (Input::RiderLean, None) => (1f64.to_radians(), "1 deg".to_string()),
    };
    let excitation = match opts.excitation {
        ExcitationKind::Step => Excitation::Step,
        ExcitationKind::Impulse => Excitation::Impulse,
        ExcitationKind::Pulse => {
            let w = opts.pulse_length;
            if !(w > 0.0 && w.is_finite()) {
                return Err(Error::option_number(
                    "--pulse-length",
                    format!("{w} s"),
                    "must be greater than zero",
                ));
            }
            Excitation::Pulse(w)
        }
    };
    let times: Vec<f64> = (0..opts.samples)
        .map(|k| opts.duration * k as f64 / (opts.samples - 1) as f64)
        .collect();
    let candidates: &[Motion] = match built.model.id() {
        ModelId::CalspanReduced => &[Motion::Steer],
        ModelId::CalspanFull => &[
            Motion::Steer,
            Motion::Roll,
            Motion::YawRate,
            Motion::Sideslip,
        ],
        ModelId::Whipple => &[Motion::Steer, Motion::Roll, Motion::YawRate],
    };
    let mut outputs = Vec::new();
    for &o in candidates {
        let h = transfer_function(&built.model, v, input, o)?;
        let r = ModalResponse::new(&h)?;
        let y = r.evaluate(excitation, &times)?;
        let values: Vec<f64> = y.iter().map(|x| x * amplitude).collect();
        if let Some(k) = values.iter().position(|x| !x.is_finite()) {
            return Err(Error::Unsupported(format!(
                "the {} response at {} m/s is not finite at t = {} s (an input of {amp_text} drives it beyond the floating-point range); use a smaller --amplitude or --duration",
                o.key(),
                bikestab_model::calspan::compact(v),
                bikestab_model::calspan::compact(times[k])
            )));
        }
        let steady = if excitation == Excitation::Step {
            r.steady_state().map(|s| s * amplitude)
        } else {
            None
        };
        outputs.push(ResponseSeries {
            output: o.key().to_string(),
            unit: o.unit().to_string(),
            values,
            steady_state: steady.filter(|s| s.is_finite()),
            motion: Some(o),
        });
    }
    let mut notes = vec![
        "Computed exactly by partial fractions of the transfer functions (no time stepping)."
            .to_string(),
    ];
    if built.model.id() == ModelId::CalspanReduced {
        notes.push("The reduced expression gives only the steer angle (Table 1); use --model calspan-full for all four outputs.".into());
    }
    if excitation == Excitation::Step && outputs.iter().all(|o| o.steady_state.is_none()) {
        notes.push("Not stable at this speed: no steady state; the response grows.".into());
    }
    let what = match excitation {
        Excitation::Step => "step",
        Excitation::Impulse => "impulse",
        Excitation::Pulse(_) => "pulse",
    };
    let input_text = format!(
        "{what} of {amp_text} {}",
        if input == Input::SteerTorque {
            "steer torque"
        } else {
            "rider lean"
        }
    );
    Ok((times, outputs, input_text, notes))
}

/// `simulate`: a time response.
pub fn simulate(req: &SimulateRequest) -> Result<SimulateResult> {
    let (subject, built, _) = req.target.load()?;
    let v = req.speed.si;
    let (time_s, outputs, input, notes) = response_of(&built, v, &req.response)?;
    Ok(SimulateResult {
        bicycle: subject.name().to_string(),
        model: built.model.id().name().to_string(),
        speed_m_per_s: v,
        input,
        time_s,
        outputs,
        notes,
    })
}

fn column(s: &ResponseSeries) -> String {
    format!(
        "{}_{}",
        if s.output == "yaw" {
            "yaw_rate"
        } else {
            &s.output
        },
        if s.unit == "rad/s" {
            "rad_per_s"
        } else {
            "rad"
        }
    )
}

impl Output for SimulateResult {
    const COMMAND: &'static str = "simulate";
    const FORMATS: &'static [Format] = &[Format::Csv, Format::Json];
    fn table(&self) -> String {
        self.csv()
    }
    fn csv(&self) -> String {
        let mut out = String::from("time_s");
        for s in &self.outputs {
            out.push(',');
            out += &column(s);
        }
        out.push('\n');
        for (k, t) in self.time_s.iter().enumerate() {
            push_num(&mut out, *t);
            for s in &self.outputs {
                out.push(',');
                push_num(&mut out, s.values[k]);
            }
            out.push('\n');
        }
        out
    }
}

//! A loaded bicycle and the models it can be analysed with.

use crate::args::ModelArg;
use crate::display::{self, SpeedUnit};
use anyhow::{Context, Result};
use bikestab_input::{load_any, AnyBicycle, UnitSystem};
use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::model::{Model, ModelId};
use bikestab_model::whipple::to_calspan;

/// A bicycle as the user gave it.
pub struct Subject {
    pub spec: String,
    pub any: AnyBicycle,
}

/// A model built for a subject, with what building it assumed or lost.
pub struct Built {
    pub model: Model,
    pub notes: Vec<String>,
}

pub fn model_id(m: ModelArg) -> ModelId {
    match m {
        ModelArg::CalspanReduced => ModelId::CalspanReduced,
        ModelArg::CalspanFull => ModelId::CalspanFull,
        ModelArg::Whipple => ModelId::Whipple,
    }
}

impl Subject {
    pub fn load(spec: &str) -> Result<Subject> {
        Ok(Subject {
            spec: spec.to_string(),
            any: load_any(spec)?,
        })
    }

    pub fn name(&self) -> &str {
        self.any.name()
    }

    /// The model used when none is asked for.
    pub fn default_model(&self) -> ModelId {
        match self.any {
            AnyBicycle::Calspan(_) => ModelId::CalspanReduced,
            AnyBicycle::Benchmark(_) => ModelId::Whipple,
        }
    }

    pub fn model_or_default(&self, m: Option<ModelArg>) -> ModelId {
        m.map(model_id).unwrap_or_else(|| self.default_model())
    }

    /// Default speed unit of tables: the Calspan file's system, m/s for benchmark bicycles.
    pub fn speed_unit(&self, arg: Option<crate::args::SpeedUnitArg>) -> SpeedUnit {
        match (&self.any, arg) {
            (_, Some(_)) => SpeedUnit::choose(arg, UnitSystem::Metric),
            (AnyBicycle::Calspan(b), None) => SpeedUnit::choose(None, b.units),
            (AnyBicycle::Benchmark(_), None) => display::MS,
        }
    }

    /// The Calspan parameters: as given, or converted from the benchmark ones.
    pub fn calspan(&self) -> Result<(CalspanBicycle, Vec<String>)> {
        match &self.any {
            AnyBicycle::Calspan(b) => Ok((b.bike, Vec::new())),
            AnyBicycle::Benchmark(b) => {
                let (f, r) = match b.cornering_stiffness {
                    Some((f, r)) => (Some(f), Some(r)),
                    None => (None, None),
                };
                let c = to_calspan(&b.bike, f, r);
                let mut notes = vec!["converted from the benchmark parameterisation (`bikestab convert --to calspan` shows the file)".to_string()];
                notes.extend(c.losses.iter().map(|l| l.to_string()));
                Ok((c.bike, notes))
            }
        }
    }

    /// The model `id` for this bicycle.
    pub fn build(&self, id: ModelId) -> Result<Built> {
        let ctx = || format!("bicycle {}", self.any.origin());
        match (&self.any, id) {
            (AnyBicycle::Benchmark(b), ModelId::Whipple) => Ok(Built {
                model: Model::whipple(b.bike).with_context(ctx)?,
                notes: Vec::new(),
            }),
            (_, ModelId::Whipple) => Err(anyhow::anyhow!(
                "{}: the whipple model needs a bicycle in the benchmark parameterisation (Meijaard et al. 2007: rear frame, front frame and wheel masses and inertia tensors); a Calspan file does not hold them. Try the `benchmark` preset or a BicycleParameters file",
                self.any.origin()
            )),
            _ => {
                let (bike, notes) = self.calspan()?;
                Ok(Built {
                    model: Model::new(id, bike).with_context(ctx)?,
                    notes,
                })
            }
        }
    }
}

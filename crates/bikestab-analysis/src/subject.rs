//! A loaded bicycle and the models it can be analysed with.

use crate::error::{Context, Error, Result};
use crate::units::{Defaults, SpeedUnit};
use bikestab_input::{load_any, parse_any, AnyBicycle, UnitSystem};
use bikestab_model::calspan::CalspanBicycle;
use bikestab_model::model::{Model, ModelId};

/// A bicycle as the user gave it: `spec` is the path or preset name it was loaded from.
#[derive(Clone, Debug)]
pub struct Subject {
    /// The path, preset name or origin label the user gave.
    pub spec: String,
    /// The bicycle in its own parameterisation.
    pub any: AnyBicycle,
}

/// A model built for a subject, with what building it assumed or lost.
#[derive(Clone, Debug)]
pub struct Built {
    /// The model.
    pub model: Model,
    /// What building it converted, assumed or lost, one sentence each.
    pub notes: Vec<String>,
}

impl Subject {
    /// Loads a file of any supported format or a preset (`bikestab presets`).
    pub fn load(spec: &str) -> Result<Subject> {
        Ok(Subject {
            spec: spec.to_string(),
            any: load_any(spec)?,
        })
    }

    /// Parses a bicycle from text; `origin` names it in messages and decides the format by
    /// its extension (`.txt`, `.yml`, anything else TOML).
    pub fn from_text(text: &str, origin: &str) -> Result<Subject> {
        Ok(Subject {
            spec: origin.to_string(),
            any: parse_any(text, origin)?,
        })
    }

    /// The bicycle's name.
    pub fn name(&self) -> &str {
        self.any.name()
    }

    /// A short label for columns and legends: the preset name, or the file's stem.
    pub fn label(&self) -> String {
        let p = std::path::Path::new(&self.spec);
        if p.exists() {
            p.file_stem()
                .map(|x| x.to_string_lossy().into_owned())
                .unwrap_or_else(|| self.name().to_string())
        } else {
            self.spec.clone()
        }
    }

    /// The model used when none is asked for: calspan-reduced for Calspan bicycles (as the
    /// report's tables), whipple for benchmark bicycles.
    pub fn default_model(&self) -> ModelId {
        match self.any {
            AnyBicycle::Calspan(_) => ModelId::CalspanReduced,
            AnyBicycle::Benchmark(_) => ModelId::Whipple,
        }
    }

    /// `m`, or the default model.
    pub fn model_or_default(&self, m: Option<ModelId>) -> ModelId {
        m.unwrap_or_else(|| self.default_model())
    }

    /// The unit system of the bicycle's file (metric for benchmark bicycles).
    pub fn system(&self) -> UnitSystem {
        match &self.any {
            AnyBicycle::Calspan(b) => b.units,
            AnyBicycle::Benchmark(_) => UnitSystem::Metric,
        }
    }

    /// Default speed unit: the Calspan file's system (mph or km/h), m/s for benchmark
    /// bicycles.
    pub fn default_speed_unit(&self) -> SpeedUnit {
        match &self.any {
            AnyBicycle::Calspan(b) => SpeedUnit::of_system(b.units),
            AnyBicycle::Benchmark(_) => SpeedUnit::MS,
        }
    }

    /// `unit`, or the bicycle's default.
    pub fn speed_unit(&self, unit: Option<SpeedUnit>) -> SpeedUnit {
        unit.unwrap_or_else(|| self.default_speed_unit())
    }

    /// The round default speeds of this bicycle's own unit (12/20 mph for imperial files).
    pub fn defaults(&self) -> Defaults {
        Defaults::of(self.default_speed_unit())
    }

    /// The Calspan parameters: as given, or converted from the benchmark ones (with the
    /// conversion's notes).
    pub fn calspan(&self) -> Result<(CalspanBicycle, Vec<String>)> {
        match &self.any {
            AnyBicycle::Calspan(b) => Ok((b.bike, Vec::new())),
            AnyBicycle::Benchmark(b) => {
                let c = b.to_calspan();
                let mut notes = b.remark_lines();
                notes.push("converted from the benchmark parameterisation (`bikestab convert --to calspan` shows the file)".to_string());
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
                model: Model::whipple(b.bike).context_with(ctx)?,
                // What the file's form estimated, computed or ignored (geometry, JBike6 and
                // BicycleParameters files), one note each.
                notes: b.remark_lines(),
            }),
            (_, ModelId::Whipple) => Err(Error::Unsupported(format!(
                "{}: the whipple model needs a bicycle in the benchmark parameterisation (Meijaard et al. 2007: rear frame, front frame and wheel masses and inertia tensors); a Calspan file does not hold them. Try the `benchmark` preset or a BicycleParameters file",
                self.any.origin()
            ))),
            _ => {
                let (bike, notes) = self.calspan()?;
                Ok(Built {
                    model: Model::new(id, bike).context_with(ctx)?,
                    notes,
                })
            }
        }
    }

    /// Loads and builds in one step: the subject and its model (`model` or the default).
    pub fn load_built(spec: &str, model: Option<ModelId>) -> Result<(Subject, Built)> {
        let s = Subject::load(spec)?;
        let b = s.build(s.model_or_default(model))?;
        Ok((s, b))
    }
}

//! The models a bicycle can be analysed with, behind one interface.

use crate::calspan::{self, CalspanBicycle, CalspanForm};
use crate::poly::Poly;

/// Identifies a model in every output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelId {
    /// The report's reduced sixth-order characteristic expression (section 2.2).
    CalspanReduced,
    /// The exact determinant of the report's 4×4 equations of motion (section 2.1).
    CalspanFull,
}

impl ModelId {
    /// Every model, in the order the tool lists them.
    pub const ALL: [ModelId; 2] = [ModelId::CalspanReduced, ModelId::CalspanFull];

    /// The model's name on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            ModelId::CalspanReduced => "calspan-reduced",
            ModelId::CalspanFull => "calspan-full",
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
        }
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
    /// Which model.
    pub id: ModelId,
    /// The bicycle, in the Calspan parameterisation.
    pub bike: CalspanBicycle,
}

/// Why an analysis could not be done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The linear models divide by the forward speed: V must be positive and finite.
    #[error("speed {value} m/s is not allowed: the models are singular at zero speed; give a finite speed greater than zero")]
    InvalidSpeed {
        /// The speed given (m/s).
        value: f64,
    },
    /// A bicycle parameter is out of range.
    #[error(transparent)]
    Parameter(#[from] calspan::ParameterError),
    /// The roots could not be found to the required accuracy.
    #[error("at {speed} m/s: {source}")]
    Roots {
        /// Speed of the failed solve (m/s).
        speed: f64,
        /// What the solver reported.
        source: crate::roots::RootError,
    },
    /// A quantity is undefined for this bicycle (for example a steady-state gain exactly
    /// at the inversion speed, where it is infinite).
    #[error("{what} is undefined at {speed} m/s: {why}")]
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
}

impl Model {
    /// A validated model.
    pub fn new(id: ModelId, bike: CalspanBicycle) -> Result<Model, AnalysisError> {
        bike.validate()?;
        Ok(Model { id, bike })
    }

    /// Degree of the characteristic polynomial (number of roots).
    pub fn order(&self) -> usize {
        6
    }

    /// The characteristic polynomial at speed `v` (m/s).
    pub fn characteristic(&self, v: f64) -> Result<Poly, AnalysisError> {
        check_speed(v)?;
        let p = match self.id {
            ModelId::CalspanReduced => calspan::characteristic(&self.bike, CalspanForm::Reduced, v),
            ModelId::CalspanFull => calspan::characteristic(&self.bike, CalspanForm::Full, v),
        };
        Ok(p)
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

/// Rejects speeds at which the models are undefined.
pub fn check_speed(v: f64) -> Result<(), AnalysisError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::InvalidSpeed { value: v })
    }
}

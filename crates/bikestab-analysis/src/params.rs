//! The parameters of a bicycle by name, to vary them (sensitivities, design search,
//! uncertainty): the Calspan parameters through the model's `CalspanParameter`, the 26
//! benchmark parameters by their names in Meijaard et al. (2007).

use crate::error::{Error, Result};
use bikestab_input::units::Kind;
use bikestab_model::calspan::{CalspanBicycle, CalspanParameter};
use bikestab_model::whipple::WhippleBicycle;

/// The independent Calspan parameters (the aggregates `head_angle`, `spin_inertia` and
/// `cornering_stiffness_scale` are left out: they move other parameters).
pub fn calspan_parameters() -> Vec<CalspanParameter> {
    use CalspanParameter::*;
    CalspanParameter::ALL
        .into_iter()
        .filter(|p| !matches!(p, HeadAngle | SpinInertia | CorneringStiffnessScale))
        .collect()
}

/// The kind of quantity of a Calspan parameter (which units it is written in).
pub fn calspan_kind(p: CalspanParameter) -> Kind {
    use bikestab_model::calspan::ParameterDimension as D;
    match p.dimension() {
        D::Length => Kind::Length,
        D::Angle => Kind::Angle,
        D::Mass => Kind::Mass,
        D::CorneringStiffness => Kind::CorneringStiffness,
        D::Inertia => Kind::Inertia,
        D::Damping => Kind::Damping,
        D::Ratio => Kind::Ratio,
    }
}

/// The SI unit of a Calspan parameter.
pub fn calspan_unit(p: CalspanParameter) -> &'static str {
    calspan_kind(p).si_unit()
}

/// The benchmark bicycle with parameter `name` set to `v` (SI).
pub fn set_benchmark(b: &WhippleBicycle, name: &str, v: f64) -> Result<WhippleBicycle> {
    let mut x = *b;
    let slot: &mut f64 = match name {
        "w" => &mut x.w,
        "c" => &mut x.c,
        "lam" => &mut x.lambda,
        "g" => &mut x.g,
        "rR" => &mut x.r_r,
        "mR" => &mut x.m_r,
        "IRxx" => &mut x.i_rxx,
        "IRyy" => &mut x.i_ryy,
        "xB" => &mut x.x_b,
        "zB" => &mut x.z_b,
        "mB" => &mut x.m_b,
        "IBxx" => &mut x.i_bxx,
        "IByy" => &mut x.i_byy,
        "IBzz" => &mut x.i_bzz,
        "IBxz" => &mut x.i_bxz,
        "xH" => &mut x.x_h,
        "zH" => &mut x.z_h,
        "mH" => &mut x.m_h,
        "IHxx" => &mut x.i_hxx,
        "IHyy" => &mut x.i_hyy,
        "IHzz" => &mut x.i_hzz,
        "IHxz" => &mut x.i_hxz,
        "rF" => &mut x.r_f,
        "mF" => &mut x.m_f,
        "IFxx" => &mut x.i_fxx,
        "IFyy" => &mut x.i_fyy,
        _ => {
            return Err(Error::Unsupported(format!(
                "unknown benchmark parameter `{name}`"
            )))
        }
    };
    *slot = v;
    Ok(x)
}

/// The Calspan bicycle with `p` set to `v` (SI).
pub fn set_calspan(b: &CalspanBicycle, p: CalspanParameter, v: f64) -> CalspanBicycle {
    p.set(b, v)
}

/// A design whose parameters can be varied: the parameters of the model it is analysed in.
#[derive(Clone, Debug)]
pub enum Design {
    /// A Calspan bicycle in a Calspan model.
    Calspan(CalspanBicycle, bikestab_model::model::ModelId),
    /// A benchmark bicycle in the Whipple model.
    Benchmark(WhippleBicycle),
}

/// One parameter of a design: its name (the file key), SI value and unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// The key (`trail`, `IBxx`).
    pub name: String,
    /// SI value.
    pub value: f64,
    /// SI unit.
    pub unit: &'static str,
    /// Its kind of quantity (the units it may be written in).
    pub kind: Kind,
}

impl Design {
    /// The design of a built model.
    pub fn of(model: &bikestab_model::model::Model) -> Result<Design> {
        match (model.calspan_bicycle(), model.whipple_bicycle()) {
            (Some(b), _) => Ok(Design::Calspan(*b, model.id())),
            (None, Some((b, _))) => Ok(Design::Benchmark(*b)),
            _ => Err(Error::Unsupported("a model without parameters".into())),
        }
    }
    /// Every independent parameter.
    pub fn parameters(&self) -> Vec<Parameter> {
        match self {
            Design::Calspan(b, _) => calspan_parameters()
                .into_iter()
                .map(|p| Parameter {
                    name: p.name().to_string(),
                    value: p.get(b),
                    unit: calspan_unit(p),
                    kind: calspan_kind(p),
                })
                .collect(),
            Design::Benchmark(b) => {
                let kinds = bikestab_input::benchmark::BENCHMARK_KEYS;
                b.named()
                    .iter()
                    .zip(kinds.iter())
                    .filter(|((n, _), _)| *n != "g")
                    .map(|((n, v), (_, k, _))| Parameter {
                        name: n.to_string(),
                        value: *v,
                        unit: k.si_unit(),
                        kind: *k,
                    })
                    .collect()
            }
        }
    }
    /// A value of parameter `key` given as text for option `flag`: a bare number is SI,
    /// anything else a quantity of the parameter's kind (`"2 mm"`, `"0.1 in"`).
    pub fn parse_value(&self, flag: &str, key: &str, text: &str) -> Result<f64> {
        let params = self.parameters();
        let p = params.iter().find(|p| p.name == key).ok_or_else(|| {
            Error::option(
                flag,
                key,
                format!(
                    "unknown parameter; use one of {}",
                    params
                        .iter()
                        .map(|p| p.name.clone())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        })?;
        match text.trim().parse::<f64>() {
            Ok(x) => Ok(x),
            Err(_) => crate::options::quantity(&format!("{flag} {key}"), text.trim(), p.kind),
        }
    }
    /// The value of `name`.
    pub fn get(&self, name: &str) -> Result<f64> {
        self.parameters()
            .into_iter()
            .find(|p| p.name == name)
            .map(|p| p.value)
            .ok_or_else(|| {
                Error::Unsupported(format!(
                    "unknown parameter `{name}` (the parameters are: {})",
                    self.parameters()
                        .iter()
                        .map(|p| p.name.clone())
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })
    }
    /// The design with `name` set to `v` (SI).
    pub fn with(&self, name: &str, v: f64) -> Result<Design> {
        match self {
            Design::Calspan(b, id) => {
                let p = CalspanParameter::from_name(name).ok_or_else(|| {
                    Error::Unsupported(format!("unknown Calspan parameter `{name}`"))
                })?;
                Ok(Design::Calspan(set_calspan(b, p, v), *id))
            }
            Design::Benchmark(b) => Ok(Design::Benchmark(set_benchmark(b, name, v)?)),
        }
    }
    /// The model of this design (validated).
    pub fn model(&self) -> Result<bikestab_model::model::Model> {
        Ok(match self {
            Design::Calspan(b, id) => bikestab_model::model::Model::new(*id, *b)?,
            Design::Benchmark(b) => bikestab_model::model::Model::whipple(*b)?,
        })
    }
}

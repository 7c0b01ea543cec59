//! Display units at the output edge: speed units, unit systems, and the round default
//! speeds of each system.

use bikestab_input::units::factor;
use bikestab_input::UnitSystem;
use serde::Serialize;

/// A speed unit of tables, labels and CSV columns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedUnit {
    /// Miles per hour.
    Mph,
    /// Kilometres per hour.
    #[serde(rename = "km/h")]
    KmH,
    /// Metres per second.
    #[serde(rename = "m/s")]
    MS,
    /// Feet per second.
    #[serde(rename = "ft/s")]
    FtS,
}

impl SpeedUnit {
    /// Every unit.
    pub const ALL: [SpeedUnit; 4] = [
        SpeedUnit::Mph,
        SpeedUnit::KmH,
        SpeedUnit::MS,
        SpeedUnit::FtS,
    ];

    /// Root-locus speed marks in this unit, round in it (10, 20, 30 mph; 15, 30, 45 km/h;
    /// 4, 8, 12 m/s; 15, 30, 45 ft/s): a metric reader of a benchmark bicycle gets
    /// 15 km/h, not 14.4 (4 m/s).
    pub fn default_marks(self) -> [f64; 3] {
        match self {
            SpeedUnit::Mph => [10.0, 20.0, 30.0],
            SpeedUnit::KmH => [15.0, 30.0, 45.0],
            SpeedUnit::MS => [4.0, 8.0, 12.0],
            SpeedUnit::FtS => [15.0, 30.0, 45.0],
        }
    }
    /// The default marks of [`SpeedUnit::default_marks`] in m/s and as text (`"15 km/h"`).
    pub fn default_marks_si(self) -> ([f64; 3], [String; 3]) {
        let m = self.default_marks();
        (
            m.map(|x| self.to_si(x)),
            m.map(|x| format!("{} {}", crate::fmt::trim(x), self.label())),
        )
    }
    /// The unit's symbol (`mph`, `km/h`, `m/s`, `ft/s`).
    pub fn label(self) -> &'static str {
        match self {
            SpeedUnit::Mph => "mph",
            SpeedUnit::KmH => "km/h",
            SpeedUnit::MS => "m/s",
            SpeedUnit::FtS => "ft/s",
        }
    }
    /// m/s per unit.
    pub fn factor(self) -> f64 {
        match self {
            SpeedUnit::Mph => factor::MPH,
            SpeedUnit::KmH => factor::KM_PER_H,
            SpeedUnit::MS => 1.0,
            SpeedUnit::FtS => factor::FOOT,
        }
    }
    /// CSV column suffix (`mph`, `km_per_h`, `m_per_s`, `ft_per_s`).
    pub fn key(self) -> &'static str {
        match self {
            SpeedUnit::Mph => "mph",
            SpeedUnit::KmH => "km_per_h",
            SpeedUnit::MS => "m_per_s",
            SpeedUnit::FtS => "ft_per_s",
        }
    }
    /// The unit of a symbol as a user writes it (`mph`, `km/h`, `kmh`, `m/s`, …).
    pub fn from_name(name: &str) -> Option<SpeedUnit> {
        match name {
            "mph" => Some(SpeedUnit::Mph),
            "km/h" | "kmh" => Some(SpeedUnit::KmH),
            "m/s" | "mps" => Some(SpeedUnit::MS),
            "ft/s" | "fps" => Some(SpeedUnit::FtS),
            _ => None,
        }
    }
    /// The default unit of a unit system.
    pub fn of_system(system: UnitSystem) -> SpeedUnit {
        match system {
            UnitSystem::Imperial => SpeedUnit::Mph,
            UnitSystem::Metric => SpeedUnit::KmH,
        }
    }
    /// `v` (m/s) in this unit.
    pub fn from_si(self, v: f64) -> f64 {
        v / self.factor()
    }
    /// `x` of this unit in m/s.
    pub fn to_si(self, x: f64) -> f64 {
        x * self.factor()
    }
    /// `"12.00 mph"` (significant digits for speeds below 0.01 of the unit).
    pub fn fmt(self, v: f64) -> String {
        let x = self.from_si(v);
        if x != 0.0 && x.abs() < 0.01 {
            format!("{} {}", crate::fmt::sig(x, 3), self.label())
        } else {
            format!("{x:.2} {}", self.label())
        }
    }
    /// The number only, to at most two decimals without trailing zeros ("12", "5.36").
    pub fn short(self, v: f64) -> String {
        let s = format!("{:.2}", self.from_si(v));
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
    /// The number only, to the given decimals.
    pub fn num(self, v: f64, decimals: usize) -> String {
        format!("{:.*}", decimals, self.from_si(v))
    }
}

/// Round default speeds in one speed unit: the report's 12 and 20 mph for imperial
/// bicycles, round numbers of km/h for metric ones and of m/s for benchmark bicycles.
/// Every value is in the unit of [`Defaults::unit`]; [`Defaults::si`] converts.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Defaults {
    /// The unit the numbers below are in.
    pub unit: SpeedUnit,
    /// Oscillatory mode evaluated here (the report: 12 mph).
    pub eval_speed: f64,
    /// Capsize time constant evaluated here (the report: 20 mph).
    pub capsize_speed: f64,
    /// Highest speed searched for crossings (100 mph).
    pub max_speed: f64,
    /// Sweep range of `sweep` (1 to 40 mph).
    pub sweep: (f64, f64),
    /// Speed range of plotted sweeps (0.5 to 40 mph).
    pub plot_sweep: (f64, f64),
    /// Root-locus speed marks (10, 20, 30 mph).
    pub marks: [f64; 3],
    /// Bode speeds (8, 12, 16 mph).
    pub bode: [f64; 3],
    /// Gains in the report (5, 10, 12 mph).
    pub gains: [f64; 3],
    /// Highest speed searched in maps (60 mph).
    pub map_max_speed: f64,
}

impl Defaults {
    /// The defaults of a speed unit.
    pub fn of(unit: SpeedUnit) -> Defaults {
        match unit {
            SpeedUnit::Mph | SpeedUnit::FtS => Defaults {
                unit: SpeedUnit::Mph,
                eval_speed: 12.0,
                capsize_speed: 20.0,
                max_speed: 100.0,
                sweep: (1.0, 40.0),
                plot_sweep: (0.5, 40.0),
                marks: [10.0, 20.0, 30.0],
                bode: [8.0, 12.0, 16.0],
                gains: [5.0, 10.0, 12.0],
                map_max_speed: 60.0,
            },
            SpeedUnit::KmH => Defaults {
                unit: SpeedUnit::KmH,
                eval_speed: 20.0,
                capsize_speed: 30.0,
                max_speed: 160.0,
                sweep: (2.0, 64.0),
                plot_sweep: (1.0, 64.0),
                marks: [15.0, 30.0, 45.0],
                bode: [12.0, 20.0, 25.0],
                gains: [8.0, 16.0, 20.0],
                map_max_speed: 100.0,
            },
            SpeedUnit::MS => Defaults {
                unit: SpeedUnit::MS,
                eval_speed: 5.0,
                capsize_speed: 9.0,
                max_speed: 45.0,
                sweep: (0.5, 18.0),
                plot_sweep: (0.2, 18.0),
                marks: [4.0, 8.0, 12.0],
                bode: [4.0, 5.0, 6.0],
                gains: [2.0, 4.0, 5.0],
                map_max_speed: 27.0,
            },
        }
    }
    /// `x` of the defaults' unit in m/s.
    pub fn si(&self, x: f64) -> f64 {
        self.unit.to_si(x)
    }
    /// `"12 mph"`.
    pub fn text(&self, x: f64) -> String {
        format!("{} {}", crate::fmt::trim(x), self.unit.label())
    }
}

/// The unit system of output files and tables (`--units`).
pub fn system_or(choice: Option<UnitSystem>, default: UnitSystem) -> UnitSystem {
    choice.unwrap_or(default)
}

/// A length in a unit system: `3.21 in` or `81.6 mm`.
pub fn length_text(m: f64, system: UnitSystem) -> String {
    match system {
        UnitSystem::Imperial => format!("{:.2} in", m / factor::INCH),
        UnitSystem::Metric => format!("{:.1} mm", m * 1e3),
    }
}

/// Why a bicycle fails a design rule, in the bicycle's own units.
pub fn violation_text(v: &bikestab_model::rules::Violation, system: UnitSystem) -> String {
    use bikestab_model::rules::{TrailKind, Violation};
    match v {
        Violation::HeadAngle { value, allowed } => format!(
            "head angle {:.2} deg is outside {:.0}-{:.0} deg",
            value.to_degrees(),
            allowed.0.to_degrees(),
            allowed.1.to_degrees()
        ),
        Violation::GroundTrail { value, allowed } => format!(
            "ground trail {} is outside {} to {} (0.15 R tan σ to 0.60 R tan σ)",
            length_text(*value, system),
            length_text(allowed.0, system),
            length_text(allowed.1, system)
        ),
        Violation::OutsidePolygon {
            head_angle,
            trail,
            kind,
            name,
        } => format!(
            "head angle {:.2} deg, {} trail {} is outside {name}",
            head_angle.to_degrees(),
            if *kind == TrailKind::Ground {
                "ground"
            } else {
                "mechanical"
            },
            length_text(*trail, system)
        ),
    }
}

/// Every reason of a rule check, in the bicycle's units, joined.
pub fn rule_reasons(c: &bikestab_model::rules::RuleCheck, system: UnitSystem) -> String {
    c.violations
        .iter()
        .map(|v| violation_text(v, system))
        .collect::<Vec<_>>()
        .join("; ")
}

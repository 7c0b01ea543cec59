//! Units and number formatting at the output edge.

use crate::args::{SpeedUnitArg, UnitsArg};
use bikestab_input::units::factor;
use bikestab_input::UnitSystem;

/// A speed unit for tables.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedUnit {
    pub label: &'static str,
    /// m/s per unit.
    pub factor: f64,
    /// CSV column suffix.
    pub key: &'static str,
}

pub const MPH: SpeedUnit = SpeedUnit {
    label: "mph",
    factor: factor::MPH,
    key: "mph",
};
pub const KMH: SpeedUnit = SpeedUnit {
    label: "km/h",
    factor: factor::KM_PER_H,
    key: "km_per_h",
};
pub const MS: SpeedUnit = SpeedUnit {
    label: "m/s",
    factor: 1.0,
    key: "m_per_s",
};
pub const FTS: SpeedUnit = SpeedUnit {
    label: "ft/s",
    factor: factor::FOOT,
    key: "ft_per_s",
};

impl SpeedUnit {
    /// The unit chosen on the command line, or the default of the unit system.
    pub fn choose(arg: Option<SpeedUnitArg>, system: UnitSystem) -> SpeedUnit {
        match arg {
            Some(SpeedUnitArg::Mph) => MPH,
            Some(SpeedUnitArg::KmH) => KMH,
            Some(SpeedUnitArg::MS) => MS,
            Some(SpeedUnitArg::FtS) => FTS,
            None => match system {
                UnitSystem::Imperial => MPH,
                UnitSystem::Metric => KMH,
            },
        }
    }
    /// `"12.00 mph"` (significant digits for speeds below 0.01 of the unit).
    pub fn fmt(&self, v: f64) -> String {
        let x = v / self.factor;
        if x != 0.0 && x.abs() < 0.01 {
            format!("{} {}", sig(x, 3), self.label)
        } else {
            format!("{x:.2} {}", self.label)
        }
    }
    /// The number only, to at most two decimals without trailing zeros ("12", "5.36").
    pub fn short(&self, v: f64) -> String {
        let s = format!("{:.2}", v / self.factor);
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
    /// The number only, to the given decimals.
    pub fn num(&self, v: f64, decimals: usize) -> String {
        format!("{:.*}", decimals, v / self.factor)
    }
}

pub fn units_system(arg: Option<UnitsArg>, default: UnitSystem) -> UnitSystem {
    match arg {
        Some(UnitsArg::Imperial) => UnitSystem::Imperial,
        Some(UnitsArg::Metric) => UnitSystem::Metric,
        None => default,
    }
}

/// Significant-digit formatting for tables: `sig(0.0123456, 4)` = `0.01235`.
pub fn sig(x: f64, digits: usize) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..=7).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// An optional number, or "—".
pub fn opt(x: Option<f64>, f: impl Fn(f64) -> String) -> String {
    x.map(f).unwrap_or_else(|| "—".into())
}

/// A JSON number, or null (never NaN).
pub fn jnum(x: Option<f64>) -> serde_json::Value {
    match x {
        Some(v) if v.is_finite() => serde_json::json!(v),
        _ => serde_json::Value::Null,
    }
}

/// A CSV field, quoted when it needs to be.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A comfy-table with the project's style.
pub fn table(header: Vec<String>) -> comfy_table::Table {
    let mut t = comfy_table::Table::new();
    t.load_style(comfy_table::presets::UTF8_FULL_CONDENSED)
        .set_content_arrangement(comfy_table::ContentArrangement::Disabled)
        .set_header(header);
    t
}

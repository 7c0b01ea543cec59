//! # bikestab-input
//!
//! The edge between users and the SI model: quantities with units ([`units`]), Calspan
//! bicycle files in TOML ([`bicycle`]), and the built-in presets ([`presets`]).
//! Converting units happens here and nowhere else.
#![warn(missing_docs)]

pub mod bicycle;
pub mod presets;
pub mod units;

pub use bicycle::{load_file, parse_bicycle, to_toml, InputError, LoadedBicycle, UnitSystem};
pub use presets::{load_bicycle, Preset, PRESETS};

//! # bikestab-model
//!
//! Linear bicycle stability models, pure computation: no I/O, no printing, no units other
//! than SI.
pub mod poly;
pub mod roots;
pub mod calspan;
pub mod model;
pub mod modes;
mod linalg;
pub mod transfer;
pub mod gains;
pub mod indices;
#[cfg(test)]
mod testdata;
#[cfg(test)]
mod tests;

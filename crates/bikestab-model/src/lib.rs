//! # bikestab-model
//!
//! Linear bicycle stability models, pure computation: no I/O, no printing, no units other
//! than SI.
//!
//! Index loops (`for i in 0..4 { a[i][j] … }`) are kept where they mirror the matrix
//! algebra of the report, hence the crate-wide `needless_range_loop` allowance.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]
pub mod calspan;
pub mod gains;
pub mod indices;
mod linalg;
pub mod model;
pub mod modes;
pub mod poly;
pub mod roots;
#[cfg(test)]
mod testdata;
#[cfg(test)]
mod tests;
pub mod transfer;

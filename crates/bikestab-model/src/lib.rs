//! # bikestab-model
//!
//! Linear bicycle stability models, pure computation: no I/O, no printing, no units other
//! than SI.
pub mod poly;
pub mod roots;
pub mod calspan;
#[cfg(test)]
mod testdata;

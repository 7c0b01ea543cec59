//! Tests against the report's tables (as reconstructed in `shared/spec/calspan-model.md`)
//! and against invariants that any correct implementation satisfies.
mod convert_check;
mod defects;
mod exact;
mod invariants;
mod reference;
mod responses;
mod robustness;
mod whipple;

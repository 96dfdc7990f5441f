//! Adapters of the study kinds (`frostrock_study`): `study.summary` and
//! `study.fidelity`, each reading its inputs, calling the crate and writing
//! its report sections.

pub mod fidelity;
mod fidelity_report;
pub mod summary;
mod summary_figures;
mod summary_report;

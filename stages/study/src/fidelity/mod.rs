//! `study.fidelity`: the same case at several fidelity levels, each level's
//! error against a reference level (speed against error, issue 6).
//!
//! A level is one upstream node of a fan-in slot. The bar slots `lumped`,
//! `wave` and `dem` take `shpb.process` outputs (the specimen model the
//! chain above ran), the `ucs` slot takes `dem.ucs` outputs; bar and UCS
//! levels are not mixed in one study. Levels are ordered coarse to fine by
//! slot (`lumped` < `wave` < `dem`) and, within a slot, in matrix order, so
//! list an axis's values from coarse to fine: the default reference is the
//! last level (the finest), or the level named by `reference`.
//!
//! Quantities compared:
//! - bar levels: dynamic strength σ_d (the three-wave peak stress of
//!   `shpb.process`), the absorbed energy E_a and the absorbed fraction
//!   η = E_a/E_i, from the same `energy::balance` (and params) as an
//!   `energy.balance` node;
//! - UCS levels: peak strength σ_c and Young's modulus E (0.05-0.15 % window).
//!
//! The error of a level is the signed relative error e = (x − x_ref)/|x_ref|
//! (undefined, and left out, when x_ref = 0 or a value is missing). The
//! artifact holds values and errors only, so it is deterministic; the wall
//! time of each level is joined for the report ([`exclusive_times`]) from the
//! compute seconds the run keeps with every node.

mod compare;
mod times;
pub mod types;

pub use compare::{bar_quantities, compare, level_label, relative_error, study, ucs_quantities};
pub use times::{cheapest_within, exclusive_times, front, LevelTime, StudyTimes, TOLERANCES};
pub use types::{FidelityParams, FidelityStudy, Level, Quantity, BAR_SLOTS, UCS_SLOT};

//! Energy split of a split Hopkinson bar test (`energy.balance`) and straight
//! line trends of that split across tests (`energy.trend`).
//!
//! The energy a one-dimensional elastic wave carries through a bar section is
//! `E_x = A0·C0·∫σ_x·ε_x dt = A0·E0·C0·∫ε_x² dt` (x = incident, reflected,
//! transmitted; A0 bar area, E0 modulus, C0 wave speed; Song & Chen
//! 2011 §2; Zhang et al., IJRMMS 2000), and what the specimen keeps is
//! `E_a = E_i - E_r - E_t`, its share `η = E_a/E_i`.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

pub mod advise;
mod balance;
pub mod error;
pub mod integral;
pub mod params;
mod to_peak;
mod trend;

pub use advise::{advise, AdviseParams, BlastAdvice, DemandModel, StateAdvice, StateInput};
pub use balance::{balance, EnergyBalance};
pub use error::{EnergyError, ParamError};
pub use frostrock_params::Validate;
pub use integral::{cumulative_energy_j, wave_energy_j, IntegrationRule, WaveBar};
pub use params::{BalanceParams, BalanceWindow, TrendParams};
pub use to_peak::energy_to_peak;
pub use trend::{trend, EnergyTrend, LineFit, TrendPoint};

//! The stage functions: pure `params + inputs + seed → artifact`.

pub mod bonding;
pub mod calibrate;
pub mod freeze;
pub mod pack;
pub mod pack_params;
pub mod servo;
pub mod transient;
pub mod ucs;

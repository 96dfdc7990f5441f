//! The lab procedures of the specimen scale, one a stage kind (`dem.pack`,
//! `dem.drain`, `dem.freeze`, `dem.ucs`, `dem.calibrate`) with the parts they
//! share (bonding, the packing servo, frost growth, transient conduction):
//! pure `params + inputs + seed → artifact`.

pub mod bonding;
pub mod calibrate;
pub mod drain;
pub mod freeze;
pub mod freeze_params;
pub mod frost;
pub mod pack;
pub mod pack_params;
pub mod servo;
pub mod transient;
pub mod ucs;

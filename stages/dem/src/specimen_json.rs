//! A specimen read from a pipeline's cached artifact: a packed `Specimen`
//! or a `FrozenSpecimen` (its specimen at the end of the path).

use crate::procedures::freeze::FrozenSpecimen;
use crate::specimen::Specimen;

/// Read a specimen from the JSON of a `Specimen` artifact or of a
/// `FrozenSpecimen` (its specimen at the end of the path), as a
/// pipeline's cache stores them; the error says which failed.
pub fn specimen_from_json(text: &str) -> Result<Specimen, String> {
    match serde_json::from_str::<FrozenSpecimen>(text) {
        Ok(f) => Ok(f.specimen),
        Err(_) => serde_json::from_str(text)
            .map_err(|e| format!("neither a FrozenSpecimen nor a Specimen: {e}")),
    }
}

//! The pore stage's states across temperature as the DEM freezing path:
//! each state colder than the specimen's start becomes one
//! [`PathPoint`], warm to cold, with the pore stage's ice fraction of the
//! pore water and its sustained ice pressure, and the volume growth
//! g = ρ_w/ρ_ice − 1 of freezing water (the DEM scales g by the ice
//! fraction itself, so the fraction is counted once).

use frostrock_dem::PathPoint;
use frostrock_pore::constants::freezing_volume_growth;
use frostrock_pore::FreezeState;

/// The freezing path from `states` (any order) for a specimen starting at
/// `start_temperature_c`, °C: the states colder than the start, warm to
/// cold. Err names why there is no path (no state colder than the start).
pub fn freeze_path<'a>(
    states: impl IntoIterator<Item = &'a FreezeState>,
    start_temperature_c: f64,
) -> Result<Vec<PathPoint>, String> {
    let mut path: Vec<PathPoint> = states
        .into_iter()
        .filter(|s| s.temperature_c < start_temperature_c)
        .map(|s| PathPoint {
            temperature_c: s.temperature_c,
            ice_fraction: s.ice_fraction_of_pore_water,
            ice_volume_expansion: freezing_volume_growth(),
            sustained_pressure_pa: Some(s.pressure.sustained_pa),
        })
        .collect();
    path.sort_by(|a, b| b.temperature_c.total_cmp(&a.temperature_c));
    if path.is_empty() {
        return Err(format!(
            "no state is colder than start_temperature_c = {start_temperature_c} °C"
        ));
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use frostrock_pore::{freeze, FreezeParams};

    fn state(t: f64) -> FreezeState {
        let p = FreezeParams {
            temperature_c: t,
            ..FreezeParams::default()
        };
        freeze(&p, None).expect("the default rock freezes")
    }

    /// Warm to cold, the start and warmer states left out, each point the
    /// pore stage's own ice fraction and sustained pressure.
    #[test]
    fn states_become_a_warm_to_cold_path_below_the_start() {
        let states: Vec<FreezeState> = [-20.0, 20.0, -5.0, 0.0, -10.0].map(state).into();
        let path = freeze_path(&states, 0.0).unwrap();
        let t: Vec<f64> = path.iter().map(|p| p.temperature_c).collect();
        assert_eq!(t, [-5.0, -10.0, -20.0]);
        for p in &path {
            let s = states
                .iter()
                .find(|s| s.temperature_c == p.temperature_c)
                .unwrap();
            assert_eq!(p.ice_fraction, s.ice_fraction_of_pore_water);
            assert_eq!(p.sustained_pressure_pa, Some(s.pressure.sustained_pa));
            // ρ_w/ρ_ice − 1 ≈ 0.09 (0.9998/0.9167 at 0 °C).
            assert!((p.ice_volume_expansion - 0.0907).abs() < 0.002);
        }
        // Colder is more ice.
        assert!(path
            .windows(2)
            .all(|w| w[1].ice_fraction >= w[0].ice_fraction));
    }

    #[test]
    fn no_state_below_the_start_is_an_error_naming_the_start() {
        let states = [state(20.0), state(5.0)];
        let e = freeze_path(&states, 0.0).unwrap_err();
        assert!(e.contains("start_temperature_c = 0"), "{e}");
    }
}

//! The study's lab figures (`docs/brief.md`: [`crate::targets`], and the
//! NMR table the freezing curve carries) set beside our results: the lab's value, ours,
//! the difference, and why they part. The reasons are the physics the study
//! itself states and the models this run used; a figure we do not produce is
//! said to be missing, never filled in.

mod bar;
mod blasting;
mod pore;
mod row;
mod specimen;

pub use row::Ours;

use crate::rows::BriefRow;
use crate::targets::StudyTargets;

/// All comparisons that our rows allow, scale by scale; what cannot be
/// compared goes to `notes`.
pub fn compare(ours: &Ours, targets: &StudyTargets, notes: &mut Vec<String>) -> Vec<BriefRow> {
    let mut out = Vec::new();
    pore::rows(ours, targets, &mut out, notes);
    specimen::rows(ours, targets, &mut out, notes);
    bar::rows(ours, targets, &mut out);
    bar::energy_rows(ours, targets, &mut out);
    blasting::rows(ours, targets, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rows::{BarRow, Case, PoreRow, SpecimenRow};

    fn case(t: f64, w: &str, gas: Option<f64>) -> Case {
        Case {
            temperature_c: t,
            water: w.into(),
            gas_pressure_mpa: gas,
        }
    }

    fn specimen(t: f64, w: &str, ucs_mpa: f64) -> SpecimenRow {
        SpecimenRow {
            case: case(t, w, None),
            ucs_pa: ucs_mpa * 1e6,
            strain_at_peak: 0.01,
            modulus_pa: Some(4.1e9),
            poisson_ratio: Some(0.21),
            tensile_cracks: 0,
            shear_cracks: 0,
            main_crack_angle_deg: Some(50.0),
            crack_planarity: Some(0.25),
        }
    }

    fn find<'a>(rows: &'a [BriefRow], quantity: &str) -> &'a BriefRow {
        rows.iter()
            .find(|r| r.quantity == quantity)
            .unwrap_or_else(|| panic!("no row {quantity}"))
    }

    /// The default targets write the study's figures as the comparison has
    /// always written them.
    #[test]
    fn the_default_targets_give_the_study_figures() {
        let pore = [PoreRow {
            case: case(-20.0, "saturated", None),
            ice_fraction: 0.9,
            ice_saturation: 0.8,
            unfrozen_water_volumetric: 0.01,
            class_fractions: None,
        }];
        let spec = [
            specimen(20.0, "saturated", 40.5),
            specimen(-20.0, "saturated", 41.0),
            specimen(-20.0, "dry", 52.0),
        ];
        let bar = [BarRow {
            case: case(20.0, "saturated", Some(0.3)),
            dynamic_strength_pa: 80e6,
            dynamic_modulus_pa: None,
            strain_rate_per_s: 150.0,
            loaded_to_failure: true,
            rdif: None,
            energies_j: Some([150.0, 50.0, 50.0, 50.0]),
            absorbed_fraction: Some(1.0 / 3.0),
            energy_to_peak_j_m3: None,
            fragments: None,
        }];
        let charge = [(case(-20.0, "saturated", Some(0.3)), Some(0.9), [0.8, 0.85])];
        let curves = Vec::new();
        let ours = Ours {
            pore: &pore,
            curves: &curves,
            specimen: &spec,
            bar: &bar,
            fits: &[],
            charge: &charge,
        };
        let mut notes = Vec::new();
        let rows = compare(&ours, &StudyTargets::default(), &mut notes);
        let porosity = find(&rows, "effective (liquid) porosity, -20 °C saturated");
        assert_eq!(porosity.brief, "8.59 → 6.15 %");
        assert_eq!(porosity.difference, "-5.15 points");
        let ucs = find(&rows, "UCS, 20 °C saturated");
        assert_eq!(
            (ucs.brief.as_str(), ucs.ours.as_str()),
            ("40.0 MPa", "40.5 MPa")
        );
        assert_eq!(ucs.why, "within the study's 5 % calibration tolerance");
        assert!(find(&rows, "UCS, -20 °C dry")
            .why
            .contains("the lab's +10 % is a gain"));
        assert_eq!(
            find(&rows, "E (0.05-0.15 %), 20 °C saturated").brief,
            "4.0 ± 0.2 GPa"
        );
        assert_eq!(find(&rows, "ν, 20 °C saturated").brief, "0.20 ± 0.02");
        let crack = find(&rows, "main crack to axis, 20 °C saturated");
        assert_eq!(
            (crack.brief.as_str(), crack.difference.as_str()),
            ("≈ 45°", "+5°")
        );
        // 50° with a clear plane: steeper than any φ > 0 gives.
        assert!(crack.why.starts_with("steeper than 45°"), "{}", crack.why);
        let rate = find(&rows, "strain rate at 0.3 MPa");
        assert_eq!(
            (rate.brief.as_str(), rate.difference.as_str()),
            ("≈ 400 1/s", "-62.5 %")
        );
        assert!(rate.why.starts_with("with E_i of 100-300 J (striker"));
        let ei = find(&rows, "incident energy E_i");
        assert_eq!(
            (ei.brief.as_str(), ei.difference.as_str()),
            ("100-300 J", "in range")
        );
        let blast = find(&rows, "charge change, -20 °C saturated at 0.3 MPa");
        assert_eq!(
            blast.brief,
            "cut 15-20 % below -10 °C: ×0.800-0.850 against the reference"
        );
        assert_eq!(blast.difference, "+5.9 % from the range");
        assert_eq!(
            notes,
            [
                "no freezing curve connected: the NMR table of the brief is not compared",
                "no static test at 20 °C dry: its UCS target is not compared",
                "saturated: the static strength changes by only 1.2 % across temperature (the study: +47 %); charge factors between temperatures then follow the bar's scatter, not a frozen-rock trend",
            ]
        );
    }
}

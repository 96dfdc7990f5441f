//! Parameters of `shpb.import`: which columns hold what, how volts become
//! strain, and the bar and specimen set-up (in the units a lab sheet uses:
//! mm, GPa; SI values come from methods).
//!
//! Defaults are the published set-up of the shipped epoxy test
//! (pipelines/data/README.md): steel bars Φ20 mm, E 210 GPa, 7,800 kg/m³,
//! gauges 1,018 mm and 741 mm from the specimen, specimen Φ10 × 4 mm.

use super::columns::{Column, Columns};
use super::error::ParamError;
use crate::{BarProps, BarSetup, SpecimenGeometry};
use frostrock_params::{key, Validate};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default time column (the epoxy file's header).
pub const DEFAULT_TIME_COLUMN: &str = "Time/s";
/// Default incident-bar column.
pub const DEFAULT_INCIDENT_COLUMN: &str = "incident_bar_signal/voltage";
/// Default transmission-bar column.
pub const DEFAULT_TRANSMISSION_COLUMN: &str = "transmission_bar_signal/voltage";
/// Default factor from the time column's unit to seconds.
pub const DEFAULT_TIME_SCALE_S: f64 = 1.0;
/// Default strain-gauge factor (metal foil gauges), 1.
pub const DEFAULT_GAUGE_FACTOR: f64 = 2.0;
/// Default bridge excitation, V.
pub const DEFAULT_EXCITATION_V: f64 = 5.0;
/// Default amplifier gain, 1.
pub const DEFAULT_AMPLIFIER_GAIN: f64 = 1.0;
/// Default bar modulus (steel), GPa.
pub const DEFAULT_BAR_MODULUS_GPA: f64 = 210.0;
/// Default bar density (steel) when neither density nor wave speed is given, kg/m³.
pub const DEFAULT_BAR_DENSITY_KG_M3: f64 = 7800.0;
/// Default bar diameter, mm.
pub const DEFAULT_BAR_DIAMETER_MM: f64 = 20.0;
/// Default bar Poisson ratio (steel), 1.
pub const DEFAULT_BAR_POISSON: f64 = 0.29;
/// Default incident-bar length, mm.
pub const DEFAULT_INCIDENT_BAR_LENGTH_MM: f64 = 2100.0;
/// Default transmission-bar length, mm.
pub const DEFAULT_TRANSMISSION_BAR_LENGTH_MM: f64 = 1800.0;
/// Default incident gauge to specimen face distance, mm.
pub const DEFAULT_INCIDENT_GAUGE_MM: f64 = 1018.0;
/// Default specimen face to transmission gauge distance, mm.
pub const DEFAULT_TRANSMISSION_GAUGE_MM: f64 = 741.0;
/// Default specimen length, mm.
pub const DEFAULT_SPECIMEN_LENGTH_MM: f64 = 4.0;
/// Default specimen diameter, mm.
pub const DEFAULT_SPECIMEN_DIAMETER_MM: f64 = 10.0;
/// Relative disagreement allowed between a given density and wave speed.
pub const DENSITY_SPEED_TOLERANCE: f64 = 0.01;

/// What the gauge columns hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SignalUnits {
    /// Amplifier output, V (converted with `strain_per_volt` or the bridge formula).
    Volts,
    /// Strain, 1.
    Strain,
    /// Microstrain, 1e-6.
    Microstrain,
}

/// Wheatstone bridge wiring of the bar gauges. With `n` active arms each
/// strained by ±ε, the bridge output is `V_out = (n/4)·GF·ε·V_ex` to first
/// order in `GF·ε` (Hoffmann, *An Introduction to Measurements using
/// Strain Gages*, HBM 1989, §7), so with amplifier gain `G`
/// `ε = 4·V/(n·GF·V_ex·G)`: quarter (n = 1) `ε = 4V/(GF·V_ex·G)`, half
/// (n = 2) `2V/(GF·V_ex·G)`, full (n = 4) `V/(GF·V_ex·G)`
/// (docs/shpb-processing.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum BridgeType {
    /// One active axial gauge: `k = 1/4` (the linearisation error is `GF·ε/2`, 0.1 % at ε = 1e-3).
    Quarter,
    /// Two axial gauges on opposite sides of the bar in opposite arms
    /// (bending cancels): `k = 1/2`.
    Half,
    /// Four axial gauges: `k = 1`.
    Full,
    /// Two axial and two transverse (Poisson) gauges: `k = (1+ν)/2`, ν of the bar.
    FullPoisson,
}

impl BridgeType {
    /// Bridge factor `k` (see the type's doc), for a bar of Poisson ratio `nu`.
    pub fn factor(self, nu: f64) -> f64 {
        match self {
            BridgeType::Quarter => 0.25,
            BridgeType::Half => 0.5,
            BridgeType::Full => 1.0,
            BridgeType::FullPoisson => 0.5 * (1.0 + nu),
        }
    }
}

/// One elastic bar as a lab sheet gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BarParams {
    /// Young's modulus, GPa.
    #[schemars(range(min = 1.0, max = 1000.0))]
    pub modulus_gpa: f64,
    /// Density, kg/m³. Give this or `wave_speed_m_s` (or both, agreeing within 1 %); with neither,
    /// 7,800 kg/m³ (steel).
    #[schemars(range(min = 500.0, max = 25000.0))]
    pub density_kg_m3: Option<f64>,
    /// One-dimensional wave speed C0 = sqrt(E/ρ), m/s.
    #[schemars(range(min = 500.0, max = 20000.0))]
    pub wave_speed_m_s: Option<f64>,
    /// Diameter, mm.
    #[schemars(range(min = 1.0, max = 500.0))]
    pub diameter_mm: f64,
    /// Poisson's ratio.
    #[schemars(range(min = 0.1, max = 0.49))]
    pub poisson_ratio: f64,
    /// Length, mm (0 = not known).
    #[schemars(range(min = 0.0, max = 100000.0))]
    pub length_mm: f64,
    /// Yield strength, MPa; the import warns when the incident strain
    /// exceeds its yield strain (absent: 1.2 %, that of maraging steel).
    #[schemars(range(min = 10.0, max = 10000.0))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub yield_strength_mpa: Option<f64>,
}

impl Default for BarParams {
    fn default() -> Self {
        Self {
            modulus_gpa: DEFAULT_BAR_MODULUS_GPA,
            density_kg_m3: None,
            wave_speed_m_s: None,
            diameter_mm: DEFAULT_BAR_DIAMETER_MM,
            poisson_ratio: DEFAULT_BAR_POISSON,
            length_mm: DEFAULT_INCIDENT_BAR_LENGTH_MM,
            yield_strength_mpa: None,
        }
    }
}

impl BarParams {
    /// The rule of a bar: a density and a wave speed given together agree
    /// with the modulus; `at` is the bar's table (`incident_bar`).
    pub fn rules(&self, at: &str) -> Result<(), ParamError> {
        if let (Some(rho), Some(c)) = (self.density_kg_m3, self.wave_speed_m_s) {
            let c_from_rho = (self.modulus_gpa * 1e9 / rho).sqrt();
            if ((c_from_rho - c) / c).abs() > DENSITY_SPEED_TOLERANCE {
                return Err(ParamError::new(
                    key(at, "wave_speed_m_s"),
                    format!(
                        "disagrees with density_kg_m3 = {rho} and modulus_gpa = {}: sqrt(E/ρ) = {c_from_rho:.1} m/s, given {c} m/s (more than 1 % apart; give one of the two)",
                        self.modulus_gpa
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Density in kg/m³: given, or from the wave speed (ρ = E/C0²), or the default.
    pub fn density(&self) -> f64 {
        match (self.density_kg_m3, self.wave_speed_m_s) {
            (Some(rho), _) => rho,
            (None, Some(c)) => self.modulus_gpa * 1e9 / (c * c),
            (None, None) => DEFAULT_BAR_DENSITY_KG_M3,
        }
    }

    /// The bar in SI units.
    pub fn to_props(&self) -> BarProps {
        BarProps {
            modulus_pa: self.modulus_gpa * 1e9,
            density_kg_m3: self.density(),
            diameter_m: self.diameter_mm * 1e-3,
            poisson_ratio: self.poisson_ratio,
            length_m: self.length_mm * 1e-3,
        }
    }
}

/// Parameters of `shpb.import`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct ImportParams {
    /// Data file, as written in the pipeline (relative to the pipeline file;
    /// the runner reads it). Text (`.csv`, `.tsv`, `.txt`, `.dat`, `.asc`:
    /// a recorder export as it is, with a preamble; delimiter `;`, tab, `,`
    /// or whitespace and a decimal comma detected; `#` comments) or a
    /// workbook (`.xlsx`, `.xlsm`, `.xls`, `.ods`).
    pub file: String,
    /// Workbook sheet to read ("" = the first sheet). Ignored for text files.
    pub sheet: String,
    /// 1-based line (sheet row) of the header; absent = the last non-numeric
    /// line before the numeric block (a workbook: its first non-empty row).
    #[schemars(range(min = 1, max = 100000000))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub header_line: Option<usize>,
    /// The time column: header name or 1-based position.
    pub time_column: Column,
    /// The incident-bar gauge column (name or 1-based position), or a list of
    /// them (the bar's gauges, averaged; e.g. `[2, 3]`).
    pub incident_column: Columns,
    /// The transmission-bar gauge column(s), as `incident_column`.
    pub transmission_column: Columns,
    /// Factor from the time column's unit to seconds (1 for s, 1e-6 for µs).
    #[schemars(range(min = 1e-12, max = 1.0))]
    pub time_scale_s: f64,
    /// What the gauge columns hold.
    pub units: SignalUnits,
    /// Calibrated strain per volt of amplifier output, 1/V. When
    /// given (with `units = "volts"`) it is used directly and the bridge
    /// fields are ignored.
    #[schemars(range(min = 1e-9, max = 1.0))]
    pub strain_per_volt: Option<f64>,
    /// Gauge factor GF.
    #[schemars(range(min = 0.5, max = 200.0))]
    pub gauge_factor: f64,
    /// Wheatstone bridge of the gauges, needed when volts are converted by the bridge formula (no
    /// `strain_per_volt`): ε = k·V_out/(GF·V_ex·G) with k = 4 for `quarter` (1 active arm), 2 for
    /// `half` (2 arms, bending cancels), 1 for `full` (4 arms), 2/(1+ν) for `full_poisson` (2
    /// axial and 2 Poisson arms) (Hoffmann, HBM 1989, §7; docs/shpb-processing.md). No default: a wrong
    /// wiring scales every strain by 2 or 4.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bridge: Option<BridgeType>,
    /// Bridge excitation voltage, V.
    #[schemars(range(min = 0.1, max = 30.0))]
    pub excitation_v: f64,
    /// Amplifier gain G.
    #[schemars(range(min = 0.01, max = 100000.0))]
    pub amplifier_gain: f64,
    /// Multiply both channels by -1 so that compression is positive (the
    /// recorder of the epoxy test shows compression negative).
    pub flip_sign: bool,
    /// The incident bar.
    pub incident_bar: BarParams,
    /// The transmission bar.
    pub transmission_bar: BarParams,
    /// Incident gauge to incident-bar/specimen face, mm.
    #[schemars(range(min = 1.0, max = 50000.0))]
    pub incident_gauge_to_specimen_mm: f64,
    /// Specimen/transmission-bar face to transmission gauge, mm.
    #[schemars(range(min = 1.0, max = 50000.0))]
    pub transmission_gauge_to_specimen_mm: f64,
    /// Specimen length along the bar axis, mm.
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub specimen_length_mm: f64,
    /// Specimen diameter, mm.
    #[schemars(range(min = 0.1, max = 1000.0))]
    pub specimen_diameter_mm: f64,
    /// Striker speed, m/s, if known: the import warns when the incident
    /// strain is far from `v/(2·C0)` (a striker of the incident bar's material).
    #[schemars(range(min = 0.1, max = 200.0))]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub striker_speed_m_s: Option<f64>,
}

impl Default for ImportParams {
    fn default() -> Self {
        Self {
            file: String::new(),
            sheet: String::new(),
            header_line: None,
            time_column: DEFAULT_TIME_COLUMN.into(),
            incident_column: DEFAULT_INCIDENT_COLUMN.into(),
            transmission_column: DEFAULT_TRANSMISSION_COLUMN.into(),
            time_scale_s: DEFAULT_TIME_SCALE_S,
            units: SignalUnits::Volts,
            strain_per_volt: None,
            gauge_factor: DEFAULT_GAUGE_FACTOR,
            bridge: None,
            excitation_v: DEFAULT_EXCITATION_V,
            amplifier_gain: DEFAULT_AMPLIFIER_GAIN,
            flip_sign: true,
            incident_bar: BarParams::default(),
            transmission_bar: BarParams {
                length_mm: DEFAULT_TRANSMISSION_BAR_LENGTH_MM,
                ..BarParams::default()
            },
            incident_gauge_to_specimen_mm: DEFAULT_INCIDENT_GAUGE_MM,
            transmission_gauge_to_specimen_mm: DEFAULT_TRANSMISSION_GAUGE_MM,
            specimen_length_mm: DEFAULT_SPECIMEN_LENGTH_MM,
            specimen_diameter_mm: DEFAULT_SPECIMEN_DIAMETER_MM,
            striker_speed_m_s: None,
        }
    }
}

impl Validate for ImportParams {
    /// Column names that name a column, the bars' rules, and each gauge on
    /// its bar (when the bar's length is known).
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        self.time_column.check(&key(at, "time_column"))?;
        self.incident_column.check(&key(at, "incident_column"))?;
        self.transmission_column
            .check(&key(at, "transmission_column"))?;
        self.incident_bar.rules(&key(at, "incident_bar"))?;
        self.transmission_bar.rules(&key(at, "transmission_bar"))?;
        for (k, gauge, bar) in [
            (
                "incident_gauge_to_specimen_mm",
                self.incident_gauge_to_specimen_mm,
                &self.incident_bar,
            ),
            (
                "transmission_gauge_to_specimen_mm",
                self.transmission_gauge_to_specimen_mm,
                &self.transmission_bar,
            ),
        ] {
            if bar.length_mm > 0.0 && gauge >= bar.length_mm {
                return Err(ParamError::new(
                    key(at, k),
                    format!(
                        "the gauge ({gauge} mm from the specimen) must lie on the bar ({} mm long)",
                        bar.length_mm
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl ImportParams {
    /// The bridge is given whenever the bridge formula converts the volts;
    /// checked when a file is imported (the defaults, with no file, stay valid).
    pub fn check_bridge(&self, at: &str) -> Result<(), ParamError> {
        if self.units == SignalUnits::Volts
            && self.strain_per_volt.is_none()
            && self.bridge.is_none()
        {
            return Err(ParamError::new(
                key(at, "bridge"),
                format!(
                    "volts without strain_per_volt are converted by the bridge formula ε = k·V/(GF·V_ex·G) (gauge_factor = {}, excitation_v = {} V, amplifier_gain = {}), which needs the wiring: bridge = \"quarter\" (k = 4), \"half\" (k = 2), \"full\" (k = 1) or \"full_poisson\" (k = 2/(1+ν)); or give strain_per_volt",
                    self.gauge_factor, self.excitation_v, self.amplifier_gain
                ),
            ));
        }
        Ok(())
    }

    /// Strain per unit of the gauge columns: `strain_per_volt`, or for volts
    /// the bridge formula `1/(G·k·GF·V_ex)` ([`BridgeType`]), 1 for strain, 1e-6 for microstrain.
    pub fn strain_per_unit(&self, bar: &BarParams) -> f64 {
        match self.units {
            SignalUnits::Strain => 1.0,
            SignalUnits::Microstrain => 1e-6,
            SignalUnits::Volts => self.strain_per_volt.unwrap_or_else(|| {
                1.0 / (self.amplifier_gain
                    * self
                        .bridge
                        .unwrap_or(BridgeType::Full)
                        .factor(bar.poisson_ratio)
                    * self.gauge_factor
                    * self.excitation_v)
            }),
        }
    }

    /// The bars and gauge positions in SI units.
    pub fn setup(&self) -> BarSetup {
        BarSetup {
            incident: self.incident_bar.to_props(),
            transmission: self.transmission_bar.to_props(),
            incident_gauge_to_specimen_m: self.incident_gauge_to_specimen_mm * 1e-3,
            transmission_gauge_to_specimen_m: self.transmission_gauge_to_specimen_mm * 1e-3,
        }
    }

    /// The specimen in SI units.
    pub fn specimen(&self) -> SpecimenGeometry {
        SpecimenGeometry {
            length_m: self.specimen_length_mm * 1e-3,
            diameter_m: self.specimen_diameter_mm * 1e-3,
        }
    }
}

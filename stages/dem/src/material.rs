//! Material parameters: per-pair contact and parallel-bond properties and
//! per-phase density and thermal properties, with the brief's calibrated
//! values as defaults (`docs/brief.md`, "Specimen scale").
//!
//! Users give moduli in GPa and strengths in MPa; [`PairTable`] holds the SI
//! values the solver uses, derived once.

use crate::ice::{BondState, IceMechanics, IceParams, Mechanisms, RateLaw, WaterWeakening};
use crate::particles::PairKind;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Default rock-rock contact effective modulus E_c, GPa (brief: E_m 9.0 GPa).
pub const DEFAULT_RR_CONTACT_MODULUS_GPA: f64 = 9.0;
/// Default rock-rock bond modulus Ē_c, GPa (brief, saturated: 9.0 GPa).
pub const DEFAULT_RR_BOND_MODULUS_GPA: f64 = 9.0;
/// Default rock-rock bond tensile strength and cohesion, MPa (brief, saturated: 40 MPa).
pub const DEFAULT_RR_BOND_STRENGTH_MPA: f64 = 40.0;
/// Default rock-rock bond friction angle, degrees (brief: 45°).
pub const DEFAULT_RR_BOND_FRICTION_ANGLE_DEG: f64 = 45.0;
/// Default rock-water bond (and contact) modulus, GPa (brief: 4.5 GPa).
pub const DEFAULT_RW_MODULUS_GPA: f64 = 4.5;
/// Default water-water bond (and contact) modulus, GPa (brief: 2.0 GPa).
pub const DEFAULT_WW_MODULUS_GPA: f64 = 2.0;
/// Default water-pair bond strengths, MPa (brief: 60 MPa, friction angle 0).
pub const DEFAULT_WATER_BOND_STRENGTH_MPA: f64 = 60.0;
/// Dry rock-rock bond modulus, GPa (brief: 4.23 GPa).
pub const DRY_RR_BOND_MODULUS_GPA: f64 = 4.23;
/// Dry rock-rock bond strengths, MPa (brief: 80 MPa).
pub const DRY_RR_BOND_STRENGTH_MPA: f64 = 80.0;
/// Default contact normal-to-shear stiffness ratio k_n/k_s (brief: 1.0).
pub const DEFAULT_CONTACT_STIFFNESS_RATIO: f64 = 1.0;
/// Default bond normal-to-shear stiffness ratio k̄_n/k̄_s (brief: 2.5, PFC's `pb_kratio`).
pub const DEFAULT_BOND_STIFFNESS_RATIO: f64 = 2.5;
/// Default rock contact friction coefficient μ (a common PFC value; not in the brief).
pub const DEFAULT_ROCK_FRICTION: f64 = 0.5;
/// Default bond radius multiplier λ̄ (Potyondy & Cundall 2004 used 1.0).
pub const DEFAULT_BOND_RADIUS_MULTIPLIER: f64 = 1.0;
/// Default moment-contribution factor β̄ of the bond strength criteria (PFC5 default 1).
pub const DEFAULT_MOMENT_CONTRIBUTION: f64 = 1.0;
/// Ice Young's modulus, GPa (brief: about 9 GPa).
pub const DEFAULT_ICE_MODULUS_GPA: f64 = 9.0;
/// Rock particle density, kg/m³ (brief).
pub const DEFAULT_ROCK_DENSITY: f64 = 2600.0;
/// Water particle density, kg/m³ (brief).
pub const DEFAULT_WATER_DENSITY: f64 = 960.0;
/// Rock linear expansion coefficient, 1/K (brief: 0.052e-4 /°C).
pub const DEFAULT_ROCK_ALPHA: f64 = 0.052e-4;
/// Liquid water linear expansion coefficient, 1/K (brief: 1.769e-4 /°C).
pub const DEFAULT_WATER_ALPHA: f64 = 1.769e-4;
/// Ice linear expansion coefficient, 1/K (brief: 2.079e-4 /°C).
pub const DEFAULT_ICE_ALPHA: f64 = 2.079e-4;
/// Rock conductivity, W/(m·K) (brief: 7.7).
pub const DEFAULT_ROCK_CONDUCTIVITY: f64 = 7.7;
/// Liquid water conductivity, W/(m·K) (brief: 0.6).
pub const DEFAULT_WATER_CONDUCTIVITY: f64 = 0.6;
/// Ice conductivity, W/(m·K) (brief: 2.2).
pub const DEFAULT_ICE_CONDUCTIVITY: f64 = 2.2;
/// Rock specific heat, J/(kg·K) (brief: 877).
pub const DEFAULT_ROCK_HEAT_CAPACITY: f64 = 877.0;
/// Liquid water specific heat, J/(kg·K) (brief: 4,215).
pub const DEFAULT_WATER_HEAT_CAPACITY: f64 = 4215.0;
/// Ice specific heat, J/(kg·K) (handbook value near −10 °C; not in the brief).
pub const DEFAULT_ICE_HEAT_CAPACITY: f64 = 2050.0;

/// Contact and bond properties of one pair type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PairParams {
    /// Linear contact effective modulus E_c, GPa: k_n = E_c·π·r̄²/(R1+R2), r̄ = min(R1,R2) (PFC5
    /// linear model deformability).
    #[schemars(range(min = 1e-6, max = 1000.0))]
    pub contact_modulus_gpa: f64,
    /// Contact normal-to-shear stiffness ratio k_n/k_s.
    #[schemars(range(min = 0.1, max = 10.0))]
    pub contact_stiffness_ratio: f64,
    /// Contact Coulomb friction coefficient μ.
    #[schemars(range(min = 0.0, max = 10.0))]
    pub friction_coefficient: f64,
    /// Whether neighbours of this pair type are bonded at packing.
    pub bonded: bool,
    /// Parallel-bond modulus Ē_c, GPa: k̄_n = Ē_c/(R1+R2) (stress per displacement).
    #[schemars(range(min = 1e-6, max = 1000.0))]
    pub bond_modulus_gpa: f64,
    /// Bond normal-to-shear stiffness ratio k̄_n/k̄_s.
    #[schemars(range(min = 0.1, max = 10.0))]
    pub bond_stiffness_ratio: f64,
    /// Bond tensile strength σ̄_c, MPa.
    #[schemars(range(min = 1e-9, max = 10000.0))]
    pub bond_tensile_strength_mpa: f64,
    /// Bond cohesion c̄, MPa.
    #[schemars(range(min = 1e-9, max = 10000.0))]
    pub bond_cohesion_mpa: f64,
    /// Bond friction angle φ̄, degrees: τ̄_c = c̄ − σ̄·tan φ̄.
    #[schemars(range(min = 0.0, max = 89.0))]
    pub bond_friction_angle_deg: f64,
    /// Bond radius multiplier λ̄: R̄ = λ̄·min(R1,R2).
    #[schemars(range(min = 1e-3, max = 2.0))]
    pub bond_radius_multiplier: f64,
}

impl PairParams {
    fn new(
        contact_gpa: f64,
        friction: f64,
        bond_gpa: f64,
        strength_mpa: f64,
        phi_deg: f64,
    ) -> Self {
        PairParams {
            contact_modulus_gpa: contact_gpa,
            contact_stiffness_ratio: DEFAULT_CONTACT_STIFFNESS_RATIO,
            friction_coefficient: friction,
            bonded: true,
            bond_modulus_gpa: bond_gpa,
            bond_stiffness_ratio: DEFAULT_BOND_STIFFNESS_RATIO,
            bond_tensile_strength_mpa: strength_mpa,
            bond_cohesion_mpa: strength_mpa,
            bond_friction_angle_deg: phi_deg,
            bond_radius_multiplier: DEFAULT_BOND_RADIUS_MULTIPLIER,
        }
    }
}

/// Density and thermal properties of one phase (water carries liquid and ice values).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PhaseParams {
    /// Particle density, kg/m³.
    #[schemars(range(min = 100.0, max = 20000.0))]
    pub density_kg_m3: f64,
    /// Linear thermal expansion coefficient α, 1/K (liquid for water).
    #[schemars(range(min = 0.0, max = 0.01))]
    pub expansion_per_k: f64,
    /// Conductivity k, W/(m·K) (liquid for water).
    #[schemars(range(min = 1e-6, max = 1000.0))]
    pub conductivity_w_per_m_k: f64,
    /// Specific heat c, J/(kg·K) (liquid for water).
    #[schemars(range(min = 1e-3, max = 100000.0))]
    pub heat_capacity_j_per_kg_k: f64,
}

/// All material parameters of the bonded-particle model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialParams {
    /// Rock-rock pair (defaults: brief, saturated calibration).
    pub rock_rock: PairParams,
    /// Rock-water pair.
    pub rock_water: PairParams,
    /// Water-water pair.
    pub water_water: PairParams,
    /// Moment-contribution factor β̄ in σ̄ = F̄n/Ā + β̄·|M̄b|·R̄/Ī.
    #[schemars(range(min = 0.0, max = 1.0))]
    pub moment_contribution: f64,
    /// Ice Young's modulus, GPa: the contact modulus of water pairs moves linearly from its liquid
    /// value to this with the ice fraction.
    #[schemars(range(min = 1e-6, max = 100.0))]
    pub ice_modulus_gpa: f64,
    /// Rock phase.
    pub rock: PhaseParams,
    /// Liquid water phase.
    pub water: PhaseParams,
    /// Ice (expansion, conductivity and heat capacity used for the frozen fraction;
    /// its density is that of the water particle, mass being conserved).
    pub ice: PhaseParams,
    /// How frozen pore water acts on the mechanics (default `physical`;
    /// the brief's presets are the study's reading, `study`).
    #[serde(default)]
    pub ice_mechanics: IceMechanics,
    /// Ice bonds of the `physical` reading: strengths, their temperature and
    /// rate laws, geometry.
    #[serde(default)]
    pub ice_bonds: IceParams,
    /// Water weakening of the rock-rock bonds (`physical`).
    #[serde(default)]
    pub water_weakening: WaterWeakening,
    /// Rate dependence of bond strengths (`physical`).
    #[serde(default)]
    pub rate: RateLaw,
    /// Which freezing mechanisms of the `physical` reading act.
    #[serde(default)]
    pub mechanisms: Mechanisms,
}

impl Default for MaterialParams {
    /// The `physical` reading with the brief's moduli and rock bonds: the
    /// water pairs are linear contacts (4.5 and 2.0 GPa, frictionless) with
    /// no bonds while liquid; ice bonds, water weakening (none until
    /// calibrated) and the rate law as [`IceParams`], [`WaterWeakening`],
    /// [`RateLaw`].
    fn default() -> Self {
        let mut m = MaterialParams::brief_saturated();
        m.ice_mechanics = IceMechanics::Physical;
        m.rate = RateLaw::default();
        for k in [PairKind::RockWater, PairKind::WaterWater] {
            m.pair_mut(k).bonded = false;
        }
        m
    }
}

impl MaterialParams {
    /// The brief's calibrated saturated-specimen values, read as the study
    /// read them (`ice_mechanics = "study"`: water pairs bonded at 60 MPa,
    /// no rate law).
    pub fn brief_saturated() -> Self {
        MaterialParams {
            rock_rock: PairParams::new(
                DEFAULT_RR_CONTACT_MODULUS_GPA,
                DEFAULT_ROCK_FRICTION,
                DEFAULT_RR_BOND_MODULUS_GPA,
                DEFAULT_RR_BOND_STRENGTH_MPA,
                DEFAULT_RR_BOND_FRICTION_ANGLE_DEG,
            ),
            rock_water: PairParams::new(
                DEFAULT_RW_MODULUS_GPA,
                0.0,
                DEFAULT_RW_MODULUS_GPA,
                DEFAULT_WATER_BOND_STRENGTH_MPA,
                0.0,
            ),
            water_water: PairParams::new(
                DEFAULT_WW_MODULUS_GPA,
                0.0,
                DEFAULT_WW_MODULUS_GPA,
                DEFAULT_WATER_BOND_STRENGTH_MPA,
                0.0,
            ),
            moment_contribution: DEFAULT_MOMENT_CONTRIBUTION,
            ice_modulus_gpa: DEFAULT_ICE_MODULUS_GPA,
            rock: PhaseParams {
                density_kg_m3: DEFAULT_ROCK_DENSITY,
                expansion_per_k: DEFAULT_ROCK_ALPHA,
                conductivity_w_per_m_k: DEFAULT_ROCK_CONDUCTIVITY,
                heat_capacity_j_per_kg_k: DEFAULT_ROCK_HEAT_CAPACITY,
            },
            water: PhaseParams {
                density_kg_m3: DEFAULT_WATER_DENSITY,
                expansion_per_k: DEFAULT_WATER_ALPHA,
                conductivity_w_per_m_k: DEFAULT_WATER_CONDUCTIVITY,
                heat_capacity_j_per_kg_k: DEFAULT_WATER_HEAT_CAPACITY,
            },
            ice: PhaseParams {
                density_kg_m3: DEFAULT_WATER_DENSITY,
                expansion_per_k: DEFAULT_ICE_ALPHA,
                conductivity_w_per_m_k: DEFAULT_ICE_CONDUCTIVITY,
                heat_capacity_j_per_kg_k: DEFAULT_ICE_HEAT_CAPACITY,
            },
            ice_mechanics: IceMechanics::Study,
            ice_bonds: IceParams::default(),
            water_weakening: WaterWeakening::default(),
            rate: RateLaw {
                enabled: false,
                ..RateLaw::default()
            },
            mechanisms: Mechanisms::default(),
        }
    }

    /// Whether bond strengths follow the strain rate: the physical reading,
    /// with the rate law enabled and the mechanism switched on.
    pub fn rate_acts(&self) -> bool {
        self.ice_mechanics == IceMechanics::Physical
            && self.rate.enabled
            && self.mechanisms.rate_dependence
    }

    /// Whether pairs of `kind` are bonded when a specimen is packed: every
    /// `bonded` kind in the study's reading, only rock-rock in the physical
    /// one (liquid water is no cement; ice bonds form when it freezes).
    pub fn bonds_at_packing(&self, kind: PairKind) -> bool {
        self.pair(kind).bonded
            && (kind == PairKind::RockRock || self.ice_mechanics == IceMechanics::Study)
    }

    /// The brief's dry-specimen values (rock-rock bond 4.23 GPa, 80 MPa).
    pub fn brief_dry() -> Self {
        let mut m = MaterialParams::brief_saturated();
        m.rock_rock.bond_modulus_gpa = DRY_RR_BOND_MODULUS_GPA;
        m.rock_rock.bond_tensile_strength_mpa = DRY_RR_BOND_STRENGTH_MPA;
        m.rock_rock.bond_cohesion_mpa = DRY_RR_BOND_STRENGTH_MPA;
        m
    }

    /// Pair parameters by kind.
    pub fn pair(&self, kind: PairKind) -> &PairParams {
        match kind {
            PairKind::RockRock => &self.rock_rock,
            PairKind::RockWater => &self.rock_water,
            PairKind::WaterWater => &self.water_water,
        }
    }

    /// Mutable pair parameters by kind.
    pub fn pair_mut(&mut self, kind: PairKind) -> &mut PairParams {
        match kind {
            PairKind::RockRock => &mut self.rock_rock,
            PairKind::RockWater => &mut self.rock_water,
            PairKind::WaterWater => &mut self.water_water,
        }
    }
}

/// Every rule of the material is a range of its schema.
impl Validate for MaterialParams {}

/// SI values of one pair type, as the solver uses them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairSi {
    /// Contact effective modulus, Pa (with the ice stiffening applied).
    pub contact_modulus_pa: f64,
    /// k_s/k_n of contacts.
    pub contact_shear_fraction: f64,
    /// μ.
    pub friction: f64,
    /// Bond modulus, Pa.
    pub bond_modulus_pa: f64,
    /// k̄_s/k̄_n of bonds.
    pub bond_shear_fraction: f64,
    /// σ̄_c, Pa.
    pub tensile_pa: f64,
    /// c̄, Pa.
    pub cohesion_pa: f64,
    /// tan φ̄.
    pub tan_phi: f64,
    /// λ̄.
    pub radius_multiplier: f64,
    /// Whether this pair type bonds.
    pub bonded: bool,
}

/// Per-pair SI table, indexed by [`PairKind::index`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PairTable {
    /// The three pair types.
    pub pairs: [PairSi; 3],
    /// β̄.
    pub moment_contribution: f64,
}

impl PairTable {
    /// Derive the SI table for the bond state `st`. Both readings stiffen
    /// the water contacts with the ice fraction f: E = (1−f)·E_pair +
    /// f·E_ice. The `physical` one also weakens the rock-rock bond
    /// strengths by the liquid saturation ([`WaterWeakening::multiplier`])
    /// and scales them by the rock rate factor, and gives the water pairs
    /// the ice-bond properties: modulus E_ice, radius multiplier
    /// λ̄_ice·√f, strength ice (water-water) or rock–ice adhesion
    /// (rock-water) at the temperature, times the ice rate factor.
    pub fn new(m: &MaterialParams, st: &BondState) -> Self {
        let f = st.ice_fraction.clamp(0.0, 1.0);
        let physical = m.ice_mechanics == IceMechanics::Physical;
        let rate = if m.rate_acts() {
            st.strain_rate_per_s
        } else {
            0.0
        };
        let one = |k: PairKind| {
            let p = m.pair(k);
            let mut e = p.contact_modulus_gpa * 1e9;
            if k.has_water() {
                e = (1.0 - f) * e + f * m.ice_modulus_gpa * 1e9;
            }
            let mut si = PairSi {
                contact_modulus_pa: e,
                contact_shear_fraction: 1.0 / p.contact_stiffness_ratio,
                friction: p.friction_coefficient,
                bond_modulus_pa: p.bond_modulus_gpa * 1e9,
                bond_shear_fraction: 1.0 / p.bond_stiffness_ratio,
                tensile_pa: p.bond_tensile_strength_mpa * 1e6,
                cohesion_pa: p.bond_cohesion_mpa * 1e6,
                tan_phi: p.bond_friction_angle_deg.to_radians().tan(),
                radius_multiplier: p.bond_radius_multiplier,
                bonded: p.bonded,
            };
            if physical {
                if k.has_water() {
                    let ice = &m.ice_bonds;
                    let strength = if k == PairKind::WaterWater {
                        ice.ice_strength_pa(st.temperature_c)
                    } else {
                        ice.adhesion_pa(st.temperature_c)
                    } * ice.rate_factor(rate);
                    si.bond_modulus_pa = m.ice_modulus_gpa * 1e9;
                    si.tensile_pa = strength;
                    si.cohesion_pa = strength;
                    si.tan_phi = ice.bond_friction_angle_deg.to_radians().tan();
                    si.radius_multiplier = ice.bond_radius_multiplier * f.max(1e-12).sqrt();
                } else {
                    let liquid = if m.mechanisms.weakening_undone {
                        st.liquid_saturation()
                    } else {
                        st.saturation.clamp(0.0, 1.0)
                    };
                    let k_w = m.water_weakening.multiplier(liquid) * m.rate.rock_factor(rate);
                    si.tensile_pa *= k_w;
                    si.cohesion_pa *= k_w;
                }
            }
            si
        };
        PairTable {
            pairs: [
                one(PairKind::RockRock),
                one(PairKind::RockWater),
                one(PairKind::WaterWater),
            ],
            moment_contribution: m.moment_contribution,
        }
    }
}

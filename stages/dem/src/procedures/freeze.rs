//! `dem.freeze`: a packed specimen taken along a temperature path with the
//! pore stage's ice fraction at each point.
//!
//! Growth laws: `study_linear` — ΔR = α·R0·ΔT with α by phase (rock; water
//! α = (1−f)·α_liquid + f·α_ice at ice fraction f), as the study ran it;
//! `physical` (default) — the same plus the frost growth of the water that
//! freezes where the pores cannot take it: the water particles' volume
//! grows by ε_w(f) = max(0, S·(1 + g·f) − 1)/S of their unfrozen volume (g
//! ≈ 0.09, S the specimen's saturation; the share of the 9 % the air in a
//! partly saturated rock takes is not pushed on the skeleton), except on a
//! particle whose mean stress has reached the pore stage's sustained ice
//! pressure (there the ice stops growing: water is expelled or the wall
//! cracks, [`frost`]). Bonds take the thermal strain
//! ΔF̄_n = −k̄_n·Ā·(ΔR_1 + ΔR_2); ice stiffens water contacts (E from
//! liquid to ice with f). Each path point is reached in increments, each
//! relaxed to equilibrium.
//!
//! With `ice_mechanics = "physical"` (the material's) each increment also
//! installs ice bonds on the water pairs that touch or nearly touch and have
//! no bond ([`frost::ice_bonds`]), and the bond state (f, T, S) weakens the
//! rock bonds less as the liquid turns to ice ([`crate::ice`]). Bonds the
//! growth breaks are the frost damage, counted per pair kind.
//!
//! Modes: `uniform` (default) sets every particle to the chamber temperature —
//! the study's 48 h hold makes the field uniform long before it ends;
//! `transient` first solves conduction from the cooled surface along the
//! chamber's cooling ramp and hold, to prove that shortcut (centre-surface
//! difference, time to uniform), then runs the mechanics as `uniform`.

use crate::error::DemError;
use crate::ice::{BondState, IceMechanics, Mechanisms};
use crate::material::MaterialParams;
use crate::observer::DemObserver;
use crate::particles::{Phase, ZERO_C_K};
use crate::procedures::frost;
pub use crate::procedures::transient::TransientReport;
use crate::procedures::transient::{transient, Programme};
use crate::solver::bonds::BondStatus;
use crate::solver::measure::relax;
use crate::solver::thermal::grow;
use crate::solver::walls::{Wall, WallShape};
use crate::solver::{Solver, SolverConfig};
use crate::specimen::Specimen;
use crate::vec3::Vec3;
use frostrock_params::Validate;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub use crate::procedures::freeze_params::*;

/// The study's measures at one path point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FreezeStepReport {
    /// Temperature, °C.
    pub temperature_c: f64,
    /// Ice fraction of the pore water.
    pub ice_fraction: f64,
    /// Largest contact normal force, N.
    pub max_contact_force_n: f64,
    /// Mean contact normal force over touching contacts, N.
    pub mean_contact_force_n: f64,
    /// Touching contacts.
    pub contact_count: u64,
    /// Bonds broken in tension during this segment.
    pub bonds_broken_tensile: u64,
    /// Bonds broken in shear during this segment.
    pub bonds_broken_shear: u64,
    /// Relative change of the total water-particle volume since the start.
    pub water_volume_change: f64,
    /// Relative change of the total contact overlap volume since the start
    /// (Σ π·δ²·(3r̄ − δ)/3 lens volumes, the study's "contact volume").
    pub contact_volume_change: Option<f64>,
    /// Volumetric strain of the specimen since the start (2·ε_r + ε_z from its outer particles).
    pub specimen_volume_strain: f64,
    /// Largest bond tensile stress F̄_n/Ā, Pa.
    pub max_bond_tension_pa: f64,
    /// Mechanical steps of the segment.
    pub steps: u64,
    /// Bonds broken in the segment by pair kind (rock-rock, rock-water,
    /// water-water): the frost damage.
    #[serde(default)]
    pub bonds_broken_by_kind: [u64; 3],
    /// Ice bonds formed in the segment (rock-water, water-water).
    #[serde(default)]
    pub ice_bonds_formed: [u64; 2],
    /// Intact ice bonds at the end of the segment (rock-water, water-water).
    #[serde(default)]
    pub ice_bonds_intact: [u64; 2],
    /// Share of the frost growth asked for in the segment that the water
    /// particles took (the rest stopped at the sustained pressure), 1;
    /// None where none was asked for.
    #[serde(default)]
    pub frost_growth_taken: Option<f64>,
    /// Rock-rock bond strength multiplier of the water weakening at the end
    /// of the segment, 1 (1 = none).
    #[serde(default = "one")]
    pub weakening_multiplier: f64,
    /// Strength of the water-water ice bonds there, Pa (before calibration
    /// scaling: the material's).
    #[serde(default)]
    pub ice_bond_strength_pa: f64,
    /// Strength of the rock-water (adhesion) ice bonds there, Pa.
    #[serde(default)]
    pub adhesion_bond_strength_pa: f64,
}

fn one() -> f64 {
    1.0
}

/// Result of `dem.freeze`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FrozenSpecimen {
    /// The specimen at the end of the path.
    pub specimen: Specimen,
    /// One report per path point.
    pub steps: Vec<FreezeStepReport>,
    /// The transient, in transient mode.
    pub transient: Option<TransientReport>,
    /// Mode that ran.
    pub mode: ThermalMode,
    /// Growth law that ran.
    pub growth_law: GrowthLaw,
    /// Reading of frozen water that ran.
    #[serde(default)]
    pub ice_mechanics: IceMechanics,
    /// The freezing mechanisms that acted.
    #[serde(default)]
    pub mechanisms: Mechanisms,
    /// Notes.
    pub notes: Vec<String>,
}

/// Σ over the overlapping Verlet pairs of the lens volume π·δ²·(3r̄ − δ)/3, m³
/// (δ = R_i + R_j − |x_j − x_i| > 0, r̄ the smaller radius). Overlap is read
/// from the geometry, not from the last step's contact forces, so the value
/// is defined before the first step too.
fn lens_volume(s: &Solver) -> f64 {
    let p = &s.state.particles;
    let mut v = 0.0;
    for pair in &s.state.contacts.pairs {
        let (i, j) = (pair[0] as usize, pair[1] as usize);
        let d = p.radius_m[i] + p.radius_m[j] - (p.position_m[j] - p.position_m[i]).norm();
        if d > 0.0 {
            let rb = p.radius_m[i].min(p.radius_m[j]);
            v += std::f64::consts::PI * d * d * (3.0 * rb - d) / 3.0;
        }
    }
    v
}

/// Outer radius and height gauges (mean ρ of the outer shell, mean z of top minus bottom layers).
fn gauges(s: &Solver, r_cyl: f64) -> (f64, f64) {
    let p = &s.state.particles;
    let rmax = p.radius_m.iter().cloned().fold(0.0, f64::max);
    let (mut sr, mut nr) = (0.0, 0.0f64);
    let zs: Vec<f64> = p.position_m.iter().map(|x| x.z).collect();
    let zlo = zs.iter().cloned().fold(f64::MAX, f64::min);
    let zhi = zs.iter().cloned().fold(f64::MIN, f64::max);
    let (mut top, mut nt, mut bot, mut nb) = (0.0, 0.0f64, 0.0, 0.0f64);
    for x in &p.position_m {
        let rho = (x.x * x.x + x.y * x.y).sqrt();
        if rho > r_cyl - 2.5 * rmax {
            sr += rho;
            nr += 1.0;
        }
        if x.z > zhi - 2.5 * rmax {
            top += x.z;
            nt += 1.0;
        }
        if x.z < zlo + 2.5 * rmax {
            bot += x.z;
            nb += 1.0;
        }
    }
    (sr / nr.max(1.0), top / nt.max(1.0) - bot / nb.max(1.0))
}

/// Run the freeze (see the module doc).
pub fn freeze(
    params: &FreezeParams,
    spec: &Specimen,
    obs: &mut dyn DemObserver,
) -> Result<FrozenSpecimen, DemError> {
    params.validate()?;
    let mut material = params
        .material
        .clone()
        .unwrap_or_else(|| spec.material.clone());
    if let Some(m) = params.mechanisms {
        material.mechanisms = m;
    }
    let physical = material.ice_mechanics == IceMechanics::Physical;
    let mech = material.mechanisms;
    let mut cfg = SolverConfig::for_particles(&spec.particles);
    cfg.damping = params.damping;
    cfg.kernel = params.kernel;
    let mut parts = spec.particles.clone();
    for t in parts.temperature_k.iter_mut() {
        *t = params.start_temperature_c + ZERO_C_K;
    }
    let start_state = BondState {
        temperature_c: params.start_temperature_c,
        ..spec.bond_state()
    };
    // Water particles without a bond (liquid in the physical reading) are
    // held in the specimen by nothing the model carries (menisci): sealed in
    // a soft membrane while it freezes, as frozen-rock labs seal saturated
    // specimens in film to keep their water.
    let loose_water = {
        let mut bonded = vec![false; parts.len()];
        for b in spec.bonds.iter().filter(|b| b.status == BondStatus::Intact) {
            bonded[b.ends[0] as usize] = true;
            bonded[b.ends[1] as usize] = true;
        }
        (0..parts.len())
            .filter(|&i| parts.phase[i] == Phase::Water && !bonded[i])
            .count()
    };
    let walls = if loose_water > 0 {
        membrane(spec, &material)
    } else {
        Vec::new()
    };
    let mut s = Solver::new(
        parts,
        spec.bonds.clone(),
        walls,
        material.clone(),
        start_state,
        cfg,
    )?;
    let mut notes = vec![match params.growth_law {
        GrowthLaw::StudyLinear => "growth law study_linear: ΔR = α·R0·ΔT by phase, no volume growth of the freezing water (with positive α, cooling shrinks the water particles, so this law gives no frost heave)".to_string(),
        GrowthLaw::Physical if physical && !mech.frost_growth => "growth law physical with frost growth switched off: ΔR = α·R0·ΔT by phase only".to_string(),
        GrowthLaw::Physical => format!("growth law physical: ΔR = α·R0·ΔT by phase plus the frost growth of the freezing water that the pores cannot take, ε_w = max(0, S·(1 + g·f) − 1)/S at S = {:.3}, stopped on a particle whose mean stress reaches the sustained ice pressure", spec.saturation),
    }];
    notes.push(if physical {
        format!(
            "ice mechanics physical: liquid water pairs unbonded; rock bonds weakened by the liquid ({}), ice bonds {} on the water pairs as they freeze (area ∝ f), rate law {}",
            if mech.weakening_undone { "easing as it freezes" } else { "held at the unfrozen saturation" },
            if mech.ice_bonds { "formed" } else { "not formed" },
            if material.rate_acts() { "on" } else { "off" }
        )
    } else {
        "ice mechanics study: the study's reading (water pairs as packed, freezing stiffens the water contacts towards ice)".into()
    });
    if loose_water > 0 {
        notes.push(format!(
            "{loose_water} water particles hold no bond (liquid): the specimen froze sealed in a soft membrane (walls of {} % of the rock contact modulus at its mantle and ends), as labs seal saturated specimens in film to keep their water",
            100.0 * MEMBRANE_MODULUS_FRACTION
        ));
    }
    let transient = match params.mode {
        ThermalMode::Uniform => None,
        ThermalMode::Transient => {
            let programme = Programme {
                start_c: params.start_temperature_c,
                path: params
                    .path
                    .iter()
                    .map(|p| (p.temperature_c, p.ice_fraction))
                    .collect(),
                cooling_rate_c_per_min: params.cooling_rate_c_per_min,
                hold_h: params.hold_h,
                uniform_threshold_c: params.uniform_threshold_c,
            };
            let tr = transient(&programme, &mut s, spec.cylinder.radius_m, obs);
            notes.push(match tr.time_to_uniform_s {
                Some(t) => format!("transient: centre-surface difference at most {:.2} °C, below {} °C {:.0} s after the ramp; the uniform field used for the mechanics is justified", tr.max_difference_c, params.uniform_threshold_c, t),
                None => format!("transient: the field was NOT uniform within {} h of hold; the uniform mechanics that follows is an approximation", params.hold_h),
            });
            Some(tr)
        }
    };
    let (r0_gauge, h0_gauge) = gauges(&s, spec.cylinder.radius_m);
    let water_v0: f64 = water_volume(&s);
    let lens0 = lens_volume(&s);
    let mut t_prev = params.start_temperature_c;
    let mut f_prev = s.state.ice_fraction();
    let mut reports = Vec::new();
    let saturation = spec.saturation;
    let surface = frost::at_free_surface(&s, spec.cylinder.radius_m);
    for (k, pt) in params.path.iter().enumerate() {
        let cursor = s.state.cracks.len();
        let step0 = s.state.step;
        let n_inc = params.increments;
        let (mut asked, mut taken) = (0.0, 0.0);
        let mut formed = [0u64; 2];
        for inc in 1..=n_inc {
            let a = inc as f64 / n_inc as f64;
            let t_new = t_prev + a * (pt.temperature_c - t_prev);
            let f_new = f_prev + a * (pt.ice_fraction - f_prev);
            let t_old = t_prev + (inc - 1) as f64 / n_inc as f64 * (pt.temperature_c - t_prev);
            let f_old = f_prev + (inc - 1) as f64 / n_inc as f64 * (pt.ice_fraction - f_prev);
            let dt_c = t_new - t_old;
            let m = &material;
            let alpha_w = (1.0 - f_new) * m.water.expansion_per_k + f_new * m.ice.expansion_per_k;
            let growth = match params.growth_law {
                GrowthLaw::Physical if !physical || mech.frost_growth => Some(frost::Growth {
                    from: frost::excess_volume_strain(saturation, pt.ice_volume_expansion, f_old),
                    to: frost::excess_volume_strain(saturation, pt.ice_volume_expansion, f_new),
                    limit_pa: pt.sustained_pressure_pa,
                }),
                _ => None,
            };
            s.set_bond_state(BondState {
                ice_fraction: f_new,
                temperature_c: t_new,
                ..s.state.bond_state
            });
            for t in s.state.particles.temperature_k.iter_mut() {
                *t = t_new + ZERO_C_K;
            }
            // The growth of the increment goes on in parts, each followed by
            // a few steps, so the assembly takes it quasi-statically (all at
            // once it would launch the particles it overlaps); a particle at
            // the sustained pressure stops growing from that part on.
            let parts = match &growth {
                Some(g) if g.to > g.from => params.growth_substeps,
                _ => 1,
            };
            for part in 0..parts {
                let blocked = match &growth {
                    Some(g) if g.to > g.from => frost::blocked(&s, &surface, g.limit_pa),
                    _ => Vec::new(),
                };
                let share = 1.0 / parts as f64;
                let dr: Vec<f64> = (0..s.state.particles.len())
                    .map(|i| {
                        let r0 = s.state.particles.reference_radius_m[i];
                        share
                            * match s.state.particles.phase[i] {
                                Phase::Rock => m.rock.expansion_per_k * r0 * dt_c,
                                Phase::Water => {
                                    let thermal = alpha_w * r0 * dt_c;
                                    let ice = match &growth {
                                        Some(g) if !blocked.get(i).copied().unwrap_or(false) => {
                                            g.radius_step(r0)
                                        }
                                        _ => 0.0,
                                    };
                                    thermal + ice
                                }
                            }
                    })
                    .collect();
                if let Some(g) = &growth {
                    let (a_k, t_k) = frost::asked_and_taken(&s, g, &blocked);
                    asked += share * a_k;
                    taken += share * t_k;
                }
                grow(&mut s, &dr);
                if part + 1 < parts {
                    for _ in 0..params.growth_substep_steps {
                        s.step()?;
                    }
                }
            }
            relax(&mut s, params.relax_ratio, params.relax_steps)?;
            // The pore ice of this temperature bonds the water pairs at the
            // end of the segment; water that freezes later grows against it.
            if physical && mech.ice_bonds && f_new > 0.0 && inc == n_inc {
                let new = frost::ice_bonds(&s, params.ice_bond_gap_fraction);
                for b in &new {
                    let (i, j) = (b.ends[0] as usize, b.ends[1] as usize);
                    let both_water = s.state.particles.phase[i] == Phase::Water
                        && s.state.particles.phase[j] == Phase::Water;
                    formed[both_water as usize] += 1;
                }
                s.add_bonds(new)?;
            }
            obs.progress(
                "dem.freeze",
                (k as u64) * n_inc + inc,
                Some(params.path.len() as u64 * n_inc),
                s.state.time_s,
            );
        }
        t_prev = pt.temperature_c;
        f_prev = pt.ice_fraction;
        let rep = step_report(
            &s,
            pt,
            cursor,
            step0,
            (r0_gauge, h0_gauge, spec.cylinder.radius_m),
            (water_v0, lens0),
            formed,
            (asked > 0.0).then(|| taken / asked),
        );
        obs.sample(
            "dem.freeze",
            s.state.time_s,
            &[
                ("temperature_c", rep.temperature_c),
                ("max_contact_force_n", rep.max_contact_force_n),
                ("mean_contact_force_n", rep.mean_contact_force_n),
                ("bonds_broken_tensile", rep.bonds_broken_tensile as f64),
                ("bonds_broken_shear", rep.bonds_broken_shear as f64),
            ],
        );
        reports.push(rep);
        // Intermediate states when snapshots are wanted during the stage
        // (one per path point; the last point is the final snapshot below).
        if obs.snapshot_interval() > 0 && k + 1 < params.path.len() {
            crate::observer::offer_snapshot(obs, "dem.freeze", &s);
        }
    }
    crate::observer::offer_snapshot(obs, "dem.freeze", &s);
    obs.phase_times("dem.freeze", &s.times());
    if lens0 == 0.0 {
        notes.push("no touching contacts at the start: contact volume change undefined".into());
    }
    if let Some(last) = reports.last() {
        let damage: u64 = reports.iter().map(|r| r.bonds_broken_by_kind[0]).sum();
        if physical {
            notes.push(format!(
                "frost damage: {damage} rock-rock bonds broken while freezing; {} rock-ice and {} ice-ice bonds intact at {} °C; water weakening multiplier of the rock bonds {:.3}",
                last.ice_bonds_intact[0], last.ice_bonds_intact[1], last.temperature_c, last.weakening_multiplier
            ));
        }
    }
    let mut out = spec.clone();
    for v in s.state.particles.velocity_m_per_s.iter_mut() {
        *v = crate::vec3::Vec3::ZERO;
    }
    for w in s.state.particles.angular_velocity_rad_per_s.iter_mut() {
        *w = crate::vec3::Vec3::ZERO;
    }
    out.particles = s.state.particles.clone();
    out.bonds = s.state.bond_records().to_vec();
    out.ice_fraction = s.state.ice_fraction();
    out.temperature_c = s.state.bond_state.temperature_c;
    out.material = material.clone();
    Ok(FrozenSpecimen {
        specimen: out,
        steps: reports,
        transient,
        mode: params.mode,
        growth_law: params.growth_law,
        ice_mechanics: material.ice_mechanics,
        mechanisms: mech,
        notes,
    })
}

/// Modulus of the sealing membrane, fraction of the rock contact modulus.
pub const MEMBRANE_MODULUS_FRACTION: f64 = 0.01;

/// The soft membrane a specimen with liquid water particles freezes in: its
/// cylinder and two planes at its bonded body's ends.
fn membrane(spec: &Specimen, m: &MaterialParams) -> Vec<Wall> {
    let e = MEMBRANE_MODULUS_FRACTION * m.rock_rock.contact_modulus_gpa * 1e9;
    let (lo, hi) = crate::specimen::body_extent_m(&spec.particles, &spec.bonds);
    let plane = |z: f64, nz: f64| {
        Wall::new(
            WallShape::Plane {
                point_m: Vec3::new(0.0, 0.0, z),
                normal: Vec3::new(0.0, 0.0, nz),
            },
            e,
        )
    };
    vec![
        Wall::new(
            WallShape::Cylinder {
                radius_m: spec.cylinder.radius_m,
            },
            e,
        ),
        plane(lo, 1.0),
        plane(hi, -1.0),
    ]
}

/// The study's measures and the frost measures at the end of a path
/// segment: `cursor` is the crack count and `step0` the step at its start,
/// `gauges` the initial outer radius, height and the cylinder radius,
/// `volumes` the initial water and contact-lens volumes.
#[allow(clippy::too_many_arguments)]
fn step_report(
    s: &Solver,
    pt: &PathPoint,
    cursor: usize,
    step0: u64,
    gauges0: (f64, f64, f64),
    volumes: (f64, f64),
    formed: [u64; 2],
    frost_growth_taken: Option<f64>,
) -> FreezeStepReport {
    let (r0_gauge, h0_gauge, r_cyl) = gauges0;
    let (water_v0, lens0) = volumes;
    let (mut fmax, mut fsum, mut nc) = (0.0f64, 0.0, 0u64);
    for f in &s.state.contacts.normal_n {
        if *f > 0.0 {
            fmax = fmax.max(*f);
            fsum += f;
            nc += 1;
        }
    }
    let (mut bt, mut bs) = (0, 0);
    let mut by_kind = [0u64; 3];
    for c in &s.state.cracks[cursor..] {
        if c.status == BondStatus::BrokenTensile {
            bt += 1
        } else {
            bs += 1
        }
        by_kind[c.kind.index()] += 1;
    }
    let bonds = &s.state.bonds;
    let max_tension = bonds
        .records
        .iter()
        .zip(&bonds.geometry)
        .filter(|(r, _)| r.status == BondStatus::Intact)
        .map(|(r, g)| r.normal_force_n * g.inv_area)
        .fold(0.0, f64::max);
    let mut intact = [0u64; 2];
    for (r, k) in s.state.bonds.records.iter().zip(&s.state.bonds.kind) {
        if r.status == BondStatus::Intact && *k > 0 {
            intact[*k as usize - 1] += 1;
        }
    }
    let (rg, hg) = gauges(s, r_cyl);
    let lens = lens_volume(s);
    let m = &s.state.material;
    let st = &s.state.bond_state;
    let physical = m.ice_mechanics == IceMechanics::Physical;
    let rr = &s.state.table.pairs[0];
    FreezeStepReport {
        temperature_c: pt.temperature_c,
        ice_fraction: pt.ice_fraction,
        max_contact_force_n: fmax,
        mean_contact_force_n: if nc > 0 { fsum / nc as f64 } else { 0.0 },
        contact_count: nc,
        bonds_broken_tensile: bt,
        bonds_broken_shear: bs,
        water_volume_change: if water_v0 > 0.0 {
            water_volume(s) / water_v0 - 1.0
        } else {
            0.0
        },
        contact_volume_change: (lens0 > 0.0).then(|| lens / lens0 - 1.0),
        specimen_volume_strain: if r0_gauge > 0.0 && h0_gauge > 0.0 {
            2.0 * (rg / r0_gauge - 1.0) + (hg / h0_gauge - 1.0)
        } else {
            0.0
        },
        max_bond_tension_pa: max_tension,
        steps: s.state.step - step0,
        bonds_broken_by_kind: by_kind,
        ice_bonds_formed: formed,
        ice_bonds_intact: intact,
        frost_growth_taken,
        weakening_multiplier: if physical {
            rr.tensile_pa / (m.rock_rock.bond_tensile_strength_mpa * 1e6)
        } else {
            1.0
        },
        ice_bond_strength_pa: if physical {
            m.ice_bonds.ice_strength_pa(st.temperature_c)
        } else {
            0.0
        },
        adhesion_bond_strength_pa: if physical {
            m.ice_bonds.adhesion_pa(st.temperature_c)
        } else {
            0.0
        },
    }
}

fn water_volume(s: &Solver) -> f64 {
    let p = &s.state.particles;
    (0..p.len())
        .filter(|&i| p.phase[i] == Phase::Water)
        .map(|i| crate::particles::sphere_volume(p.radius_m[i]))
        .sum()
}

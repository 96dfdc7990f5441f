//! A [`DemState`] saved as JSON and read back resumes the run: the resumed
//! solver, whose scratch is built afresh, steps to the bits of the original
//! when the original rebuilds its scratch at the same step.

use super::state::DemState;
use super::step::Solver;
use super::test_scenes::bonded_lattice;

/// Everything the comparison covers: the step's words, the cracks, the
/// energy account and the time step, as bits.
fn bits(s: &Solver) -> Vec<u64> {
    let st = &s.state;
    let d = st.dissipation();
    let mut w = st.state_words();
    w.extend(
        st.cracks
            .iter()
            .flat_map(|c| [c.step, c.time_s.to_bits(), c.position_m.x.to_bits()]),
    );
    w.extend(
        [
            d.initial_j,
            d.wall_work_j,
            d.external_j,
            d.damping_j(),
            st.energy_budget_j,
            st.dt_s,
            st.critical_dt_s,
        ]
        .map(f64::to_bits),
    );
    w
}

#[test]
fn a_saved_state_resumes_to_the_same_bits() {
    // Bonds break and contacts slide from the first steps on.
    let mut original = bonded_lattice(12, 1.998e-3, 2e-6, 0.4, 11);
    for _ in 0..60 {
        original.step().unwrap();
    }
    let saved = serde_json::to_string(&original.state).unwrap();
    let state: DemState = serde_json::from_str(&saved).unwrap();
    assert_eq!(
        serde_json::to_string(&state).unwrap(),
        saved,
        "JSON round trip"
    );
    let mut resumed = Solver::resume(state, original.config.clone()).unwrap();
    // The original rebuilds its scratch at its next step, as the resumed
    // solver did when it was built.
    original.scratch.stale = true;
    let cracks_before = original.state.cracks.len();
    for step in 0..120 {
        original.step().unwrap();
        resumed.step().unwrap();
        assert!(
            bits(&original) == bits(&resumed),
            "the resumed run differs {} steps after the save",
            step + 1
        );
    }
    assert!(
        original.state.cracks.len() > cracks_before,
        "bonds broke after the save"
    );
}

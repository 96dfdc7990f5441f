//! The stage contract: defaults validate, params round-trip through JSON and
//! reject unknown keys, schemas generate.

use frostrock_dem::{BenchParams, CalibrateParams, FreezeParams, PackParams, UcsParams, Validate};

#[test]
fn defaults_validate_and_round_trip() {
    PackParams::default().validate().unwrap();
    FreezeParams::default().validate().unwrap();
    UcsParams::default().validate().unwrap();
    CalibrateParams::default().validate().unwrap();
    BenchParams::default().validate().unwrap();
    let p: PackParams =
        serde_json::from_str(&serde_json::to_string(&PackParams::default()).unwrap()).unwrap();
    assert_eq!(p, PackParams::default());
    let f: FreezeParams = serde_json::from_str("{\"mode\": \"transient\"}").unwrap();
    assert_eq!(f.path, FreezeParams::default().path);
    assert!(
        serde_json::from_str::<UcsParams>("{\"strain_rate\": 1.0}").is_err(),
        "unknown keys are rejected"
    );
}

#[test]
fn schemas_generate_with_ranges() {
    let s = serde_json::to_string(&schemars::schema_for!(PackParams)).unwrap();
    assert!(s.contains("radius_mm") && s.contains("maximum"));
    for s in [
        serde_json::to_string(&schemars::schema_for!(FreezeParams)).unwrap(),
        serde_json::to_string(&schemars::schema_for!(UcsParams)).unwrap(),
        serde_json::to_string(&schemars::schema_for!(CalibrateParams)).unwrap(),
        serde_json::to_string(&schemars::schema_for!(frostrock_dem::UcsResult)).unwrap(),
        serde_json::to_string(&schemars::schema_for!(frostrock_dem::FrozenSpecimen)).unwrap(),
    ] {
        assert!(s.len() > 100);
    }
}

#[test]
fn ice_above_zero_is_rejected_naming_the_path_entry() {
    let mut f = FreezeParams::default();
    f.path[0].ice_fraction = 0.5;
    assert_eq!(f.validate().unwrap_err().field, "path[0].ice_fraction");
}

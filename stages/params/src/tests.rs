use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::Serialize;

use crate::{key, ParamError, Validate};

#[derive(Serialize, JsonSchema, Clone)]
#[serde(tag = "law", rename_all = "snake_case")]
enum Law {
    Wide {
        #[schemars(range(min = 0.0, max = 100.0))]
        max_nm: f64,
    },
    Narrow {
        #[schemars(range(min = 1.0, max = 2.0))]
        max_nm: f64,
    },
    Off,
}

#[derive(Serialize, JsonSchema, Clone)]
#[serde(rename_all = "snake_case")]
enum Outer {
    Plain,
    Scaled(#[schemars(range(min = 1, max = 9))] u32),
}

#[derive(Serialize, JsonSchema, Clone)]
struct Inner {
    #[schemars(range(min = 0.5, max = 1.0))]
    share: f64,
    #[schemars(extend("exclusiveMinimum" = 0.0))]
    width_m: Option<f64>,
}

#[derive(Serialize, JsonSchema, Clone)]
struct Params {
    #[schemars(range(min = -100.0, max = 100.0))]
    temperature_c: f64,
    #[schemars(range(min = 10, max = 1000))]
    steps: u64,
    #[schemars(range(min = 1e-9, max = 1.0))]
    ratio: Option<f64>,
    #[schemars(inner(range(min = 0.0, max = 0.9)))]
    cut: [f64; 2],
    inner: Inner,
    maybe: Option<Inner>,
    points: Vec<Inner>,
    targets: BTreeMap<String, Inner>,
    law: Law,
    outer: Outer,
    free: f64,
}

impl Validate for Inner {}

impl Validate for Params {
    fn rules(&self, at: &str) -> Result<(), ParamError> {
        if self.cut[1] < self.cut[0] {
            return Err(ParamError::new(
                key(at, "cut[1]"),
                "must not be below cut[0]",
            ));
        }
        Ok(())
    }
}

fn good() -> Params {
    let inner = Inner {
        share: 0.75,
        width_m: None,
    };
    Params {
        temperature_c: -10.0,
        steps: 100,
        ratio: None,
        cut: [0.1, 0.2],
        inner: inner.clone(),
        maybe: None,
        points: vec![inner.clone(), inner.clone()],
        targets: [("dry".to_string(), inner)].into_iter().collect(),
        law: Law::Narrow { max_nm: 1.5 },
        outer: Outer::Scaled(3),
        free: 1e300,
    }
}

fn err(p: &Params) -> (String, String) {
    let e = p.validate().unwrap_err();
    (e.field, e.message)
}

#[test]
fn good_params_pass() {
    good().validate().unwrap();
    let mut p = good();
    p.law = Law::Off;
    p.outer = Outer::Plain;
    p.maybe = Some(Inner {
        share: 1.0,
        width_m: Some(1e-30),
    });
    p.validate().unwrap();
}

#[test]
fn a_number_outside_names_its_key_and_range() {
    let mut p = good();
    p.temperature_c = -100.5;
    assert_eq!(
        err(&p),
        (
            "temperature_c".into(),
            "must be in [-100, 100], got -100.5".into()
        )
    );
    let mut p = good();
    p.steps = 1001;
    assert_eq!(
        err(&p),
        ("steps".into(), "must be in [10, 1000], got 1001".into())
    );
    let mut p = good();
    p.ratio = Some(2.0);
    assert_eq!(
        err(&p),
        ("ratio".into(), "must be in [1e-9, 1], got 2".into())
    );
}

#[test]
fn nan_and_infinity_are_rejected_even_inside_an_option() {
    let mut p = good();
    p.ratio = Some(f64::NAN);
    assert_eq!(
        err(&p),
        (
            "ratio".into(),
            "must be a finite number in [1e-9, 1], got NaN".into()
        )
    );
    let mut p = good();
    p.free = f64::INFINITY;
    assert_eq!(
        err(&p),
        ("free".into(), "must be a finite number, got inf".into())
    );
}

#[test]
fn nested_tables_lists_maps_and_options_are_walked() {
    let mut p = good();
    p.inner.share = 0.4;
    assert_eq!(err(&p).0, "inner.share");
    let mut p = good();
    p.points[1].share = 2.0;
    assert_eq!(err(&p).0, "points[1].share");
    let mut p = good();
    p.targets.get_mut("dry").unwrap().share = 0.0;
    assert_eq!(err(&p).0, "targets.dry.share");
    let mut p = good();
    p.maybe = Some(Inner {
        share: 0.6,
        width_m: Some(0.0),
    });
    assert_eq!(
        err(&p),
        ("maybe.width_m".into(), "must be > 0, got 0".into())
    );
    let mut p = good();
    p.cut = [0.95, 0.5];
    assert_eq!(
        err(&p),
        ("cut[0]".into(), "must be in [0, 0.9], got 0.95".into())
    );
}

#[test]
fn an_enum_variant_is_checked_against_its_own_schema() {
    let mut p = good();
    p.law = Law::Narrow { max_nm: 50.0 };
    assert_eq!(
        err(&p),
        ("law.max_nm".into(), "must be in [1, 2], got 50".into())
    );
    p.law = Law::Wide { max_nm: 50.0 };
    p.validate().unwrap();
    p.law = Law::Wide { max_nm: 150.0 };
    assert_eq!(err(&p).0, "law.max_nm");
    let mut p = good();
    p.outer = Outer::Scaled(10);
    assert_eq!(
        err(&p),
        ("outer.scaled".into(), "must be in [1, 9], got 10".into())
    );
}

#[test]
fn rules_run_after_the_ranges_and_below_their_table() {
    let mut p = good();
    p.cut = [0.3, 0.2];
    assert_eq!(err(&p).0, "cut[1]");
    assert_eq!(p.validate_at("blast").unwrap_err().field, "blast.cut[1]");
    p.temperature_c = 200.0;
    assert_eq!(
        p.validate_at("blast").unwrap_err().field,
        "blast.temperature_c"
    );
}

#[test]
fn numbers_read_plainly_or_in_exponent_form() {
    use crate::number;
    assert_eq!(number(1e6), "1e6");
    assert_eq!(number(1e-6), "1e-6");
    assert_eq!(number(0.01), "0.01");
    assert_eq!(number(25000.0), "25000");
    assert_eq!(number(0.0), "0");
    assert_eq!(number(-1.5e7), "-1.5e7");
}

#[test]
fn a_blank_name_is_refused_by_its_key() {
    use crate::check_not_blank;
    check_not_blank("", [("label", "dry"), ("axis", "temperature_c")]).unwrap();
    let e = check_not_blank("summary", [("label", "dry"), ("axis", "  ")]).unwrap_err();
    assert_eq!(e.field, "summary.axis");
    assert_eq!(e.message, "must not be empty");
}

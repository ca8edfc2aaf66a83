//! Tests of the spec: parsing, units, and errors that name the file, line and key.

use super::*;
use crate::format::show;
use proptest::prelude::*;

const K1: &str = r#"
name = "t"
[capsule]
sliders = 12
pitch_radius_mm = 10.0
contact_inner_radius_mm = 9.0
[law]
family = "oscar"
jumps = 1
stroke_mm = 10.0
advance_fraction = 0.085
dwell_fraction = 0.005714
"#;

fn err(src: &str) -> SpecError {
    parse(Path::new("s.toml"), src, "s").unwrap_err()
}

#[test]
fn spec_parses_and_converts_units() {
    let d = parse(Path::new("s.toml"), K1, "s").unwrap();
    assert_eq!(d.sliders, 12);
    assert_eq!(d.pitch_radius, 0.01);
    assert_eq!(d.inner_radius, 0.009);
    assert_eq!(d.outer_radius, 0.01);
    assert!((d.law.stroke() - 0.01).abs() < 1e-15);
    assert_eq!(d.friction_limit, 0.14);
}

#[test]
fn spec_range_errors_name_line_and_key() {
    let e = err(&K1.replace("advance_fraction = 0.085", "advance_fraction = 1.2"));
    assert_eq!(e.key.as_deref(), Some("law.advance_fraction"));
    assert_eq!(e.at, Some((11, 1)));
    let e = err(&K1.replace("sliders = 12", "sliders = 0"));
    assert_eq!(e.key.as_deref(), Some("capsule.sliders"));
    assert_eq!(e.at, Some((4, 1)));
}

#[test]
fn spec_serde_errors_name_key() {
    let e = err(&K1.replace("sliders = 12", "sliders = 12\nslidres = 3"));
    assert_eq!(e.key.as_deref(), Some("capsule.slidres"));
    assert_eq!(e.at.unwrap().0, 5);
    assert!(
        e.message
            .starts_with("unknown key `slidres`: did you mean `sliders`?"),
        "{}",
        e.message
    );
    let e = err(&K1.replace("stroke_mm = 10.0", "stroke_mm = \"ten\""));
    assert_eq!(e.key.as_deref(), Some("law.stroke_mm"));
    let e = err(&K1.replace("[law]", "[law"));
    assert!(e.at.is_some());
}

proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(400))]
    /// Any number in any numeric slot, or any line deleted: an answer, never a panic.
    #[test]
    fn spec_never_panics_on_mutated_numbers(
        slot in 0usize..8,
        value in prop_oneof![
            any::<f64>().prop_map(|v| format!("{v:?}")),
            (-1_000_000i64..1_000_000).prop_map(|v| v.to_string()),
            Just("nan".to_string()),
            Just("-inf".to_string()),
            Just("1e308".to_string()),
            "[a-z\\[\\]\"=., 0-9]{0,12}",
        ],
        drop_line in 0usize..20,
    ) {
        let numbers = ["12", "10.0", "9.0", "1", "10.0", "0.085", "0.005714", "0.0"];
        let keys = ["sliders", "pitch_radius_mm", "contact_inner_radius_mm", "jumps", "stroke_mm",
            "advance_fraction", "dwell_fraction", "blend_mm"];
        let mut src = K1.to_string() + "blend_mm = 0.0\n";
        let from = format!("{} = {}", keys[slot], numbers[slot]);
        src = src.replace(&from, &format!("{} = {value}", keys[slot]));
        let dropped: Vec<&str> = src.lines().enumerate().filter(|(i, _)| *i != drop_line).map(|(_, l)| l).collect();
        for text in [src.clone(), dropped.join("\n")] {
            if let Err(e) = parse(Path::new("s.toml"), &text, "s") {
                prop_assert!(!e.message.is_empty());
                prop_assert!(e.at.is_some(), "no line for {e} in\n{text}");
            }
        }
    }
}

const BODY: &str =
    "[cam_body]\ninner_radius_mm = 6.0\nouter_radius_mm = 12.0\nbase_height_mm = 4.0\n";

#[test]
fn spec_fit_tolerance_is_checked_at_load_with_its_key_and_line() {
    let with = |extra: &str| format!("{K1}{BODY}{extra}");
    let d = parse(Path::new("s.toml"), &with(""), "s").unwrap();
    assert_eq!(d.export.unwrap().fit_tolerance, 5e-7);
    let src = with("[export]\nfit_tolerance_mm = 0.002\n");
    let ex = parse(Path::new("s.toml"), &src, "s")
        .unwrap()
        .export
        .unwrap();
    assert!((ex.fit_tolerance - 2e-6).abs() < 1e-21);
    // a law of lines and arcs does not fit anything: a fit tolerance above the path's is fine
    let src = with("[export]\npath_tolerance_mm = 0.0001\nfit_tolerance_mm = 0.05\n");
    assert!(parse(Path::new("s.toml"), &src, "s").is_ok());
    for bad in ["0", "-0.001", "1e-7", "0.5", "nan"] {
        let e = err(&with(&format!("[export]\nfit_tolerance_mm = {bad}\n")));
        assert_eq!(e.key.as_deref(), Some("export.fit_tolerance_mm"), "{bad}");
        assert_eq!(e.at, Some((18, 1)), "{bad}");
        assert!(
            e.message.ends_with("must lie from 0.000001 mm to 0.1 mm"),
            "{bad}: {}",
            e.message
        );
    }
    let key = crate::keys::input_key("fit tolerance");
    assert_eq!(key, Some(crate::keys::SpecKey::FitTolerance));
    assert_eq!(
        crate::keys::SpecKey::FitTolerance.as_str(),
        "export.fit_tolerance_mm"
    );
}

#[test]
fn spec_export_settings_are_checked_at_load_in_spec_units() {
    let with = |extra: &str| format!("{K1}{BODY}{extra}");
    let d = parse(Path::new("s.toml"), &with(""), "s").unwrap();
    let ex = d.export.unwrap();
    assert_eq!(ex.table_step, 10f64.to_radians());
    assert_eq!(ex.path_tolerance, 1e-6);
    assert!((ex.feed - 20e-3 / 60.0).abs() < 1e-18);
    // the bounds pass the export's own checks
    let src = with("[export]\ntable_step_deg = 0.001\nchordal_tolerance_mm = 0.0001\n");
    let ex = parse(Path::new("s.toml"), &src, "s")
        .unwrap()
        .export
        .unwrap();
    assert!(ex.table_step >= export::toolpath::MIN_STEP);
    assert!(ex.chordal_tolerance >= export::stl::MIN_TOLERANCE);
    let e = err(&with("[export]\ntable_step_deg = 0.0005\n"));
    assert_eq!(e.key.as_deref(), Some("export.table_step_deg"));
    assert_eq!(e.at, Some((18, 1)));
    assert_eq!(e.message, "0.0005° must lie from 0.001° to 10°");
    let e = err(&with("[export]\ntable_step_deg = 10.5\n"));
    assert_eq!(e.message, "10.5° must lie from 0.001° to 10°");
    let e = err(&with("[export]\nchordal_tolerance_mm = 1e-9\n"));
    assert_eq!(e.key.as_deref(), Some("export.chordal_tolerance_mm"));
    assert!(
        e.message
            .starts_with("1e-9 mm must lie from 0.0001 mm to 1 mm ("),
        "{e}"
    );
    let e = err(&with("[export]\npath_tolerance_mm = 0.00001\n"));
    assert_eq!(e.key.as_deref(), Some("export.path_tolerance_mm"));
    assert_eq!(e.message, "0.00001 mm must lie from 0.0001 mm to 0.1 mm");
    let e = err(&with("[export]\nfeed_mm_per_min = 0.0\n"));
    assert_eq!(e.key.as_deref(), Some("export.feed_mm_per_min"));
    assert!(
        e.message
            .starts_with("0 mm/min must lie in [0.01, 10000] mm/min"),
        "{e}"
    );
    for (feed, ok) in [
        (0.0099, false),
        (0.01, true),
        (10_000.0, true),
        (10_000.5, false),
    ] {
        let r = parse(
            Path::new("s.toml"),
            &with(&format!("[export]\nfeed_mm_per_min = {feed:?}\n")),
            "s",
        );
        assert_eq!(r.is_ok(), ok, "feed {feed}");
    }
    let src = with("[export]\npath_tolerance_mm = 0.0001\nfeed_mm_per_min = 60\n");
    let ex = parse(Path::new("s.toml"), &src, "s")
        .unwrap()
        .export
        .unwrap();
    assert!(ex.path_tolerance >= export::toolpath::MIN_PATH_TOLERANCE);
    assert!((ex.feed - 1e-3).abs() < 1e-15);
    let e = err(&with("[export]\nchordal_tolerance_mm = 1.5\n"));
    assert_eq!(e.message, "1.5 mm must lie from 0.0001 mm to 1 mm");
    let e = err(&with("").replace("base_height_mm = 4.0", "base_height_mm = 1e-9"));
    assert_eq!(e.key.as_deref(), Some("cam_body.base_height_mm"));
    assert_eq!(e.at, Some((16, 1)));
    assert!(e.message.starts_with("1e-9 mm is too low"), "{e}");
    assert!(
        e.message
            .ends_with("use a base height of at least 0.001 mm"),
        "{e}"
    );
    // a rounded tip lowers the surface below h = 0 by its radius
    let e = err(&with("[follower]\ntip_radius_mm = 0.5\n")
        .replace("base_height_mm = 4.0", "base_height_mm = 0.4")
        .replace(
            "dwell_fraction = 0.005714",
            "dwell_fraction = 0.005714\nblend_mm = 0.5",
        ));
    assert!(e.message.contains("comes down to -0.1 mm"), "{e}");
    assert!(e.message.ends_with("at least 0.501 mm"), "{e}");
    let e = err(&with("").replace("inner_radius_mm = 6.0", "inner_radius_mm = 9.5"));
    assert_eq!(e.key.as_deref(), Some("cam_body.inner_radius_mm"));
    assert_eq!(
        e.message,
        "9.5 mm: the bore must not cut into the sliders' contact footprint 9–10 mm"
    );
    let e = err(&with("").replace("outer_radius_mm = 12.0", "outer_radius_mm = 9.8"));
    assert_eq!(e.key.as_deref(), Some("cam_body.outer_radius_mm"));
}

#[test]
fn spec_toml_errors_name_the_key() {
    let e = err(&K1.replace("sliders = 12", "sliders = 12\nsliders = 13"));
    assert_eq!(e.key.as_deref(), Some("capsule.sliders"));
    assert_eq!(e.at, Some((5, 1)));
    assert_eq!(
        e.message,
        "duplicate key: it is given a second time here (first at line 4); give each key once"
    );
    let e = err(&format!("{K1}[capsule]\nsliders = 3\n"));
    assert_eq!(e.key.as_deref(), Some("capsule"));
    assert_eq!(e.at, Some((13, 2)));
    assert!(e.message.starts_with("duplicate section: [capsule]"), "{e}");
    let e = err("");
    assert_eq!(e.key.as_deref(), Some("capsule"));
    assert_eq!(e.at, Some((1, 1)));
    assert_eq!(
        e.message,
        "the [capsule] section is required but missing: add it"
    );
    let e = err(&K1.replace("pitch_radius_mm = 10.0\n", ""));
    assert_eq!(e.key.as_deref(), Some("capsule.pitch_radius_mm"));
    assert_eq!(e.message, "is required in [capsule] but missing");
}

#[test]
fn spec_numbers_in_messages_are_readable() {
    assert_eq!(show(1e-9), "1e-9");
    assert_eq!(show(1e308), "1e308");
    assert_eq!(show(0.5), "0.5");
    assert_eq!(show(-9.0), "-9");
    assert_eq!(show(0.0), "0");
    let e = err(&K1.replace("stroke_mm = 10.0", "stroke_mm = 1e308"));
    assert_eq!(e.message, "1e308 mm is beyond the sanity limit of 1000 mm");
}

#[test]
fn spec_at_key_locates_or_points_at_the_end() {
    let dir = std::env::temp_dir().join(format!("camforge-at-key-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("s.toml");
    std::fs::write(&f, K1).unwrap();
    let e = SpecError::at_key(&f, "law.stroke_mm", "x");
    assert_eq!(e.at, Some((10, 1)));
    let e = SpecError::at_key(&f, "spring", "x");
    assert_eq!(e.at, Some((13, 1)));
    let e = SpecError::at_key(&dir.join("missing.toml"), "spring", "x");
    assert_eq!(e.at, None);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn spec_polyline_corners_are_two_numbers() {
    let poly = K1
        .replace(
            "jumps = 1\nstroke_mm = 10.0\nadvance_fraction = 0.085\ndwell_fraction = 0.005714\n",
            "points = [[0.0, 0.0, 1.0], [300.0, 10.0], [330.0, 0.0]]\n",
        )
        .replace("family = \"oscar\"", "family = \"polyline\"");
    let e = err(&poly);
    assert_eq!(e.key.as_deref(), Some("law.points[0]"));
    assert_eq!(e.at, Some((9, 11)));
    assert_eq!(
        e.message,
        "corner 0 has 3 numbers: a corner is two numbers, [θ in degrees, h in mm]"
    );
    let e = err(&poly.replace("[0.0, 0.0, 1.0], [300.0, 10.0]", "[0.0, 0.0], [300.0]"));
    assert_eq!(e.key.as_deref(), Some("law.points[1]"));
    assert!(e.message.starts_with("corner 1 has 1 number:"), "{e}");
}

#[test]
fn spec_polyline_and_family_keys() {
    let poly = K1
        .replace(
            "jumps = 1\nstroke_mm = 10.0\nadvance_fraction = 0.085\ndwell_fraction = 0.005714\n",
            "points = [[0.0, 0.0], [300.0, 10.0], [330.0, 0.0]]\nblends_mm = [0.0, 0.3, 0.2]\n",
        )
        .replace("family = \"oscar\"", "family = \"polyline\"");
    let d = parse(Path::new("s.toml"), &poly, "s").unwrap();
    assert!(matches!(d.law_kind, LawKind::Polyline { corners: 3 }));
    let e = err(&poly.replace(
        "blends_mm = [0.0, 0.3, 0.2]",
        "blends_mm = [0.0, 30.0, 0.2]",
    ));
    assert_eq!(e.key.as_deref(), Some("law.blends_mm[1]"));
    let e = err(&poly.replace("[300.0, 10.0]", "[300.0, -1.0]"));
    assert_eq!(e.key.as_deref(), Some("law.points[1]"));
    let e = err(&K1.replace("jumps = 1", "jumps = 1\npoints = [[0.0, 0.0], [1.0, 1.0]]"));
    assert_eq!(e.key.as_deref(), Some("law.points"));
    assert!(e.message.contains("not a key of family"));
}

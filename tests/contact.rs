//! End-to-end tests of the contact stress (issue 20): the `contact` object of `analyze` and
//! `torque`, the knife edge's note, and the optimiser's `max_contact_stress_mpa`.

mod common;
use common::*;

const KEYS: [&str; 8] = [
    "max_pressure_mpa",
    "max_pressure_at_deg",
    "half_width_um",
    "max_shear_mpa",
    "shear_depth_um",
    "yield_margin",
    "life_cycles",
    "life_hours",
];

#[test]
fn contact_keys_in_analyze_and_torque() {
    let a = json(&["analyze", "examples/oscar-contact.toml", "--json"]);
    let t = json(&["torque", "examples/oscar-contact.toml", "--json"]);
    for c in [&a["contact"], &t["contact"]] {
        for k in KEYS {
            assert!(c[k].is_number(), "{k}: {c}");
        }
        assert_eq!(c["cam_material"], "7075-T6");
        assert_eq!(c["tip_material"], "steel");
        // the crest fillet (1.2 mm under a 1 mm tip) is where it yields
        assert!(c["yields"].as_bool().unwrap());
        assert!((c["cam_radius_mm"].as_f64().unwrap() - 0.2).abs() < 1e-9);
        let series = c["pressure_mpa"].as_array().unwrap();
        let max = c["max_pressure_mpa"].as_f64().unwrap();
        assert!(
            series
                .iter()
                .all(|p| p.as_f64().unwrap() <= max * (1.0 + 1e-12))
        );
    }
    assert_eq!(
        a["contact"]["max_pressure_mpa"],
        t["contact"]["max_pressure_mpa"]
    );
    // the paper's cam: a knife edge has no contact stress, and says why
    let k1 = json(&["analyze", "examples/oscar-k1.toml", "--json"]);
    assert!(k1["contact"].is_null());
    assert!(
        k1["contact_note"]
            .as_str()
            .unwrap()
            .contains("follower.tip_radius_mm")
    );
}

#[test]
fn optimize_honours_the_contact_stress_limit() {
    let v = json(&["optimize", "examples/oscar-contact.toml", "--json"]);
    assert_eq!(v["status"], "optimal");
    let check = v["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["limit"] == "max_contact_stress_mpa")
        .expect("the verification checks the limit")
        .clone();
    assert_eq!(check["ok"], true);
    assert!(check["value"].as_f64().unwrap() <= 840.0);
    assert!(
        v["binding"]
            .as_array()
            .unwrap()
            .iter()
            .any(|b| b["limit"] == "max_contact_stress_mpa"
                && b["gain_per_unit"].as_f64().unwrap() > 0.0),
        "{}",
        v["binding"]
    );
    // the optimum re-analysed from its emitted spec meets the limit on the exact figure
    let dir = std::env::temp_dir().join(format!("camforge-contact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let best = dir.join("best.toml");
    let best = best.to_str().unwrap();
    camforge_ok(&[
        "optimize",
        "examples/oscar-contact.toml",
        "--emit-spec",
        best,
    ]);
    let a = json(&["analyze", best, "--json"]);
    let p = a["contact"]["max_pressure_mpa"].as_f64().unwrap();
    assert!(p <= 840.0 * (1.0 + 1e-9), "{p}");
    assert!(a["contact"]["yield_margin"].as_f64().unwrap() >= 1.0 - 1e-9);
}

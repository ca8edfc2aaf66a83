//! The report's one line on the free capsule (`locomotion.json`).

use crate::format::significant as sig;
use crate::json::LocomoteReport;

/// The free capsule in one sentence: each model's speed at the spec's load and stall load,
/// next to the paper's 3.08 mm/s and 0.85 N.
pub fn line(r: &LocomoteReport) -> String {
    let model = |name: &str, m: &crate::json::locomote::ModelLocomotion| match (
        m.speed_mm_s,
        m.stall_load_n,
    ) {
        (Some(v), Some(s)) => format!("{name} {} mm/s, stall load {} N", sig(v), sig(s)),
        (Some(v), None) => format!("{name} {} mm/s (no stall load)", sig(v)),
        _ => format!("{name} does not settle ({})", m.status),
    };
    format!(
        "Free capsule at {} rpm under {} N (simulated, `locomotion.json`, `speed-load.svg`): {}; {} (the paper measured 3.08 mm/s crawling and 0.85 N clamped; it gives neither its cam speed nor its load).",
        sig(r.rpm),
        sig(r.load_n),
        model("kv-coulomb", &r.models.kv_coulomb),
        model("paper", &r.models.paper)
    )
}

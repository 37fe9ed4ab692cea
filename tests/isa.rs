//! `shgen isa` on RADV's null devices for RDNA2 (navi21) and RDNA3 (gfx1100):
//! the register budgets that the light-list functions are generated to fit,
//! and the IR's live-value measure against ACO's pre-scheduling count. The
//! driver comes with mesa-vulkan-drivers, which the test command installs;
//! a missing driver fails these tests.

mod common;

use common::binary::{failure, shgen};
use serde_json::Value;

/// The rows of `shgen isa ARGS --format json`.
fn isa(args: &[&str]) -> Vec<Value> {
    let mut all = vec!["isa", "--format", "json"];
    all.extend(args);
    let output = shgen(&all);
    assert!(
        output.status.success(),
        "shgen {all:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice::<Vec<Value>>(&output.stdout).expect("JSON rows")
}

fn stat(row: &Value, name: &str) -> f64 {
    row["statistics"]
        .as_array()
        .expect("statistics")
        .iter()
        .find(|s| s["name"] == name)
        .and_then(|s| s["value"].as_f64())
        .unwrap_or_else(|| panic!("no {name} in {row}"))
}

fn label(row: &Value) -> String {
    format!(
        "{} {} at {} bands through {}",
        row["target"], row["subject"], row["bands"], row["front"]
    )
}

#[test]
fn the_two_light_pass_at_9_bands_fits_in_128_vgprs_without_spills() {
    let rows = isa(&[
        "--bands",
        "9",
        "--subjects",
        "passes",
        "--lights",
        "2",
        "--probe",
        "without",
    ]);
    assert_eq!(rows.len(), 4, "two families, two front ends");
    for row in &rows {
        assert!(
            stat(row, "VGPRs") <= 128.0,
            "{}: {} VGPRs",
            label(row),
            stat(row, "VGPRs")
        );
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
        assert_eq!(stat(row, "Spilled SGPRs"), 0.0, "{}", label(row));
    }
    let navi21: Vec<&Value> = rows.iter().filter(|r| r["target"] == "navi21").collect();
    for row in navi21 {
        assert!(
            stat(row, "Subgroups per SIMD") >= 8.0,
            "{}: 8 waves per SIMD",
            label(row)
        );
    }
}

#[test]
fn no_pass_of_sphere_lights_spills_at_1_to_9_bands() {
    let rows = isa(&[
        "--bands",
        "1..=9",
        "--subjects",
        "passes",
        "--probe",
        "without",
    ]);
    assert_eq!(rows.len(), 2 * 2 * 9 * 4);
    for row in &rows {
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
        assert_eq!(stat(row, "Spilled SGPRs"), 0.0, "{}", label(row));
        assert_eq!(stat(row, "Scratch size"), 0.0, "{}", label(row));
    }
}

#[test]
fn passes_with_the_probe_keep_every_sgpr_in_registers() {
    let rows = isa(&[
        "--bands",
        "3,6,9",
        "--subjects",
        "passes",
        "--lights",
        "1,2",
        "--probe",
        "with",
    ]);
    for row in &rows {
        assert_eq!(stat(row, "Spilled SGPRs"), 0.0, "{}", label(row));
    }
    // Up to 8 bands, no VGPR spills either, on both families.
    for row in rows.iter().filter(|r| r["bands"].as_u64() < Some(9)) {
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
    }
}

/// The functions whose live values the driver's pre-scheduling count does
/// not follow: mul_cos's rows, which ACO keeps more of live than the order
/// shgen emits (docs/isa.md).
const UNFOLLOWED: [&str; 2] = ["sh_mul_cos kernel", "sh_mul_cos_rgb kernel"];

#[test]
fn the_ir_live_values_follow_the_driver_pre_scheduling_vgprs() {
    let rows = isa(&[
        "--bands",
        "3,6,9",
        "--subjects",
        "kernels",
        "--family",
        "navi21",
        "--front",
        "naga",
    ]);
    let mut compared = 0;
    for row in &rows {
        let pre = stat(row, "Pre-Sched VGPRs");
        let live = row["ir_live"]
            .as_f64()
            .expect("a kernel has its IR live count");
        // 256 is ACO's ceiling: the count is then a bound, not a measure.
        if pre >= 250.0 || UNFOLLOWED.iter().any(|u| row["subject"] == *u) {
            continue;
        }
        let within = (live - pre).abs() <= (0.15 * pre).max(3.0);
        assert!(
            within,
            "{}: IR {live} live values, driver {pre} VGPRs",
            label(row)
        );
        compared += 1;
    }
    assert!(compared >= 60, "compared {compared} functions");
}

#[test]
fn an_unknown_family_is_one_line_and_exit_2() {
    let output = shgen(&[
        "isa",
        "--family",
        "no-such-family",
        "--subjects",
        "passes",
        "--lights",
        "1",
        "--probe",
        "without",
        "--bands",
        "2",
    ]);
    let (code, text) = failure(&output);
    assert_eq!(code, 2, "{text}");
    assert!(
        text.contains("unknown AMD family 'no-such-family'"),
        "{text}"
    );
}

//! `shgen isa` on RADV's null devices for RDNA2 (navi21) and RDNA3 (gfx1100):
//! the register budgets that the light-list functions are generated to fit,
//! and the IR's live-value measure against ACO's pre-scheduling count. The
//! driver comes with mesa-vulkan-drivers, which the test command installs;
//! a missing driver fails these tests.

use crate::common;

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

/// Every engine-like pass at 1..9 bands with 1, 2, 4 or 8 sphere lights,
/// with and without the probe, on both families: through naga at every band
/// count, and through glslang at 9 bands, where the registers run out first
/// (glslang's pipelines take RADV 25 times as long to compile, and give the
/// same statistics: docs/isa.md).
#[test]
fn no_engine_pass_spills_and_each_light_costs_at_most_600_cycles() {
    let mut rows = isa(&[
        "--bands",
        "1..=9",
        "--subjects",
        "passes",
        "--front",
        "naga",
    ]);
    assert_eq!(rows.len(), 2 * 9 * 4 * 2);
    // Through glslang, which RADV takes 25 times as long over, the light
    // counts the budgets below read.
    rows.extend(isa(&[
        "--bands",
        "9",
        "--subjects",
        "passes",
        "--front",
        "glslang",
        "--lights",
        "1,2,8",
    ]));
    for row in &rows {
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
        assert_eq!(stat(row, "Spilled SGPRs"), 0.0, "{}", label(row));
        assert_eq!(stat(row, "Scratch size"), 0.0, "{}", label(row));
    }
    // The 2-light pass at 9 bands, with and without the probe, through both
    // front ends: at most 128 VGPRs, and 8 waves on RDNA2.
    let two_lights = rows
        .iter()
        .filter(|r| r["bands"] == 9 && r["lights"] == 2)
        .collect::<Vec<_>>();
    assert_eq!(two_lights.len(), 2 * 2 * 2, "families, front ends, probe");
    for row in two_lights {
        assert!(
            stat(row, "VGPRs") <= 128.0,
            "{}: {} VGPRs",
            label(row),
            stat(row, "VGPRs")
        );
        if row["target"] == "navi21" {
            assert!(
                stat(row, "Subgroups per SIMD") >= 8.0,
                "{}: 8 waves per SIMD",
                label(row)
            );
        }
    }
    // At 9 bands, each sphere light beyond the first, by ACO's estimate.
    let at_nine = |row: &&Value| row["bands"] == 9;
    for one in rows.iter().filter(at_nine).filter(|r| r["lights"] == 1) {
        let eight = rows
            .iter()
            .filter(at_nine)
            .find(|r| {
                r["lights"] == 8
                    && r["probe"] == one["probe"]
                    && r["target"] == one["target"]
                    && r["front"] == one["front"]
            })
            .expect("the 8-light pass");
        let per_light = (stat(eight, "Inverse Throughput") - stat(one, "Inverse Throughput")) / 7.0;
        assert!(
            per_light <= 600.0,
            "{}: {per_light} cycles per light",
            label(one)
        );
    }
}

/// Kernels that hold at most this many VGPRs are far below the 64 that
/// keep RDNA2 at 16 waves per SIMD.
const SMALL_KERNEL_VGPRS: f64 = 48.0;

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
        let live = row["ir_live"]
            .as_f64()
            .expect("a kernel has its IR live count");
        // At ACO's ceiling of 256 the pre-scheduling count is a bound; what
        // the driver had to hold is then what it allocated and what it spilled.
        let pre = stat(row, "Pre-Sched VGPRs");
        let held = if pre >= 250.0 {
            stat(row, "VGPRs") + stat(row, "Spilled VGPRs")
        } else {
            pre
        };
        let tolerance = (0.15 * held).max(3.0);
        // Below SMALL_KERNEL_VGPRS the driver is far from any budget, and
        // keeps whole the vec4s it loads a kernel's record in (a record of
        // 27 floats is 7 loads): it may hold more than the IR needs, never
        // the IR more than the driver.
        let within = if held <= SMALL_KERNEL_VGPRS {
            live <= held + tolerance
        } else {
            (live - held).abs() <= tolerance
        };
        assert!(
            within,
            "{}: IR {live} live values, driver {held} VGPRs",
            label(row)
        );
        compared += 1;
    }
    assert!(compared >= 87, "compared {compared} functions");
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

#[test]
fn the_scene_shader_is_a_subject_of_its_own() {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml");
    let rows = isa(&["--scene", scene]);
    assert_eq!(
        rows.len(),
        4,
        "two families, two front ends, the scene alone"
    );
    for row in &rows {
        assert_eq!(row["subject"], "sh_shade kernel");
        assert_eq!(row["bands"], 9, "the band count the scene decided");
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
    }
}

/// The diffuse pass of an RGB probe, instruction for instruction against
/// our renditions of Filament's (pre-scaled) and three.js's (plain) forms.
#[test]
fn the_irradiance_at_2_and_3_bands_takes_fewer_instructions_than_the_engines() {
    let rows = isa(&["--bands", "2,3", "--subjects", "irradiance"]);
    let instructions = |form: &str, row: &Value| {
        let twin = rows
            .iter()
            .find(|r| {
                r["form"] == form
                    && r["bands"] == row["bands"]
                    && r["target"] == row["target"]
                    && r["front"] == row["front"]
            })
            .unwrap_or_else(|| panic!("{form} beside {}", label(row)));
        stat(twin, "Instructions")
    };
    for row in rows.iter().filter(|r| r["form"] == "plain") {
        let (plain, threejs) = (instructions("plain", row), instructions("threejs", row));
        assert!(
            plain < threejs,
            "{}: {plain} against three.js's {threejs}",
            label(row)
        );
        if row["bands"] == 3 {
            assert!(plain <= 76.0, "{}: {plain} instructions", label(row));
        }
    }
    // naga's SPIR-V is wgpu's for a device that bounds buffer accesses.
    for row in rows.iter().filter(|r| r["front"] == "naga") {
        let glslang = rows
            .iter()
            .find(|r| {
                r["form"] == row["form"]
                    && r["bands"] == row["bands"]
                    && r["target"] == row["target"]
                    && r["front"] == "glslang"
            })
            .expect("both front ends");
        assert_eq!(
            stat(row, "Instructions"),
            stat(glslang, "Instructions"),
            "{}",
            label(row)
        );
    }
    for row in rows.iter().filter(|r| r["form"] == "prescaled") {
        let (ours, filament) = (
            instructions("prescaled", row),
            instructions("filament", row),
        );
        if row["bands"] == 3 {
            assert!(
                ours <= 62.0 && ours + 10.0 <= filament,
                "{}: {ours} against Filament's {filament}",
                label(row)
            );
        } else {
            // The same three fmas per channel; the packed probe is one
            // uniform load fewer.
            assert!(
                ours < filament,
                "{}: {ours} against Filament's {filament}",
                label(row)
            );
        }
    }
}

/// The passes as users write them: every variant compiles through both
/// front ends, and the padded probe gives the code of the vec3 probe,
/// instruction for instruction (at 9 bands the copy loop spills through
/// naga and these do not: docs/cli.md's "What users write", which
/// tests/markdown_snippets.rs holds for the snippet).
#[test]
fn a_padded_probe_compiles_to_the_code_of_a_vec3_probe() {
    let rows = isa(&["--bands", "3", "--subjects", "user"]);
    assert_eq!(rows.len(), 4 * 2 * 2, "4 passes, 2 front ends, 2 families");
    let instructions = |subject: &str, row: &Value| {
        rows.iter()
            .find(|r| {
                r["subject"] == subject
                    && r["target"] == row["target"]
                    && r["front"] == row["front"]
            })
            .map(|r| stat(r, "Instructions"))
            .unwrap_or_else(|| panic!("no {subject}"))
    };
    for row in &rows {
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
        assert_eq!(
            instructions("user, probe padded, environment last", row),
            instructions("user, probe vec3, environment last", row),
            "{}",
            label(row)
        );
    }
}

/// The grid sampler in every encoding at 3 bands, on both families
/// through both front ends: it compiles without spills, and the bit-packed
/// encodings cost more instructions than plain f32.
#[test]
fn the_grid_sampler_compiles_in_every_encoding_without_spills() {
    let rows = isa(&["--subjects", "grid", "--bands", "3"]);
    let encodings = shgen::environment::Encoding::ALL;
    assert_eq!(
        rows.len(),
        2 * 2 * encodings.len(),
        "families × fronts × encodings"
    );
    for row in &rows {
        assert_eq!(stat(row, "Spilled VGPRs"), 0.0, "{}", label(row));
    }
    let instructions = |encoding: &str| {
        rows.iter()
            .find(|r| {
                r["encoding"] == encoding
                    && r["bands"] == 3
                    && r["front"] == "naga"
                    && r["target"] == "navi21"
            })
            .map(|r| stat(r, "Instructions"))
            .unwrap_or_else(|| panic!("no {encoding} row"))
    };
    for packed in ["ratio-unorm8", "shared-exponent"] {
        assert!(instructions(packed) > instructions("f32"), "{packed}");
    }
}

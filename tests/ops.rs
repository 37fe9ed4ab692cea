//! `shgen ops`: counts agree between the IR and naga, stay within the
//! published bounds, and the command line writes what it promises.

use crate::common;

use common::tools::spirv_opt;
use shgen::bands::Bands;
use shgen::ir::Name;
use shgen::methods::{Method, normal_frame_angles};
use shgen::report::ops::{self, OpsRow, naga_counts};

const BANDS: [u32; 9] = [1, 2, 3, 4, 5, 6, 7, 8, 9];

fn row(rows: &[OpsRow], method: Method, bands: u32) -> OpsRow {
    *rows
        .iter()
        .find(|r| r.method == method && r.bands == bands)
        .unwrap_or_else(|| panic!("no row for {} at {bands}", method.name()))
}

#[test]
fn naga_counts_calls_once_per_call() {
    let wgsl = "
        fn f(a: f32, b: f32) -> f32 { return fma(a, b, a) * b - a; }
        fn g(a: f32) -> f32 { return f(a, a) + f(a, 2.0); }
    ";
    let (module, _) = shgen::backends::parse(wgsl).unwrap();
    let counts = naga_counts(&module);
    let f = counts["f"];
    assert_eq!((f.mul, f.add, f.fma), (1, 1, 1));
    let g = counts["g"];
    assert_eq!((g.mul, g.add, g.fma), (2, 3, 2));
}

#[test]
fn counted_fused_every_product_goes_into_its_sums() {
    // Counted as generated, `shgen ops` (in
    // `json_lists_every_method_and_band_count_and_svg_is_written`) holds the
    // IR's counts against naga's for every method and band count.
    let fused = ops::count(&[Method::Eq11], &[Bands::of(9)], true).unwrap();
    assert_eq!(fused[0].cost.fused, fused[0].cost.total, "{:?}", fused[0]);
    assert!(fused[0].cost.fma > 0, "{:?}", fused[0]);
}

#[test]
fn eq11_stays_within_the_non_zeros_of_k_and_the_rotation() {
    let bands = [3, 5, 7, 9];
    let k_non_zeros = [19, 77, 191, 377];
    let zxzxz_muls = [56, 208, 488, 924];
    let angles = normal_frame_angles().ops;
    let rows = ops::count(
        &[Method::Eq11, Method::Eq11Rot],
        &bands.map(Bands::of),
        false,
    )
    .unwrap();
    for ((n, k), rotation) in bands.into_iter().zip(k_non_zeros).zip(zxzxz_muls) {
        let eq11 = row(&rows, Method::Eq11, n);
        assert!(eq11.cost.mul <= k, "eq11 at {n}: {eq11:?}");
        // The eq11-rot row includes the angles from n; the bound is on mul_cos_world.
        let eq11_rot = row(&rows, Method::Eq11Rot, n);
        assert!(
            eq11_rot.cost.mul - angles.mul <= k + rotation,
            "eq11-rot at {n}: {eq11_rot:?}"
        );
        assert!(
            eq11_rot.cost.mul > eq11.cost.mul,
            "eq11-rot at {n} costs no rotation"
        );
    }
}

use common::binary::shgen;

#[test]
fn json_lists_every_method_and_band_count_and_svg_is_written() {
    let directory = tempfile::tempdir().unwrap();
    let svg = directory.path().join("ops.svg");
    let output = shgen(&["ops", "--format", "json", "--svg", svg.to_str().unwrap()]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let rows: Vec<serde_json::Map<String, serde_json::Value>> =
        serde_json::from_slice(&output.stdout).unwrap();
    let keys = [
        "method", "bands", "mul", "add", "fma", "div", "builtin", "total", "fused", "live",
    ];
    for r in &rows {
        let mut got: Vec<&str> = r.keys().map(String::as_str).collect();
        let mut want = keys.to_vec();
        got.sort_unstable();
        want.sort_unstable();
        assert_eq!(got, want);
        let number = |key: &str| r[key].as_u64().unwrap();
        // Every method holds its N² inputs or outputs live at some point.
        let bands = number("bands");
        assert!(number("live") >= bands * bands, "{r:?}");
        assert_eq!(
            number("total"),
            number("mul") + number("add") + number("fma") + number("div") + number("builtin")
        );
        assert!(number("fused") <= number("total"), "{r:?}");
        // As generated: fma appears only once fused.
        assert_eq!(number("fma"), 0, "{r:?}");
    }
    assert!(
        rows.iter()
            .any(|r| r["fused"].as_u64() < r["total"].as_u64()),
        "no fma fused at all"
    );
    for method in Method::ALL {
        for n in BANDS {
            let listed = rows
                .iter()
                .filter(|r| r["method"] == method.name() && r["bands"] == n)
                .count();
            assert_eq!(listed, 1, "{} at {n}", method.name());
        }
    }
    assert_eq!(rows.len(), Method::ALL.len() * BANDS.len());
    let plot = std::fs::read_to_string(&svg).unwrap();
    assert!(plot.starts_with("<svg"), "{}", &plot[..plot.len().min(80)]);
    assert!(plot.contains("eq11-rot") && plot.contains("XMSHMultiply"));
}

/// `ops --rotation` as JSON: rotate_matrix under the Euler path's
/// multiplies at every band count past 1 (to 16 in the unit tests, without
/// naga's check, which takes seconds on rotation_blocks there), the dense
/// count by its formula, the blocks' construction above what it saves per
/// set, and the table's 3-band line.
#[test]
fn rotation_counts_beat_the_euler_path_at_every_band_count() {
    let output = shgen(&["ops", "--rotation", "--bands", "1..=9", "--format", "json"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(rows.len(), 4 * 9);
    let mul = |product: &str, bands: u64| {
        rows.iter()
            .find(|r| r["product"] == product && r["bands"] == bands)
            .and_then(|r| r["mul"].as_u64())
            .unwrap_or_else(|| panic!("{product} at {bands}"))
    };
    assert_eq!(mul("rotate_matrix", 3), 47);
    for n in 2..=9u64 {
        assert!(
            mul("rotate_matrix", n) < mul("rotate_matrix_euler", n),
            "{n} bands"
        );
        assert_eq!(
            mul("dense", n),
            (0..n).map(|l| (2 * l + 1).pow(2)).sum::<u64>()
        );
        // Building the blocks costs more than applying them saves on one set.
        assert!(
            mul("rotation_blocks", n) + mul("dense", n) > mul("rotate_matrix", n),
            "{n} bands"
        );
    }
    let table = shgen(&["ops", "--rotation", "--bands", "3"]);
    let text = String::from_utf8(table.stdout).unwrap();
    assert!(
        text.lines()
            .any(|l| l.starts_with(" 3 |") || l.starts_with("3 |"))
            && text.contains("47 / 78"),
        "{text}"
    );
}

#[test]
fn bad_band_ranges_fail_with_one_line_and_exit_code_2() {
    for bands in ["0..=3", "1..=99", "5..3", "4..4", "x"] {
        let output = shgen(&["ops", "--bands", bands]);
        assert_eq!(output.status.code(), Some(2), "--bands {bands}");
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "--bands {bands}: {stderr}");
        assert!(stderr.contains(bands), "--bands {bands}: {stderr}");
    }
}

#[test]
fn band_lists_and_exclusive_ranges_select_those_band_counts() {
    let output = shgen(&[
        "ops", "--format", "csv", "--method", "eq11", "--bands", "2..4,7",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = String::from_utf8(output.stdout).unwrap();
    let bands: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(bands, ["2", "3", "7"]);
}

/// The float arithmetic instructions of a SPIR-V binary: OpFAdd, OpFSub,
/// OpFMul, OpFDiv and GLSL.std.450 Fma (negations are source modifiers).
/// spirv-opt folds a negated x·k into x·(−k), a product of its own where
/// x·k has other uses; a GPU negates the source instead, so each x·(−k)
/// beside an x·k is not counted.
fn float_instructions(spirv: &[u8]) -> u64 {
    const CONSTANT: u32 = 43;
    const EXT_INST: u32 = 12;
    const FMUL: u32 = 133;
    const GLSL_FMA: u32 = 50;
    const SIGN: u32 = 0x8000_0000;
    let words: Vec<u32> = spirv
        .chunks_exact(4)
        .map(|b| u32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let mut count = 0;
    let mut constants = std::collections::HashMap::new();
    let mut scaled = std::collections::HashSet::new();
    let mut at = 5; // after the header
    while at < words.len() {
        let (length, opcode) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        match opcode {
            CONSTANT if length == 4 => {
                constants.insert(words[at + 2], words[at + 3]);
            }
            129 | 131 | 133 | 136 => {
                count += 1;
                if opcode == FMUL {
                    let (a, b) = (words[at + 3], words[at + 4]);
                    let scale = match (constants.get(&a), constants.get(&b)) {
                        (None, Some(&k)) => Some((a, k)),
                        (Some(&k), None) => Some((b, k)),
                        _ => None,
                    };
                    if let Some((x, k)) = scale {
                        scaled.insert((x, k));
                    }
                }
            }
            EXT_INST if words[at + 4] == GLSL_FMA => count += 1,
            _ => {}
        }
        at += length.max(1);
    }
    let negated_twins = scaled
        .iter()
        .filter(|&&(x, k)| k & SIGN != 0 && scaled.contains(&(x, k ^ SIGN)))
        .count() as u64;
    count - negated_twins
}

/// The SPIR-V of `builder`'s one kernel, fused, after `spirv-opt -O`.
fn optimised_kernel(builder: shgen::Builder, function: Name) -> Vec<u8> {
    let kernel = shgen::emit::kernel_name(shgen::emit::DEFAULT_PREFIX, function.into());
    let generated = builder
        .languages(&[shgen::Lang::Spirv])
        .kernel(&kernel)
        .fma(true)
        .generate()
        .unwrap();
    spirv_opt(generated.files[0].output.as_bytes()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn fused_counts_are_what_spirv_opt_leaves_for_every_method() {
    // The engines' band count and the largest, where eq5's triple product
    // gives spirv-opt the most to fold.
    let bands = [3, 9].map(Bands::of);
    let rows = ops::count(&Method::ALL, &bands, false).unwrap();
    let angles = normal_frame_angles().ops.total();
    // (what, shgen's fused count, the builder of its kernel, the function)
    let mut jobs: Vec<(String, u64, shgen::Builder, Name)> = Vec::new();
    for r in &rows {
        // The kernel takes the angles; the row adds normal_frame_angles.
        let own = r.cost.fused
            - if r.method == Method::Eq11Rot {
                angles
            } else {
                0
            };
        let builder = shgen::Builder::new(r.bands).methods(&[r.method]);
        jobs.push((
            format!("{} at {}", r.method.name(), r.bands),
            own,
            builder,
            r.method.function(),
        ));
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| {
                while let Some((what, ours, builder, function)) =
                    jobs.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
                {
                    let theirs = float_instructions(&optimised_kernel(builder.clone(), *function));
                    results.lock().unwrap().push((what.clone(), *ours, theirs));
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    assert_eq!(results.len(), jobs.len());
    for (what, ours, theirs) in &results {
        let gap = ours.abs_diff(*theirs) as f64 / *theirs as f64;
        assert!(
            gap <= 0.02,
            "{what}: shgen counts {ours} fused instructions, spirv-opt -O leaves {theirs}"
        );
    }
    let eq5 = results
        .iter()
        .find(|(what, ..)| what == "eq5 at 9")
        .unwrap();
    assert!(eq5.1 <= 13_576, "eq5 at 9 bands: {eq5:?}");
}

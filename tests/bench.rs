//! `shgen bench` end to end on a small image: the paper's Table 1 ordering,
//! a converged reference, and every output file.

use crate::common;

use std::path::Path;

use serde_json::Value;

use common::binary::shgen;

/// Runs `shgen bench` at 48×32 into `out` and returns results.json.
fn bench(out: &Path, extra: &[&str]) -> Value {
    bench_with(out, extra, &[])
}

/// [`bench`] with `environment` set for it.
fn bench_with(out: &Path, extra: &[&str], environment: &[(&str, &str)]) -> Value {
    let mut args = vec!["bench", "--out", out.to_str().unwrap()];
    if !extra.contains(&"--width") {
        args.extend(["--width", "48", "--height", "32"]);
    }
    // One scene and no window unless the test names them: every built-in
    // scene takes four times as long, and every window renders eq11 again.
    if !extra.iter().any(|a| a.starts_with("--scene")) {
        args.extend(["--scenes", "mixed"]);
    }
    if !extra.contains(&"--window") {
        args.extend(["--window", "none"]);
    }
    // The compilers' statistics only where a test reads them.
    if !extra.contains(&"--compile-for") {
        args.extend(["--compile-for", "none"]);
    }
    // The times are not under test unless the test times: the fewest runs each.
    if !extra.contains(&"--time-limit") {
        args.extend(["--time-limit", "0"]);
    }
    // No test joins the user's history of runs unless it names its own.
    if !extra.contains(&"--history") {
        args.extend(["--history", "none"]);
    }
    args.extend(extra);
    common::references::lend(out);
    let output = common::binary::command()
        .args(&args)
        .envs(environment.iter().copied())
        .output()
        .expect("shgen runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "shgen bench failed: {stderr}");
    common::references::keep(out);
    let stdout = String::from_utf8(output.stdout).unwrap();
    // No progress bar off a terminal: stdout is the results table alone,
    // headed by the machine and build its figures come from.
    assert!(stdout.starts_with("Machine: "), "{stdout}");
    let json = std::fs::read_to_string(out.join("results.json")).unwrap();
    let results: Value = serde_json::from_str(&json).unwrap();
    let machine = &results["machine"];
    for field in ["cpu", "adapter", "commit"] {
        let value = machine[field]
            .as_str()
            .unwrap_or_else(|| panic!("{field}: {machine}"));
        assert!(
            !value.is_empty() && stdout.contains(value),
            "{field}: {value}"
        );
    }
    assert!(machine["cores"].as_u64().unwrap() >= 1, "{machine}");
    // lavapipe's threads: the caller's where set, else the one the bench sets.
    let threads = environment
        .iter()
        .find(|(name, _)| *name == "LP_NUM_THREADS")
        .map(|(_, value)| value.to_string())
        .or_else(|| std::env::var("LP_NUM_THREADS").ok())
        .unwrap_or_else(|| "1".to_string());
    assert_eq!(machine["lp_num_threads"], threads.as_str(), "{machine}");
    assert!(
        stdout.contains(&format!("LP_NUM_THREADS={threads};")),
        "{stdout}"
    );
    every_time_carries_its_uncertainty(&results);
    no_negative_time_in(&std::fs::read_to_string(out.join("results.md")).unwrap());
    results
}

/// No time is negative and each carries an uncertainty: a shading pass a
/// median and its interval, the SH work alone a resolved difference or a
/// bound, a ratio its uncertainty. What the times are stays untested.
fn every_time_carries_its_uncertainty(results: &Value) {
    let positive = |v: &Value, what: &str| {
        let x = v.as_f64().unwrap_or_else(|| panic!("{what}: {v}"));
        assert!(x.is_finite() && x >= 0.0, "{what}: {x}");
    };
    let ratio = |v: &Value, what: &str| {
        positive(&v["value"], what);
        positive(&v["uncertainty"], what);
    };
    if !results["eq11_across_scenes"].is_null() {
        ratio(&results["eq11_across_scenes"]["spread"], "across scenes");
    }
    for scene in results["scenes"].as_array().unwrap() {
        positive(&scene["baseline"]["median_ms"], "baseline");
        positive(&scene["baseline"]["uncertainty_ms"], "baseline");
        for row in scene["rows"].as_array().unwrap() {
            let what = format!("{} at {}", row["series"], row["bands"]);
            positive(&row["timing"]["median_ms"], &what);
            positive(&row["timing"]["uncertainty_ms"], &what);
            assert!(row["timing"]["runs"].as_u64().unwrap() >= 5, "{what}");
            let sh = &row["sh_time"];
            match (sh.get("resolved"), sh.get("below")) {
                (Some(d), None) => {
                    positive(&d["ms"], &what);
                    positive(&d["uncertainty_ms"], &what);
                }
                (None, Some(b)) => positive(&b["at_most_ms"], &what),
                _ => panic!("{what}: {sh}"),
            }
            ratio(&row["ps_per_op"], &what);
        }
        if !scene["ratio"].is_null() {
            ratio(&scene["ratio"]["shading_time"], "eq5 / eq11");
        }
        if !scene["lights_over_eq11_rot"].is_null() {
            ratio(&scene["lights_over_eq11_rot"], "lights / eq11-rot");
        }
        if !scene["time_per_op"].is_null() {
            ratio(&scene["time_per_op"]["spread"], "time per operation");
        }
    }
}

/// The time tables of results.md hold no negative number.
fn no_negative_time_in(markdown: &str) {
    let mut in_time_table = false;
    for line in markdown.lines() {
        if line.starts_with("Shading time on") || line.starts_with("The SH work alone") {
            in_time_table = true;
        } else if in_time_table && line.starts_with('|') {
            assert!(!line.contains("| -") && !line.contains("± -"), "{line}");
        } else if in_time_table && !line.is_empty() && !line.starts_with('|') {
            in_time_table = false;
        }
    }
}

fn rmse(results: &Value, series: &str, bands: u64) -> f64 {
    results["scenes"][0]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["series"] == series && r["bands"] == bands)
        .unwrap_or_else(|| panic!("no row for {series} at {bands} bands"))["rmse_x100"]
        .as_f64()
        .unwrap()
}

/// The series at `bands`, lowest RMSE first, in groups whose neighbours'
/// gaps are not resolved; each group sorted by name.
fn ordered_groups(scene: &Value, bands: u64) -> Vec<Vec<String>> {
    let mut groups: Vec<Vec<String>> = Vec::new();
    for o in scene["orderings"].as_array().unwrap() {
        if o["bands"] != bands {
            continue;
        }
        let name = |key: &str| o[key].as_str().unwrap().to_string();
        if groups.is_empty() {
            groups.push(vec![name("lower")]);
        }
        if o["resolved"].as_bool().unwrap() {
            groups.push(vec![name("higher")]);
        } else {
            groups.last_mut().unwrap().push(name("higher"));
        }
    }
    for group in &mut groups {
        group.sort();
    }
    groups
}

fn assert_png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
        "{} is not a PNG",
        path.display()
    );
}

#[test]
fn table_1_ordering_and_a_converged_reference() {
    let out = tempfile::tempdir().unwrap();
    let results = bench(
        out.path(),
        &[
            "--bands",
            "3,5,7,9",
            "--methods",
            "eq5,eq10,eq10-l3,eq11,irrmap",
            "--check-seed",
            "2",
            "--scenes",
            "mixed,diffuse,glossy,horizon",
            "--window",
            "hann,lanczos,sinc4",
        ],
    );
    // Every ordering resolved beyond the references' noise, whichever way it
    // goes, in every scene and at every band count: `<` between groups of
    // ties (`=`), lowest RMSE first. At 3 bands eq5, eq10 and eq10-l3 are
    // one product, and the irradiance map is the same diffuse. The windows
    // (W = N) cost the most, lanczos least and sinc4 most, everywhere.
    let eq5_at_3 = "eq10=eq10-l3=eq5=eq5+irrmap";
    let expected = [
        ("mixed", 3, format!("{eq5_at_3} < eq11")),
        ("mixed", 5, "eq11 < eq10=eq5 < eq5+irrmap < eq10-l3".into()),
        ("mixed", 7, "eq10=eq5 < eq11 < eq5+irrmap < eq10-l3".into()),
        ("mixed", 9, "eq11 < eq10=eq5 < eq5+irrmap < eq10-l3".into()),
        ("diffuse", 3, format!("{eq5_at_3}=eq11")),
        ("diffuse", 5, "eq10=eq11=eq5 < eq5+irrmap < eq10-l3".into()),
        ("diffuse", 7, "eq10=eq11=eq5 < eq5+irrmap < eq10-l3".into()),
        ("diffuse", 9, "eq10=eq11=eq5 < eq5+irrmap < eq10-l3".into()),
        ("glossy", 3, format!("eq11 < {eq5_at_3}")),
        ("glossy", 5, "eq10=eq5 < eq5+irrmap < eq11 < eq10-l3".into()),
        ("glossy", 7, "eq5+irrmap < eq10=eq5 < eq11 < eq10-l3".into()),
        ("glossy", 9, "eq11 < eq5+irrmap < eq10=eq5 < eq10-l3".into()),
        ("horizon", 3, format!("eq11 < {eq5_at_3}")),
        (
            "horizon",
            5,
            "eq10=eq5 < eq11 < eq5+irrmap < eq10-l3".into(),
        ),
        (
            "horizon",
            7,
            "eq11 < eq10=eq5 < eq5+irrmap < eq10-l3".into(),
        ),
        (
            "horizon",
            9,
            "eq11 < eq10=eq5 < eq5+irrmap < eq10-l3".into(),
        ),
    ];
    let scenes = results["scenes"].as_array().unwrap();
    for (name, bands, order) in expected {
        let scene = scenes.iter().find(|s| s["scene"] == name).unwrap();
        let order = format!("{order} < eq11+lanczos < eq11+hann < eq11+sinc4");
        let want: Vec<Vec<String>> = order
            .split(" < ")
            .map(|group| {
                let mut group: Vec<String> = group.split('=').map(str::to_string).collect();
                group.sort();
                group
            })
            .collect();
        assert_eq!(ordered_groups(scene, bands), want, "{name}, {bands} bands");
    }
    for scene in results["scenes"].as_array().unwrap() {
        let ranked: Vec<String> = ordered_groups(scene, 9).concat();
        let unwindowed: Vec<&String> = ranked.iter().filter(|s| !s.contains("eq11+")).collect();
        assert_eq!(
            unwindowed.last().unwrap().as_str(),
            "eq10-l3",
            "{}: eq10-l3 highest of the unwindowed at 9 bands",
            scene["scene"]
        );
    }
    for row in results["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|scene| scene["rows"].as_array().unwrap())
    {
        assert_eq!(row["rmse_by_reference_x100"].as_array().unwrap().len(), 4);
        let uncertainty = row["rmse_uncertainty_x100"].as_f64().unwrap();
        let rmse = row["rmse_x100"].as_f64().unwrap();
        assert!(uncertainty > 0.0 && uncertainty < 0.01 * rmse, "{row}");
    }
    let eq11 = rmse(&results, "eq11", 9);
    let reference_distance = results["reference_check"]["rmse_x100"].as_f64().unwrap();
    assert!(
        reference_distance < 0.1 * eq11,
        "references of two seeds differ by {reference_distance}, eq11 by {eq11}"
    );
    assert!(reference_distance > 0.0, "the seed changes the jitter");

    let errors: Vec<(&str, f64)> = ["eq5", "eq10", "eq10-l3", "eq11", "eq5+irrmap"]
        .iter()
        .map(|&s| (s, rmse(&results, s, 9)))
        .collect();
    let highest = errors.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert_eq!(highest.0, "eq10-l3", "{errors:?}");
    // Table 1: Eq. 11 strictly lowest. Eq. 5 and Eq. 10 share T_0 with it and
    // differ only by ⟨L_N·F_N, cos_N − cos⁺⟩ in the specular term, which is
    // deterministic (it does not move with the reference's seed).
    for (series, error) in &errors {
        if *series != "eq11" {
            assert!(eq11 < *error, "{series} {error} not above eq11 {eq11}");
        }
    }

    // Eq. 5 runs on the default triple product; the ratio also counts it by each other.
    let ratio = &results["scenes"][0]["ratio"];
    assert_eq!(ratio["triple"], "rings", "{ratio}");
    let by_triple: Vec<(&str, f64)> = ratio["ops_by_triple"]
        .as_array()
        .unwrap()
        .iter()
        .map(|pair| (pair[0].as_str().unwrap(), pair[1].as_f64().unwrap()))
        .collect();
    assert_eq!(by_triple.len(), 3, "{ratio}");
    let of = |name: &str| by_triple.iter().find(|(t, _)| *t == name).unwrap().1;
    assert_eq!(of("rings"), ratio["ops"].as_f64().unwrap());
    assert!(
        of("gaunt") > of("factored") && of("factored") > of("rings"),
        "{by_triple:?}"
    );

    // The irradiance map removes the ringing of 3-band diffuse (Fig. 5).
    let ringing_cases = results["ringing"].as_array().unwrap();
    assert_eq!(
        ringing_cases.len(),
        4 * 4,
        "one case per band count from 3 and window"
    );
    for case in ringing_cases {
        for diffuse in ["irradiance_map", "from_product"] {
            let share = case[diffuse]["negative_share"].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&share), "{case}");
        }
    }
    let ringing = ringing_cases
        .iter()
        .find(|r| r["bands"] == 9 && r["window"] == "none")
        .unwrap();
    assert!(
        ringing["from_product"]["rmse_x100"].as_f64().unwrap()
            < ringing["irradiance_map"]["rmse_x100"].as_f64().unwrap(),
        "{ringing}"
    );

    for file in ["results.csv", "results.md", "speed_vs_error.svg"] {
        assert!(out.path().join(file).is_file(), "{file} missing");
    }
    let csv = std::fs::read_to_string(out.path().join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 4 * (5 + 3));
    for image in [
        "mixed-reference.png",
        "glossy-eq11-9.png",
        "horizon-eq11-9-diff.png",
        "ringing-irrmap-3.png",
        "ringing-product-9.png",
    ] {
        assert_png(&out.path().join(image));
    }
    let svg = std::fs::read_to_string(out.path().join("speed_vs_error.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("eq10-l3"));
}

#[test]
fn the_triple_product_changes_eq5s_cost_and_not_its_image() {
    let rows = |triple: Option<&str>| {
        let out = tempfile::tempdir().unwrap();
        let mut args = vec!["--bands", "3,5", "--methods", "eq5"];
        args.extend(triple.map(|t| ["--triple", t]).into_iter().flatten());
        let results = bench(out.path(), &args);
        [3, 5].map(|n| {
            let row = results["scenes"][0]["rows"]
                .as_array()
                .unwrap()
                .iter()
                .find(|r| r["bands"] == n)
                .unwrap()
                .clone();
            (
                row["rmse_x100"].as_f64().unwrap(),
                row["ops"]["mul"].as_u64().unwrap(),
            )
        })
    };
    let (default, gaunt) = (rows(None), rows(Some("gaunt")));
    for ((rmse, mul), (gaunt_rmse, gaunt_mul)) in default.into_iter().zip(gaunt) {
        assert!(
            (rmse - gaunt_rmse).abs() < 1e-4 * gaunt_rmse,
            "{rmse} against {gaunt_rmse}"
        );
        assert!(
            mul < gaunt_mul,
            "{mul} multiplies against Gaunt's {gaunt_mul}"
        );
    }
}

#[test]
fn a_window_renders_eq11_again_and_the_ringing_case_under_it() {
    let out = tempfile::tempdir().unwrap();
    let results = bench(
        out.path(),
        &[
            "--bands",
            "9",
            "--methods",
            "eq11",
            "--window",
            "hann:9,sinc4",
        ],
    );
    let plain = rmse(&results, "eq11", 9);
    for series in ["eq11+hann:9", "eq11+sinc4"] {
        // Windowing the light and the lobe smooths the highlights: a larger error here.
        let windowed = rmse(&results, series, 9);
        assert!(windowed > plain, "{series}: {windowed} against {plain}");
    }
    let cases = results["ringing"].as_array().unwrap();
    let windows: Vec<&str> = cases
        .iter()
        .map(|r| r["window"].as_str().unwrap())
        .collect();
    assert_eq!(windows, ["none", "hann:9", "sinc4"]);
    // Behind the horizon the windows shrink the ringing of diffuse from the
    // product: its most negative radiance is several times smaller.
    let most_negative = |case: &Value| case["from_product"]["most_negative"].as_f64().unwrap();
    for case in &cases[1..] {
        assert!(
            most_negative(case) > 0.5 * most_negative(&cases[0]),
            "{case} against {}",
            cases[0]
        );
    }
    assert_png(&out.path().join("mixed-eq11+hann-9-9.png"));
    assert_png(&out.path().join("mixed-eq11+sinc4-9.png"));
    assert_png(&out.path().join("ringing-product+hann-9-9.png"));
    let svg = std::fs::read_to_string(out.path().join("speed_vs_error.svg")).unwrap();
    assert!(
        svg.contains("eq11+sinc4 (windowed)"),
        "the windowed series are marked"
    );
}

#[test]
fn irradiance_map_is_eq5_diffuse_at_3_bands() {
    // At 3 bands √(4π)·(L ⊗ c)_0 = Σ_{l<3} Â_l·L_lm·Y_lm(n): the same image.
    let out = tempfile::tempdir().unwrap();
    let results = bench(out.path(), &["--bands", "3", "--methods", "eq5,irrmap"]);
    let (eq5, irradiance_map) = (rmse(&results, "eq5", 3), rmse(&results, "eq5+irrmap", 3));
    assert!(
        (eq5 - irradiance_map).abs() < 1e-3 * eq5,
        "eq5 {eq5}, eq5+irrmap {irradiance_map}"
    );
    let first_reference = results["scenes"][0]["reference_file"]
        .as_str()
        .unwrap()
        .to_string();
    // The cached reference is reused; another seed makes another file. The
    // user's own lavapipe threads are kept (and recorded, as `bench_with` asserts).
    let again = bench_with(
        out.path(),
        &["--bands", "3", "--methods", "eq11", "--seed", "7"],
        &[("LP_NUM_THREADS", "2")],
    );
    assert_ne!(
        again["scenes"][0]["reference_file"].as_str().unwrap(),
        first_reference
    );
    assert!(out.path().join(&first_reference).is_file());
}

#[test]
fn a_scene_file_replaces_the_lights_and_the_brdf() {
    let out = tempfile::tempdir().unwrap();
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml");
    let results = bench(
        out.path(),
        &["--scene", paper, "--bands", "3,9", "--methods", "eq11"],
    );
    assert_eq!(results["scenes"][0]["scene"], paper);
    assert_eq!(
        results["scenes"][0]["lights"], 2,
        "paper.toml has two spherical lights"
    );
    let built_in = bench(out.path(), &["--bands", "3", "--methods", "eq11"]);
    assert_eq!(built_in["scenes"][0]["scene"], "mixed");
    assert_ne!(
        results["scenes"][0]["reference_file"],
        built_in["scenes"][0]["reference_file"]
    );
    assert!(rmse(&results, "eq11", 9) < rmse(&results, "eq11", 3));
}

/// `--compare` on a live run: the comparison in results.md and
/// results.json, the paired ratio judged and the series' times listed, and
/// `--slow-down` shading eq11 at least 10 times a dispatch so that 1.3 is
/// kept. The times are not asserted: a run of 48×32 lasts seconds, too short
/// for its blocks to sample lavapipe's fast and slow stretches (docs/bench.md),
/// which `compare_judges_three_default_runs_figures` covers.
#[test]
fn compare_writes_the_comparison_and_slow_down_repeats_the_series() {
    let runs = tempfile::tempdir().unwrap();
    let history = runs.path().join("cache").join("history.jsonl");
    let earlier = runs.path().join("earlier");
    let earlier_arg = earlier.to_str().unwrap();
    let timed = [
        "--methods",
        "eq5,eq11",
        "--bands",
        "9",
        "--references",
        "1",
        "--time-limit",
        "0.05",
        "--history",
        history.to_str().unwrap(),
    ];
    // A build's first run has its own intervals alone; its second, the
    // spread of both.
    let first = bench(&runs.path().join("first"), &timed);
    assert_eq!(first["scenes"][0]["paired"][0]["between_runs"], Value::Null);
    let first_markdown = std::fs::read_to_string(runs.path().join("first/results.md")).unwrap();
    assert!(
        first_markdown.contains("which holds within this run only"),
        "{first_markdown}"
    );
    let second = bench(&earlier, &timed);
    let between = &second["scenes"][0]["paired"][0]["between_runs"];
    assert_eq!(
        (&between["runs"], &between["degrees"]),
        (&2.into(), &1.into())
    );
    let out = runs.path().join("slowed");
    let args: Vec<&str> = timed
        .iter()
        .copied()
        .chain(["--compare", earlier_arg, "--slow-down", "eq11=1.3"])
        .collect();
    let results = bench(&out, &args);
    let recorded = std::fs::read_to_string(&history).unwrap();
    assert_eq!(recorded.lines().count(), 3, "{recorded}");
    let markdown = std::fs::read_to_string(out.join("results.md")).unwrap();
    assert!(
        markdown.contains(&format!("against the run in `{earlier_arg}`")),
        "{markdown}"
    );
    assert!(
        markdown.contains("this machine's 3 runs in its history give"),
        "{markdown}"
    );
    let comparison = &results["comparison"];
    assert_eq!(comparison["same_machine"], true, "{comparison}");
    assert_eq!(comparison["earlier_runs_measured"], 2, "{comparison}");
    // The slowed run is a setup of its own, widened by the other's spread.
    assert_eq!(comparison["now_runs_measured"], 3, "{comparison}");
    let judged = comparison["judged"].as_array().unwrap();
    let figures: Vec<&str> = judged
        .iter()
        .map(|c| c["figure"].as_str().unwrap())
        .collect();
    assert_eq!(figures, ["eq5 / eq11", "eq5", "eq11"], "{comparison}");
    // Every series row is in both runs, and none of them is judged.
    assert_eq!(comparison["not_judged"].as_array().unwrap().len(), 2);
    let rows = results["scenes"][0]["rows"].as_array().unwrap();
    let eq11 = rows.iter().find(|r| r["series"] == "eq11").unwrap();
    assert!(eq11["repeats"].as_u64().unwrap() >= 10, "{eq11}");
    // The paired blocks are in the run's order, one per block, each with
    // its replicas, and the ratio is that of the fastest numerator of every
    // round to the fastest denominator.
    let paired = &results["scenes"][0]["paired"][0];
    let blocks = paired["block_ms"].as_array().unwrap();
    assert_eq!(blocks.len(), shgen::bench::BLOCKS);
    let replicas = blocks[0].as_array().unwrap().len();
    assert!(replicas >= 2, "{paired}");
    let fastest = |pass: usize| {
        blocks
            .iter()
            .flat_map(|b| b.as_array().unwrap().iter())
            .map(|replica| replica[pass].as_f64().unwrap())
            .fold(f64::INFINITY, f64::min)
    };
    let floor = fastest(0) / fastest(1);
    let ratio = paired["ratio"]["value"].as_f64().unwrap();
    assert!((ratio - floor).abs() <= 1e-12 * ratio, "{paired}");
}

/// `shgen bench --compare folder/earlier --against folder/later`'s output.
fn compare_recorded(folder: &str, earlier: &str, later: &str) -> String {
    let output = shgen(&[
        "bench",
        "--compare",
        &format!("{folder}/{earlier}"),
        "--against",
        &format!("{folder}/{later}"),
    ]);
    assert!(output.status.success(), "{output:?}");
    String::from_utf8(output.stdout).unwrap()
}

/// Issue 41 on real figures: three default runs at 5279637 on this 2-core
/// machine, one after another, kept in `tests/out/bench-compare/` (their
/// results.json cut to what a comparison reads). A run with eq11 made 1.3×
/// slower (`--slow-down eq11=1.3`) lowers eq5/eq11 in every scene against
/// both of the others, resolved, and leaves the light list over eq11-rot,
/// which does not time eq11, unresolved. The two plain runs are the same
/// build, yet the first found eq5's floor 4% high through the whole run and
/// resolves three scenes of four against the second: the case issue 41
/// still misses (docs/bench.md, "Replicas"). These runs had no history, so
/// their intervals are their own and only the ratios are judged.
#[test]
fn compare_judges_three_default_runs_figures() {
    let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/out/bench-compare");
    let against = |earlier: &str, later: &str| compare_recorded(folder, earlier, later);
    let verdict = |comparison: &str, scene: &str, figure: &str| {
        let line = comparison
            .lines()
            .find(|l| l.starts_with(&format!("| {scene} | {figure} |")))
            .unwrap_or_else(|| panic!("{scene} {figure}: {comparison}"));
        line.rsplit('|').nth(1).unwrap().trim().to_string()
    };
    let scenes = ["mixed", "diffuse", "glossy", "horizon"];
    for earlier in ["first", "second"] {
        let slowed = against(earlier, "slowed");
        assert!(slowed.contains("4 of 8 differences resolved."), "{slowed}");
        assert!(slowed.contains("so only the ratios are."), "{slowed}");
        for scene in scenes {
            assert_eq!(verdict(&slowed, scene, "eq5 / eq11"), "resolved: lower");
            assert_eq!(verdict(&slowed, scene, "lights / eq11-rot"), "not resolved");
        }
    }
    let rerun = against("first", "second");
    let eq5: Vec<String> = scenes
        .iter()
        .map(|scene| verdict(&rerun, scene, "eq5 / eq11"))
        .collect();
    assert_eq!(
        eq5,
        [
            "not resolved",
            "resolved: lower",
            "resolved: lower",
            "resolved: lower"
        ],
        "{rerun}"
    );
    let (code, stderr) = common::binary::failure(&shgen(&["bench", "--against", folder]));
    assert_eq!(code, 2, "{stderr}");
}

/// The same with `--history`: runs 9 and 10 of each of six sets of ten
/// default runs (twice at 391f337, then at 413a860, c7cc82b, 5424bb9 and
/// 115dff0 on one lavapipe thread) and a run with eq11 made 1.3× slower
/// after them, each widened by the machine's runs before it
/// (`tests/out/bench-compare-set{1,2,3,4,5,6}/`). Both runs' intervals hold the
/// spread between runs, so each pass's floor is judged too. In the first
/// set the host drifted (eq11's floor 0.63 to 0.98 ms over the ten) and the
/// intervals widened to match: the rerun resolves horizon's eq5/eq11
/// (1.28×), and the slower eq11 lowers eq5/eq11 resolved in two scenes of
/// four. In the second, what issue 41 asks: the rerun resolves nothing, and
/// the slower eq11 lowers eq5/eq11 resolved in every scene, though its own
/// floor (1.15× to 1.27×) in none. On one thread, the same and more: the
/// slower eq11's own floor (1.25× to 1.32×) is resolved in every scene too,
/// in all four sets.
#[test]
fn compare_judges_the_floors_of_runs_widened_by_their_history() {
    let resolved = |comparison: &str| -> Vec<String> {
        comparison
            .lines()
            .filter(|l| l.ends_with("| resolved: lower |") || l.ends_with("| resolved: higher |"))
            .map(|l| {
                let cells: Vec<&str> = l.split('|').map(str::trim).collect();
                format!("{} {} {}", cells[1], cells[2], cells[6])
            })
            .collect()
    };
    // These verdicts in each scene, scene by scene.
    let in_every_scene = |verdicts: &[&str]| -> Vec<String> {
        ["mixed", "diffuse", "glossy", "horizon"]
            .into_iter()
            .flat_map(|scene| verdicts.iter().map(move |v| format!("{scene} {v}")))
            .collect()
    };
    let every_scene = |figure: &str| in_every_scene(&[&format!("{figure} resolved: lower")]);
    let eq11_slower_in_every_scene =
        || in_every_scene(&["eq5 / eq11 resolved: lower", "eq11 resolved: higher"]);
    // Each set, the runs that widened its first run's intervals and its
    // second's (set4 went on from set3's history, up to the window of 20
    // runs and the run itself), and what each comparison resolves.
    let sets = [
        (
            "set1",
            (9, 10),
            [
                vec!["horizon eq5 / eq11 resolved: higher".to_string()],
                vec![
                    "mixed eq5 / eq11 resolved: lower".to_string(),
                    "horizon eq5 / eq11 resolved: lower".to_string(),
                ],
                vec![
                    "mixed eq5 / eq11 resolved: lower".to_string(),
                    "horizon eq5 / eq11 resolved: lower".to_string(),
                    "horizon eq11 resolved: higher".to_string(),
                ],
            ],
        ),
        (
            "set2",
            (9, 10),
            [
                Vec::new(),
                {
                    let mut v = every_scene("eq5 / eq11");
                    v.insert(1, "mixed eq5 resolved: lower".to_string());
                    v
                },
                every_scene("eq5 / eq11"),
            ],
        ),
        (
            "set3",
            (9, 10),
            [
                Vec::new(),
                eq11_slower_in_every_scene(),
                eq11_slower_in_every_scene(),
            ],
        ),
        (
            "set4",
            (20, 21),
            [Vec::new(), eq11_slower_in_every_scene(), {
                // Run 10 found eq5 slower than any run before it: its floor
                // is resolved too, as the host's state, not the build's.
                let mut v = eq11_slower_in_every_scene();
                for (at, scene) in [(3, "diffuse"), (6, "glossy"), (9, "horizon")] {
                    v.insert(at, format!("{scene} eq5 resolved: lower"));
                }
                v
            }],
        ),
        (
            "set5",
            (9, 10),
            [
                Vec::new(),
                eq11_slower_in_every_scene(),
                eq11_slower_in_every_scene(),
            ],
        ),
        (
            "set6",
            (9, 10),
            [
                Vec::new(),
                eq11_slower_in_every_scene(),
                eq11_slower_in_every_scene(),
            ],
        ),
    ];
    for (set, (first_runs, second_runs), [rerun, slowed_first, slowed_second]) in sets {
        let folder = format!(
            "{}/tests/out/bench-compare-{set}",
            env!("CARGO_MANIFEST_DIR")
        );
        let against = |earlier: &str, later: &str| compare_recorded(&folder, earlier, later);
        let first_second = against("first", "second");
        assert!(
            first_second.contains(&format!(
                "widened by the spread of {first_runs} runs; this run's widened by the spread of {second_runs} runs."
            )),
            "{first_second}"
        );
        assert_eq!(resolved(&first_second), rerun, "{set}");
        assert_eq!(resolved(&against("first", "slowed")), slowed_first, "{set}");
        assert_eq!(
            resolved(&against("second", "slowed")),
            slowed_second,
            "{set}"
        );
    }
}

#[test]
fn bad_arguments_fail_in_one_line() {
    for (args, needle) in [
        (&["bench", "--methods", "eq12"][..], "unknown method 'eq12'"),
        (&["bench", "--bands", "0"][..], "bands must be"),
        (
            &["bench", "--bands", "12", "--methods", "eq5"][..],
            "12 bands",
        ),
        (&["bench", "--width", "0"][..], "must not be empty"),
        (
            &["bench", "--references", "0"][..],
            "at least one reference",
        ),
        (&["bench", "--window", "box:3"][..], "unknown window 'box'"),
        // The irradiance map needs the 9 coefficients of 3 bands.
        (
            &["bench", "--bands", "2", "--methods", "irrmap"][..],
            "2 bands",
        ),
        // A range expands: its first count is the one refused.
        (
            &["bench", "--bands", "1..=3", "--methods", "irrmap"][..],
            "supports 1 bands",
        ),
        (
            &["bench", "--scene", "scenes/prt.toml"][..],
            "has directional lights",
        ),
        (
            &["bench", "--scene", "missing.toml"][..],
            "cannot read missing.toml",
        ),
        (
            &["bench", "--compare", "no-such-run"][..],
            "--compare no-such-run/results.json",
        ),
        (
            &["bench", "--compare", "tests"][..],
            "--compare tests/results.json",
        ),
        (
            &["bench", "--slow-down", "eq11=0.5"][..],
            "a factor from 1 to 16",
        ),
        (&["bench", "--slow-down", "eq11"][..], "SERIES=FACTOR"),
        (
            &["bench", "--history", "Cargo.toml"][..],
            "--history Cargo.toml: line 1: not a run of shgen bench's history",
        ),
        (
            &["bench", "--methods", "eq5", "--slow-down", "eq11=1.3"][..],
            "--slow-down eq11: not a series of this run",
        ),
    ] {
        let (code, stderr) = common::binary::failure(&shgen(args));
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn the_light_list_matches_eq11_and_costs_less_per_pixel() {
    let out = tempfile::tempdir().unwrap();
    let results = bench(
        out.path(),
        &[
            "--bands",
            "3,9",
            "--methods",
            "eq11,eq11-rot,lights",
            "--compile-for",
            "navi21,gfx1100",
        ],
    );
    for bands in [3, 9] {
        // The same quantity as Eq. 11, computed on the shared side: the same
        // RMSE up to f32 rounding, far below the reference's noise.
        let (lights, eq11) = (
            rmse(&results, "lights", bands),
            rmse(&results, "eq11", bands),
        );
        assert!(
            (lights - eq11).abs() < 1e-3 * eq11,
            "{lights} vs {eq11} at {bands}"
        );
    }
    let row = |series: &str| {
        results["scenes"][0]["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["series"] == series && r["bands"] == 9)
            .unwrap()
            .clone()
    };
    let total = |r: &Value| {
        let ops = &r["ops_per_pixel"];
        ["mul", "add", "fma", "div"]
            .iter()
            .map(|k| ops[k].as_u64().unwrap_or(0))
            .sum::<u64>()
    };
    let (lights, per_channel) = (row("lights"), row("eq11-rot"));
    assert!(lights["method"].is_null());
    assert!(
        3 * total(&lights) < total(&per_channel),
        "{} vs {}",
        total(&lights),
        total(&per_channel)
    );
    // Three lights: the setup once and a sphere light each.
    assert!(total(&lights) <= 1_000 + 3 * 420, "{}", total(&lights));
    // Beside its time, what RDNA2's and RDNA3's compiler made of each kernel:
    // the light list's fewer live values buy waves over the per-channel path.
    let compiled = |r: &Value, family: &str| {
        r["compiled"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["target"] == family)
            .unwrap_or_else(|| panic!("{family} in {}", r["compiled"]))
            .clone()
    };
    for family in ["navi21", "gfx1100"] {
        let (l, p) = (compiled(&lights, family), compiled(&per_channel, family));
        assert_eq!(l["spilled_vgprs"], 0, "{family}: {l}");
        assert!(
            l["waves"].as_u64() >= p["waves"].as_u64(),
            "{family}: {l} vs {p}"
        );
        assert!(
            l["instructions"].as_u64() < p["instructions"].as_u64(),
            "{family}: {l} vs {p}"
        );
    }
    let template =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/templates/bench.wgsl"))
            .unwrap();
    for sh_math in ["Y_lm", "legendre", "zonal", "rotat", "phong"] {
        assert!(
            !template.contains(sh_math),
            "the template holds SH math: {sh_math}"
        );
    }
}

#[test]
fn a_visibility_cone_is_rendered_against_a_reference_restricted_to_it() {
    let out = tempfile::tempdir().unwrap();
    let cone = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/cone.toml");
    let results = bench(out.path(), &["--scene", cone, "--bands", "3,9"]);
    // Only Eq. 11 with diffuse from the product takes the cone's matrix.
    let series: Vec<&str> = results["scenes"][0]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["series"].as_str().unwrap())
        .collect();
    assert!(
        series.iter().all(|s| ["eq11", "eq11-rot"].contains(s)),
        "{series:?}"
    );
    // The same lights and BRDF without the cone: another reference, which
    // differs from the cone's by about 1.2 (RMSE×10²); shading through the
    // cone stays far closer to its own.
    let paper = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/paper.toml");
    let open = bench(
        out.path(),
        &["--scene", paper, "--bands", "9", "--methods", "eq11-rot"],
    );
    assert_ne!(
        results["scenes"][0]["reference_file"],
        open["scenes"][0]["reference_file"]
    );
    let at_9 = rmse(&results, "eq11-rot", 9);
    assert!(at_9 < rmse(&results, "eq11-rot", 3));
    assert!(at_9 < 0.4, "{at_9}");
}

/// The mean radiance (r + g + b) over the covered pixels of a reference cache file.
fn reference_mean(path: &Path) -> f64 {
    let bytes = std::fs::read(path).unwrap();
    let values: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    let covered: Vec<&[f32]> = values.chunks_exact(4).filter(|p| p[3] > 0.0).collect();
    covered
        .iter()
        .map(|p| f64::from(p[0] + p[1] + p[2]))
        .sum::<f64>()
        / covered.len() as f64
}

#[test]
fn ten_thousand_lights_render_and_their_reference_is_the_sum_of_its_lights() {
    let dir = tempfile::tempdir().unwrap();
    let light = "[[lights.spherical]]\ndirection = [0.3, 0.2, 0.9]\nradius = 0.05\nradiance = [1.0, 1.0, 1.0]\n";
    let brdf = "[brdf.lambert]\nalbedo = [0.6, 0.5, 0.4]\n[brdf.phong]\nexponent = [4.0, 16.0]\nspecular = [0.3, 0.3, 0.3]\n[target]\nbands = 9\n[outputs]\nlanguages = [\"wgsl\"]\n";
    let mut means = Vec::new();
    for count in [1, 10_000] {
        let scene = dir.path().join(format!("lights{count}.toml"));
        std::fs::write(
            &scene,
            "visibility = \"none\"\n".to_string() + &light.repeat(count) + brdf,
        )
        .unwrap();
        let out = dir.path().join(format!("out{count}"));
        let args = [
            "--scene",
            scene.to_str().unwrap(),
            "--methods",
            "lights",
            "--bands",
            "9",
            "--references",
            "1",
            // What is under test is the sum over lights, not the image.
            "--width",
            "16",
            "--height",
            "16",
        ];
        let results = bench(&out, &args);
        let measured = &results["scenes"][0];
        assert_eq!(measured["lights"], count);
        let mean = reference_mean(&out.join(measured["reference_file"].as_str().unwrap()));
        // The light list against it: a few per cent of the radiance, as for one light.
        let rmse = rmse(&results, "lights", 9) / 100.0;
        assert!(
            rmse < 0.05 * mean / 3.0,
            "{count} lights: RMSE {rmse}, mean {mean}"
        );
        means.push((
            mean,
            measured["reference_samples_per_light"].as_u64().unwrap(),
        ));
    }
    // llvmpipe stops a loop after 65,535 iterations: one dispatch of 10,000
    // lights kept only 6 lights' worth at 10,000 rays each, or 2,370 at 16.
    let (one, many) = (means[0].0, means[1].0 / 10_000.0);
    assert!(
        (many / one - 1.0).abs() < 0.01,
        "per light: {many} of 10,000 against {one} alone"
    );
    assert_eq!((means[0].1, means[1].1), (10_000, 16));
}

/// An environment map of three bands, a turned cube cross, lights a Lambert scene: Eq.
/// 11 at three bands shades it exactly, so only the reference's noise is
/// left, which the reference's map lookup and the projection's rotation
/// agreeing shows.
#[test]
fn a_band_limited_environment_map_is_shaded_exactly_from_three_bands() {
    use shgen::environment::{Basis, EnvironmentMap, Layout};
    let dir = tempfile::tempdir().unwrap();
    let basis = Basis::new(3);
    let coefficients = [4.0, 0.3, 0.5, -0.4, 0.2, -0.1, 0.25, 0.15, -0.2];
    let map = EnvironmentMap::render(Layout::HorizontalCross, 24, |d| {
        let mut y = [0.0; 9];
        basis.eval(d, &mut y);
        let value: f64 = y.iter().zip(coefficients).map(|(y, c)| y * c).sum();
        [value, 0.8 * value, 0.6 * value]
    });
    common::maps::save_map(&dir.path().join("l2.exr"), &map);
    let scene = dir.path().join("l2.toml");
    std::fs::write(
        &scene,
        "visibility = \"none\"\n[lights]\nenvironment = { file = \"l2.exr\", rotation = { axis = [1, 2, 0], degrees = 70 } }\n[brdf.lambert]\nalbedo = [0.7, 0.7, 0.7]\n[dynamic]\nlight = true\n[target]\nbands = 3\n[outputs]\nlanguages = [\"wgsl\"]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let results = bench(
        &out,
        &[
            "--scene",
            scene.to_str().unwrap(),
            "--bands",
            "1,2,3",
            "--methods",
            "eq11",
        ],
    );
    let rows = results["scenes"][0]["rows"].as_array().unwrap();
    let rmse = |bands: u64| {
        rows.iter().find(|r| r["bands"] == bands).unwrap()["rmse_x100"]
            .as_f64()
            .unwrap()
    };
    assert!(
        rmse(3) < rmse(2) / 10.0 && rmse(2) < rmse(1),
        "{} {} {}",
        rmse(1),
        rmse(2),
        rmse(3)
    );
    // Measured: 7.2, 1.7 and 0.008 (×100).
    assert!(rmse(3) < 0.02, "{}", rmse(3));
}

#[test]
fn a_ggx_scene_is_shaded_by_its_zonal_lobe_and_the_fitted_one_against_true_ggx() {
    let out = tempfile::tempdir().unwrap();
    let results = bench(
        out.path(),
        &[
            "--scenes",
            "ggx-0.5",
            "--bands",
            "2,3,5",
            "--methods",
            "eq11,fitted-ggx,lights",
        ],
    );
    let scene = &results["scenes"][0];
    assert_eq!(scene["scene"], "ggx-0.5");
    let rmse = |series: &str, bands: u64| {
        scene["rows"]
            .as_array()
            .unwrap()
            .iter()
            .find(|r| r["series"] == series && r["bands"] == bands)
            .map(|r| r["rmse_x100"].as_f64().unwrap())
    };
    // The light list takes a Phong exponent; SHforHLSL's fit has 2 and 3 bands.
    assert_eq!(scene["rows"].as_array().unwrap().len(), 5, "{scene}");
    assert!(rmse("lights", 3).is_none());
    assert!(rmse("eq11+fitted-ggx", 5).is_none());
    // Table 1 leaves out a series that no scene shades at a band count.
    let table = std::fs::read_to_string(out.path().join("results.md")).unwrap();
    assert!(table.contains("`eq11+fitted-ggx` | 3 |"), "{table}");
    assert!(!table.contains("`eq11+fitted-ggx` | 5 |"), "{table}");
    let eq11 = [2, 3, 5].map(|b| rmse("eq11", b).unwrap());
    // The band limit's error falls, to a floor that is the zonal lobe's own:
    // the reference renders GGX's D, Smith's G and Schlick's F at every view.
    assert!(eq11[0] > eq11[1] && eq11[1] > eq11[2], "{eq11:?}");
    assert!(eq11[1] - eq11[2] < (eq11[0] - eq11[1]) / 4.0, "{eq11:?}");
    assert!(eq11[2] > 5.0, "{eq11:?}");
    // The fit, made against GGX itself, is the closer lobe at its band counts.
    for bands in [2, 3] {
        let fitted = rmse("eq11+fitted-ggx", bands).unwrap();
        assert!(fitted < rmse("eq11", bands).unwrap(), "{bands}: {fitted}");
    }
}

//! Issue 41's recorded sets of ten runs, replayed through the history.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::super::Series;
use super::super::stats::{Block, Floors, Ratio};
use super::super::summary::mean_and_deviation;
use super::tests::{empty, machine, paired_of, scenes};
use super::{Machine, Paired};
use crate::methods::Method;

/// A recorded set's name and its blocks, read from
/// `tests/out/bench-blocks/ten-runs-NAME.json`.
macro_rules! recorded {
    ($name:literal) => {
        (
            $name,
            include_str!(concat!(
                "../../../tests/out/bench-blocks/ten-runs-",
                $name,
                ".json"
            )),
        )
    };
}

/// Issue 41 on nine recorded sets of ten default runs, each run's floors
/// and replicas' intervals from its blocks, then widened by the runs
/// before it and itself, as `--history` does: at 074e114, where the host
/// stayed in one state; at 320fc1e, where eq5's floor was 25 to 45% high
/// through the whole of runs 3, 5 and 9; at 391f337, twice: where eq11's
/// floor drifted 20 to 40% up over the last three runs, and where single
/// runs missed eq11's fast state in one scene or more; at 413a860, on
/// one lavapipe thread, where only the first run, which has no history,
/// fails; at c7cc82b straight after, going on from that history, where
/// run 10 found eq5 slower than any run before it; at 5424bb9 on a
/// steadier host, where all 45 pairs overlap in every scene; and at
/// bd39675 straight after, where run 6 found glossy's eq5 alone slow,
/// which glossy's own spread covers; and at 115dff0, the first set run
/// with the scene's own spread, back on a drifting host, where every
/// pair overlaps and every half-width is within 2.5 SD. Per scene,
/// eq5/eq11's intervals overlap in at least as many of the 45 pairs as
/// the replay gives (`least`; issue 41 asks 41, which 413a860 misses in
/// three scenes), more than the replicas' intervals alone where those
/// fail; the median half-width is within 2.5 standard deviations of the
/// ten but in two calm diffuse scenes: the second set at 391f337's (6.0),
/// where the pool over scenes carried mixed's misses in, and bd39675's
/// (2.52); and the widest is within the set's bound (`widest`: 2.5 at
/// 115dff0).
#[test]
fn recorded_sets_of_ten_runs_overlap_once_widened_by_their_history() {
    #[derive(Deserialize)]
    struct Recorded {
        scene: String,
        numerator: String,
        denominator: String,
        block_ms: Vec<Block>,
    }
    // Each set's name (its commit, which makes its build) and blocks,
    // whether it goes on from the set before's history (the default, the
    // user's cache) or starts empty, the overlapping pairs it gives per
    // scene, the median half-width's bound and the widest's, in SDs of the
    // ten.
    let sets = [
        (recorded!("074e114"), false, [45, 45, 45, 45], [2.5; 4], 7.7),
        (recorded!("320fc1e"), false, [44, 44, 45, 44], [2.5; 4], 3.4),
        (recorded!("391f337"), false, [41, 41, 45, 41], [2.5; 4], 3.3),
        (
            recorded!("391f337-second"),
            false,
            [42, 45, 42, 41],
            [2.5, 6.1, 2.5, 2.5],
            8.1,
        ),
        (recorded!("413a860"), false, [45, 40, 40, 40], [2.5; 4], 3.8),
        (recorded!("c7cc82b"), true, [41, 42, 41, 41], [2.5; 4], 1.6),
        (recorded!("5424bb9"), false, [45; 4], [2.5; 4], 5.3),
        (
            recorded!("bd39675"),
            true,
            [43, 45, 42, 45],
            [2.5, 2.6, 2.5, 2.5],
            3.9,
        ),
        (recorded!("115dff0"), false, [45; 4], [2.5; 4], 2.5),
    ];
    let scenes = scenes();
    let eq5 = Series::product(Method::Eq5).name();
    let overlapping = |ratios: &[Ratio]| {
        (0..ratios.len())
            .flat_map(|i| (i + 1..ratios.len()).map(move |j| (i, j)))
            .filter(|&(i, j)| !ratios[i].resolved_from(ratios[j]))
            .count()
    };
    let mut history = empty();
    for ((name, set), goes_on, least, median_bounds, widest) in sets {
        let runs: Vec<Vec<Recorded>> = serde_json::from_str(set).unwrap();
        if !goes_on {
            history = empty();
        }
        let machine = Machine {
            commit: name,
            ..machine("EPYC")
        };
        let mut by_scene: BTreeMap<usize, (Vec<Ratio>, Vec<Ratio>)> = BTreeMap::new();
        for run in &runs {
            let slices: Vec<&[Block]> = run.iter().map(|p| p.block_ms.as_slice()).collect();
            let mut figures: Vec<(usize, Paired)> = run
                .iter()
                .zip(Floors::pooled(&slices))
                .map(|(pair, floors)| {
                    let scene = scenes.iter().position(|s| s.name == pair.scene).unwrap();
                    let [numerator, denominator] = floors.ms;
                    let own = [floors.ratio, numerator, denominator];
                    (scene, paired_of(&pair.numerator, &pair.denominator, own))
                })
                .collect();
            let own: Vec<Ratio> = figures.iter().map(|(_, f)| f.ratio).collect();
            history.add_and_widen(&machine, "default", &scenes, &mut figures);
            for ((scene, figures), own) in figures.into_iter().zip(own) {
                if figures.numerator == eq5 {
                    let entry = by_scene.entry(scene).or_default();
                    entry.0.push(figures.ratio);
                    entry.1.push(own);
                }
            }
        }
        assert_eq!(by_scene.len(), 4);
        let bounds = least.into_iter().zip(median_bounds);
        for ((scene, (ratios, own)), (least, median_bound)) in by_scene.iter().zip(bounds) {
            let values: Vec<f64> = ratios.iter().map(|r| r.value).collect();
            let sd = mean_and_deviation(&values).1;
            let mut widths: Vec<f64> = ratios.iter().map(|r| r.uncertainty).collect();
            widths.sort_by(f64::total_cmp);
            let median = (widths[4] + widths[5]) / 2.0;
            assert!(widths[9] <= widest * sd, "{scene}: {widths:?} against {sd}");
            assert!(
                median <= median_bound * sd,
                "{scene}: {widths:?} against {sd}"
            );
            let (widened, alone) = (overlapping(ratios), overlapping(own));
            assert!(widened >= least, "{scene}: {widened} of 45");
            assert!(
                widened > alone || alone == 45,
                "{scene}: {widened}, alone {alone}"
            );
        }
    }
}

//! The machine's runs, kept in a history file, for how far each paired
//! figure moves from one run to the next: what no single run can see. On
//! a shared host a state can last minutes and hold eq5 a quarter slower
//! through a whole default run, and a run's replicas share it
//! (docs/bench.md, "Between runs"). The runs of one build on this machine,
//! this one among them, show it: their figures' deviation about their
//! build's mean, pooled over the scenes and the builds of the machine's
//! latest runs, and over the figure's own scene alone where that moves
//! more, widens each paired interval to what another run gives.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::output::write_outputs;

use super::results::{Host, Machine, Paired};
use super::scene::Scene;
use super::stats::student_t975;

/// The latest runs of this machine whose spread widens a run's intervals:
/// enough for the pooled spread to settle, few enough that the host's
/// states of other days age out.
pub const HISTORY_RUNS: usize = 20;
/// The runs of all machines a history file keeps.
const KEPT_RUNS: usize = 200;

/// How far a paired figure moves from one run to the next on this machine.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BetweenRuns {
    /// The machine's runs with the figure it is measured from, this one included.
    pub runs: usize,
    /// Pooled over the scenes.
    #[serde(flatten)]
    pub pooled: Spread,
    /// The figure's own scene alone, once it has [`SCENE_DEGREES`]: a state
    /// of the host can fall on one scene's passes, which the pool dilutes.
    #[serde(default)]
    pub scene: Option<Spread>,
}

/// The deviation of runs about their build's mean, pooled over groups.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Per build (and scene), its runs less one.
    pub degrees: usize,
    /// The standard deviation of one run's log ratio, log numerator time
    /// and log denominator time: each a relative deviation.
    pub relative_deviation: [f64; 3],
}

/// The degrees of freedom from which a scene's own spread counts: below
/// them Student's t (12.7 at one, 4.3 at two) would make its interval
/// wider than any run needs, and the pool over scenes covers those runs.
pub const SCENE_DEGREES: usize = 3;

/// A history file and the runs it holds, oldest first.
#[derive(Debug)]
pub struct History {
    path: PathBuf,
    runs: Vec<Recorded>,
}

/// One run as the history keeps it.
#[derive(Debug, Serialize, Deserialize)]
struct Recorded {
    #[serde(flatten)]
    host: Host,
    /// The commit and the options that decide what is timed: the runs of
    /// one build are the repeats whose spread is pooled.
    build: String,
    figures: Vec<Figure>,
}

#[derive(Debug, Serialize, Deserialize)]
struct Figure {
    scene: String,
    numerator: String,
    denominator: String,
    bands: u32,
    /// The ratio, the numerator's time and the denominator's.
    values: [f64; 3],
}

/// The default history file: `shgen/bench-history.jsonl` in the user's
/// cache folder (`$XDG_CACHE_HOME`, else `~/.cache`), if there is one.
pub fn default_history() -> Option<PathBuf> {
    let absolute = |name: &str| {
        std::env::var_os(name)
            .map(PathBuf::from)
            .filter(|p| p.is_absolute())
    };
    let cache =
        absolute("XDG_CACHE_HOME").or_else(|| absolute("HOME").map(|h| h.join(".cache")))?;
    Some(cache.join("shgen").join("bench-history.jsonl"))
}

impl History {
    /// The runs in `path`, none if it does not exist yet.
    pub fn read(path: &Path) -> Result<History> {
        let fail = |what: String| Error::usage(format!("--history {}: {what}", path.display()));
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
            Err(e) => return Err(fail(e.to_string())),
        };
        let runs = text
            .lines()
            .enumerate()
            .filter(|(_, line)| !line.trim().is_empty())
            .map(|(number, line)| {
                serde_json::from_str(line).map_err(|e| {
                    fail(format!(
                        "line {}: not a run of shgen bench's history ({e})",
                        number + 1
                    ))
                })
            })
            .collect::<Result<_>>()?;
        Ok(History {
            path: path.to_path_buf(),
            runs,
        })
    }

    /// Adds this run's paired figures (by index into `scenes`) to the
    /// history and widens each interval to the larger of the run's own and
    /// the spread between runs: the latest [`HISTORY_RUNS`] of `machine`
    /// and this one, `setup` the options that decide what the run timed.
    pub fn add_and_widen(
        &mut self,
        machine: &Machine,
        setup: &str,
        scenes: &[Scene],
        paired: &mut [(usize, Paired)],
    ) {
        self.runs.push(Recorded {
            host: machine.host.clone(),
            build: format!("{} {setup}", machine.commit),
            figures: paired
                .iter()
                .filter(|(_, p)| {
                    [p.ratio, p.numerator_ms, p.denominator_ms]
                        .iter()
                        .all(|f| f.value.is_finite() && f.value > 0.0)
                })
                .map(|(scene, p)| Figure {
                    scene: scenes[*scene].name.clone(),
                    numerator: p.numerator.clone(),
                    denominator: p.denominator.clone(),
                    bands: p.bands,
                    values: [p.ratio.value, p.numerator_ms.value, p.denominator_ms.value],
                })
                .collect(),
        });
        let now = self.runs.last().expect("this run was just added");
        let same_machine: Vec<&Recorded> = self
            .runs
            .iter()
            .rev()
            .filter(|r| r.host == now.host)
            .take(HISTORY_RUNS + 1)
            .collect();
        for (scene, figures) in paired.iter_mut() {
            if let Some(between) = spread(&same_machine, figures, &scenes[*scene].name) {
                widen(figures, between);
            }
        }
    }

    /// Writes the history back, the oldest runs beyond [`KEPT_RUNS`] dropped.
    pub fn write(&self) -> Result<()> {
        let kept = &self.runs[self.runs.len().saturating_sub(KEPT_RUNS)..];
        let mut text = String::new();
        for run in kept {
            text += &serde_json::to_string(run).expect("a run serialises");
            text.push('\n');
        }
        if let Some(folder) = self.path.parent().filter(|f| !f.as_os_str().is_empty()) {
            std::fs::create_dir_all(folder).map_err(|e| {
                Error::usage(format!(
                    "--history: cannot create {}: {e}",
                    folder.display()
                ))
            })?;
        }
        write_outputs(&[(self.path.clone(), text.as_bytes())])
    }
}

/// How far `figures`' kind (its two series and band count) moves between
/// `runs`: per build and scene, the deviation of the logs about their mean,
/// pooled over the scenes and over `scene`'s alone. None with no build
/// timed twice.
fn spread(runs: &[&Recorded], figures: &Paired, scene: &str) -> Option<BetweenRuns> {
    let mut by_build_and_scene: BTreeMap<(&str, &str), Vec<[f64; 3]>> = BTreeMap::new();
    let mut timed_in = 0;
    for run in runs {
        let mut timed = false;
        for figure in &run.figures {
            if figure.numerator == figures.numerator
                && figure.denominator == figures.denominator
                && figure.bands == figures.bands
            {
                timed = true;
                by_build_and_scene
                    .entry((&run.build, &figure.scene))
                    .or_default()
                    .push(figure.values.map(f64::ln));
            }
        }
        timed_in += usize::from(timed);
    }
    let pooled = Spread::pooled(by_build_and_scene.values())?;
    let own = by_build_and_scene
        .iter()
        .filter(|((_, of), _)| *of == scene)
        .map(|(_, logs)| logs);
    Some(BetweenRuns {
        runs: timed_in,
        pooled,
        scene: Spread::pooled(own).filter(|s| s.degrees >= SCENE_DEGREES),
    })
}

impl Spread {
    /// The logs' deviation about each group's mean, pooled; none without
    /// a degree of freedom.
    fn pooled<'a>(groups: impl Iterator<Item = &'a Vec<[f64; 3]>>) -> Option<Spread> {
        let mut squares = [0.0; 3];
        let mut degrees = 0;
        for logs in groups {
            let n = logs.len() as f64;
            for (q, square) in squares.iter_mut().enumerate() {
                let mean = logs.iter().map(|l| l[q]).sum::<f64>() / n;
                *square += logs.iter().map(|l| (l[q] - mean).powi(2)).sum::<f64>();
            }
            degrees += logs.len() - 1;
        }
        (degrees > 0).then(|| Spread {
            degrees,
            relative_deviation: squares.map(|s| (s / degrees as f64).sqrt()),
        })
    }

    /// Each relative half-width of the 95% comparison interval: t/√2 of one
    /// run's deviation, as two runs' intervals overlap unless they differ
    /// by t·√2 deviations.
    fn half_widths(&self) -> [f64; 3] {
        let factor = student_t975(self.degrees) / std::f64::consts::SQRT_2;
        self.relative_deviation.map(|d| factor * d)
    }
}

/// Each of `figures`' intervals the largest of its own and the comparison
/// intervals of `between`'s spreads, over the scenes and the scene's own.
fn widen(figures: &mut Paired, between: BetweenRuns) {
    let mut half_widths = between.pooled.half_widths();
    if let Some(scene) = between.scene {
        for (width, own) in half_widths.iter_mut().zip(scene.half_widths()) {
            *width = width.max(own);
        }
    }
    let [ratio, numerator, denominator] = half_widths;
    for (figure, relative) in [
        (&mut figures.ratio, ratio),
        (&mut figures.numerator_ms, numerator),
        (&mut figures.denominator_ms, denominator),
    ] {
        figure.uncertainty = figure.uncertainty.max(relative * figure.value);
    }
    figures.between_runs = Some(between);
}

#[cfg(test)]
mod replay;

#[cfg(test)]
mod tests {
    use super::super::scene::TableScene;
    use super::super::stats::Ratio;
    use super::*;

    pub(super) fn machine(cpu: &str) -> Machine {
        Machine {
            host: Host {
                cpu: cpu.to_string(),
                cores: 2,
                adapter: "lavapipe".to_string(),
                lp_num_threads: Some("1".to_string()),
            },
            commit: "abc1234",
        }
    }

    pub(super) fn scenes() -> Vec<Scene> {
        TableScene::ALL.map(TableScene::scene).to_vec()
    }

    /// `numerator` over `denominator` at 9 bands with these figures (the
    /// ratio and the two floors) as the run's own.
    pub(super) fn paired_of(numerator: &str, denominator: &str, figures: [Ratio; 3]) -> Paired {
        let [ratio, numerator_ms, denominator_ms] = figures;
        Paired {
            numerator: numerator.to_string(),
            denominator: denominator.to_string(),
            bands: 9,
            ratio,
            numerator_ms,
            denominator_ms,
            block_ms: Vec::new(),
            within_run: figures.map(|f| f.uncertainty),
            between_runs: None,
        }
    }

    /// eq5 over eq11 with these floors, each interval `within` of its value.
    pub(super) fn paired(numerator_ms: f64, denominator_ms: f64, within: f64) -> Paired {
        let figure = |value: f64| Ratio {
            value,
            uncertainty: within * value,
        };
        let floors = [numerator_ms / denominator_ms, numerator_ms, denominator_ms];
        paired_of("eq5", "eq11", floors.map(figure))
    }

    /// One run of the first scene with these floors, added to `history`.
    fn add(history: &mut History, machine: &Machine, setup: &str, ms: [f64; 2]) -> Paired {
        let mut figures = [(0, paired(ms[0], ms[1], 0.001))];
        history.add_and_widen(machine, setup, &scenes(), &mut figures);
        figures[0].1.clone()
    }

    pub(super) fn empty() -> History {
        History {
            path: PathBuf::from("unused"),
            runs: Vec::new(),
        }
    }

    #[test]
    fn the_spread_pools_each_builds_deviation_on_this_machine_only() {
        let mut history = empty();
        for ms in [[9.0, 1.0], [10.0, 1.0], [11.0, 1.0]] {
            add(&mut history, &machine("EPYC"), "a", ms);
        }
        // Another machine's runs, however far apart, do not count.
        for ms in [[1.0, 1.0], [50.0, 1.0]] {
            add(&mut history, &machine("Xeon"), "a", ms);
        }
        // Nor do the same CPU's on lavapipe's default threads.
        let mut every_core = machine("EPYC");
        every_core.host.lp_num_threads = None;
        for ms in [[1.0, 1.0], [50.0, 1.0]] {
            add(&mut history, &every_core, "a", ms);
        }
        // Another build's runs are repeats of each other, not of the first
        // build's: its shift to 20 ms is not spread.
        add(&mut history, &machine("EPYC"), "b", [20.0, 2.0]);
        let last = add(&mut history, &machine("EPYC"), "b", [22.0, 2.0]);
        let logs = |v: &[f64]| -> f64 {
            let logs: Vec<f64> = v.iter().map(|x| x.ln()).collect();
            let mean = logs.iter().sum::<f64>() / logs.len() as f64;
            logs.iter().map(|l| (l - mean).powi(2)).sum()
        };
        let squares = logs(&[9.0, 10.0, 11.0]) + logs(&[20.0, 22.0]);
        let between = last.between_runs.unwrap();
        assert_eq!((between.runs, between.pooled.degrees), (5, 3));
        // One scene: its own spread is the pool.
        assert_eq!(between.scene, Some(between.pooled));
        let deviation = (squares / 3.0).sqrt();
        assert!((between.pooled.relative_deviation[1] - deviation).abs() < 1e-12);
        assert!((between.pooled.relative_deviation[0] - deviation).abs() < 1e-12);
        assert_eq!(between.pooled.relative_deviation[2], 0.0);
        // t at 3 degrees of freedom over √2, of the deviation, of the value.
        let expected = 3.182 / std::f64::consts::SQRT_2 * deviation * 22.0;
        assert!((last.numerator_ms.uncertainty - expected).abs() < 1e-9);
        // eq11's floor never moved: its own interval stays.
        assert_eq!(last.denominator_ms.uncertainty, 0.002);
        assert_eq!(last.within_run[2], 0.002);
    }

    #[test]
    fn a_scene_that_moves_alone_takes_its_own_spread_once_it_has_three_degrees() {
        let mut history = empty();
        // mixed's eq5 moves by 40% from run to run; the other scenes' stay.
        let mut run = |mixed_ms: f64| {
            let mut figures: Vec<(usize, Paired)> = (0..4)
                .map(|scene| {
                    let ms = if scene == 0 { mixed_ms } else { 10.0 };
                    (scene, paired(ms, 1.0, 0.001))
                })
                .collect();
            history.add_and_widen(&machine("EPYC"), "a", &scenes(), &mut figures);
            figures.into_iter().map(|(_, p)| p).collect::<Vec<Paired>>()
        };
        run(10.0);
        let second = run(14.0);
        let between = second[0].between_runs.unwrap();
        assert_eq!((between.pooled.degrees, between.scene), (4, None));
        // Below three degrees every scene takes the pool's interval alike.
        let relative = |p: &Paired| p.numerator_ms.uncertainty / p.numerator_ms.value;
        assert!((relative(&second[0]) - relative(&second[1])).abs() < 1e-12);
        run(10.0);
        let fourth = run(14.0);
        let mixed = fourth[0].between_runs.unwrap();
        let own = mixed.scene.unwrap();
        assert_eq!((own.degrees, mixed.pooled.degrees), (3, 12));
        // Its own deviation is twice the pool's, diluted by three calm scenes.
        assert!(
            (own.relative_deviation[1] - 2.0 * mixed.pooled.relative_deviation[1]).abs() < 1e-12
        );
        let expected = 3.182 / std::f64::consts::SQRT_2 * own.relative_deviation[1];
        assert!((relative(&fourth[0]) - expected).abs() < 1e-12);
        // A calm scene keeps the pool's, wider than its own (none).
        let calm = fourth[1].between_runs.unwrap();
        assert_eq!(calm.scene.unwrap().relative_deviation[1], 0.0);
        let pooled = 2.179 / std::f64::consts::SQRT_2 * calm.pooled.relative_deviation[1];
        assert!((relative(&fourth[1]) - pooled).abs() < 1e-12);
        assert!(relative(&fourth[0]) > 2.0 * relative(&fourth[1]));
    }

    #[test]
    fn a_first_run_keeps_its_own_interval_and_a_new_build_takes_the_machines_spread() {
        let mut history = empty();
        let first = add(&mut history, &machine("EPYC"), "a", [9.0, 1.0]);
        assert_eq!(first.between_runs, None);
        assert_eq!(first.ratio.uncertainty, first.within_run[0]);
        add(&mut history, &machine("EPYC"), "a", [10.0, 1.0]);
        let new_build = add(&mut history, &machine("EPYC"), "b", [30.0, 1.0]);
        let between = new_build.between_runs.unwrap();
        assert_eq!((between.runs, between.pooled.degrees), (3, 1));
        assert!(new_build.ratio.uncertainty > 10.0 * new_build.within_run[0]);
    }

    #[test]
    fn only_the_machines_latest_runs_count() {
        let mut history = empty();
        for k in 0..10 {
            add(
                &mut history,
                &machine("EPYC"),
                "a",
                [if k % 2 == 0 { 5.0 } else { 20.0 }, 1.0],
            );
        }
        let mut last = None;
        for k in 0..HISTORY_RUNS {
            last = Some(add(
                &mut history,
                &machine("EPYC"),
                "a",
                [10.0 + 0.01 * k as f64, 1.0],
            ));
        }
        let between = last.unwrap().between_runs.unwrap();
        assert_eq!(between.runs, HISTORY_RUNS + 1);
        assert!(between.pooled.relative_deviation[0] < 0.2, "{between:?}");
    }

    #[test]
    fn a_history_is_read_back_and_a_bad_line_is_refused() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("cache").join("history.jsonl");
        let mut history = History::read(&path).unwrap();
        add(&mut history, &machine("EPYC"), "a", [9.0, 1.0]);
        history.write().unwrap();
        let mut again = History::read(&path).unwrap();
        assert_eq!(again.runs.len(), 1);
        assert!(
            add(&mut again, &machine("EPYC"), "a", [10.0, 1.0])
                .between_runs
                .is_some()
        );
        std::fs::write(&path, "{\"cpu\": 1}\n").unwrap();
        let error = History::read(&path).unwrap_err().to_string();
        assert!(
            error.contains("line 1: not a run of shgen bench's history"),
            "{error}"
        );
        assert!(!error.contains('\n'), "{error}");
    }
}

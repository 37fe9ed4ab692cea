//! `shgen bench --compare EARLIER`: this run against an earlier run's
//! results.json, figure by figure. Only the paired figures carry intervals
//! that hold from one run to the next, so only they are judged: the ratio
//! of two passes timed in turn, which cancels most of the machine's state,
//! and, where both runs' histories measured how far they move between
//! runs, each pass's floor (docs/bench.md, "Between runs"). A series
//! row's time moves with the machine's state by more than its interval
//! says.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::results::{Host, Paired, Results};
use super::stats::Ratio;

/// What a run's results.json holds that a comparison reads.
#[derive(Debug, Deserialize)]
pub struct Figures {
    #[serde(skip)]
    folder: String,
    machine: RunMachine,
    scenes: Vec<SceneFigures>,
}

#[derive(Debug, Deserialize)]
struct RunMachine {
    #[serde(flatten)]
    host: Host,
    commit: String,
}

#[derive(Debug, Deserialize)]
struct SceneFigures {
    scene: String,
    paired: Vec<Paired>,
    rows: Vec<RowTime>,
}

#[derive(Debug, Deserialize)]
struct RowTime {
    series: String,
    bands: u32,
    timing: Median,
}

#[derive(Debug, Deserialize)]
struct Median {
    median_ms: f64,
}

impl Figures {
    /// The run in `folder`, from its results.json as this version of the
    /// bench writes it; `flag` names the option that gave the folder.
    pub fn read(folder: &Path, flag: &str) -> Result<Figures> {
        let path = folder.join("results.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| Error::usage(format!("{flag} {}: {e}", path.display())))?;
        let mut figures: Figures = serde_json::from_str(&text).map_err(|e| {
            Error::usage(format!(
                "{flag} {}: not a results.json of this shgen bench ({e})",
                path.display()
            ))
        })?;
        figures.folder = folder.display().to_string();
        Ok(figures)
    }

    /// The figures of a run just finished, to be written into `folder`.
    pub fn of(results: &Results, folder: &Path) -> Figures {
        let json = serde_json::to_value(results).expect("results serialise");
        let mut figures: Figures =
            serde_json::from_value(json).expect("results.json holds what a comparison reads");
        figures.folder = folder.display().to_string();
        figures
    }
}

/// One run against an earlier one.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The earlier run's folder and commit.
    pub earlier: String,
    pub earlier_commit: String,
    /// The later run's folder and commit.
    pub now: String,
    pub now_commit: String,
    /// The same CPU, core count and adapter in both runs.
    pub same_machine: bool,
    /// The machine's runs each run's spread between runs comes from (the
    /// fewest over its figures): 0 where its intervals are its own alone.
    pub earlier_runs_measured: usize,
    pub now_runs_measured: usize,
    /// The paired figures both runs timed across the run, judged: the
    /// ratios, and the floors where both runs measured their spread
    /// between runs.
    pub judged: Vec<Compared>,
    /// The series timed in both runs whose intervals hold within a run
    /// only: their change, not judged.
    pub not_judged: Vec<Change>,
    /// Paired figures that only one of the runs has.
    pub in_one_run_only: Vec<String>,
}

/// One figure in both runs.
#[derive(Clone, Debug, Serialize)]
pub struct Compared {
    pub scene: String,
    /// `eq5 / eq11`: the ratio of two series' shading times; `eq11`: a
    /// series' floor, in ms.
    pub figure: String,
    pub earlier: Ratio,
    pub now: Ratio,
    /// now / earlier.
    pub change: f64,
    /// The two intervals do not overlap.
    pub resolved: bool,
}

/// A series' time in both runs, by its median alone.
#[derive(Clone, Debug, Serialize)]
pub struct Change {
    pub scene: String,
    pub series: String,
    pub bands: u32,
    /// now / earlier.
    pub change: f64,
}

/// A paired entry's figures: the ratio of its two series, and with
/// `times` each series' floor.
fn figures(paired: &Paired, times: bool) -> Vec<(String, Ratio)> {
    let mut figures = vec![(
        format!("{} / {}", paired.numerator, paired.denominator),
        paired.ratio,
    )];
    if times {
        figures.push((paired.numerator.clone(), paired.numerator_ms));
        figures.push((paired.denominator.clone(), paired.denominator_ms));
    }
    figures
}

impl Figures {
    /// The fewest of the machine's runs that any paired figure's spread
    /// between runs comes from; 0 where one has none.
    fn runs_measured(&self) -> usize {
        self.scenes
            .iter()
            .flat_map(|s| &s.paired)
            .map(|p| p.between_runs.map_or(0, |b| b.runs))
            .min()
            .unwrap_or(0)
    }
}

/// `now` against `earlier`.
pub fn compare(earlier: &Figures, now: &Figures) -> Comparison {
    let mut judged: Vec<Compared> = Vec::new();
    let mut not_judged = Vec::new();
    let mut in_one_run_only = Vec::new();
    let (earlier_runs, now_runs) = (earlier.runs_measured(), now.runs_measured());
    let times = earlier_runs > 0 && now_runs > 0;
    for scene in &now.scenes {
        let before = earlier.scenes.iter().find(|s| s.scene == scene.scene);
        let earlier_figures: Vec<(String, Ratio)> = before
            .map(|b| b.paired.iter().flat_map(|p| figures(p, times)).collect())
            .unwrap_or_default();
        let mut seen = Vec::new();
        for (figure, value) in scene.paired.iter().flat_map(|p| figures(p, times)) {
            seen.push(figure.clone());
            match earlier_figures.iter().find(|(f, _)| *f == figure) {
                Some(&(_, was)) => judged.push(Compared {
                    scene: scene.scene.clone(),
                    change: value.value / was.value,
                    resolved: value.resolved_from(was),
                    figure,
                    earlier: was,
                    now: value,
                }),
                None => in_one_run_only.push(format!("{}: {figure}", scene.scene)),
            }
        }
        for (figure, _) in &earlier_figures {
            if !seen.contains(figure) {
                in_one_run_only.push(format!("{}: {figure}", scene.scene));
            }
        }
        let Some(before) = before else { continue };
        for row in &scene.rows {
            let was = before
                .rows
                .iter()
                .find(|r| r.series == row.series && r.bands == row.bands);
            if let Some(was) = was {
                not_judged.push(Change {
                    scene: scene.scene.clone(),
                    series: row.series.clone(),
                    bands: row.bands,
                    change: row.timing.median_ms / was.timing.median_ms,
                });
            }
        }
    }
    let (was, is) = (&earlier.machine, &now.machine);
    Comparison {
        earlier: earlier.folder.clone(),
        earlier_commit: was.commit.clone(),
        now: now.folder.clone(),
        now_commit: is.commit.clone(),
        same_machine: was.host == is.host,
        earlier_runs_measured: earlier_runs,
        now_runs_measured: now_runs,
        judged,
        not_judged,
        in_one_run_only,
    }
}

/// The comparison as a section of results.md.
pub fn markdown(comparison: &Comparison) -> String {
    let mut text = format!(
        "\n## The run in `{}` (commit {}) against the run in `{}` (commit {})\n\n",
        comparison.now, comparison.now_commit, comparison.earlier, comparison.earlier_commit
    );
    if !comparison.same_machine {
        text += "The earlier run is from another machine (CPU, cores, adapter or lavapipe's threads): a difference may be the machine's.\n\n";
    }
    text += "Each figure is a pass's floor, its fastest round of the blocks timed across the run (ms), or the ratio of two passes' floors, ± the interval its run gives it: the wider of the run's own and the spread of the machine's runs in its history. A difference is resolved where the two intervals do not overlap.";
    let measured = |runs: usize| match runs {
        0 => "its own alone (no build timed twice in its history)".to_string(),
        runs => format!("widened by the spread of {runs} runs"),
    };
    text += &format!(
        " The earlier run's intervals are {}; this run's {}.",
        measured(comparison.earlier_runs_measured),
        measured(comparison.now_runs_measured)
    );
    if comparison.earlier_runs_measured == 0 || comparison.now_runs_measured == 0 {
        text += " The floors are judged only where both runs measured their spread between runs, so only the ratios are.";
    }
    text += "\n\n";
    text += "| scene | figure | earlier | now | now / earlier | |\n|---|---|---:|---:|---:|---|\n";
    for c in &comparison.judged {
        let verdict = match (c.resolved, c.change > 1.0) {
            (false, _) => "not resolved",
            (true, true) => "resolved: higher",
            (true, false) => "resolved: lower",
        };
        text += &format!(
            "| {} | {} | {} | {} | {:.3} | {verdict} |\n",
            c.scene,
            c.figure,
            c.earlier.display(),
            c.now.display(),
            c.change
        );
    }
    let resolved = comparison.judged.iter().filter(|c| c.resolved).count();
    text += &format!(
        "\n{resolved} of {} differences resolved.",
        comparison.judged.len()
    );
    let changes = comparison.not_judged.iter().map(|c| c.change);
    let least = changes.clone().fold(f64::INFINITY, f64::min);
    let most = changes.fold(f64::NEG_INFINITY, f64::max);
    if !comparison.not_judged.is_empty() {
        text += &format!(
            " The times of the {} series rows in both runs moved by {least:.3}× to {most:.3}×; a time's interval holds within its run only, so they are not judged.",
            comparison.not_judged.len()
        );
    }
    if !comparison.in_one_run_only.is_empty() {
        text += &format!(
            " In one run only: {}.",
            comparison.in_one_run_only.join(", ")
        );
    }
    text + "\n"
}

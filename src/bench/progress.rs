//! The run's progress: an indicatif bar, or nothing at all.

/// An indicatif bar, or nothing at all.
pub(super) struct Progress(indicatif::ProgressBar);

impl Progress {
    pub(super) fn new(visible: bool, steps: u64) -> Progress {
        let bar = if visible {
            let bar = indicatif::ProgressBar::new(steps);
            bar.set_style(
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} {elapsed} {msg}")
                    .expect("valid progress template"),
            );
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        Progress(bar)
    }

    /// Marks the previous step done and names the next.
    pub(super) fn step(&self, name: &str) {
        if !self.0.message().is_empty() {
            self.0.inc(1);
        }
        self.0.set_message(name.to_string());
    }

    pub(super) fn finish(&self) {
        self.0.finish_and_clear();
    }
}

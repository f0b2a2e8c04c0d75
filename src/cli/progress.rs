//! What `tileshade render` says while it works: for one image exactly what it always
//! said; for a batch a progress bar on a terminal, plain lines otherwise, and a summary.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// How progress is shown.
enum Mode {
    /// One image: `wrote PATH (WxH)`, errors left to the caller.
    Single,
    /// A batch on a terminal.
    Bar(ProgressBar),
    /// A batch writing to a file or pipe: one line per image.
    Lines,
}

/// Counts and shows the images of a run.
pub struct Progress {
    mode: Mode,
    /// Images to render in this run.
    planned: usize,
    rendered: usize,
    failed: usize,
    started: Instant,
}

impl Progress {
    /// `single`: the run is one image. `planned`: images this run renders.
    pub fn new(single: bool, planned: usize) -> Self {
        let mode = if single {
            Mode::Single
        } else if std::io::stderr().is_terminal() {
            let bar =
                ProgressBar::with_draw_target(Some(planned as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:30} {pos}/{len} images, {elapsed} elapsed, {eta} left  {wide_msg}",
            ) {
                bar.set_style(style);
            }
            Mode::Bar(bar)
        } else {
            Mode::Lines
        };
        Progress {
            mode,
            planned,
            rendered: 0,
            failed: 0,
            started: Instant::now(),
        }
    }

    /// A line that must not be torn by the bar.
    fn say(&self, line: &str) {
        match &self.mode {
            Mode::Bar(bar) => bar.println(line),
            Mode::Single | Mode::Lines => eprintln!("{line}"),
        }
    }

    /// Position `[k/n]` of the next finished image.
    fn position(&self) -> String {
        format!("[{}/{}]", self.rendered + self.failed, self.planned)
    }

    pub fn warning(&self, text: &str) {
        self.say(&format!("warning: {text}"));
    }

    /// An image written to `path`.
    pub fn wrote(&mut self, path: &Path, size: (u32, u32)) {
        self.rendered += 1;
        let line = format!("wrote {} ({}x{})", path.display(), size.0, size.1);
        match &self.mode {
            Mode::Single => eprintln!("{line}"),
            Mode::Lines => eprintln!("{} {line}", self.position()),
            Mode::Bar(bar) => {
                bar.set_message(path.display().to_string());
                bar.inc(1);
            }
        }
    }

    /// `images` images of `what` that failed because of `reason`.
    pub fn failed(&mut self, what: &str, images: usize, reason: &str) {
        self.failed += images;
        let line = format!("{} failed: {what}: {reason}", self.position());
        self.say(&line);
        if let Mode::Bar(bar) = &self.mode {
            bar.inc(images as u64);
        }
    }

    pub fn failures(&self) -> usize {
        self.failed
    }

    /// Ends the bar and prints `rendered R, failed F, skipped S … in T s (X images/s)`.
    pub fn summary(&self, skipped: usize, scope: &str) {
        if let Mode::Bar(bar) = &self.mode {
            bar.finish_and_clear();
        }
        if matches!(self.mode, Mode::Single) {
            return;
        }
        let seconds = self.started.elapsed().as_secs_f64();
        let rate = if seconds > 0.0 {
            self.rendered as f64 / seconds
        } else {
            0.0
        };
        eprintln!(
            "rendered {}, failed {}, skipped {} ({scope}) in {seconds:.2} s ({rate:.2} images/s)",
            self.rendered, self.failed, skipped
        );
    }
}

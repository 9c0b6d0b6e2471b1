//! Progress on stderr for commands that run many simulations: a bar on a terminal, a few plain
//! lines otherwise (logs, CI), nothing with `--quiet`.

use std::io::IsTerminal;
use std::sync::Mutex;

pub struct Progress {
    label: &'static str,
    total: usize,
    mode: Mode,
}

enum Mode {
    Quiet,
    Bar(indicatif::ProgressBar),
    /// Plain lines, one every `every` steps (and the last); the count so far.
    Lines {
        every: usize,
        done: Mutex<usize>,
    },
}

impl Progress {
    pub fn new(label: &'static str, total: usize, quiet: bool) -> Self {
        let mode = if quiet || total == 0 {
            Mode::Quiet
        } else if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{prefix} [{bar:30}] {pos}/{len} {elapsed_precise} (eta {eta}) {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_prefix(label);
            Mode::Bar(bar)
        } else {
            // A log stays readable: every step of a short job, about twenty lines of a long one.
            Mode::Lines {
                every: if total <= 40 { 1 } else { total.div_ceil(20) },
                done: Mutex::new(0),
            }
        };
        Progress { label, total, mode }
    }

    /// One step done; `what` names it.
    pub fn tick(&self, what: &str) {
        match &self.mode {
            Mode::Quiet => {}
            Mode::Bar(bar) => {
                bar.set_message(what.to_string());
                bar.inc(1);
            }
            Mode::Lines { every, done } => {
                let mut done = done.lock().unwrap_or_else(|e| e.into_inner());
                *done += 1;
                if *done % every == 0 || *done == self.total {
                    say!("{} [{}/{}] {what}", self.label, *done, self.total);
                }
            }
        }
    }

    /// `done` steps of the total done (one long job reporting its own count).
    pub fn at(&self, done: usize, what: &str) {
        match &self.mode {
            Mode::Quiet => {}
            Mode::Bar(bar) => {
                bar.set_message(what.to_string());
                bar.set_position(done as u64);
            }
            Mode::Lines { every, done: last } => {
                let mut last = last.lock().unwrap_or_else(|e| e.into_inner());
                if done / every > *last / every || (done == self.total && *last < done) {
                    say!("{} [{done}/{}] {what}", self.label, self.total);
                }
                *last = done;
            }
        }
    }

    /// Remove the bar before the command's summary line.
    pub fn finish(&self) {
        if let Mode::Bar(bar) = &self.mode {
            bar.finish_and_clear();
        }
    }
}

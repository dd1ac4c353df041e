//! Progress of a long command on the terminal: a bar with an ETA on an interactive stderr, plain
//! lines on stdout otherwise (CI logs, pipes), so logs stay readable either way.

use indicatif::{ProgressBar, ProgressStyle};

pub struct Progress {
    bar: ProgressBar,
    interactive: bool,
}

impl Progress {
    /// A bar of `total` steps drawn with indicatif's `template`.
    pub fn new(total: u64, template: &str) -> Self {
        let interactive = std::io::IsTerminal::is_terminal(&std::io::stderr());
        let bar = match interactive {
            true => ProgressBar::new(total).with_style(
                ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            ),
            false => ProgressBar::hidden(),
        };
        Self { bar, interactive }
    }

    /// Prints `line` above the bar (or on stdout without one).
    pub fn say(&self, line: &str) {
        match self.interactive {
            true => self.bar.println(line),
            false => println!("{line}"),
        }
    }

    pub fn set_position(&self, position: u64) {
        self.bar.set_position(position);
    }

    pub fn set_message(&self, message: String) {
        self.bar.set_message(message);
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

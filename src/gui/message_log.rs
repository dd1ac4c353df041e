//! The app's message log: every status a panel reports, with the time it appeared and its level;
//! the status line shows the newest, so an old error never hides what happened after it.

use std::collections::VecDeque;

/// How serious a message is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Info,
    Error,
}

/// One message.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Seconds since midnight UTC when it appeared.
    pub utc_s: u64,
    pub level: Level,
    /// The panel it came from ("label", "train", "eval").
    pub source: &'static str,
    pub text: String,
}

impl Entry {
    /// `HH:MM:SS` (UTC).
    pub fn time(&self) -> String {
        let s = self.utc_s % 86_400;
        format!("{:02}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    }
}

/// The last [`MessageLog::CAPACITY`] messages, oldest first.
#[derive(Debug, Default)]
pub struct MessageLog {
    entries: VecDeque<Entry>,
    /// The last text seen from each source (a status repeated every frame is logged once).
    last: Vec<(&'static str, String)>,
}

impl MessageLog {
    pub const CAPACITY: usize = 500;

    /// Notes `text` as the current status of `source`; logs it when it differs from that source's
    /// last status. A text starting with "error" is an error.
    pub fn observe(&mut self, source: &'static str, text: &str, utc_s: u64) {
        if text.is_empty() {
            return;
        }
        match self.last.iter_mut().find(|(s, _)| *s == source) {
            Some((_, last)) if last == text => return,
            Some((_, last)) => *last = text.to_string(),
            None => self.last.push((source, text.to_string())),
        }
        let level = if text.trim_start().to_lowercase().starts_with("error") {
            Level::Error
        } else {
            Level::Info
        };
        if self.entries.len() == Self::CAPACITY {
            self.entries.pop_front();
        }
        self.entries.push_back(Entry {
            utc_s,
            level,
            source,
            text: text.to_string(),
        });
    }

    /// The newest message.
    pub fn newest(&self) -> Option<&Entry> {
        self.entries.back()
    }

    /// The newest message of `source`.
    pub fn newest_from(&self, source: &str) -> Option<&Entry> {
        self.entries.iter().rev().find(|e| e.source == source)
    }

    pub fn entries(&self) -> impl DoubleEndedIterator<Item = &Entry> {
        self.entries.iter()
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// Seconds since the Unix epoch, now (0 if the clock is before it).
pub fn now_utc_s() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_later_message_replaces_an_error_and_repeats_are_logged_once() {
        let mut log = MessageLog::default();
        log.observe("label", "error: no checkpoint at data/x", 10);
        log.observe("label", "error: no checkpoint at data/x", 11);
        log.observe("label", "saved YcbHammer 1", 3_723);
        assert_eq!(log.len(), 2);
        let newest = log.newest().unwrap();
        assert_eq!(newest.text, "saved YcbHammer 1");
        assert_eq!(newest.level, Level::Info);
        assert_eq!(newest.time(), "01:02:03");
        assert_eq!(log.entries().next().unwrap().level, Level::Error);
        // Another panel's status is its own line of history.
        log.observe("train", "saved YcbHammer 1", 3_724);
        assert_eq!(log.len(), 3);
    }

    #[test]
    fn keeps_the_newest_capacity_messages() {
        let mut log = MessageLog::default();
        for i in 0..MessageLog::CAPACITY + 5 {
            log.observe("eval", &format!("attempt {i}"), i as u64);
        }
        assert_eq!(log.len(), MessageLog::CAPACITY);
        assert_eq!(log.entries().next().unwrap().text, "attempt 5");
    }
}

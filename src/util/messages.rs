//! Errors as users read them: an error and its causes on one line, each cause once.

/// `error` and its causes joined by ": ", each once: a message that already quotes its cause
/// (`cannot read X: <os error>`) does not repeat it, and a captured backtrace (candle adds one when
/// RUST_BACKTRACE is set) is left out.
pub fn one_line(error: &(dyn std::error::Error + 'static)) -> String {
    let without_backtrace = |text: String| -> String {
        let mut kept = Vec::new();
        for line in text.lines() {
            let t = line.trim_start();
            let frame = t
                .split_once(": ")
                .is_some_and(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
            if frame && !kept.is_empty() {
                break;
            }
            kept.push(line);
        }
        kept.join("\n").trim_end().to_string()
    };
    let mut out = String::new();
    let mut cause = Some(error);
    while let Some(e) = cause {
        let text = without_backtrace(e.to_string());
        if !text.is_empty() && !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
        cause = e.source();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[derive(Debug, thiserror::Error)]
    #[error("loading the model")]
    struct Context(#[source] candle_core::Error);

    #[test]
    fn names_each_cause_once_and_drops_backtraces() {
        let os = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file (os error 2)");
        let quoted = crate::scene::SceneError::Io {
            path: "set".into(),
            source: os,
        };
        let text = one_line(&quoted);
        assert_eq!(text.matches("os error 2").count(), 1, "{text}");

        let candle = candle_core::Error::WithBacktrace {
            inner: Box::new(candle_core::Error::Msg("shape mismatch".into())),
            backtrace: Box::new(std::backtrace::Backtrace::force_capture()),
        };
        assert_eq!(
            one_line(&Context(candle)),
            "loading the model: shape mismatch"
        );
    }
}

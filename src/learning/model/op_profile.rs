//! Wall time spent in each custom CPU op, summed per op and input shape while profiling is on (for
//! `bench train --profile`); off, a timer costs one atomic load.

use std::collections::BTreeMap;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

static ENABLED: AtomicBool = AtomicBool::new(false);
static TOTALS: Mutex<BTreeMap<String, OpTotal>> = Mutex::new(BTreeMap::new());

/// Calls and summed wall time of one op on one input shape.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct OpTotal {
    pub calls: usize,
    pub seconds: f64,
}

/// Turns recording on or off (process-wide).
pub fn set_enabled(on: bool) {
    ENABLED.store(on, Ordering::Relaxed);
}

/// The totals recorded since the last call, by op label; clears them.
pub fn take() -> BTreeMap<String, OpTotal> {
    std::mem::take(&mut *TOTALS.lock().unwrap_or_else(|e| e.into_inner()))
}

/// Records the time until it is dropped under a label, built only while profiling is on.
pub struct OpTimer(Option<(Instant, String)>);

impl OpTimer {
    pub fn start(label: impl FnOnce() -> String) -> Self {
        Self(
            ENABLED
                .load(Ordering::Relaxed)
                .then(|| (Instant::now(), label())),
        )
    }
}

impl Drop for OpTimer {
    fn drop(&mut self) {
        if let Some((start, label)) = self.0.take() {
            let seconds = start.elapsed().as_secs_f64();
            let mut totals = TOTALS.lock().unwrap_or_else(|e| e.into_inner());
            let total = totals.entry(label).or_default();
            total.calls += 1;
            total.seconds += seconds;
        }
    }
}

/// `"name NxCxHxW"` for an op on `dims`.
pub fn label(name: &str, dims: &[usize]) -> String {
    let dims: Vec<String> = dims.iter().map(|d| d.to_string()).collect();
    format!("{name} {}", dims.join("x"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_only_while_enabled() {
        // One test touches the process-wide state, so parallel tests cannot interleave with it.
        set_enabled(false);
        drop(OpTimer::start(|| "off".into()));
        set_enabled(true);
        drop(OpTimer::start(|| label("op", &[2, 3])));
        drop(OpTimer::start(|| label("op", &[2, 3])));
        set_enabled(false);
        let totals = take();
        assert!(!totals.contains_key("off"));
        assert_eq!(totals["op 2x3"].calls, 2);
        assert!(take().is_empty());
    }
}

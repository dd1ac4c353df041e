//! What a grasp or place ends with: a held object or the one reason it failed. One failure enum
//! serves the simulator, the evaluation records, labeling and every report.

use serde::{Deserialize, Serialize};

/// Why a grasp attempt failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureReason {
    /// The fingers closed on nothing.
    Missed,
    /// Something was between the pads after closing but not at home.
    Slipped,
    /// No joint solution for the grasp or approach pose.
    Unreachable,
    /// The object between the pads at home was already there with the jaw fully open, before the
    /// descent: something wedged in the open jaw (a place cannot release it), so nothing was picked.
    StuckInGripper,
    /// The arm or palm hit an object on the way down, and the grasp failed.
    Collision,
    /// The chosen pixel has no depth or lies outside the image: there was nothing to grasp at.
    InvalidPixel,
    /// The grasp lifted an object other than the one being labelled.
    HeldAnotherObject,
    /// The policy found nothing to grasp, so no attempt was made.
    NoPick,
}

impl FailureReason {
    /// Every reason, in report order.
    pub const ALL: [Self; 8] = [
        Self::Missed,
        Self::Slipped,
        Self::Unreachable,
        Self::StuckInGripper,
        Self::Collision,
        Self::InvalidPixel,
        Self::HeldAnotherObject,
        Self::NoPick,
    ];

    /// The name used in reports (the same as its JSON form).
    pub fn name(self) -> &'static str {
        match self {
            Self::Missed => "missed",
            Self::Slipped => "slipped",
            Self::Unreachable => "unreachable",
            Self::StuckInGripper => "stuck_in_gripper",
            Self::Collision => "collision",
            Self::InvalidPixel => "invalid_pixel",
            Self::HeldAnotherObject => "held_another_object",
            Self::NoPick => "no_pick",
        }
    }
}

impl std::fmt::Display for FailureReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A successful grasp: the object held between the pads at home.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Held {
    /// Its name (its folder in the object set).
    pub object: String,
}

/// The result of a grasp attempt.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspOutcome {
    pub result: Result<Held, FailureReason>,
    /// The jaw's opening at the end (m).
    pub opening_m: f64,
    pub sim_time_s: f64,
}

impl GraspOutcome {
    pub fn success(&self) -> bool {
        self.result.is_ok()
    }

    /// The object held at home, on a success.
    pub fn held_object(&self) -> Option<&str> {
        self.result.as_ref().ok().map(|h| h.object.as_str())
    }

    /// Why it failed, on a failure.
    pub fn failure(&self) -> Option<FailureReason> {
        self.result.as_ref().err().copied()
    }
}

/// The result of a place: whether the held object ended in tote 2.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlaceOutcome {
    pub object: Option<String>,
    pub in_tote_2: bool,
    pub sim_time_s: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_json_forms_and_unique() {
        let mut seen = std::collections::BTreeSet::new();
        for r in FailureReason::ALL {
            assert_eq!(
                serde_json::to_string(&r).unwrap(),
                format!("\"{}\"", r.name())
            );
            let back: FailureReason = serde_json::from_str(&format!("\"{r}\"")).unwrap();
            assert_eq!(back, r);
            assert!(seen.insert(r.name()));
        }
    }
}

//! The homework's protocol in one place: which scene seed each label and evaluation attempt uses,
//! how many labels, tries and attempts there are. Users compare their runs against these numbers.

/// Labels per training object (5 objects x 12 = the homework's 60 labels).
pub const LABELS_PER_OBJECT: usize = 12;
/// Oracle candidates tried on one labeling scene before it is skipped.
pub const LABEL_MAX_TRIES: usize = 12;
/// Labeling scenes of one object skipped (no candidate lifted it) before the object is given up.
pub const LABEL_MAX_SKIPS: usize = 5;

/// Offset of the pick tasks' seeds from the labeling seeds, so evaluation scenes are never labelled.
pub const PICK_SEED_OFFSET: u64 = 10_000;
/// Attempts per object in pick_training and pick_testing.
pub const PICK_ATTEMPTS_PER_OBJECT: usize = 3;

/// The homework's default empty_bin seed.
pub const EMPTY_BIN_SEED: u64 = 10_000_000;
/// The five empty_bin seeds the homework's target is stated on.
pub const HOMEWORK_EMPTY_BIN_SEEDS: [u64; 5] = [EMPTY_BIN_SEED, 1, 2, 3, 4];
/// Attempts in one empty_bin run.
pub const EMPTY_BIN_ATTEMPTS: usize = 25;
/// The homework's empty_bin target: at most this many objects left in a bin.
pub const EMPTY_BIN_TARGET_LEFT: usize = 3;

/// Epochs of a homework training run: the MiniUNet's and the action-regression baseline's.
pub const AFFORDANCE_EPOCHS: usize = 101;
pub const ACTION_REGRESSION_EPOCHS: usize = 201;

/// The scene seed of label `label_index` of the object at `object_index` in the object list.
pub fn label_seed(object_index: usize, label_index: usize) -> u64 {
    object_index as u64 * 100 + label_index as u64
}

/// The scene seed of pick attempt `attempt_index` on the object at `object_index`.
pub fn pick_seed(object_index: usize, attempt_index: usize) -> u64 {
    label_seed(object_index, attempt_index) + PICK_SEED_OFFSET
}

/// Whether labeling scene `label_index` of an object is one of the homework's own (its first
/// `per_object` seeds), as opposed to a later scene tried after skips.
pub fn is_homework_label_scene(label_index: usize, per_object: usize) -> bool {
    label_index < per_object
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_follow_the_homework_rules() {
        // The homework's train.py/eval.py: seed n*100 + i, and +10000 for the pick evaluations.
        assert_eq!(label_seed(0, 0), 0);
        assert_eq!(label_seed(4, 11), 411);
        assert_eq!(pick_seed(2, 1), 10_201);
        assert_eq!(HOMEWORK_EMPTY_BIN_SEEDS, [10_000_000, 1, 2, 3, 4]);
        assert_eq!(5 * LABELS_PER_OBJECT, 60);
    }
}

//! The checkpoint chooser shared by the label and eval panels: a path field whose empty value means
//! the model kind's default checkpoint in the data folder.

use std::path::{Path, PathBuf};

/// A one-line "checkpoint" text field; leave it empty for `<data>/<model>/best.safetensors`.
pub fn checkpoint_field(ui: &mut egui::Ui, text: &mut String, width: f32) {
    ui.horizontal(|ui| {
        ui.label("checkpoint");
        ui.add(
            egui::TextEdit::singleline(text)
                .hint_text("data/<model>/best.safetensors")
                .desired_width(width),
        );
    });
}

/// The checkpoint the field's `text` names, or `<data_dir>/<folder>/best.safetensors` when it is empty.
pub fn chosen_checkpoint(text: &str, folder: &str, data_dir: &Path) -> PathBuf {
    match text.trim() {
        "" => data_dir.join(folder).join("best.safetensors"),
        chosen => PathBuf::from(chosen),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_means_the_kind_default_and_a_path_is_taken_as_typed() {
        let data = Path::new("data");
        assert_eq!(
            chosen_checkpoint("  ", "action_regression", data),
            Path::new("data/action_regression/best.safetensors")
        );
        assert_eq!(
            chosen_checkpoint(" out/run/best.safetensors ", "affordance", data),
            Path::new("out/run/best.safetensors")
        );
    }
}

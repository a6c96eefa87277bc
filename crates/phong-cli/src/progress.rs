//! Progress bars for commands that render many frames (`phong sweep`, `phong turntable`): on
//! standard error, and only when it is a terminal (indicatif hides a bar drawn elsewhere), so
//! pipes, logs and tests see nothing of them.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar counting `total` items of `what` (`cells`, `frames`).
pub fn bar(total: usize, what: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    let template = format!("{{spinner}} {what} [{{bar:30}}] {{pos}}/{{len}} {{elapsed}}");
    if let Ok(style) = ProgressStyle::with_template(&template) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

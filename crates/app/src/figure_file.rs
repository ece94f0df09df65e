//! A figure written to the file a request names, in the format of its extension; the
//! extension is checked before any work.

use crate::AppError;
use softfuse_plot::{Figure, Format};

/// Refuses a figure path whose extension names no format we write.
pub fn check_figure_path(path: &str) -> Result<(), AppError> {
    Format::from_path(path)
        .map(|_| ())
        .map_err(|e| AppError::Input(format!("plot: {e}")))
}

/// Writes `figure` to `path` in the format its extension names.
pub fn write_figure(figure: &Figure, path: &str) -> Result<(), AppError> {
    let format = Format::from_path(path).map_err(|e| AppError::Input(e.to_string()))?;
    let bytes = softfuse_plot::render(figure, format).map_err(|e| match e {
        softfuse_plot::PlotError::Empty(_) => AppError::Input(e.to_string()),
        e => AppError::Output(e.to_string()),
    })?;
    std::fs::write(path, bytes).map_err(|e| AppError::Output(format!("cannot write {path}: {e}")))
}

//! `preview export`: the synthesised controller as code that runs outside Preview Lab —
//! C99 for an embedded loop, a numpy module, an Octave/MATLAB function file — with a
//! test-vector file of the Rust controller's own outputs to check it against.
//!
//! Every language runs the same step (Fig. 4.1 of the thesis, [`crate::h2::ControllerRuntime`]):
//! an IIR part of order n_K driven by ζ = [y; r(k−N); r(k); v] and an FIR part
//! v = F·[r(k−N); …; r(k−1)] over a ring buffer of the last N previewed samples:
//!
//! ```text
//! v       = F [r(k−N); …; r(k−1)]
//! [ξ⁺; u] = K [ξ; y; r(k−N); r(k); v],      K = [A B; C D]
//! ```
//!
//! [`Runnable`] brings every kind of synthesis to that form; [`c`], [`python`] and
//! [`matlab`] print it; [`vectors`] runs it in Rust on seeded inputs; [`write`] puts the
//! files on disk all at once or not at all.

pub mod c;
pub mod matlab;
mod modal;
pub mod python;
mod runnable;
mod text;
pub mod vectors;
pub mod write;

#[cfg(test)]
mod tests;

use crate::design::Design;
use crate::error::{Error, Result};
pub use runnable::{Kind, Provenance, Runnable};

/// The target languages of `preview export --lang`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Language {
    /// C99: `NAME.h` and `NAME.c`.
    C,
    /// Python with numpy: `NAME.py`.
    Python,
    /// GNU Octave / MATLAB: `NAME.m`.
    Matlab,
}

impl Language {
    /// The names `--lang` accepts.
    pub const NAMES: [&'static str; 3] = ["c", "python", "matlab"];

    /// The language called `name` (one of [`Language::NAMES`]).
    pub fn parse(name: &str) -> Result<Language> {
        match name {
            "c" => Ok(Language::C),
            "python" => Ok(Language::Python),
            "matlab" | "octave" => Ok(Language::Matlab),
            other => Err(Error::input(
                "--lang",
                format!("\"{other}\" is not a language the controller can be exported to"),
                "use c, python or matlab (matlab also runs in GNU Octave)",
            )),
        }
    }
}

/// One generated file: its name (no directory) and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct File {
    pub name: String,
    pub contents: String,
}

/// The default `--name`.
pub const DEFAULT_NAME: &str = "preview_controller";

/// The longest name accepted (MATLAB's limit on function names).
const MAX_NAME: usize = 63;

/// Checks that `name` can be a C identifier prefix, a Python module and a MATLAB
/// function: a letter, then letters, digits or underscores.
pub fn check_name(name: &str) -> Result<()> {
    let mut chars = name.chars();
    let starts = chars.next().is_some_and(|c| c.is_ascii_alphabetic());
    if !starts || !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') || name.len() > MAX_NAME {
        return Err(Error::input(
            "--name",
            format!("\"{name}\" cannot name the controller's code"),
            format!(
                "use a letter followed by letters, digits or underscores, at most {MAX_NAME} characters (it prefixes every C name and is the Python module and MATLAB function name), e.g. {DEFAULT_NAME}"
            ),
        ));
    }
    Ok(())
}

/// Synthesises `design` and returns the files of its controller in `language`, named
/// `name`, with the test-vector file `NAME_vectors.txt`.
pub fn export(design: &Design, language: Language, name: &str) -> Result<Vec<File>> {
    check_name(name)?;
    let runnable = Runnable::new(design)?;
    export_runnable(&runnable, language, name)
}

/// The files of an already synthesised controller (see [`export`]).
pub fn export_runnable(runnable: &Runnable, language: Language, name: &str) -> Result<Vec<File>> {
    check_name(name)?;
    let mut files = match language {
        Language::C => c::generate(runnable, name),
        Language::Python => vec![python::generate(runnable, name)],
        Language::Matlab => vec![matlab::generate(runnable, name)],
    };
    files.push(vectors::file(runnable, name)?);
    Ok(files)
}

//! Errors of the lab-signal stages: a bad parameter ([`ParamError`]), a bad
//! data file ([`ImportError`], naming the line or sheet row and the column),
//! and a record that cannot be processed ([`ProcessError`]).

use thiserror::Error;

/// A parameter out of range (`field` = its TOML key): the params kit's type.
pub use frostrock_params::ParamError;

/// Where in a data file a problem sits: a CSV line or a spreadsheet row
/// (both 1-based, as an editor or a spreadsheet shows them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    /// Line of a text (CSV) file.
    Line(usize),
    /// Row of a spreadsheet.
    SheetRow(usize),
}

impl std::fmt::Display for Place {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Place::Line(n) => write!(f, "line {n}"),
            Place::SheetRow(n) => write!(f, "sheet row {n}"),
        }
    }
}

/// Why a lab file could not be imported. Every variant names the file; the
/// cell-level ones name the line (or sheet row) and the column.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ImportError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The file extension is not one the importer reads.
    #[error(
        "{file}: unsupported file type (expected .csv, .tsv, .txt, .xlsx, .xlsm, .xls or .ods)"
    )]
    UnsupportedType {
        /// File name.
        file: String,
    },
    /// The file could not be read as a workbook or as UTF-8 text.
    #[error("{file}: cannot read: {reason}")]
    Unreadable {
        /// File name.
        file: String,
        /// What the reader said.
        reason: String,
    },
    /// The header lacks a column the parameters name.
    #[error("{file}: {place}: no column `{column}` in the header (found: {found})")]
    MissingColumn {
        /// File name.
        file: String,
        /// Where the header is.
        place: Place,
        /// The column asked for.
        column: String,
        /// The header's columns, comma-separated.
        found: String,
    },
    /// A cell is not a finite number.
    #[error("{file}: {place}, column `{column}`: {problem}")]
    BadCell {
        /// File name.
        file: String,
        /// Where the cell is.
        place: Place,
        /// Column name.
        column: String,
        /// What is wrong (`not a number: "abc"`, `NaN`, `missing cell`).
        problem: String,
    },
    /// Time does not increase, or the sampling is not uniform.
    #[error("{file}: {place}, column `{column}`: {problem}")]
    BadTime {
        /// File name.
        file: String,
        /// Where the offending sample is.
        place: Place,
        /// The time column's name.
        column: String,
        /// What is wrong.
        problem: String,
    },
    /// Fewer samples than processing needs.
    #[error("{file}: only {found} data rows, at least {needed} are needed")]
    TooFewSamples {
        /// File name.
        file: String,
        /// Rows found.
        found: usize,
        /// Rows needed.
        needed: usize,
    },
}

/// Why a bar record could not be processed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProcessError {
    /// A parameter is out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The record itself is inconsistent (lengths, non-finite values, set-up).
    #[error("bad record: {0}")]
    BadRecord(String),
    /// No pulse stands out of the noise, or the record ends too early.
    #[error("no usable pulse: {0}")]
    NoPulse(String),
}

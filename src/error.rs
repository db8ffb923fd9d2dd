//! Errors that reach the user. Each renders as one line that says where (file, line and column
//! when there is one) and what was expected, in the `file:line:column: message` form that
//! editors and terminals turn into links.

use std::fmt;
use std::ops::Range;
use std::path::PathBuf;

/// A position in a text file, 1-based.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub column: usize,
}

impl Location {
    /// The line and column (in characters) of byte `offset` of `source`.
    pub fn of_offset(file: &str, source: &str, offset: usize) -> Location {
        let mut offset = offset.min(source.len());
        while !source.is_char_boundary(offset) {
            offset -= 1;
        }
        let before = &source[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let column = before[line_start..].chars().count() + 1;
        Location {
            file: file.to_owned(),
            line,
            column,
        }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Everything that can go wrong between a scene file and the written images.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene file is not valid TOML, has an unknown key, or a value is out of range.
    #[error("{location}: {message}")]
    Scene { location: Location, message: String },
    /// A file could not be read or written, or its contents are not what was expected.
    #[error("{}: {message}", path.display())]
    File { path: PathBuf, message: String },
    /// A command-line value is invalid.
    #[error("{option}: {message}")]
    Option {
        option: &'static str,
        message: String,
    },
    /// A render was asked to stop (a signal) and left what it had in its checkpoint.
    #[error("stopped: {0}")]
    Stopped(String),
}

/// `text` (a name or value read from a file) with its control characters escaped (`\n`,
/// `\u{1b}`), so that a message quoting it stays on one line and cannot move the terminal's
/// cursor.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl Error {
    /// A scene error at byte range `span` of `source`.
    pub fn at(file: &str, source: &str, span: Range<usize>, message: impl Into<String>) -> Error {
        Error::Scene {
            location: Location::of_offset(file, source, span.start),
            message: message.into(),
        }
    }

    /// An error about a file.
    pub fn file(path: impl Into<PathBuf>, message: impl Into<String>) -> Error {
        Error::File {
            path: path.into(),
            message: message.into(),
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_become_lines_and_columns() {
        let src = "a = 1\nbé = 2\n";
        assert_eq!(Location::of_offset("f", src, 0).to_string(), "f:1:1");
        // 'é' is two bytes but one column.
        let at = src.find('=').unwrap();
        assert_eq!(Location::of_offset("f", src, at).to_string(), "f:1:3");
        let second = src.rfind('=').unwrap();
        assert_eq!(Location::of_offset("f", src, second).to_string(), "f:2:4");
    }
}

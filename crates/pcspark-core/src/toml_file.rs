//! Reading a configuration struct from TOML text with the dotted key path of every error.
//!
//! serde's own path tracking (`serde_path_to_error`) names the key for every kind of error the
//! deserializer can raise — a wrong type (`catenary.stagger_m`), a missing field
//! (`pantograph.static_uplift_n`), an unknown key (`catenary.bogus`) — whatever table the struct
//! comes from, so a new `[table]` gets key paths without code of its own. Syntax errors, which
//! happen before any key is known, are located by line and column.

use crate::error::{Error, Result};
use serde::de::DeserializeOwned;

/// Parse `text` into `T`; every error is an [`Error::Config`] whose path is the key the user wrote.
pub fn from_toml<T: DeserializeOwned>(text: &str) -> Result<T> {
    let deserializer = toml::de::Deserializer::parse(text).map_err(|e| syntax_error(text, &e))?;
    serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let parent = e.path().to_string();
        let message = e.inner().message().to_string();
        Error::Config {
            path: key_path(&parent, &message),
            message,
        }
    })
}

/// The path of the offending key: serde's path, plus the field for a missing one (serde stops
/// at the enclosing table, the message names the field).
fn key_path(parent: &str, message: &str) -> String {
    let parent = if parent == "." { "" } else { parent };
    let missing = message
        .strip_prefix("missing field `")
        .and_then(|rest| rest.split('`').next());
    match missing {
        Some(field) if parent.is_empty() => field.to_string(),
        Some(field) => format!("{parent}.{field}"),
        None => parent.to_string(),
    }
}

/// A TOML syntax error: serde has no path yet, so the key written on the offending line (under
/// its `[table]` header, when the line has a `key =`) and the line and column.
fn syntax_error(text: &str, e: &toml::de::Error) -> Error {
    let (mut path, mut at) = (String::new(), String::new());
    if let Some(span) = e.span() {
        let start = (0..=span.start.min(text.len()))
            .rev()
            .find(|&i| text.is_char_boundary(i))
            .unwrap_or(0);
        let before = &text[..start];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        at = format!(
            " (line {}, column {})",
            before.matches('\n').count() + 1,
            start - line_start + 1
        );
        let line = text[line_start..].lines().next().unwrap_or("");
        let table = before
            .lines()
            .rev()
            .map(str::trim)
            .find(|l| l.starts_with('['))
            .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim());
        if let Some((key, _)) = line.split_once('=') {
            let key = key.trim();
            path = match table {
                Some(t) if !line.trim_start().starts_with('[') => format!("{t}.{key}"),
                _ => key.to_string(),
            };
        }
    }
    Error::Config {
        path,
        message: format!("TOML syntax error{at}: {}", e.message()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        x_m: f64,
        #[serde(default)]
        list: Vec<f64>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Outer {
        inner: Inner,
        #[serde(default)]
        rows: Vec<Inner>,
    }

    fn path_of(text: &str) -> String {
        match from_toml::<Outer>(text) {
            Err(Error::Config { path, .. }) => path,
            other => panic!("expected a config error, got {other:?}"),
        }
    }

    #[test]
    fn every_kind_of_error_names_its_key() {
        assert_eq!(path_of("[inner]\nx_m = \"abc\"\n"), "inner.x_m");
        assert_eq!(path_of("[inner]\nlist = [1.0]\n"), "inner.x_m");
        assert_eq!(path_of("[inner]\nx_m = 1.0\nbogus = 2\n"), "inner.bogus");
        assert_eq!(
            path_of("[inner]\nx_m = 1.0\nlist = [1.0, \"a\"]\n"),
            "inner.list[1]"
        );
        assert_eq!(
            path_of("rows = [{x_m = 1.0}, {x_m = true}]\n[inner]\nx_m = 1.0\n"),
            "rows[1].x_m"
        );
        assert_eq!(path_of("# only a comment\n"), "inner");
    }

    #[test]
    fn syntax_errors_give_line_and_column() {
        match from_toml::<Outer>("[inner]\nx_m = = 1\n") {
            Err(Error::Config { path, message }) => {
                assert_eq!(path, "inner.x_m");
                assert!(message.contains("line 2"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }
}

//! Reading pacer's JSON files (paths, arms, trajectories, solver problems): each is one JSON
//! object, and a parse error says where it is.

use serde::de::DeserializeOwned;

/// A JSON text that is not the object asked for: where (1-based line and column; 0 when
/// unknown) and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonError {
    /// 1-based line of the problem (0 when unknown).
    pub line: usize,
    /// 1-based column of the problem (0 when unknown).
    pub column: usize,
    /// What is wrong, without the position.
    pub message: String,
}

impl std::fmt::Display for JsonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for JsonError {}

/// Parses `text` as the JSON object of a `T`, `expected` naming it for the error ("an arm
/// object {\"links\": [...], …}").
///
/// Anything but an object at the top is refused with what was found there. serde reads a
/// struct from an array too, its fields by position, so without this check a bare list such as
/// `[[1.5, 1.5, 0.5]]` passed for an arm file (its links), and a bare list of points failed
/// with serde's "expected struct PathFile with 3 elements".
///
/// # Errors
/// [`JsonError`] at the value that is not an object, or with serde's message and position.
pub fn from_json_object<T: DeserializeOwned>(text: &str, expected: &str) -> Result<T, JsonError> {
    if let Some((line, column, found)) = top_level_non_object(text) {
        return Err(JsonError {
            line,
            column,
            message: format!("expected {expected}, found {found}"),
        });
    }
    serde_json::from_str(text).map_err(|e| JsonError {
        line: e.line(),
        column: e.column(),
        message: json_message(&e),
    })
}

/// The line, column and kind of the top-level value when it is plainly not an object (an
/// array, a string, a number, `true`, `false` or `null`); `None` for an object, an empty text
/// or anything else, which serde then reports.
fn top_level_non_object(text: &str) -> Option<(usize, usize, &'static str)> {
    let start = text.find(|c: char| !matches!(c, ' ' | '\t' | '\n' | '\r'))?;
    let found = match text.as_bytes()[start] {
        b'[' => "an array",
        b'"' => "a string",
        b'-' | b'0'..=b'9' => "a number",
        b't' | b'f' => "a boolean",
        b'n' => "null",
        _ => return None,
    };
    let before = &text[..start];
    let line = before.matches('\n').count() + 1;
    let column = start - before.rfind('\n').map_or(0, |at| at + 1) + 1;
    Some((line, column, found))
}

/// serde_json's message without its trailing " at line L column C" (the position is given
/// apart).
pub fn json_message(e: &serde_json::Error) -> String {
    let message = e.to_string();
    match message.rfind(" at line ") {
        Some(at) => message[..at].to_string(),
        None => message,
    }
}

#[cfg(test)]
mod tests {
    use super::{from_json_object, JsonError};
    use serde::Deserialize;

    #[derive(Debug, Deserialize, PartialEq)]
    struct Pair {
        a: f64,
        b: Vec<f64>,
    }

    fn read(text: &str) -> Result<Pair, JsonError> {
        from_json_object(text, "a pair {\"a\": …, \"b\": […]}")
    }

    #[test]
    fn an_object_is_read_by_its_keys() {
        let pair = read("{\"b\": [2, 3], \"a\": 1}").unwrap();
        assert_eq!(
            pair,
            Pair {
                a: 1.0,
                b: vec![2.0, 3.0]
            }
        );
    }

    #[test]
    fn an_array_with_the_fields_in_order_is_refused_where_it_starts() {
        // serde alone reads this as {"a": 1, "b": [2, 3]}.
        assert!(serde_json::from_str::<Pair>("[1, [2, 3]]").is_ok());
        let err = read("\n\n   [1, [2, 3]]").unwrap_err();
        assert_eq!((err.line, err.column), (3, 4));
        assert_eq!(
            err.message,
            "expected a pair {\"a\": …, \"b\": […]}, found an array"
        );
        assert_eq!(
            err.to_string(),
            "line 3, column 4: expected a pair {\"a\": …, \"b\": […]}, found an array"
        );
    }

    #[test]
    fn other_values_at_the_top_say_what_they_are() {
        for (text, found) in [
            ("\"pair\"", "a string"),
            ("-1.5", "a number"),
            ("7", "a number"),
            ("true", "a boolean"),
            ("false", "a boolean"),
            ("null", "null"),
        ] {
            let err = read(text).unwrap_err();
            assert_eq!((err.line, err.column), (1, 1), "{text}");
            assert!(err.message.ends_with(&format!("found {found}")), "{text}");
        }
    }

    #[test]
    fn serde_reports_the_rest_with_its_position() {
        let err = read("{\"a\": 1,\n \"b\": [2,]}").unwrap_err();
        assert_eq!(err.line, 2);
        assert!(!err.message.contains(" at line "), "{}", err.message);
        let err = read("{\"a\": 1}").unwrap_err();
        assert_eq!(err.message, "missing field `b`");
        let err = read("  ").unwrap_err();
        assert!(err.message.contains("EOF"), "{}", err.message);
    }
}

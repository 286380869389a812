//! Reading pacer's JSON files (paths, arms, trajectories, solver problems): each is a JSON
//! object, read by its keys, and a parse error says where it is.
//!
//! serde reads a struct from a JSON array too, its fields by position. Without the check here
//! a bare list such as `[[1.5, 1.5, 0.5]]` passed for an arm file (its links), and a bare list
//! of points failed with serde's "expected struct PathFile with 3 elements".

use serde::de::value::MapAccessDeserializer;
use serde::de::{DeserializeOwned, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::fmt;
use std::marker::PhantomData;

/// A JSON text that is not the object asked for: where and what is wrong.
///
/// The position is serde_json's: that of the last character it read, at or just before the
/// problem (column 0 where that is the end of the line before), except that a top-level value
/// that is not an object is placed on its own first character.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsonError {
    /// 1-based line of the problem.
    pub line: usize,
    /// 1-based column of the problem (0 just before a line's first character, see above).
    pub column: usize,
    /// What is wrong, without the position.
    pub message: String,
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.message
        )
    }
}

impl std::error::Error for JsonError {}

/// Parses `text` as the JSON object of a `T`, `expected` naming it for the error ("an arm
/// object {\"links\": [...], …}"): anything else at the top, an array included, is refused.
///
/// # Errors
/// [`JsonError`] with serde's message and position, e.g. "invalid type: sequence, expected an
/// arm object …" at line 1, column 1.
pub fn from_json_object<T: DeserializeOwned>(text: &str, expected: &str) -> Result<T, JsonError> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    ObjectSeed::new(expected)
        .deserialize(&mut deserializer)
        .and_then(|value| deserializer.end().map(|()| value))
        .map_err(|e| {
            // serde_json places an error after the last character it read, so one at the
            // top-level value itself (an array where the object should be) comes out before
            // the value, at column 0 when it starts a line: it is placed on the value's first
            // character instead.
            let at = (e.line(), e.column());
            let (line, column) = value_start(text).filter(|&start| at < start).unwrap_or(at);
            JsonError {
                line,
                column,
                message: json_message(&e),
            }
        })
}

/// The 1-based line and column of the first character of `text` that is not JSON whitespace;
/// `None` for whitespace alone.
fn value_start(text: &str) -> Option<(usize, usize)> {
    let start = text.find(|c: char| !matches!(c, ' ' | '\t' | '\n' | '\r'))?;
    let before = &text[..start];
    let line_start = before.rfind('\n').map_or(0, |at| at + 1);
    Some((
        before.matches('\n').count() + 1,
        before[line_start..].chars().count() + 1,
    ))
}

/// A list of `T`, each read from a JSON object only, `expected` naming one for the error: for
/// a field of objects, through a function of the field's own for `#[serde(deserialize_with)]`.
///
/// # Errors
/// The deserializer's, where the value is not a list or an element not an object or not a `T`.
pub fn object_list<'de, D, T>(deserializer: D, expected: &str) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    deserializer.deserialize_seq(ObjectList::<T> {
        expected,
        _marker: PhantomData,
    })
}

/// Reads one `T` through `deserialize_map`, which a JSON value other than an object fails
/// ("invalid type: sequence, expected …").
struct ObjectSeed<'e, T> {
    expected: &'e str,
    _marker: PhantomData<T>,
}

impl<'e, T> ObjectSeed<'e, T> {
    fn new(expected: &'e str) -> Self {
        Self {
            expected,
            _marker: PhantomData,
        }
    }
}

impl<'de, T: Deserialize<'de>> DeserializeSeed<'de> for ObjectSeed<'_, T> {
    type Value = T;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<T, D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for ObjectSeed<'_, T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.expected)
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        T::deserialize(MapAccessDeserializer::new(map))
    }
}

/// The list of [`object_list`].
struct ObjectList<'e, T> {
    expected: &'e str,
    _marker: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for ObjectList<'_, T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a list of {}", self.expected)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let mut out = Vec::new();
        while let Some(item) = seq.next_element_seed(ObjectSeed::new(self.expected))? {
            out.push(item);
        }
        Ok(out)
    }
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
    use super::{from_json_object, object_list, JsonError};
    use serde::{Deserialize, Deserializer};

    #[derive(Debug, Deserialize, PartialEq)]
    struct Pair {
        a: f64,
        b: Vec<f64>,
    }

    const PAIR: &str = "a pair {\"a\": …, \"b\": […]}";

    fn read(text: &str) -> Result<Pair, JsonError> {
        from_json_object(text, PAIR)
    }

    #[derive(Debug, Deserialize, PartialEq)]
    struct Pairs {
        #[serde(deserialize_with = "pairs")]
        pairs: Vec<Pair>,
    }

    fn pairs<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<Pair>, D::Error> {
        object_list(deserializer, PAIR)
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
            err.to_string(),
            "line 3, column 4: invalid type: sequence, expected a pair {\"a\": …, \"b\": […]}"
        );
    }

    #[test]
    fn other_values_at_the_top_say_what_they_are() {
        for (text, found) in [
            ("\"pair\"", "string \"pair\""),
            ("-1.5", "floating point `-1.5`"),
            ("7", "integer `7`"),
            ("true", "boolean `true`"),
            ("null", "null"),
        ] {
            let err = read(text).unwrap_err();
            assert_eq!(err.line, 1, "{text}");
            assert_eq!(
                err.message,
                format!("invalid type: {found}, expected {PAIR}"),
                "{text}"
            );
        }
    }

    #[test]
    fn serde_reports_the_rest_with_its_position() {
        let err = read("{\"a\": 1,\n \"b\": [2,]}").unwrap_err();
        assert_eq!(err.line, 2);
        assert!(!err.message.contains(" at line "), "{}", err.message);
        let err = read("{\"a\": 1}").unwrap_err();
        assert_eq!(err.message, "missing field `b`");
        let err = read("{\"a\": 1, \"b\": []} x").unwrap_err();
        assert_eq!(err.message, "trailing characters");
        let err = read("  ").unwrap_err();
        assert!(err.message.contains("EOF"), "{}", err.message);
    }

    #[test]
    fn a_list_field_takes_objects_only() {
        let text = "{\"pairs\": [{\"a\": 1, \"b\": []}, {\"b\": [2], \"a\": 3}]}";
        let read: Pairs = from_json_object(text, "pairs").unwrap();
        assert_eq!(read.pairs.len(), 2);
        assert_eq!(read.pairs[1].b, vec![2.0]);
        // serde alone reads the second element by position.
        let text = "{\"pairs\": [{\"a\": 1, \"b\": []},\n [3, [2]]]}";
        let err = from_json_object::<Pairs>(text, "pairs").unwrap_err();
        // Placed by serde, after the last character it read (the space before it).
        assert_eq!((err.line, err.column), (2, 1));
        assert_eq!(
            err.message,
            format!("invalid type: sequence, expected {PAIR}")
        );
        let err = from_json_object::<Pairs>("{\"pairs\": 1}", "pairs").unwrap_err();
        assert_eq!(
            err.message,
            format!("invalid type: integer `1`, expected a list of {PAIR}")
        );
    }
}

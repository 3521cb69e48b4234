//! Reading design JSON exactly as written: a leading byte-order mark is skipped, and an
//! object that gives one key twice is an error naming that key's path (`serde_json`
//! alone keeps the last value, so `"norm": "h2", "norm": "hinf"` would silently run H∞).
//! The same reader serves JSON text and any other serde format (a JavaScript object
//! passed from the page), so both get one set of checks.

use super::parse::{join, quote};
use crate::error::{Error, Result};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};
use std::cell::RefCell;
use std::fmt;

/// The UTF-8 byte-order mark some editors put at the start of a file.
const BOM: char = '\u{feff}';

/// The JSON value of a design's text, or an error with the line and column of the fault.
pub(super) fn parse(text: &str) -> Result<Value> {
    let text = text.strip_prefix(BOM).unwrap_or(text);
    let duplicate = RefCell::new(None);
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = Strict { path: String::new(), duplicate: &duplicate }.deserialize(&mut de).and_then(|v| {
        de.end()?;
        Ok(v)
    });
    parsed.map_err(|e| match duplicate.take() {
        Some(path) => duplicate_key(&path, &format!(" (line {}, column {})", e.line(), e.column())),
        None => Error::input(
            "design",
            format!("is not valid JSON ({e})"),
            "fix the JSON at that line and column (quotes around keys, commas between entries, no trailing commas, numbers within ±1.8e308)",
        ),
    })
}

/// The value of any serde format with the checks of [`parse`] (duplicate keys).
pub(super) fn from_deserializer<'de, D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Value, D::Error> {
    let duplicate = RefCell::new(None);
    let parsed = Strict { path: String::new(), duplicate: &duplicate }.deserialize(deserializer);
    parsed.map_err(|e| match duplicate.take() {
        Some(path) => de::Error::custom(duplicate_key(&path, "")),
        None => e,
    })
}

fn duplicate_key(path: &str, place: &str) -> Error {
    Error::input(
        quote(path),
        format!("is given twice in the same object{place}"),
        "keep one of the two entries (JSON readers disagree on which one counts)",
    )
}

/// A value at `path`; records the path of the first repeated key in `duplicate`.
struct Strict<'c> {
    path: String,
    duplicate: &'c RefCell<Option<String>>,
}

impl<'de> DeserializeSeed<'de> for Strict<'_> {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> std::result::Result<Value, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Strict<'_> {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> std::result::Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> std::result::Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    fn visit_u64<E>(self, v: u64) -> std::result::Result<Value, E> {
        Ok(Value::Number(v.into()))
    }
    /// A non-finite number (possible from a JavaScript object, never from JSON text) is
    /// kept as its name, so that the field's reader says it is not a finite number.
    fn visit_f64<E>(self, v: f64) -> std::result::Result<Value, E> {
        Ok(Number::from_f64(v).map_or_else(|| Value::String(v.to_string()), Value::Number))
    }
    fn visit_str<E>(self, v: &str) -> std::result::Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> std::result::Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E>(self) -> std::result::Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_none<E>(self) -> std::result::Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> std::result::Result<Value, D::Error> {
        self.deserialize(d)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Value, A::Error> {
        let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
        while let Some(v) =
            seq.next_element_seed(Strict { path: format!("{}[{}]", self.path, out.len()), duplicate: self.duplicate })?
        {
            out.push(v);
        }
        Ok(Value::Array(out))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let path = join(&self.path, &key);
            if out.contains_key(&key) {
                *self.duplicate.borrow_mut() = Some(path);
                return Err(de::Error::custom("a key is given twice"));
            }
            let value = map.next_value_seed(Strict { path, duplicate: self.duplicate })?;
            out.insert(key, value);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeated_key_is_an_error_naming_its_path() {
        let e = parse(r#"{"norm": "h2", "norm": "hinf"}"#).unwrap_err().to_string();
        assert!(e.starts_with("norm: is given twice") && e.contains("line 1"), "{e}");
        let e = parse(r#"{"plant": {"A": [[1]], "B": [], "A": [[2]]}}"#).unwrap_err().to_string();
        assert!(e.starts_with("plant.A: is given twice"), "{e}");
        let e = parse(r#"{"weights": [{"x": 1}, {"y": 1, "y": 2}]}"#).unwrap_err().to_string();
        assert!(e.starts_with("weights[1].y: is given twice"), "{e}");
        // The same key in different objects is fine.
        assert!(parse(r#"{"a": {"x": 1}, "b": {"x": 1}}"#).is_ok());
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_values_are_kept_exactly() {
        let v = parse("\u{feff}{\"Ts\": 0.1, \"n\": -0, \"big\": 18446744073709551615, \"s\": \"é\"}").unwrap();
        assert_eq!(v["Ts"].as_f64(), Some(0.1));
        assert_eq!(v["n"].as_f64(), Some(0.0));
        assert_eq!(v["big"].as_u64(), Some(u64::MAX));
        assert_eq!(v["s"], "é");
        // A mark anywhere else is not whitespace in JSON.
        assert!(parse("{\"a\": 1}\u{feff}").is_err());
    }

    #[test]
    fn malformed_json_names_line_and_column() {
        let e = parse("{\"a\": 1,\n \"b\": }").unwrap_err().to_string();
        assert!(e.starts_with("design: is not valid JSON") && e.contains("line 2"), "{e}");
        let deep = format!("{}{}", "[".repeat(10_000), "]".repeat(10_000));
        assert!(parse(&deep).unwrap_err().to_string().contains("recursion limit"));
    }
}

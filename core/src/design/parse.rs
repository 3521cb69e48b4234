//! Reading a JSON value field by field, so that every error names the JSON path of the
//! offending field (`plant.B`, `weights.Wr.A[1][0]`) and says what to write instead.

use crate::error::{Error, Result, short};
use serde_json::{Map, Value};

/// A JSON object at `path` whose keys have been checked against the allowed set.
pub(super) struct Object<'a> {
    map: &'a Map<String, Value>,
    path: String,
}

/// `parent.key`, or `key` at the top level (a very long key is cut, see [`quote`]).
pub(super) fn join(parent: &str, key: &str) -> String {
    let key = quote(key);
    if parent.is_empty() { key } else { format!("{parent}.{key}") }
}

/// The most characters of the user's own text a message quotes.
const QUOTE_LIMIT: usize = 80;

/// `text` for a message: whole when it is short, else its first characters and how
/// many more there are (a 10 MB string must not become a 10 MB error line).
pub(super) fn quote(text: &str) -> String {
    let mut chars = text.chars();
    let head: String = chars.by_ref().take(QUOTE_LIMIT).collect();
    match chars.count() {
        0 => head,
        more => format!("{head}… ({more} more characters)"),
    }
}

/// What kind of JSON value `v` is, for messages.
fn kind(v: &Value) -> String {
    match v {
        Value::Null => "null".into(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {}", n.as_f64().map_or_else(|| n.to_string(), short)),
        Value::String(s) => format!("the string \"{}\"", quote(s)),
        Value::Array(_) => "an array".into(),
        Value::Object(_) => "an object".into(),
    }
}

/// The name of a path for messages (`the design` at the top level).
fn display(path: &str) -> &str {
    if path.is_empty() { "the design" } else { path }
}

/// Levenshtein distance, for "did you mean" suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.to_lowercase().chars().collect(), b.to_lowercase().chars().collect());
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push((prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The allowed name closest to `given`, if it is close enough to be a likely typo.
fn closest<'b>(given: &str, allowed: &[&'b str]) -> Option<&'b str> {
    if given.len() > 2 * QUOTE_LIMIT {
        return None;
    }
    allowed
        .iter()
        .map(|a| (edit_distance(given, a), *a))
        .filter(|&(d, a)| d <= 2.max(a.len() / 3))
        .min_by_key(|&(d, _)| d)
        .map(|(_, a)| a)
}

/// "did you mean X?" or the list of allowed names.
fn suggestion(given: &str, allowed: &[&str]) -> String {
    let list = allowed.iter().map(|a| format!("\"{a}\"")).collect::<Vec<_>>().join(", ");
    match closest(given, allowed) {
        Some(a) => format!("did you mean \"{a}\"? (allowed: {list})"),
        None => format!("use one of {list}"),
    }
}

impl<'a> Object<'a> {
    /// `v` as an object whose keys are all in `allowed`.
    pub(super) fn new(v: &'a Value, path: &str, allowed: &[&str]) -> Result<Self> {
        let map = v.as_object().ok_or_else(|| {
            Error::input(
                display(path),
                format!("expected an object, found {}", kind(v)),
                format!("write {} as {{ \"key\": value, … }}", display(path)),
            )
        })?;
        if let Some(key) = map.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(Error::input(
                join(path, key),
                "is not a known field",
                format!("remove it or correct its name: {}", suggestion(key, allowed)),
            ));
        }
        Ok(Object { map, path: path.to_string() })
    }

    /// The path of `key` in this object.
    pub(super) fn path(&self, key: &str) -> String {
        join(&self.path, key)
    }

    /// The value of `key`; `null` counts as absent.
    pub(super) fn optional(&self, key: &str) -> Option<&'a Value> {
        self.map.get(key).filter(|v| !v.is_null())
    }

    /// The value of `key`, which must be present and not `null`; `hint` says what it is.
    pub(super) fn required(&self, key: &str, hint: &str) -> Result<&'a Value> {
        self.optional(key).ok_or_else(|| Error::input(self.path(key), "is missing", format!("add it: {hint}")))
    }
}

/// `v` as a finite number.
pub(super) fn number(v: &Value, path: &str) -> Result<f64> {
    let found = v.as_f64().filter(|x| x.is_finite());
    found.ok_or_else(|| {
        let fix = if v.is_string() || v.is_null() {
            "JSON has no NaN or Infinity: write a finite number such as 0.5"
        } else {
            "write a finite number such as 0.5"
        };
        Error::input(path, format!("expected a number, found {}", kind(v)), fix)
    })
}

/// `v` as a non-negative whole number at most `max`. A whole number may be written as
/// any JSON number with that value: `30`, `30.0`, `3e1`, `-0`.
pub(super) fn count(v: &Value, path: &str, max: u64) -> Result<usize> {
    let too_large =
        |n: &str| Error::input(path, format!("{n} is larger than the supported {max}"), format!("use at most {max}"));
    if let Some(n) = v.as_u64() {
        if n > max {
            return Err(too_large(&n.to_string()));
        }
        return usize::try_from(n)
            .map_err(|_| Error::input(path, format!("{n} is too large for this machine"), "use a smaller value"));
    }
    let problem = match v.as_f64() {
        // Every whole f64 up to `max` (≤ 2⁵³ here) is exactly that integer.
        Some(x) if x.fract() == 0.0 && x >= 0.0 && x <= max as f64 => return Ok(x.abs() as usize),
        Some(x) if x.fract() == 0.0 && x > 0.0 => return Err(too_large(&short(x))),
        Some(x) if x < 0.0 => format!("{} is negative", short(x)),
        Some(x) => format!("{} is not a whole number", short(x)),
        None => format!("expected a whole number, found {}", kind(v)),
    };
    Err(Error::input(path, problem, "give a whole number ≥ 0, e.g. 30"))
}

/// `v` as one of the string choices in `allowed`.
pub(super) fn choice<'b>(v: &Value, path: &str, allowed: &[&'b str]) -> Result<&'b str> {
    let given = v
        .as_str()
        .ok_or_else(|| Error::input(path, format!("expected a string, found {}", kind(v)), suggestion("", allowed)))?;
    allowed.iter().find(|a| **a == given).copied().ok_or_else(|| {
        Error::input(path, format!("\"{}\" is not a valid choice", quote(given)), suggestion(given, allowed))
    })
}

/// `v` as a matrix written as an array of rows of numbers (`[]` for an empty matrix,
/// `[[]]`-style rows for one with no columns). Ragged rows, non-numbers and bare numbers
/// where rows are expected are errors naming the entry. A bare number is accepted as a
/// 1×1 matrix when `allow_scalar` is set.
pub(super) fn matrix(v: &Value, path: &str, allow_scalar: bool) -> Result<Vec<Vec<f64>>> {
    if allow_scalar && v.is_number() {
        return Ok(vec![vec![number(v, path)?]]);
    }
    let rows_fix = "write a matrix as an array of rows, e.g. [[1, 0], [0, 1]]";
    let rows =
        v.as_array().ok_or_else(|| Error::input(path, format!("expected a matrix, found {}", kind(v)), rows_fix))?;
    let mut out = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let row_path = format!("{path}[{i}]");
        let entries = row.as_array().ok_or_else(|| {
            Error::input(&row_path, format!("expected a row (an array of numbers), found {}", kind(row)), rows_fix)
        })?;
        let parsed = entries
            .iter()
            .enumerate()
            .map(|(j, x)| number(x, &format!("{row_path}[{j}]")))
            .collect::<Result<Vec<_>>>()?;
        if let Some(first) = out.first().map(Vec::len) {
            if parsed.len() != first {
                return Err(Error::dimension(
                    &row_path,
                    format!("{first} entries like row 0"),
                    format!("{} entries", parsed.len()),
                    "give every row of the matrix the same number of entries",
                ));
            }
        }
        out.push(parsed);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn unknown_keys_get_a_suggestion() {
        let v = json!({"preveiw": 3});
        let err = Object::new(&v, "", &["preview", "norm"]).err().unwrap().to_string();
        assert!(err.starts_with("preveiw: is not a known field") && err.contains("did you mean \"preview\""), "{err}");
        let v = json!({"plant": {"xyz": 1}});
        let plant = Object::new(&v, "", &["plant"]).unwrap().required("plant", "").unwrap();
        let err = Object::new(plant, "plant", &["A", "B"]).err().unwrap().to_string();
        assert!(err.starts_with("plant.xyz") && err.contains("\"A\", \"B\""), "{err}");
    }

    #[test]
    fn numbers_counts_and_choices() {
        assert!(number(&json!("NaN"), "Ts").unwrap_err().to_string().contains("NaN"));
        assert_eq!(count(&json!(30), "preview", 100).unwrap(), 30);
        assert!(count(&json!(-3), "preview", 100).unwrap_err().to_string().contains("negative"));
        assert!(count(&json!(2.5), "preview", 100).unwrap_err().to_string().contains("whole"));
        assert!(count(&json!(101), "preview", 100).is_err());
        assert_eq!(choice(&json!("h2"), "norm", &["h2", "hinf"]).unwrap(), "h2");
        let err = choice(&json!("H2"), "norm", &["h2", "hinf"]).unwrap_err().to_string();
        assert!(err.contains("did you mean \"h2\""), "{err}");
    }

    #[test]
    fn a_whole_number_may_be_written_as_any_json_number_with_that_value() {
        for v in [json!(30), json!(30.0), json!(3e1), serde_json::from_str::<Value>("3.0e1").unwrap()] {
            assert_eq!(count(&v, "preview", 100).unwrap(), 30, "{v}");
        }
        assert_eq!(count(&serde_json::from_str("-0").unwrap(), "preview", 100).unwrap(), 0);
        assert_eq!(count(&json!(-0.0), "preview", 100).unwrap(), 0);
        assert!(count(&json!(-3.0), "preview", 100).unwrap_err().to_string().contains("-3 is negative"));
        let e = count(&json!(1e7), "preview", 1_000_000).unwrap_err().to_string();
        assert!(e.contains("1e7 is larger than the supported 1000000"), "{e}");
        let e = count(&json!(1e-300), "preview", 100).unwrap_err().to_string();
        assert!(e.contains("1e-300 is not a whole number"), "{e}");
    }

    #[test]
    fn long_user_text_is_quoted_short() {
        assert_eq!(quote("norm"), "norm");
        let q = quote(&"é".repeat(1000));
        assert!(q.starts_with(&"é".repeat(80)) && q.ends_with("… (920 more characters)"), "{q}");
        let e = choice(&json!("x".repeat(1 << 20)), "norm", &["h2", "hinf"]).unwrap_err().to_string();
        assert!(e.len() < 300, "{} bytes", e.len());
        let key = "k".repeat(100_000);
        let v = Value::Object([(key, json!(1))].into_iter().collect());
        let e = Object::new(&v, "", &["preview"]).err().unwrap().to_string();
        assert!(e.len() < 300, "{} bytes", e.len());
    }

    #[test]
    fn matrices_name_the_bad_entry() {
        assert_eq!(matrix(&json!([[1, 2], [3, 4]]), "A", false).unwrap(), vec![vec![1.0, 2.0], vec![3.0, 4.0]]);
        assert!(matrix(&json!([]), "A", false).unwrap().is_empty());
        assert_eq!(matrix(&json!(2), "Wr", true).unwrap(), vec![vec![2.0]]);
        assert!(matrix(&json!(2), "A", false).is_err());
        let err = matrix(&json!([[1, null]]), "plant.B", false).unwrap_err().to_string();
        assert!(err.starts_with("plant.B[0][1]"), "{err}");
        let err = matrix(&json!([[1, 2], [3]]), "plant.A", false).unwrap_err().to_string();
        assert!(err.starts_with("plant.A[1]"), "{err}");
        let err = matrix(&json!([1, 2]), "plant.C", false).unwrap_err().to_string();
        assert!(err.starts_with("plant.C[0]") && err.contains("array of rows"), "{err}");
    }
}

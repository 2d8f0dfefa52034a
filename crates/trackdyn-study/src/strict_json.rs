//! JSON text parsed into a [`serde_json::Value`] strictly: a key that appears twice in one
//! object is an error naming the key, its path and its position (serde_json alone keeps the
//! last value silently, so a study with two `speed` keys would run with the second one
//! unnoticed), and a UTF-8 byte-order mark before the text is skipped (editors on Windows
//! write one).

use std::fmt;

use serde::Deserializer;
use serde::de::{DeserializeSeed, Error, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value};

/// Parse `text` (see the module documentation); errors carry line and column.
pub fn from_str(text: &str) -> Result<Value, serde_json::Error> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let v = At(String::new()).deserialize(&mut de)?;
    de.end()?;
    Ok(v)
}

/// A value at a path (`train.vehicles[0]`; empty for the root).
struct At(String);

impl At {
    fn key(&self, k: &str) -> At {
        At(if self.0.is_empty() { k.to_string() } else { format!("{}.{k}", self.0) })
    }
}

impl<'de> DeserializeSeed<'de> for At {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for At {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E: Error>(self, v: bool) -> Result<Value, E> {
        Ok(Value::Bool(v))
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<Value, E> {
        Ok(v.into())
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<Value, E> {
        Ok(v.into())
    }
    fn visit_f64<E: Error>(self, v: f64) -> Result<Value, E> {
        serde_json::Number::from_f64(v)
            .map(Value::Number)
            .ok_or_else(|| E::custom(format!("{}: not a finite number", self.0)))
    }
    fn visit_str<E: Error>(self, v: &str) -> Result<Value, E> {
        Ok(Value::String(v.to_string()))
    }
    fn visit_string<E: Error>(self, v: String) -> Result<Value, E> {
        Ok(Value::String(v))
    }
    fn visit_unit<E: Error>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(At(format!("{}[{}]", self.0, out.len())))? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(k) = map.next_key::<String>()? {
            if out.contains_key(&k) {
                return Err(A::Error::custom(format!(
                    "duplicate key `{}`: each key may appear once in an object",
                    self.key(&k).0
                )));
            }
            let v = map.next_value_seed(self.key(&k))?;
            out.insert(k, v);
        }
        Ok(Value::Object(out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn duplicates_are_refused_with_their_path_and_position() {
        let e = from_str("{\"train\": {\"speed\": 1,\n \"speed\": 2}}").unwrap_err().to_string();
        assert!(e.contains("duplicate key `train.speed`") && e.contains("line 2"), "{e}");
        let e = from_str(r#"{"a": [{"b": 1}, {"b": 2, "b": 3}]}"#).unwrap_err().to_string();
        assert!(e.contains("`a[1].b`"), "{e}");
    }

    #[test]
    fn same_value_as_serde_json_otherwise_and_a_bom_is_skipped() {
        let text = r#"{"z": 1, "a": [1.5, -2, 18446744073709551615, null, true, "x"], "m": {}}"#;
        assert_eq!(from_str(text).unwrap(), serde_json::from_str::<Value>(text).unwrap());
        assert_eq!(from_str("\u{feff}{\"a\": 1}").unwrap(), json!({"a": 1}));
        assert!(from_str("{\"a\": 1} x").is_err(), "trailing characters");
    }
}

//! Attribute values as the document holds them: the text as written and, if the text is a valid
//! lexical form, the typed value. A bad value is kept (not a serde error) so that the validation
//! pass can name the element, the attribute and the text at fault.

use std::fmt;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A type written as the text of an XML attribute (an XML Schema simple type).
pub trait Lexical: Sized {
    /// The value `text` denotes (surrounding whitespace ignored, as XML Schema collapses it), or
    /// `None` if it is not a valid lexical form.
    fn parse(text: &str) -> Option<Self>;
    /// The canonical text of the value; `parse` of it gives the value back.
    fn write(&self) -> String;
}

/// `xs:double`: Rust's shortest round-trip form (`0.1`, `5e-324`), so parsing the written text
/// gives back the same bits; `INF`, `-INF` and `NaN` are read.
impl Lexical for f64 {
    fn parse(text: &str) -> Option<Self> {
        text.trim().parse().ok()
    }
    fn write(&self) -> String {
        format!("{self:?}")
    }
}

/// `xs:boolean`: `true`, `false`, `1`, `0`; written `true` or `false`.
impl Lexical for bool {
    fn parse(text: &str) -> Option<Self> {
        match text.trim() {
            "true" | "1" => Some(true),
            "false" | "0" => Some(false),
            _ => None,
        }
    }
    fn write(&self) -> String {
        self.to_string()
    }
}

/// Implements [`Lexical`] through `FromStr` (of the trimmed text) and `Display`.
macro_rules! lexical_by_from_str {
    ($($t:ty),*) => {$(
        impl Lexical for $t {
            fn parse(text: &str) -> Option<Self> {
                text.trim().parse().ok()
            }
            fn write(&self) -> String {
                self.to_string()
            }
        }
    )*};
}

lexical_by_from_str!(
    i32,
    u32,
    usize,
    super::Causality,
    super::Variability,
    super::Initial,
    super::NamingConvention
);

/// An attribute value: its text and, when the text is valid, its typed value.
#[derive(Clone, PartialEq)]
pub struct Value<T> {
    text: String,
    value: Option<T>,
}

impl<T: Lexical> Value<T> {
    /// The value read from `text` (invalid text is kept, for the validation pass to report).
    pub fn from_text(text: impl Into<String>) -> Self {
        let text = text.into();
        Value {
            value: T::parse(&text),
            text,
        }
    }
}

impl<T> Value<T> {
    /// The text as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The typed value, `None` if the text is not a valid lexical form.
    pub fn value(&self) -> Option<&T> {
        self.value.as_ref()
    }
}

impl<T: Lexical> From<T> for Value<T> {
    fn from(value: T) -> Self {
        Value {
            text: value.write(),
            value: Some(value),
        }
    }
}

impl<T: fmt::Debug> fmt::Debug for Value<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.value {
            Some(v) => v.fmt(f),
            None => write!(f, "invalid {:?}", self.text),
        }
    }
}

impl<T> Serialize for Value<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.text)
    }
}

impl<'de, T: Lexical> Deserialize<'de> for Value<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Ok(Value::from_text(String::deserialize(deserializer)?))
    }
}

/// A whitespace-separated list of 1-based variable indices (`dependencies="1 3"`); each entry is
/// kept as written for the validation pass.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct IndexList(pub Vec<Value<usize>>);

impl Serialize for IndexList {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let texts: Vec<&str> = self.0.iter().map(Value::text).collect();
        serializer.serialize_str(&texts.join(" "))
    }
}

impl<'de> Deserialize<'de> for IndexList {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        Ok(IndexList(
            text.split_whitespace().map(Value::from_text).collect(),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_round_trip_bit_for_bit_and_keep_bad_text() {
        for x in [0.0, -0.0, 0.1, 5e-324, 1e300, f64::MAX, 1.0 / 4096.0] {
            let v = Value::from(x);
            assert_eq!(f64::parse(v.text()).map(f64::to_bits), Some(x.to_bits()));
        }
        let bad = Value::<f64>::from_text("heavy");
        assert_eq!((bad.text(), bad.value()), ("heavy", None));
        assert_eq!(
            Value::<f64>::from_text(" INF ").value(),
            Some(&f64::INFINITY)
        );
        assert_eq!(Value::<bool>::from_text("1").value(), Some(&true));
        assert_eq!(Value::<bool>::from_text("yes").value(), None);
        assert_eq!(Value::<u32>::from_text("-3").value(), None);
    }
}

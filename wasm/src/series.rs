//! A numeric series that reaches JavaScript as a `Float64Array` (long series
//! as typed arrays) and every other serializer (serde_json in the native tests) as a
//! plain array. It reads back from either, since serde-wasm-bindgen deserialises any
//! iterable as a sequence.

use serde::{Deserialize, Deserializer, Serialize, Serializer};

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series(pub Vec<f64>);

impl Serialize for Series {
    #[cfg(target_arch = "wasm32")]
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let array = js_sys::Float64Array::from(self.0.as_slice());
        serde_wasm_bindgen::preserve::serialize(&array, serializer)
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Series {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Vec::<f64>::deserialize(deserializer).map(Series)
    }
}

impl Series {
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }
}

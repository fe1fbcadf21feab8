//! Reference values written by proofs/derive.py into reference-data/.

use serde_json::Value;

/// Loads reference-data/NAME.
pub fn load(name: &str) -> Value {
    let path = format!("{}/reference-data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A JSON array of numbers (or of arrays of numbers, flattened row by row).
pub fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Number(n) => vec![n.as_f64().unwrap()],
        Value::Array(a) => a.iter().flat_map(flat).collect(),
        other => panic!("not a number or array: {other}"),
    }
}

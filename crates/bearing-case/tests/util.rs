//! Helpers shared by the test modules.

use std::path::PathBuf;

/// `sweeps/cases/NAME` in the workspace.
pub fn shipped_case(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../sweeps/cases")
        .join(name)
}

/// Asserts two serializable values have the same shape and every number
/// agrees to `rel` relative (absolute near zero).
pub fn assert_close<T: serde::Serialize>(actual: &T, expected: &T, rel: f64) {
    let a = serde_json::to_value(actual).unwrap();
    let e = serde_json::to_value(expected).unwrap();
    compare(&a, &e, rel, "");
}

fn compare(a: &serde_json::Value, e: &serde_json::Value, rel: f64, path: &str) {
    use serde_json::Value as J;
    match (a, e) {
        (J::Number(x), J::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let tolerance = rel * y.abs().max(1e-300);
            assert!(
                (x - y).abs() <= tolerance,
                "{path}: {x} differs from {y} by more than {rel} relative"
            );
        }
        (J::Object(x), J::Object(y)) => {
            let keys_x: Vec<_> = x.keys().collect();
            let keys_y: Vec<_> = y.keys().collect();
            assert_eq!(keys_x, keys_y, "{path}: different fields");
            for (key, value) in x {
                compare(value, &y[key], rel, &format!("{path}.{key}"));
            }
        }
        (J::Array(x), J::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: different lengths");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                compare(p, q, rel, &format!("{path}[{i}]"));
            }
        }
        _ => assert_eq!(a, e, "{path}"),
    }
}

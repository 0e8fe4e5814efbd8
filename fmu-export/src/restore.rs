//! Checks of restored FMU states: what a model's [`crate::Model::check_restored`] and the
//! layer's own restore check use.

use serde::Serialize;
use serde_json::Value;

/// Whether `restored` is what the parameters build (`rebuilt`), apart from the fields named
/// in `dynamic` (the evolving state, at any depth: e.g. `state` of a plant, `x` of a
/// controller). Both are compared as their serialized form, so a model need not expose
/// the internals of the objects it builds; `Err` names the first field that differs.
pub fn same_configuration<T: Serialize>(
    what: &str,
    restored: &T,
    rebuilt: &T,
    dynamic: &[&str],
) -> Result<(), String> {
    let restored = serde_json::to_value(restored).map_err(|e| e.to_string())?;
    let rebuilt = serde_json::to_value(rebuilt).map_err(|e| e.to_string())?;
    match first_difference(&restored, &rebuilt, dynamic, what.to_owned()) {
        None => Ok(()),
        Some(at) => Err(format!(
            "{at} is not what the state's parameters give (a state edited or corrupted after it \
             was saved)"
        )),
    }
}

/// The path of the first difference between `a` and `b` outside the `dynamic` fields.
fn first_difference(a: &Value, b: &Value, dynamic: &[&str], at: String) -> Option<String> {
    match (a, b) {
        (Value::Object(a), Value::Object(b)) => {
            if a.len() != b.len() {
                return Some(at);
            }
            a.iter().find_map(|(k, va)| {
                if dynamic.contains(&k.as_str()) {
                    return None;
                }
                let path = format!("{at}.{k}");
                match b.get(k) {
                    Some(vb) => first_difference(va, vb, dynamic, path),
                    None => Some(path),
                }
            })
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                return Some(at);
            }
            a.iter()
                .zip(b)
                .enumerate()
                .find_map(|(i, (va, vb))| first_difference(va, vb, dynamic, format!("{at}[{i}]")))
        }
        _ => (a != b).then_some(at),
    }
}

/// `Err` naming `name` unless every number is finite.
pub fn finite(name: &str, values: &[f64]) -> Result<(), String> {
    match values.iter().find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(v) => Err(format!("{name} = {v} is not finite")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        ts: f64,
        x: [f64; 2],
    }

    #[derive(Serialize)]
    struct Outer {
        gain: f64,
        inner: Inner,
        items: Vec<u32>,
    }

    fn outer(ts: f64, x: f64, items: Vec<u32>) -> Outer {
        Outer {
            gain: 2.0,
            inner: Inner { ts, x: [x, x] },
            items,
        }
    }

    #[test]
    fn only_the_dynamic_fields_may_differ_and_the_first_difference_is_named() {
        let rebuilt = outer(1e-4, 0.0, vec![1, 2]);
        assert_eq!(
            same_configuration("plant", &outer(1e-4, 5.0, vec![1, 2]), &rebuilt, &["x"]),
            Ok(())
        );
        let err = same_configuration("plant", &outer(0.0, 0.0, vec![1, 2]), &rebuilt, &["x"])
            .unwrap_err();
        assert!(err.starts_with("plant.inner.ts is not what"), "{err}");
        let err =
            same_configuration("plant", &outer(1e-4, 5.0, vec![1, 2]), &rebuilt, &[]).unwrap_err();
        assert!(err.starts_with("plant.inner.x[0] is not"), "{err}");
        let err =
            same_configuration("p", &outer(1e-4, 0.0, vec![1]), &rebuilt, &["x"]).unwrap_err();
        assert!(err.starts_with("p.items is not"), "{err}");
    }

    #[test]
    fn non_finite_numbers_are_named() {
        assert_eq!(finite("y", &[1.0, -2.0]), Ok(()));
        assert_eq!(
            finite("y", &[1.0, f64::NAN]),
            Err("y = NaN is not finite".into())
        );
    }
}

//! Named parameters of registry entries (models, disturbances, controllers), as they arrive from
//! scenario files, the CLI and Python, with validation that names the key and the allowed range.

use std::collections::BTreeMap;

/// One parameter value.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ParamValue {
    /// A number (integers are accepted as numbers).
    Number(f64),
    /// A list of numbers.
    List(Vec<f64>),
    /// A string.
    Text(String),
    /// A boolean.
    Bool(bool),
}

impl ParamValue {
    /// Type name for error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Number(_) => "number",
            ParamValue::List(_) => "list of numbers",
            ParamValue::Text(_) => "string",
            ParamValue::Bool(_) => "boolean",
        }
    }
}

/// The value as a user wrote it: `3.5`, `[1, 2]`, `"karman"`, `true` (for error messages).
impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Number(x) => write!(f, "{x}"),
            ParamValue::List(v) => {
                let items: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                write!(f, "[{}]", items.join(", "))
            }
            ParamValue::Text(t) => write!(f, "{t:?}"),
            ParamValue::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// Parameters by name.
pub type ParamMap = BTreeMap<String, ParamValue>;

pub use vesselsim_core::params::ParamError;

/// Description of one parameter, for `vesselsim list` and validation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ParamSpec {
    /// Key.
    pub name: &'static str,
    /// Unit (SI, or `deg` for keys ending in `_deg`).
    pub unit: &'static str,
    /// Default value, if the parameter is optional.
    pub default: Option<f64>,
    /// Allowed closed range.
    pub range: [f64; 2],
    /// What it is.
    pub description: &'static str,
}

/// Reject keys not in `allowed`.
pub fn check_keys(params: &ParamMap, allowed: &[&str]) -> Result<(), ParamError> {
    for k in params.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(ParamError::new(k.clone(), format!("unknown key; allowed: {}", allowed.join(", "))));
        }
    }
    Ok(())
}

/// Reject any key that is neither one of `specs` nor one of `extra` (non-numeric options such as
/// a wind coefficient table), naming the key and every allowed one.
pub fn check_keys_of(params: &ParamMap, specs: &[ParamSpec], extra: &[&str]) -> Result<(), ParamError> {
    for k in params.keys() {
        if !specs.iter().any(|s| s.name == k) && !extra.contains(&k.as_str()) {
            let allowed: Vec<&str> = specs.iter().map(|s| s.name).chain(extra.iter().copied()).collect();
            return Err(ParamError::new(k.clone(), format!("unknown key; allowed: {}", allowed.join(", "))));
        }
    }
    Ok(())
}

/// The number under `key`, or None if absent; errors on a wrong type, non-finite value or one
/// outside `range`.
pub fn number(params: &ParamMap, key: &str, range: [f64; 2]) -> Result<Option<f64>, ParamError> {
    match params.get(key) {
        None => Ok(None),
        Some(ParamValue::Number(v)) => {
            if v.is_finite() && *v >= range[0] && *v <= range[1] {
                Ok(Some(*v))
            } else {
                Err(ParamError::new(key, format!("value {v} out of range [{}, {}]", range[0], range[1])))
            }
        }
        Some(other) => Err(ParamError::new(key, format!("expected a number, found a {}", other.type_name()))),
    }
}

/// The number of `spec` (its default if absent and optional; an error if absent and required).
pub fn number_of(params: &ParamMap, spec: &ParamSpec) -> Result<f64, ParamError> {
    match number(params, spec.name, spec.range)? {
        Some(v) => Ok(v),
        None => spec.default.ok_or_else(|| ParamError::new(spec.name, "required key is missing")),
    }
}

/// A 0/1 (or boolean) option of `spec`; any other value is an error naming the key.
pub fn flag(params: &ParamMap, spec: &ParamSpec) -> Result<bool, ParamError> {
    match params.get(spec.name) {
        Some(ParamValue::Bool(b)) => Ok(*b),
        _ => {
            let v = number_of(params, spec)?;
            if v != 0.0 && v != 1.0 {
                return Err(ParamError::new(spec.name, format!("value {v}: allowed 0, 1, true, false")));
            }
            Ok(v == 1.0)
        }
    }
}

/// The list of numbers under `key`.
pub fn list(params: &ParamMap, key: &str) -> Result<Option<Vec<f64>>, ParamError> {
    match params.get(key) {
        None => Ok(None),
        Some(ParamValue::List(v)) => {
            if let Some(bad) = v.iter().find(|x| !x.is_finite()) {
                return Err(ParamError::new(key, format!("non-finite element {bad}")));
            }
            Ok(Some(v.clone()))
        }
        Some(ParamValue::Number(v)) => Ok(Some(vec![*v])),
        Some(other) => Err(ParamError::new(key, format!("expected a list of numbers, found a {}", other.type_name()))),
    }
}

/// The string option `key`, one of `allowed` (the first when absent); anything else is an
/// error naming the key and the choices.
pub fn choice<'a>(params: &ParamMap, key: &str, allowed: &[&'a str]) -> Result<&'a str, ParamError> {
    match params.get(key) {
        None => Ok(allowed[0]),
        Some(ParamValue::Text(t)) => allowed.iter().copied().find(|a| a == t).ok_or_else(|| {
            let quoted: Vec<String> = allowed.iter().map(|a| format!("{a:?}")).collect();
            ParamError::new(key, format!("{t:?}: allowed {}", quoted.join(", ")))
        }),
        Some(other) => Err(ParamError::new(key, format!("expected a string, found a {}", other.type_name()))),
    }
}

/// Degrees to radians.
pub const DEG: f64 = std::f64::consts::PI / 180.0;

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: &[ParamSpec] = &[
        ParamSpec { name: "speed", unit: "m/s", default: Some(1.0), range: [0.0, 10.0], description: "" },
        ParamSpec { name: "depth", unit: "m", default: Some(5.0), range: [0.0, 100.0], description: "" },
    ];

    fn map(keys: &[&str]) -> ParamMap {
        keys.iter().map(|k| (k.to_string(), ParamValue::Number(1.0))).collect()
    }

    #[test]
    fn keys_must_be_specs_or_named_extras() {
        assert!(check_keys_of(&map(&["speed", "depth", "table"]), SPECS, &["table"]).is_ok());
        assert!(check_keys_of(&map(&[]), &[], &[]).is_ok());
        let e = check_keys_of(&map(&["speed", "sped"]), SPECS, &["table"]).unwrap_err();
        assert_eq!(e.key, "sped");
        assert!(e.message.contains("allowed: speed, depth, table"), "{}", e.message);
        assert_eq!(check_keys_of(&map(&["u0"]), &[], &[]).unwrap_err().key, "u0");
    }
}

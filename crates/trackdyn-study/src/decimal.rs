//! Generated parameter values as a user would write them: rounded to 12 significant digits and
//! held as JSON numbers (the form a run's swept values take).

use serde_json::Value;

/// Round to 12 significant digits, so that generated values carry no floating-point drift
/// (`0.1 * 3` gives 0.3, a logspace endpoint gives exactly 1e8).
pub(crate) fn clean(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// `x` as a JSON number (null for a non-finite `x`).
pub(crate) fn num(x: f64) -> Value {
    serde_json::Number::from_f64(x).map(Value::Number).unwrap_or(Value::Null)
}

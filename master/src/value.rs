//! A variable's value as the Python master holds it (float, int, bool, str), with Python's
//! conversions (`float()`, `int()`, truth value, `str()`) and number formatting (`repr`, `:g`).

use serde_json::Value as Json;

#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
}

impl Value {
    /// A JSON scalar (a start value of a flight spec).
    pub fn from_json(v: &Json) -> Result<Self, String> {
        Ok(match v {
            Json::Bool(b) => Value::Boolean(*b),
            Json::Number(n) => match n.as_i64() {
                Some(i) => Value::Integer(i),
                None => Value::Real(
                    n.as_f64()
                        .ok_or_else(|| format!("{n} is not a number this master takes"))?,
                ),
            },
            Json::String(s) => Value::String(s.clone()),
            other => return Err(format!("{other} is not a number, a boolean or a string")),
        })
    }

    pub fn to_json(&self) -> Json {
        match self {
            Value::Real(x) => serde_json::Number::from_f64(*x).map_or(Json::Null, Json::Number),
            Value::Integer(i) => Json::from(*i),
            Value::Boolean(b) => Json::Bool(*b),
            Value::String(s) => Json::String(s.clone()),
        }
    }

    /// Python's `float(v)`.
    pub fn as_real(&self) -> Result<f64, String> {
        match self {
            Value::Real(x) => Ok(*x),
            Value::Integer(i) => Ok(*i as f64),
            Value::Boolean(b) => Ok(if *b { 1.0 } else { 0.0 }),
            Value::String(s) => {
                let t = s.trim();
                t.parse::<f64>()
                    .map_err(|_| format!("could not convert string to float: {s:?}"))
            }
        }
    }

    /// Python's `int(v)`, as an FMI 32-bit integer.
    pub fn as_integer(&self) -> Result<i32, String> {
        let wide: i64 = match self {
            Value::Real(x) if x.is_finite() => x.trunc() as i64,
            Value::Real(x) => {
                return Err(format!("cannot convert float {} to integer", py_repr(*x)))
            }
            Value::Integer(i) => *i,
            Value::Boolean(b) => *b as i64,
            Value::String(s) => s
                .trim()
                .parse::<i64>()
                .map_err(|_| format!("invalid literal for int() with base 10: {s:?}"))?,
        };
        i32::try_from(wide).map_err(|_| format!("{wide} does not fit a 32-bit FMI integer"))
    }

    /// Python's truth value.
    pub fn truth(&self) -> bool {
        match self {
            Value::Real(x) => *x != 0.0,
            Value::Integer(i) => *i != 0,
            Value::Boolean(b) => *b,
            Value::String(s) => !s.is_empty(),
        }
    }

    /// Python's `str(v)`.
    pub fn as_text(&self) -> String {
        match self {
            Value::Real(x) => py_repr(*x),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => if *b { "True" } else { "False" }.to_string(),
            Value::String(s) => s.clone(),
        }
    }
}

/// The shortest round-tripping digits and decimal exponent of a finite, nonzero `x`:
/// `x = 0.d1d2d3... * 10^(exponent + 1)`, i.e. `d1.d2d3... e exponent`.
fn digits(x: f64) -> (String, i32) {
    let s = format!("{:e}", x.abs());
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    (mantissa.replace('.', ""), exponent.parse().unwrap_or(0))
}

/// Python's `repr(float)`.
pub fn py_repr(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    let sign = if x.is_sign_negative() { "-" } else { "" };
    if x == 0.0 {
        return format!("{sign}0.0");
    }
    let (d, e) = digits(x);
    let body = if (-4..16).contains(&e) {
        if e < 0 {
            format!("0.{}{d}", "0".repeat((-e - 1) as usize))
        } else if (e as usize) + 1 >= d.len() {
            format!("{d}{}.0", "0".repeat(e as usize + 1 - d.len()))
        } else {
            format!("{}.{}", &d[..=e as usize], &d[e as usize + 1..])
        }
    } else {
        let mantissa = if d.len() == 1 {
            d.clone()
        } else {
            format!("{}.{}", &d[..1], &d[1..])
        };
        format!("{mantissa}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    };
    format!("{sign}{body}")
}

/// Python's `format(x, "g")`: 6 significant digits, trailing zeros removed.
pub fn py_g(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    if x == 0.0 {
        return if x.is_sign_negative() { "-0" } else { "0" }.into();
    }
    let s = format!("{:.5e}", x);
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = exponent.parse().unwrap_or(0);
    let strip = |t: String| -> String {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t
        }
    };
    if (-4..6).contains(&e) {
        strip(format!("{:.*}", (5 - e) as usize, x))
    } else {
        format!(
            "{}e{}{:02}",
            strip(mantissa.to_string()),
            if e < 0 { '-' } else { '+' },
            e.abs()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repr_is_pythons() {
        for (x, text) in [
            (0.1, "0.1"),
            (12.0, "12.0"),
            (12.200000000000001, "12.200000000000001"),
            (1e-5, "1e-05"),
            (0.0001, "0.0001"),
            (1e16, "1e+16"),
            (123456789012345.6, "123456789012345.6"),
            (-2.5e-7, "-2.5e-07"),
            (1.5e300, "1.5e+300"),
            (-0.0, "-0.0"),
            (300.0, "300.0"),
        ] {
            assert_eq!(py_repr(x), text, "{x:e}");
        }
    }

    #[test]
    fn g_is_pythons() {
        for (x, text) in [
            (12.4, "12.4"),
            (300.0, "300"),
            (0.2, "0.2"),
            (123456.7, "123457"),
            (1234567.0, "1.23457e+06"),
            (0.0001, "0.0001"),
            (0.00001234, "1.234e-05"),
            (0.0, "0"),
            (59.800000000000004, "59.8"),
        ] {
            assert_eq!(py_g(x), text, "{x:e}");
        }
    }

    #[test]
    fn conversions_are_pythons() {
        assert_eq!(Value::Integer(3).as_real(), Ok(3.0));
        assert_eq!(Value::Boolean(true).as_real(), Ok(1.0));
        assert_eq!(Value::Real(-2.7).as_integer(), Ok(-2));
        assert!(Value::Real(f64::NAN).as_integer().is_err());
        assert!(Value::Integer(1 << 40).as_integer().is_err());
        assert!(Value::Real(f64::NAN).truth());
        assert!(!Value::String(String::new()).truth());
        assert_eq!(Value::Real(3.0).as_text(), "3.0");
        assert_eq!(Value::Boolean(false).as_text(), "False");
        assert_eq!(Value::String(" 2.5 ".into()).as_real(), Ok(2.5));
    }
}

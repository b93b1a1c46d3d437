//! Input validation shared by every model: one place that turns a bad number into an [`Error`].

use crate::error::{Error, Num, Result};

/// `value` must be finite and strictly positive.
pub fn positive(parameter: &str, value: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(parameter, value, "(0, inf)", unit))
    }
}

/// `value` must be finite and not negative.
pub fn non_negative(parameter: &str, value: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(parameter, value, "[0, inf)", unit))
    }
}

/// `value` must be finite and inside the closed interval `[lo, hi]`.
pub fn within(parameter: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(Error::out_of_range(
            parameter,
            value,
            format!("[{}, {}]", Num(lo), Num(hi)),
            unit,
        ))
    }
}

/// Every sample of `series` must be finite.
pub fn finite_series(parameter: &str, series: &[f64]) -> Result<()> {
    match series.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            parameter: parameter.to_string(),
            index,
            value: series[index],
        }),
    }
}

/// Every sample must be finite and not negative.
pub fn non_negative_series(parameter: &str, series: &[f64], unit: &str) -> Result<()> {
    finite_series(parameter, series)?;
    match series.iter().position(|v| *v < 0.0) {
        None => Ok(()),
        Some(i) => Err(Error::out_of_range(
            format!("{parameter}[{i}]"),
            series[i],
            "[0, inf)",
            unit,
        )),
    }
}

/// Two series must have the same length.
pub fn same_length(first: &str, a: usize, second: &str, b: usize) -> Result<()> {
    if a == b {
        Ok(())
    } else {
        Err(Error::LengthMismatch {
            first: first.to_string(),
            first_len: a,
            second: second.to_string(),
            second_len: b,
        })
    }
}

/// One input of a computed quantity: its name, value, unit and a typical magnitude.
pub type Input<'a> = (&'a str, f64, &'a str, f64);

/// A computed `quantity` must be finite. Otherwise the error names the input furthest (in
/// orders of magnitude) from its typical value — the one that drove the result out of the range
/// of f64 — and lists the others.
pub fn finite_result(quantity: &str, value: f64, inputs: &[Input<'_>]) -> Result<f64> {
    if value.is_finite() {
        return Ok(value);
    }
    let distance = |&(_, v, _, typical): &Input<'_>| (v.abs() / typical).ln().abs();
    let culprit = inputs
        .iter()
        .max_by(|a, b| distance(a).total_cmp(&distance(b)));
    let Some(&(name, v, unit, _)) = culprit else {
        return Err(Error::NonFinite {
            parameter: quantity.to_string(),
            index: 0,
            value,
        });
    };
    let others: Vec<String> = inputs
        .iter()
        .filter(|i| i.0 != name)
        .map(|(n, v, u, _)| format!("{n} = {} {u}", Num(*v)))
        .collect();
    Err(Error::out_of_range(
        name,
        v,
        format!(
            "values for which {quantity} is finite (it is {value} here, with {})",
            others.join(", ")
        ),
        unit,
    ))
}

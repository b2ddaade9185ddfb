//! A configuration that is not usable, said in terms of its fields.
//!
//! The pure-Rust layers (airframe, plants, controller) know fields, not FMU variable names: a
//! check reports *which field* and why, as an [`Invalid`] whose message holds the field (and
//! any other field it is compared with) as values of the layer's field type, e.g.
//! `control::Field::MaxAirspeed`. Whoever shows the message names the fields: the FMU adapters
//! in `src/models/` by the variable that sets each field ([`Invalid::named`]), everyone else by
//! the field itself (`Display`, through `Debug`).

use std::fmt;

/// One piece of a message: text, or a field its reader names.
#[derive(Debug, Clone, PartialEq)]
enum Piece<F> {
    Text(String),
    Field(F),
}

/// Why a configuration is not usable: a message about `subject()`, the first field it names.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid<F> {
    pieces: Vec<Piece<F>>,
}

impl<F: Copy> Invalid<F> {
    /// `field` followed by `why` (e.g. `" must be > 0, got -1"`).
    pub fn new(field: F, why: impl Into<String>) -> Self {
        Self {
            pieces: vec![Piece::Field(field), Piece::Text(why.into())],
        }
    }

    /// `text` followed by `field` (e.g. `"trajectory needs 31 m/s airspeed; "`, then the limit).
    pub fn starting(text: impl Into<String>, field: F) -> Self {
        Self {
            pieces: vec![Piece::Text(text.into()), Piece::Field(field)],
        }
    }

    /// The message continued by another field's name.
    pub fn field(mut self, field: F) -> Self {
        self.pieces.push(Piece::Field(field));
        self
    }

    /// The message continued by text.
    pub fn text(mut self, text: impl Into<String>) -> Self {
        self.pieces.push(Piece::Text(text.into()));
        self
    }

    /// The message continued by another message.
    pub fn then(mut self, other: Self) -> Self {
        self.pieces.extend(other.pieces);
        self
    }

    /// The field the message is about (the first it names).
    pub fn subject(&self) -> F {
        self.fields()
            .next()
            .expect("an Invalid starts with its field")
    }

    /// Every field the message names, in order.
    pub fn fields(&self) -> impl Iterator<Item = F> + '_ {
        self.pieces.iter().filter_map(|p| match p {
            Piece::Field(f) => Some(*f),
            Piece::Text(_) => None,
        })
    }

    /// The same message about the fields of an enclosing configuration (`Field::Airframe`).
    pub fn map<G>(self, mut f: impl FnMut(F) -> G) -> Invalid<G> {
        Invalid {
            pieces: self
                .pieces
                .into_iter()
                .map(|p| match p {
                    Piece::Field(x) => Piece::Field(f(x)),
                    Piece::Text(t) => Piece::Text(t),
                })
                .collect(),
        }
    }

    /// The message with each field spelled by `name` (an FMU adapter: its variable's name).
    pub fn named<S: fmt::Display>(&self, mut name: impl FnMut(F) -> S) -> String {
        let mut out = String::new();
        for p in &self.pieces {
            match p {
                Piece::Field(f) => out.push_str(&name(*f).to_string()),
                Piece::Text(t) => out.push_str(t),
            }
        }
        out
    }
}

/// The message with each field spelled as its Rust name (`Debug`).
impl<F: Copy + fmt::Debug> fmt::Display for Invalid<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.named(|x| format!("{x:?}")))
    }
}

impl<F: Copy + fmt::Debug> From<Invalid<F>> for String {
    fn from(e: Invalid<F>) -> String {
        e.to_string()
    }
}

/// The first of `values` (field, value) that is not a finite number > 0.
pub fn require_positive<F: Copy>(values: &[(F, f64)]) -> Result<(), Invalid<F>> {
    match values.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0)) {
        Some(&(field, value)) => Err(Invalid::new(field, format!(" must be > 0, got {value}"))),
        None => Ok(()),
    }
}

/// The first of `values` (field, value) that is not finite.
pub fn require_finite<F: Copy>(values: &[(F, f64)]) -> Result<(), Invalid<F>> {
    match values.iter().find(|(_, v)| !v.is_finite()) {
        Some(&(field, value)) => Err(Invalid::new(field, format!(" must be finite, got {value}"))),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum F {
        Low,
        High,
    }

    #[test]
    fn a_message_names_its_fields_as_its_reader_spells_them() {
        let e = Invalid::new(F::High, " must be > ")
            .field(F::Low)
            .text(", got 1");
        assert_eq!(e.subject(), F::High);
        assert_eq!(e.fields().collect::<Vec<_>>(), [F::High, F::Low]);
        assert_eq!(e.to_string(), "High must be > Low, got 1");
        let named = e.named(|f| match f {
            F::Low => "range.min",
            F::High => "range.max",
        });
        assert_eq!(named, "range.max must be > range.min, got 1");
        assert_eq!(
            e.map(|f| (f, 0)).to_string(),
            "(High, 0) must be > (Low, 0), got 1"
        );
        assert_eq!(
            require_positive(&[(F::Low, 1.0), (F::High, 0.0)])
                .unwrap_err()
                .subject(),
            F::High
        );
        assert!(require_finite(&[(F::Low, f64::NAN)]).is_err());
    }
}

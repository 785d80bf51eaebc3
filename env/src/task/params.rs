//! Parameter parsing for the family constructors: the parameter names of
//! each family and a reader that turns TEACh's strings into classes, counts
//! and prepositions, or a [`TaskError`] naming the family, the parameter's
//! position and name, the value and what was expected.

use super::{Class, Prep, TaskError};
use crate::catalog::{classes, Affordances, ObjectType};

/// The parameter names of a family (empty for parameterless ones).
pub fn param_names(family: &str) -> Option<&'static [&'static str]> {
    Some(match family {
        "Water Plant" | "Coffee" | "Plate Of Toast" => &[],
        "Clean All X" | "Boil X" => &["X"],
        "Put All X On Y" | "Put All X In One Y" => &["X", "on|in", "Y"],
        "N Slices Of X In Y" | "N Cooked Slices Of X In Y" => &["N", "X", "on|in", "Y"],
        "Sandwich" => &["lettuce slices", "tomato slices"],
        "Salad" => &["lettuce slices", "tomato slices", "cooked potato slices"],
        "Breakfast" => &[
            "#coffees",
            "#plates of toast",
            "#potato dishes",
            "potato container",
            "#apple dishes",
            "apple container",
            "#sandwiches",
            "sandwich lettuce slices",
            "sandwich tomato slices",
            "#salads",
            "salad lettuce slices",
            "salad tomato slices",
            "salad cooked potato slices",
            "serving receptacle",
        ],
        _ => return None,
    })
}

/// Parameter reader for one family call.
pub(super) struct P<'a> {
    /// The family.
    pub family: &'static str,
    /// Its parameters.
    pub params: &'a [String],
}

impl P<'_> {
    pub fn err(&self, i: usize, why: &str) -> TaskError {
        let names = param_names(self.family).unwrap_or(&[]);
        TaskError::BadParam {
            family: self.family.to_string(),
            index: i,
            what: names.get(i).unwrap_or(&"?").to_string(),
            value: self.params[i].clone(),
            why: why.to_string(),
        }
    }
    pub fn class(&self, i: usize) -> Result<Class, TaskError> {
        let v = self.params[i].as_str();
        match v {
            "Tables" => Ok(Class::Set("Tables", classes::TABLES)),
            "Drinkware" => Ok(Class::Set("Drinkware", classes::DRINKWARE)),
            "Dishware" => Ok(Class::Set("Dishware", classes::DISHWARE)),
            _ => ObjectType::from_name(v).map(Class::Type).ok_or_else(|| {
                self.err(
                    i,
                    "is not a TEACh object type (e.g. Mug, Tomato, CounterTop) \
                     or class (Tables, Drinkware, Dishware)",
                )
            }),
        }
    }
    pub fn class_with(&self, i: usize, a: Affordances, what: &str) -> Result<Class, TaskError> {
        let c = self.class(i)?;
        if c.types().iter().any(|t| t.has(a)) {
            Ok(c)
        } else {
            Err(self.err(i, &format!("must be {what}")))
        }
    }
    pub fn prep(&self, i: usize) -> Result<Prep, TaskError> {
        match self.params[i].as_str() {
            "on" => Ok(Prep::On),
            "in" => Ok(Prep::In),
            _ => Err(self.err(i, "must be \"on\" or \"in\"")),
        }
    }
    pub fn count(&self, i: usize, min: u32) -> Result<u32, TaskError> {
        match self.params[i].trim().parse::<u32>() {
            Ok(n) if n >= min && n <= 20 => Ok(n),
            _ => Err(self.err(i, &format!("must be a whole number in {min}..=20"))),
        }
    }
    /// A type whose slices a task can ask for: returns it and its slice type
    /// (`<X>Sliced`; with `cooked`, only types whose slices cook). Eggs crack
    /// rather than slice, so there is no EggSliced to ask for.
    pub fn sliceable(&self, i: usize, cooked: bool) -> Result<(ObjectType, ObjectType), TaskError> {
        let c = self.class(i)?;
        let pair = match c {
            Class::Type(t) => ObjectType::from_name(&format!("{}Sliced", t.name()))
                .filter(|p| p.slice_source() == Some(t))
                .map(|p| (t, p)),
            Class::Set(..) => None,
        };
        match pair {
            Some((t, p)) if !cooked || p.has(Affordances::COOKABLE) => Ok((t, p)),
            _ if cooked => Err(self.err(
                i,
                "must be a sliceable type whose slices cook (Bread, Potato)",
            )),
            _ => Err(self.err(
                i,
                "must be a sliceable type (Apple, Bread, Lettuce, Potato, Tomato)",
            )),
        }
    }
}

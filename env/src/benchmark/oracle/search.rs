//! SearchObject: fuzzy type-name matching and the nearest live instance.
//!
//! Invariants: names are compared normalised (lower case, no spaces,
//! underscores or hyphens); a synonym or exact name wins over a plural, which
//! wins over an edit-distance match; ties go to catalog order.

use super::{locate, Located, OracleError};
use crate::catalog::ObjectType;
use crate::sim::Sim;

/// Common names of types (normalised name -> TEACh type name).
const SYNONYMS: &[(&str, &str)] = &[
    ("fridge", "Fridge"),
    ("refrigerator", "Fridge"),
    ("counter", "CounterTop"),
    ("countertop", "CounterTop"),
    ("sink", "SinkBasin"),
    ("stove", "StoveBurner"),
    ("burner", "StoveBurner"),
    ("oven", "StoveBurner"),
    ("tap", "Faucet"),
    ("cup", "Cup"),
    ("coffeemaker", "CoffeeMachine"),
    ("trash", "GarbageCan"),
    ("trashcan", "GarbageCan"),
    ("bin", "GarbageCan"),
    ("couch", "Sofa"),
    ("tv", "Television"),
    ("telly", "Television"),
    ("remote", "RemoteControl"),
    ("phone", "CellPhone"),
    ("table", "DiningTable"),
    ("lamp", "FloorLamp"),
    ("plant", "HousePlant"),
    ("sponge", "DishSponge"),
    ("soap", "SoapBar"),
    ("bathtub", "Bathtub"),
    ("tub", "Bathtub"),
];

fn norm(s: &str) -> String {
    s.chars()
        .filter(|c| !matches!(c, ' ' | '_' | '-'))
        .flat_map(char::to_lowercase)
        .collect()
}

/// Levenshtein distance.
fn edit(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

fn exact(n: &str) -> Option<ObjectType> {
    SYNONYMS
        .iter()
        .find(|(s, _)| *s == n)
        .and_then(|(_, t)| ObjectType::from_name(t))
        .or_else(|| {
            ObjectType::ALL
                .iter()
                .copied()
                .find(|t| norm(t.name()) == n)
        })
}

/// The types `name` matches, best first, or the 3 closest type names.
pub fn match_types(name: &str) -> Result<Vec<ObjectType>, Vec<String>> {
    let n = norm(name);
    if let Some(t) = exact(&n) {
        return Ok(vec![t]);
    }
    for suffix in ["es", "s"] {
        if let Some(t) = n.strip_suffix(suffix).and_then(exact) {
            return Ok(vec![t]);
        }
    }
    // Edit distance to type names and synonyms, the plural stripped or not.
    let stems: Vec<&str> = [Some(n.as_str()), n.strip_suffix('s')]
        .into_iter()
        .flatten()
        .collect();
    let dist = |cand: &str| {
        stems
            .iter()
            .map(|s| edit(s, cand))
            .min()
            .unwrap_or(usize::MAX)
    };
    let mut scored: Vec<(usize, ObjectType)> = ObjectType::ALL
        .iter()
        .map(|t| {
            let syn = SYNONYMS
                .iter()
                .filter(|(_, tn)| *tn == t.name())
                .map(|(s, _)| dist(s));
            (
                syn.chain([dist(&norm(t.name()))])
                    .min()
                    .unwrap_or(usize::MAX),
                *t,
            )
        })
        .collect();
    scored.sort_by_key(|(d, _)| *d); // stable: ties stay in catalog order
    let best = scored.first().map(|x| x.0).unwrap_or(usize::MAX);
    let allowed = (n.chars().count() / 4).clamp(1, 3);
    if best <= allowed {
        return Ok(scored
            .iter()
            .take_while(|(d, _)| *d == best)
            .map(|(_, t)| *t)
            .collect());
    }
    Err(scored
        .iter()
        .take(3)
        .map(|(_, t)| t.name().to_string())
        .collect())
}

/// SearchObject: the nearest live, unheld instance of the best-matching type
/// (by distance from the agent's body centre to the object's, ties by id), located as [`super::select_oid`] does;
/// if it has no reachable pose, the next nearest.
pub fn search_object(sim: &Sim, name: &str) -> Result<Located, OracleError> {
    let types = match_types(name).map_err(|suggestions| OracleError::NoMatch {
        name: name.to_string(),
        suggestions,
    })?;
    let w = sim.world();
    let eye = w.agent.body();
    let mut cands: Vec<(f32, crate::world::ObjectId)> = w
        .live()
        .filter(|o| types.contains(&o.kind) && w.agent.held != Some(o.id))
        .filter(|o| w.agent.held.is_none_or(|h| !w.is_inside(o.id, h)))
        .map(|o| ((o.center() - eye).length(), o.id))
        .collect();
    cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut first_err = None;
    for (_, id) in cands {
        match locate::select_oid_at(sim, id, super::MAP_PX_PER_METRE) {
            Ok(l) => return Ok(l),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    Err(first_err.unwrap_or(OracleError::NotPresent {
        name: name.to_string(),
        type_name: types.first().map_or("object", |t| t.name()),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::catalog::ObjectType as T;

    #[test]
    fn edit_distance_counts_single_character_edits() {
        assert_eq!(edit("knfe", "knife"), 1);
        assert_eq!(edit("", "abc"), 3);
        assert_eq!(edit("kitten", "sitting"), 3);
        assert_eq!(norm("Coffee_Machine- x"), "coffeemachinex");
    }

    #[test]
    fn names_match_types_fuzzily() {
        let m = |n: &str| match_types(n).unwrap();
        assert_eq!(m("refrigerator"), vec![T::Fridge]);
        assert_eq!(m("Knfe"), vec![T::Knife]);
        assert_eq!(m("plates"), vec![T::Plate]);
        assert_eq!(m("couch"), vec![T::Sofa]);
        assert_eq!(m("coffee maker"), vec![T::CoffeeMachine]);
        assert_eq!(m("Coffee_Machine"), vec![T::CoffeeMachine]);
        assert_eq!(m("sink"), vec![T::SinkBasin]);
        assert_eq!(m("stove"), vec![T::StoveBurner]);
        assert_eq!(m("trash"), vec![T::GarbageCan]);
        assert_eq!(m("TV"), vec![T::Television]);
        assert_eq!(m("tomatos"), vec![T::Tomato]);
        assert_eq!(m("potatoes"), vec![T::Potato]);
        assert!(match_types("spaceship").is_err());
    }
}

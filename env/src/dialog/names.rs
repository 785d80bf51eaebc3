//! How people name things: object types as lower-case English nouns with
//! synonyms (fridge / refrigerator, counter / countertop / counter top),
//! plurals, slice phrases ("a slice of tomato", "two tomato slices") and
//! counts in words or digits.
//!
//! Invariant: the first synonym of a type is its plain name, and every
//! synonym list is non-empty, so [`noun`] always has something to say.

use crate::catalog::ObjectType as T;
use crate::task::Class;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The synonyms people use for a type, most common first (never empty).
pub fn synonyms(t: T) -> Vec<String> {
    let fixed: &[&str] = match t.task_class() {
        T::Fridge => &["fridge", "refrigerator", "fridge"],
        T::CounterTop => &["counter", "countertop", "counter top", "counter"],
        T::Sink => &["sink", "basin", "sink"],
        T::StoveBurner => &["stove", "burner", "stove top", "stove"],
        T::StoveKnob => &["stove", "stove knob", "burner knob"],
        T::CoffeeMachine => &["coffee machine", "coffee maker", "coffee machine"],
        T::Faucet => &["faucet", "tap", "water"],
        T::DiningTable => &["dining table", "table", "kitchen table"],
        T::CoffeeTable => &["coffee table", "low table"],
        T::SideTable => &["side table", "end table", "little table"],
        T::GarbageCan => &["trash can", "bin", "garbage can", "trash"],
        T::HousePlant => &["plant", "house plant", "houseplant", "plant"],
        T::Knife => &["knife", "knife"],
        T::ButterKnife => &["butter knife", "knife"],
        T::Sofa => &["sofa", "couch", "sofa"],
        T::ArmChair => &["armchair", "arm chair", "chair"],
        T::TVStand => &["tv stand", "tv table"],
        T::Television => &["tv", "television"],
        T::RemoteControl => &["remote", "remote control", "remote"],
        T::CellPhone => &["phone", "cell phone", "cellphone"],
        T::CreditCard => &["credit card", "card"],
        T::KeyChain => &["keys", "keychain", "key chain"],
        T::PepperShaker => &["pepper shaker", "pepper"],
        T::SaltShaker => &["salt shaker", "salt"],
        T::SoapBottle => &["soap bottle", "soap"],
        T::SoapBar => &["bar of soap", "soap bar", "soap"],
        T::DishSponge => &["sponge", "dish sponge"],
        T::PaperTowelRoll => &["paper towels", "paper towel roll"],
        T::ToiletPaper => &["toilet paper", "toilet roll"],
        T::SprayBottle => &["spray bottle", "spray"],
        T::WateringCan => &["watering can", "watering can"],
        T::TissueBox => &["tissue box", "tissues"],
        T::Potato => &["potato", "potato"],
        T::Bread => &["bread", "loaf of bread", "bread"],
        T::Lettuce => &["lettuce", "head of lettuce", "lettuce"],
        T::BreadSliced => &["bread slice", "slice of bread", "toast"],
        T::TomatoSliced => &["tomato slice", "slice of tomato"],
        T::LettuceSliced => &["lettuce slice", "slice of lettuce"],
        T::PotatoSliced => &["potato slice", "slice of potato"],
        T::AppleSliced => &["apple slice", "slice of apple"],
        T::Drawer => &["drawer", "drawer"],
        T::Cabinet => &["cabinet", "cupboard", "cabinet"],
        T::Shelf => &["shelf", "shelf"],
        T::Dresser => &["dresser", "chest of drawers"],
        T::Bathtub => &["bathtub", "tub", "bath"],
        T::Toilet => &["toilet", "toilet"],
        T::Cloth => &["cloth", "rag", "cloth"],
        _ => &[],
    };
    if fixed.is_empty() {
        vec![split_camel(t.task_class().name())]
    } else {
        fixed.iter().map(|s| s.to_string()).collect()
    }
}

/// "CounterTop" -> "counter top", "CD" -> "cd".
pub fn split_camel(name: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = name.chars().collect();
    for (i, c) in chars.iter().enumerate() {
        let starts_word = i > 0
            && c.is_uppercase()
            && (chars[i - 1].is_lowercase() || chars.get(i + 1).is_some_and(|n| n.is_lowercase()));
        if starts_word {
            out.push(' ');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// The names TEACh players use beyond the plain synonyms ("coffee cup" for a
/// mug, "cutting knife", "spud", "the red fruit"), for the varied dialogs;
/// empty for types people call by their plain names.
pub fn folk(t: T) -> &'static [&'static str] {
    match t.task_class() {
        T::Mug => &["coffee cup", "coffee mug", "tea cup"],
        T::Cup => &["tumbler"],
        T::Knife => &[
            "cutting knife",
            "kitchen knife",
            "bread knife",
            "sharp knife",
        ],
        T::ButterKnife => &["table knife", "dinner knife"],
        T::Potato => &["spud"],
        T::Apple => &["red fruit"],
        T::Pan => &["frying pan", "skillet", "fry pan"],
        T::Pot => &["cooking pot", "saucepan"],
        T::Kettle => &["tea kettle", "teapot"],
        T::Bowl => &["cereal bowl", "mixing bowl"],
        T::Plate => &["dinner plate"],
        T::Bread => &["loaf of bread", "baguette"],
        T::Lettuce => &["head of lettuce", "greens"],
        T::RemoteControl => &["tv remote", "clicker", "remote control"],
        T::CellPhone => &["mobile phone", "smartphone"],
        T::PaperTowelRoll => &["kitchen roll"],
        T::SoapBottle => &["dish soap", "hand soap"],
        T::DishSponge => &["scrub sponge"],
        T::Cloth => &["dish cloth", "dishcloth", "washcloth"],
        T::Newspaper => &["paper"],
        T::Pillow => &["cushion"],
        T::CreditCard => &["bank card"],
        T::KeyChain => &["key ring"],
        T::TissueBox => &["box of tissues"],
        T::Book => &["novel"],
        T::Statue => &["figurine"],
        T::Spatula => &["turner"],
        _ => &[],
    }
}

/// One of [`folk`]'s names for `t`, drawn at `rate` (`None` otherwise, and for
/// types without one; no draw at rate 0).
pub fn folk_name(t: T, rng: &mut ChaCha8Rng, rate: f64) -> Option<String> {
    let f = folk(t);
    if rate > 0.0 && !f.is_empty() && rng.random_bool(rate.min(1.0)) {
        return Some(f[rng.random_range(0..f.len())].to_string());
    }
    None
}

/// The plain name of a type (its first synonym).
pub fn plain(t: T) -> String {
    synonyms(t).swap_remove(0)
}

/// A random synonym of a type.
pub fn noun(t: T, rng: &mut ChaCha8Rng) -> String {
    let mut s = synonyms(t);
    let i = rng.random_range(0..s.len());
    s.swap_remove(i)
}

/// The plural of a noun phrase (only the last word changes).
pub fn plural(noun: &str) -> String {
    let (head, last) = match noun.rsplit_once(' ') {
        Some((h, l)) => (format!("{h} "), l),
        None => (String::new(), noun),
    };
    if let Some((a, b)) = noun.split_once(" of ") {
        // "slice of tomato" -> "slices of tomato", "bar of soap" -> "bars of soap".
        return format!("{} of {b}", plural(a));
    }
    let p = match last {
        "knife" => "knives".to_string(),
        "loaf" => "loaves".to_string(),
        "shelf" => "shelves".to_string(),
        "lettuce" | "bread" | "toast" | "soap" | "salt" | "pepper" | "spray" | "toilet paper"
        | "tissues" | "keys" | "paper towels" | "shelves" | "water" | "trash" => last.to_string(),
        l if l.ends_with('o')
            || l.ends_with('s')
            || l.ends_with('x')
            || l.ends_with("ch")
            || l.ends_with("sh") =>
        {
            format!("{l}es")
        }
        l if l.ends_with('y') && !l.ends_with("ey") && !l.ends_with("ay") => {
            format!("{}ies", &l[..l.len() - 1])
        }
        l => format!("{l}s"),
    };
    format!("{head}{p}")
}

/// A class in the singular ("table" for Tables, a synonym for a type).
pub fn class_noun(c: &Class, rng: &mut ChaCha8Rng) -> String {
    match c {
        Class::Type(t) => noun(*t, rng),
        Class::Set(name, _) => {
            let opts: &[&str] = match *name {
                "Tables" => &["table", "table", "surface"],
                "Drinkware" => &["cup", "drinking glass", "cup"],
                "Dishware" => &["dish", "dish", "plate or bowl"],
                _ => &["thing"],
            };
            opts[rng.random_range(0..opts.len())].to_string()
        }
    }
}

/// The type of a sliceable whose slices are `product`, if any.
pub fn slice_source(product: T) -> Option<T> {
    T::ALL
        .iter()
        .copied()
        .find(|t| t.info().slices_into.is_some_and(|(p, _)| p == product))
}

/// A count: "two" or "2" (1 is "one", "a" or "1").
pub fn count(n: u32, rng: &mut ChaCha8Rng) -> String {
    const WORDS: [&str; 11] = [
        "zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
    ];
    if rng.random_bool(0.3) || n as usize >= WORDS.len() {
        n.to_string()
    } else {
        WORDS[n as usize].to_string()
    }
}

/// "a slice of tomato", "1 tomato slice", "three slices of tomato", "3 tomato slices",
/// with "cooked " before the slice word when `cooked`.
pub fn slices_phrase(n: u32, food: &str, cooked: bool, rng: &mut ChaCha8Rng) -> String {
    let c = if cooked { "cooked " } else { "" };
    let num = if n == 1 && rng.random_bool(0.7) {
        "a".to_string()
    } else {
        count(n, rng)
    };
    let s = if n == 1 { "slice" } else { "slices" };
    match rng.random_range(0..3) {
        0 => format!("{num} {c}{s} of {food}"),
        1 => format!("{num} {c}{food} {s}"),
        _ if cooked => format!("{num} {s} of cooked {food}"),
        _ => format!("{num} {s} of {food}"),
    }
}

/// "a" or "an" for a following word.
pub fn article(word: &str) -> &'static str {
    match word.chars().next() {
        Some('a' | 'e' | 'i' | 'o' | 'u') => "an",
        _ => "a",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn plurals_and_camel_case() {
        assert_eq!(plural("potato"), "potatoes");
        assert_eq!(plural("knife"), "knives");
        assert_eq!(plural("butter knife"), "butter knives");
        assert_eq!(plural("mug"), "mugs");
        assert_eq!(plural("dish"), "dishes");
        assert_eq!(plural("box"), "boxes");
        assert_eq!(plural("slice of tomato"), "slices of tomato");
        assert_eq!(plural("lettuce"), "lettuce");
        assert_eq!(plural("teddy bear"), "teddy bears");
        assert_eq!(plural("key chain"), "key chains");
        assert_eq!(split_camel("CounterTop"), "counter top");
        assert_eq!(split_camel("CD"), "cd");
        assert_eq!(split_camel("TVStand"), "tv stand");
        assert_eq!(plain(T::SinkBasin), "sink");
        assert_eq!(plain(T::AlarmClock), "alarm clock");
    }

    #[test]
    fn every_type_has_a_name_and_counts_read() {
        for t in T::ALL {
            assert!(!synonyms(*t).is_empty(), "{t:?}");
            assert!(!plain(*t).is_empty());
        }
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..20 {
            let c = count(2, &mut rng);
            assert!(c == "2" || c == "two", "{c}");
        }
        assert_eq!(article("apple"), "an");
        assert_eq!(article("mug"), "a");
        let p = slices_phrase(2, "tomato", true, &mut rng);
        assert!(p.contains("tomato") && p.contains("cooked") && p.contains("slices"));
    }
}

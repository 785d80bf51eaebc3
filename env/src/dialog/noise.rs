//! Chat noise: lower-casing, dropped final punctuation, typos (swap, drop or
//! double a letter) and chat spellings ("u" for "you", "pls" for "please").
//!
//! Invariant: a rate of 0 never changes anything of its kind, so a style with
//! every rate 0 returns the text unchanged. Noise draws only from its own rng,
//! so the content of a dialog does not depend on the noise rates.

use super::Style;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

const SLANG: [(&str, &str); 7] = [
    ("you", "u"),
    ("please", "pls"),
    ("okay", "ok"),
    ("thanks", "thx"),
    ("your", "ur"),
    ("are", "r"),
    ("great", "gr8"),
];

/// Applies `style`'s noise to one utterance.
pub fn apply(text: &str, style: &Style, rng: &mut ChaCha8Rng) -> String {
    let mut words: Vec<String> = Vec::new();
    for w in text.split(' ') {
        let (core, tail) = split_punct(w);
        let lower = core.to_lowercase();
        let mut out = core.to_string();
        let mut slang = false;
        if let Some((_, s)) = SLANG.iter().find(|(full, _)| *full == lower) {
            if style.slang_rate > 0.0 && rng.random_bool(style.slang_rate) {
                out = s.to_string();
                slang = true;
            }
        }
        if !slang
            && out.chars().count() >= 3
            && out.chars().all(|c| c.is_ascii_alphabetic())
            && style.typo_rate > 0.0
            && rng.random_bool(style.typo_rate)
        {
            out = typo(&out, rng);
        }
        words.push(format!("{out}{tail}"));
    }
    let mut s = words.join(" ");
    if style.lowercase_rate > 0.0 && rng.random_bool(style.lowercase_rate) {
        s = s.to_lowercase();
    }
    if style.drop_punct_rate > 0.0
        && s.ends_with(['.', '!', '?'])
        && rng.random_bool(style.drop_punct_rate)
    {
        s.pop();
    }
    s
}

/// Splits trailing punctuation off a word.
fn split_punct(w: &str) -> (&str, &str) {
    let cut = w.trim_end_matches(|c: char| c.is_ascii_punctuation()).len();
    w.split_at(cut)
}

/// One typo in an ASCII word of at least 3 letters: swap two adjacent
/// letters, drop one, or double one (never the first letter).
fn typo(w: &str, rng: &mut ChaCha8Rng) -> String {
    let mut c: Vec<char> = w.chars().collect();
    let i = rng.random_range(1..c.len());
    match rng.random_range(0..3) {
        0 if i + 1 < c.len() && c[i] != c[i + 1] => c.swap(i, i + 1),
        1 => {
            c.remove(i);
        }
        _ => c.insert(i, c[i]),
    }
    c.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn zero_rates_change_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let t = "Hello, could you please grab the Knife? Thanks.";
        for _ in 0..50 {
            assert_eq!(apply(t, &Style::clean(), &mut rng), t);
        }
    }

    #[test]
    fn full_rates_change_every_kind() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let s = Style {
            typo_rate: 1.0,
            lowercase_rate: 1.0,
            drop_punct_rate: 1.0,
            slang_rate: 1.0,
            ..Style::clean()
        };
        let out = apply("Could you please grab the Knife.", &s, &mut rng);
        let words: Vec<&str> = out.split(' ').collect();
        assert_eq!(words[1], "u");
        assert_eq!(words[2], "pls");
        assert_ne!(words[3], "grab");
        assert_ne!(words[5], "knife");
        assert!(!out.ends_with('.'));
        assert_eq!(out, out.to_lowercase());
        for _ in 0..200 {
            let t = typo("knife", &mut rng);
            assert!((4..=6).contains(&t.len()), "{t}");
            assert!(t.starts_with('k'));
            assert_ne!(t, "knife");
        }
    }
}

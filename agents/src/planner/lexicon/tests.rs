//! The lexicon on single texts and on short dialogs.

use super::*;

#[test]
fn typos_plurals_and_synonyms_match() {
    assert!(word_matches("tomatoo", "tomato"));
    assert!(word_matches("potaot", "potato"));
    assert!(word_matches("potatoes", "potato"));
    assert!(word_matches("frdige", "fridge"));
    assert!(!word_matches("pot", "potato"));
    assert!(!word_matches("pan", "plan"));
    let m: Vec<T> = mentions("Put it on teh coffee mcahine, not the counter top")
        .into_iter()
        .map(|x| x.1)
        .collect();
    assert_eq!(m, vec![T::CoffeeMachine, T::CounterTop]);
    assert_eq!(mentions("the refrigerator")[0].1, T::Fridge);
    assert_eq!(mentions("a low table")[0].1, T::CoffeeTable);
}

#[test]
fn tasks_compare_by_what_they_ask() {
    let p = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let t = Task {
        family: "N Slices Of X In Y",
        params: p(&["2", "AppleSliced", "in", "Bowl"]),
    };
    assert!(t.is("N Slices Of X In Y", &p(&["2", "Apple", "on", "Bowl"])));
    assert!(!t.is("N Slices Of X In Y", &p(&["3", "Apple", "on", "Bowl"])));
    assert!(!t.is(
        "N Cooked Slices Of X In Y",
        &p(&["2", "Apple", "on", "Bowl"])
    ));
    // A breakfast item asked 0 times: its details do not matter.
    let b = |coffee: &str, cup: &str| {
        let mut v = p(&["0", "1", coffee, cup]);
        v.extend(p(&[
            "0",
            "Plate",
            "0",
            "1",
            "1",
            "0",
            "1",
            "1",
            "1",
            "CounterTop",
        ]));
        v
    };
    let t = Task {
        family: "Breakfast",
        params: b("0", "Plate"),
    };
    assert!(t.is("Breakfast", &b("0", "Bowl")));
    assert!(!t.is("Breakfast", &b("1", "Plate")));
}

#[test]
fn family_cues() {
    assert_eq!(
        family_cue("Your task: can you water the plant?"),
        Some("Water Plant")
    );
    assert_eq!(family_cue("so, can you make me a coffee?"), Some("Coffee"));
    assert_eq!(
        family_cue("please clean all dishes in thee room"),
        Some("Clean All X")
    );
    assert_eq!(
        family_cue("so, move every potato on a kitchen table."),
        Some("Put All X On Y")
    );
    assert_eq!(
        family_cue("put every potato in one trash."),
        Some("Put All X In One Y")
    );
    assert_eq!(family_cue("cook a potato in boiling water"), Some("Boil X"));
    assert_eq!(
        family_cue("i'd like some toast on a clean plate."),
        Some("Plate Of Toast")
    );
    assert_eq!(
        family_cue("please place two slices of tomatoo on a plate."),
        Some("N Slices Of X In Y")
    );
    assert_eq!(
        family_cue("place two slices of cookedd potato on a bowl."),
        Some("N Cooked Slices Of X In Y")
    );
    assert_eq!(family_cue("Make a sandwich."), Some("Sandwich"));
    assert_eq!(family_cue("hello, thanks for helping."), None);
    assert_eq!(
        family_cue("today: two bread slices on a plate."),
        Some("N Slices Of X In Y")
    );
    assert_eq!(
        family_cue("so, all the pans need to be cleaned."),
        Some("Clean All X")
    );
    assert_eq!(family_cue("Bol the potato"), Some("Boil X"));
    assert_eq!(family_cue("put the bowl in the sink"), None);
    assert_eq!(
        family_cue("today we tiy up: soap in the cabinets."),
        Some("Put All X On Y")
    );
}

#[test]
fn single_step_instructions() {
    assert_eq!(
        instruction("now put that in the bin."),
        Some((Verb::Place, Some(T::GarbageCan)))
    );
    assert_eq!(
        instruction("run it under the faucet"),
        Some((Verb::ToggleOn, Some(T::Faucet)))
    );
    assert_eq!(
        instruction("Turn the water off."),
        Some((Verb::ToggleOff, Some(T::Faucet)))
    );
    assert_eq!(
        instruction("grab teh bowl"),
        Some((Verb::Pickup, Some(T::Bowl)))
    );
    assert_eq!(
        instruction("cut the potaot."),
        Some((Verb::Slice, Some(T::Potato)))
    );
    assert_eq!(
        instruction("turn on teh microwave"),
        Some((Verb::ToggleOn, Some(T::Microwave)))
    );
    assert_eq!(instruction("lol."), None);
    assert_eq!(count_word("two"), Some(2));
    assert_eq!(count_word("3"), Some(3));
}

#[test]
fn a_verb_is_not_read_into_a_name_spelt_like_it() {
    // "plate" is one letter from "place", "oven" from "open".
    assert_eq!(
        instruction("grab the plate"),
        Some((Verb::Pickup, Some(T::Plate)))
    );
    assert_eq!(
        instruction("you'll need the plate"),
        Some((Verb::Pickup, Some(T::Plate)))
    );
    assert_eq!(
        instruction("put it in the oven").map(|s| s.0),
        Some(Verb::Place)
    );
    // Misspelt verbs still read, the short ones too.
    for (text, verb) in [
        ("plcae it on the plate", Verb::Place),
        ("sett it on the plate", Verb::Place),
        ("pt it on the plate", Verb::Place),
        ("putt it in the sink", Verb::Place),
        ("opne the fridge", Verb::Open),
        ("ct the potato", Verb::Slice),
        ("slcie te lettuce", Verb::Slice),
    ] {
        assert_eq!(instruction(text).map(|s| s.0), Some(verb), "{text}");
    }
    // A misspelt noun is not a short verb ("tat" is not "tap").
    assert_eq!(
        instruction("now put tat on the plate"),
        Some((Verb::Place, Some(T::Plate)))
    );
}

#[test]
fn a_slice_named_after_its_food_is_a_thing() {
    assert_eq!(
        instruction("the potato slice should be on the table."),
        None
    );
    assert_eq!(
        instruction("now grabb the apple slice").map(|s| s.0),
        Some(Verb::Pickup)
    );
    assert_eq!(
        instruction("get thhe slice of potato"),
        Some((Verb::Pickup, Some(T::PotatoSliced)))
    );
    assert_eq!(
        instruction("slice the apple").map(|s| s.0),
        Some(Verb::Slice)
    );
}

fn c(text: &str) -> Utterance {
    Utterance {
        speaker: Speaker::Commander,
        text: text.to_string(),
        at: 0,
    }
}
fn f(text: &str) -> Utterance {
    Utterance {
        speaker: Speaker::Follower,
        text: text.to_string(),
        at: 0,
    }
}

#[test]
fn multi_step_messages_split_into_steps() {
    assert_eq!(
        instructions("grab the knife and slice the bread, then put a slice on the plate"),
        vec![
            (Verb::Pickup, Some(T::Knife)),
            (Verb::Slice, Some(T::Bread)),
            (Verb::Place, Some(T::Plate)),
        ]
    );
    assert_eq!(
        instructions("First open the fridge. After that take out the lettuce"),
        vec![
            (Verb::Open, Some(T::Fridge)),
            (Verb::Pickup, Some(T::Lettuce))
        ]
    );
    assert_eq!(instructions("hi, how are you?"), vec![]);
    // One step stays one step, as `instruction` reads it.
    assert_eq!(
        instructions("now put that in the bin."),
        vec![(Verb::Place, Some(T::GarbageCan))]
    );
}

#[test]
fn corrections_take_names_back() {
    assert_eq!(
        instructions("grab the mug, sorry I mean the cup"),
        vec![(Verb::Pickup, Some(T::Cup))]
    );
    // The correcting word in a part of its own.
    for text in [
        "Slice the apple. No wait, I meant the tomato.",
        "Slice the apple. Oops, not the apple, the tomato.",
        "Slice the apple. Wait, no, the tomato.",
        "Slice the apple. Sorry, tomato!",
        "Slice the apple. I mean the tomato, sorry.",
    ] {
        assert_eq!(
            instructions(text),
            vec![(Verb::Slice, Some(T::Tomato))],
            "{text}"
        );
    }
    // Without one, a name alone changes nothing.
    assert_eq!(
        instructions("slice the apple. the knife is on the table"),
        vec![(Verb::Slice, Some(T::Apple))]
    );
    let kept = |t: &str| -> Vec<T> { corrected_mentions(t).into_iter().map(|m| m.1).collect() };
    assert_eq!(kept("Use the mug, not a cup."), vec![T::Mug]);
    assert_eq!(kept("wait, did i say the sofa? no, the bed"), vec![T::Bed]);
    // A place after a thing corrects nothing.
    assert_eq!(
        kept("the mug, sorry, it is in the sink"),
        vec![T::Mug, T::Sink]
    );
}

#[test]
fn indirect_requests_name_their_family() {
    assert_eq!(
        family_cue("the plant looks really thirsty"),
        Some("Water Plant")
    );
    assert_eq!(
        family_cue("Today we need to pour some water on the houseplant."),
        Some("Water Plant")
    );
    assert_eq!(
        family_cue("I'm hungry, toast would be great"),
        Some("Plate Of Toast")
    );
    assert_eq!(
        family_cue("i'm hungry, could you toast a slice of bread for me"),
        Some("Plate Of Toast")
    );
    assert_eq!(family_cue("coffee and toast please"), Some("Breakfast"));
    assert_eq!(
        family_cue("i could really use a cup of coffee right now"),
        Some("Coffee")
    );
    assert_eq!(
        family_cue("Please fry three pieces of potato and put them on a clean plate."),
        Some("N Cooked Slices Of X In Y")
    );
    assert_eq!(
        family_cue("Move the apples onto the dining table."),
        Some("Put All X On Y")
    );
    assert_eq!(family_cue("the toaster is next to the coffee maker"), None);
}

#[test]
fn tasks_read_across_messages() {
    let task = |d: &[Utterance]| detect(d).map(|t| (t.family, t.params));
    let p = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // The object of "wash every one of them" is in the message before.
    let d = [
        c("the mugs are all dirty"),
        c("could you wash every one of them in the sink"),
    ];
    assert_eq!(task(&d), Some(("Clean All X", p(&["Mug"]))));
    // A count given when asked, and a count corrected.
    let d = [
        c("hey, we need bread slices on a plate"),
        f("how many"),
        c("two. not toasted"),
    ];
    assert_eq!(
        task(&d),
        Some((
            "N Slices Of X In Y",
            p(&["2", "BreadSliced", "on", "Plate"])
        ))
    );
    let d = [
        c("slice an apple and put three pieces on the plate"),
        c("sorry, i meant two"),
    ];
    assert_eq!(task(&d).unwrap().1[0], "2");
    // Recipe slices in a later message, per food.
    let d = [
        c("make me a sandwich"),
        c("two pieces of toast, a slice of lettuce and two of tomato"),
    ];
    assert_eq!(task(&d), Some(("Sandwich", p(&["1", "2"]))));
    let d = [
        c("let's make a salad"),
        c("one slice each of lettuce, tomato and cooked potato"),
    ];
    assert_eq!(task(&d), Some(("Salad", p(&["1", "1", "1"]))));
    let d = [
        c("make a salad pls. 2 lettuce and 1 tomato slice"),
        c("no potato this time"),
    ];
    assert_eq!(task(&d), Some(("Salad", p(&["2", "1", "0"]))));
    // The breakfast menu after the statement; the spot from the statement.
    let d = [
        c("hi, set breakfast on the dining table"),
        f("what do you want"),
        c("cooked potato slices on a plate, 2 of them, and an apple slice in a bowl"),
    ];
    let t = task(&d).unwrap();
    assert_eq!(t.0, "Breakfast");
    assert_eq!(t.1[..6], p(&["0", "0", "1", "Plate", "1", "Bowl"]));
    assert_eq!(t.1[13], "DiningTable");
    // Put all: the objects named alone first, then where they go.
    let d = [
        c("hi. soap bottles"),
        c("gather every one of them on a single sink"),
    ];
    assert_eq!(
        task(&d),
        Some(("Put All X In One Y", p(&["SoapBottle", "on", "Sink"])))
    );
    let d = [c("collect all the credit cards onto one shelf please")];
    assert_eq!(
        task(&d),
        Some(("Put All X In One Y", p(&["CreditCard", "on", "Shelf"])))
    );
}

#[test]
fn other_names_for_the_task_and_its_objects() {
    let task = |d: &[Utterance]| detect(d).map(|t| (t.family, t.params));
    let p = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // A plant by its kind, thirst by another word, coffee by another name.
    assert_eq!(
        family_cue("ugh my poor fern is drying out"),
        Some("Water Plant")
    );
    assert_eq!(
        family_cue("Please hydrate the potted plant."),
        Some("Water Plant")
    );
    assert_eq!(
        family_cue("i could really use a caffeine fix"),
        Some("Coffee")
    );
    assert_eq!(family_cue("a cup of joe in a clean mug"), Some("Coffee"));
    assert_eq!(family_cue("hi. i need my morning brew"), Some("Coffee"));
    assert_eq!(family_cue("a cup of tea"), None);
    // Scrubbing every one is cleaning, not putting each in one place.
    let d = [
        c("all the frying pans are greasy"),
        c("scrub em in the sink please. every single one"),
    ];
    assert_eq!(task(&d), Some(("Clean All X", p(&["Pan"]))));
    // The object washed, not the fixture it is washed under.
    let d = [
        c("every bowl in this kitchen is filthy"),
        c("clean em all under the faucet pls"),
    ];
    assert_eq!(task(&d), Some(("Clean All X", p(&["Bowl"]))));
    // "every one of them" is all of them, each where it goes.
    let d = [
        c("i can never find the tv remotes"),
        c("put every one of them on the armchair"),
    ];
    assert_eq!(
        task(&d),
        Some(("Put All X On Y", p(&["RemoteControl", "on", "ArmChair"])))
    );
    // "to" says where when nothing else does.
    let d = [c("Move all the keys to the end table, please.")];
    assert_eq!(
        task(&d),
        Some(("Put All X On Y", p(&["KeyChain", "on", "SideTable"])))
    );
    // Plurals in -ches, -shes and -xes.
    let d = [
        c("i keep losing my watches"),
        c("could you put them all in one box for me?"),
    ];
    assert_eq!(
        task(&d),
        Some(("Put All X In One Y", p(&["Watch", "in", "Box"])))
    );
}

#[test]
fn counts_read_as_people_give_them() {
    let task = |d: &[Utterance]| detect(d).map(|t| (t.family, t.params));
    let p = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // Ordinary words are not near spellings of numbers; typos of numbers are.
    assert_eq!(count_word("fine"), None);
    assert_eq!(count_word("thre"), Some(3));
    let d = [
        c("make me a cooked potato slice please"),
        f("ok, then?"),
        c("put it on a plate when it's done. microwave is fine"),
    ];
    assert_eq!(
        task(&d),
        Some((
            "N Cooked Slices Of X In Y",
            p(&["1", "PotatoSliced", "on", "Plate"])
        ))
    );
    // "a lettuce sandwich" names the kind; the later count is the count.
    let d = [
        c("make a lettuce sandwich"),
        c("toast 2 slices of bread and add 2 slices of lettuce"),
        f("tomato?"),
        c("no tomato. put it all on a plate"),
    ];
    assert_eq!(task(&d), Some(("Sandwich", p(&["2", "0"]))));
    // "thee" is a misspelt "the", not three.
    assert_eq!(count_word("thee"), None);
    let d = [
        c("serve 2 slices of cooked potato on a clean plate. thanks"),
        c("cook it in thee microwave."),
    ];
    assert_eq!(
        task(&d),
        Some((
            "N Cooked Slices Of X In Y",
            p(&["2", "PotatoSliced", "on", "Plate"])
        ))
    );
}

#[test]
fn tasks_people_word_their_own_way() {
    let task = |d: &[Utterance]| detect(d).map(|t| (t.family, t.params));
    let p = |x: &[&str]| x.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    // A slice of toast is toast, before the bread is named.
    let d = [c("make a slice of toast."), c("slice the bread please")];
    assert_eq!(task(&d), Some(("Plate Of Toast", vec![])));
    // The place named before the things.
    let d = [c("Pick one cabinet and put all teh pepper in it.")];
    assert_eq!(
        task(&d),
        Some(("Put All X In One Y", p(&["PepperShaker", "in", "Cabinet"])))
    );
    // A doubled letter in a short name; a plural of a two-letter one.
    let d = [c("alright, find all books and place them on an armm chair")];
    assert_eq!(
        task(&d),
        Some(("Put All X On Y", p(&["Book", "on", "ArmChair"])))
    );
    let d = [c("collect all the cds adn put them on a desk.")];
    assert_eq!(task(&d), Some(("Put All X On Y", p(&["CD", "on", "Desk"]))));
    // Washing things named in the plural is washing all of them.
    let d = [
        c("We need to wash the cups."),
        c("put it in the basin pls."),
    ];
    assert_eq!(task(&d), Some(("Clean All X", p(&["Cup"]))));
    let d = [
        c("we need to washh the dishes"),
        c("Run it under the faucet."),
    ];
    assert_eq!(task(&d), Some(("Clean All X", p(&["Dishware"]))));
}

#[test]
fn a_follower_guess_the_commander_confirms_is_the_commanders() {
    let d = [
        c("hi. i'm so hungry"),
        f("a sandwich?"),
        c("yes please, on a plate"),
    ];
    assert_eq!(detect(&d).map(|t| t.family), Some("Sandwich"));
    // Not confirmed: the commander's own words count.
    let d = [
        c("hi. i'm so hungry"),
        f("a sandwich?"),
        c("no, toast on a plate"),
    ];
    assert_eq!(detect(&d).map(|t| t.family), Some("Plate Of Toast"));
    let w = with_confirmed_guesses(&[f("coffee?"), c("yep, in a clean mug")]);
    assert_eq!(w[1].text, "coffee? yep, in a clean mug");
    assert_eq!(w[0].text, "coffee?");
}

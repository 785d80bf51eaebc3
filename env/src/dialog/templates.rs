//! Phrase tables for everything but the task statement: openings, step
//! instructions, location hints, follower questions and replies, corrections,
//! fillers and closings.
//!
//! Slots: `{o}` an object noun, `{prep}` "on" / "in", `{loc}` a location
//! phrase ("in the drawer left of the sink"), `{np}` the same without its
//! preposition ("the drawer left of the sink"), `{w}` a wrongly chosen noun.
//! Templates are written in sentence case with final punctuation; the noise
//! stage lower-cases and trims them.

use crate::catalog::ObjectType as T;
use crate::subgoal::Verb;

/// The follower's first words.
pub const FOLLOWER_OPEN: &[&str] = &[
    "Hi.",
    "Hello!",
    "Hello, what should I do today?",
    "Hi, what's my task?",
    "What's my task?",
    "Hi, what can I do for you?",
    "Ready. What first?",
    "Hey.",
    "Good morning, what do you need?",
    "What shall I do?",
    "Hi there, what are we doing?",
    "Hello. Task?",
];

/// The commander's greeting.
pub const COMMANDER_GREET: &[&str] = &[
    "Hi!",
    "Hello.",
    "Hi there.",
    "Hey.",
    "Hello, thanks for helping.",
    "Good day.",
    "Hi, how are you?",
];

/// A follower asking for the task after a greeting.
pub const FOLLOWER_ASK_TASK: &[&str] = &[
    "What should I do?",
    "What's the task?",
    "What do you need?",
    "How can I help?",
    "What are we doing today?",
];

/// Step instructions by verb (generic forms).
pub fn instruction(verb: Verb, object: T) -> &'static [&'static str] {
    match (verb, object.task_class()) {
        (Verb::Pickup, _) => &[
            "Grab the {o}.",
            "Pick up the {o}.",
            "Get the {o}.",
            "Take the {o}.",
            "First get the {o}.",
            "Now grab the {o}.",
            "You'll need the {o}.",
            "Please pick up the {o}.",
            "Grab a {o}.",
        ],
        (Verb::Place, _) => &[
            "Put it {prep} the {o}.",
            "Place it {prep} the {o}.",
            "Now put that {prep} the {o}.",
            "Set it {prep} the {o}.",
            "Put it {prep} the {o} please.",
            "Then place it {prep} the {o}.",
        ],
        (Verb::Slice, _) => &[
            "Slice the {o}.",
            "Now slice the {o}.",
            "Cut the {o}.",
            "Cut the {o} into slices.",
            "Use the knife to slice the {o}.",
            "Slice the {o} please.",
        ],
        (Verb::ToggleOn, T::Faucet) => &[
            "Turn on the tap.",
            "Rinse it with water.",
            "Turn the water on.",
            "Run it under the faucet.",
            "Wash it in the sink.",
        ],
        (Verb::ToggleOn, T::Toaster) => &[
            "Toast it.",
            "Turn on the toaster.",
            "Put it in the toaster and turn it on.",
        ],
        (Verb::ToggleOn, T::Microwave) => &[
            "Turn on the microwave.",
            "Cook it in the microwave.",
            "Start the microwave.",
        ],
        (Verb::ToggleOn, T::StoveKnob) => &[
            "Turn on the stove.",
            "Turn the burner on.",
            "Switch on the stove.",
        ],
        (Verb::ToggleOn, T::CoffeeMachine) => &[
            "Turn on the coffee machine.",
            "Start the coffee maker.",
            "Switch the coffee machine on.",
        ],
        (Verb::ToggleOn, _) => &["Turn on the {o}.", "Switch the {o} on."],
        (Verb::ToggleOff, T::Faucet) => &["Turn the water off.", "Turn off the tap."],
        (Verb::ToggleOff, _) => &["Turn off the {o}.", "Switch off the {o}."],
        (Verb::Open, _) => &[
            "Open the {o}.",
            "Open the {o} door.",
            "You need to open the {o}.",
        ],
        (Verb::Close, _) => &["Close the {o}.", "Shut the {o}."],
        (Verb::Pour, T::HousePlant) => &[
            "Pour the water on the plant.",
            "Water the plant with it.",
            "Pour it into the plant.",
        ],
        (Verb::Pour, _) => &[
            "Pour it into the {o}.",
            "Empty it into the {o}.",
            "Pour it out in the {o}.",
        ],
        (Verb::Navigate, _) => &[
            "Go to the {o}.",
            "Head over to the {o}.",
            "Walk to the {o}.",
        ],
    }
}

/// Where an object is.
pub const HINT: &[&str] = &[
    "The {o} is {loc}.",
    "There's a {o} {loc}.",
    "You can find the {o} {loc}.",
    "{o} is {loc}.",
    "Check {np}.",
    "Try {np}.",
    "Look {loc}.",
    "I see a {o} {loc}.",
    "It's {loc}.",
    "The {o} should be {loc}.",
];

/// Follower asking where something is.
pub const WHERE: &[&str] = &[
    "Where is the {o}?",
    "Where can I find the {o}?",
    "Where's the {o}?",
    "I can't find the {o}.",
    "Do you know where the {o} is?",
    "Where is a {o}?",
];

/// Follower asking which of several.
pub const WHICH: &[&str] = &["Which {o}?", "Which one?", "Which {o} should I use?"];

/// Commander answering "which".
pub const WHICH_ANSWER: &[&str] = &["The one {loc}.", "Use the one {loc}.", "The {o} {loc}."];

/// Follower asking for the next step.
pub const NEXT: &[&str] = &[
    "What next?",
    "What's next?",
    "Next?",
    "What should I do next?",
    "Now what?",
    "Ok, what now?",
];

/// Follower acknowledging an instruction.
pub const ACK: &[&str] = &[
    "Ok.", "Okay.", "Got it.", "Sure.", "On it.", "Alright.", "Will do.", "Ok!",
];

/// Follower reporting a finished step.
pub const DONE: &[&str] = &[
    "Done.",
    "I did that.",
    "Finished.",
    "That's done.",
    "Ok, done.",
];

/// Commander praise.
pub const PRAISE: &[&str] = &[
    "Great job.",
    "Good.",
    "Nice!",
    "Perfect.",
    "Awesome.",
    "Great!",
    "Well done.",
    "Thanks.",
];

/// Follower fillers.
pub const FOLLOWER_FILLER: &[&str] = &[
    "One sec.",
    "Lol.",
    "Hmm.",
    "Give me a sec.",
    "Sorry, I'm slow.",
    "Almost there.",
];

/// Commander fillers.
pub const COMMANDER_FILLER: &[&str] = &[
    "Thanks.",
    "No rush.",
    "Take your time.",
    "Lol.",
    "You're doing great.",
];

/// Corrections: the other object of the same type.
pub const CORRECT_OTHER: &[&str] = &[
    "No, the other {o}.",
    "Not that one, the other {o}.",
    "Wrong {o}, try another one.",
    "Sorry, I meant the other {o}.",
];

/// Corrections: a confusable type was taken.
pub const CORRECT_WRONG: &[&str] = &[
    "That's a {w}, I need the {o}.",
    "No, that's a {w}. Get the {o}.",
    "Not the {w}, the {o}.",
];

/// Follower reacting to a correction.
pub const SORRY: &[&str] = &["Oops.", "Sorry!", "My bad.", "Ok, got it.", "Oh, ok."];

/// Follower's last check.
pub const FOLLOWER_CLOSE: &[&str] = &[
    "Done.",
    "All done?",
    "Anything else?",
    "Is that everything?",
    "Finished!",
    "What else?",
];

/// Commander closing.
pub const COMMANDER_CLOSE: &[&str] = &[
    "All done!",
    "Thanks, that's everything.",
    "That's it, thank you!",
    "Great job, we're done.",
    "Task complete. Thanks!",
    "Perfect, that was all.",
    "That's all, good work.",
];

/// Follower's goodbye.
pub const BYE: &[&str] = &["Bye!", "Cool.", "Thanks!", "Yay.", "Great, bye."];

/// The commander correcting its own slip of the tongue, said right after an
/// instruction that named the wrong type `{w}` ("Grab the cup. Sorry, I mean
/// the mug.").
pub const SELF_CORRECT: &[&str] = &[
    "Sorry, I mean the {o}.",
    "Oops, not the {w}, the {o}.",
    "Wait, no, the {o}.",
    "I mean the {o}, sorry.",
    "Sorry, {o}!",
    "No wait, I meant the {o}.",
];

/// Location hints the commander is unsure of.
pub const HEDGED_HINT: &[&str] = &[
    "I think the {o} is {loc}.",
    "It might be {loc}.",
    "Maybe {loc}? Not sure.",
    "Probably {loc}.",
    "Try {np}, I think it's there.",
    "Not sure, maybe {loc}.",
    "Should be {loc}, I think.",
];

/// The commander before an answer it has to look up.
pub const HOLD_ON: &[&str] = &[
    "One sec, let me look.",
    "Hold on, checking.",
    "Let me see.",
    "Hmm, give me a second.",
    "Looking...",
    "Wait, let me check.",
];

/// The follower asking for the details of a task named in a word.
pub const DETAILS_ASK: &[&str] = &[
    "What do you want in it?",
    "Ok, what exactly?",
    "Sure, what do you need?",
    "What should go where?",
    "Sounds good. Details?",
    "Which ones?",
];

/// Joins two instructions said in one message (the second one lower-cased).
pub const THEN: &[&str] = &[
    ", then ",
    " and then ",
    ". After that, ",
    ". Next, ",
    " and ",
];

/// Types easily mistaken for `t`, for "that's a cup, I need the mug".
pub fn confusable(t: T) -> &'static [T] {
    match t {
        T::Mug => &[T::Cup],
        T::Cup => &[T::Mug, T::Bowl],
        T::Plate => &[T::Bowl],
        T::Bowl => &[T::Plate, T::Cup],
        T::Knife => &[T::ButterKnife],
        T::ButterKnife => &[T::Knife],
        T::Pot => &[T::Pan, T::Kettle],
        T::Pan => &[T::Pot],
        T::Potato => &[T::Apple],
        T::Apple => &[T::Potato, T::Tomato],
        T::Tomato => &[T::Apple],
        T::SaltShaker => &[T::PepperShaker],
        T::PepperShaker => &[T::SaltShaker],
        T::Pen => &[T::Pencil],
        T::Pencil => &[T::Pen],
        _ => &[],
    }
}

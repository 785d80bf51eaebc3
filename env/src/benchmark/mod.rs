//! The TEACh benchmark on top of the simulator: game records and their replay
//! (`game`), the TATC commander's oracle calls (`oracle`), the expert's task
//! solver (`solve`), EDH/TfD instances (`edh`), TATC instances (`tatc`) and
//! deterministic dataset generation (`generate`). Instances are played by
//! [`crate::episode::Episode`].

pub mod edh;
pub mod game;
pub mod generate;
pub mod oracle;
pub mod solve;
pub mod tatc;

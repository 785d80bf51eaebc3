//! The TEACh benchmark on top of the simulator: game records and their replay
//! (`game`) and the TATC commander's oracle calls (`oracle`). EDH/TfD/TATC
//! instances and dataset generation build on these.

pub mod edh;
pub mod game;
pub mod generate;
pub mod oracle;
pub mod solve;

//! The TEACh benchmark on top of the simulator: game records and their replay
//! (`game`). EDH/TfD/TATC instances, the commander calls and dataset generation
//! build on these records.

pub mod edh;
pub mod game;

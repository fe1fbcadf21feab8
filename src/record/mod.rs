//! Records of runs: files written whole or not at all.

mod files;

pub use files::write_atomic;

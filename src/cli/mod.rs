//! The command-line interface: argument definitions, scene assembly, output writing.

pub mod args;
pub mod bench;
pub mod render;

pub use args::{Cli, Command};

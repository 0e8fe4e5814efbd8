//! One module per subcommand.

pub mod baseline;
pub mod run_loop;

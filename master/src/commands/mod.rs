//! One module per subcommand.

pub mod baseline;
pub mod batch;
pub mod identify;
pub mod reproduce;
pub mod run_loop;
pub mod simulate;
pub mod train;

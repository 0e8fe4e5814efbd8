//! One module per subcommand.

pub mod baseline;
pub mod identify;
pub mod io_csv;
pub mod reproduce;
pub mod run_loop;
pub mod train;

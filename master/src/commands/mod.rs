//! One module per subcommand.

pub mod baseline;

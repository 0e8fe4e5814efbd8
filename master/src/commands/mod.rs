//! One module per subcommand, and the argument groups and progress bars they share.

pub mod bars;
pub mod baseline;
pub mod batch;
pub mod evaluate;
pub mod export;
pub mod identify;
pub mod options;
pub mod reproduce;
pub mod run_loop;
pub mod simulate;
pub mod study;
pub mod train;
pub mod train_compliance;
pub mod train_regularization;
pub mod train_selection;

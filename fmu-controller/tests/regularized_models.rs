//! Model files of the regularized PGNN-II (Bolderman et al. 2022) and of the orthogonal-projection
//! PGNN-II (Kon et al. 2022), with their regularization record, run in the controller FMU exactly
//! as the Rust inference runs them, bit for bit.

mod common;

use common::{assert_runs_bit_for_bit, trained_with};
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_training::{Lambda, Regularization};

#[test]
fn regularized_and_orthogonal_models_run_in_the_fmu_bit_for_bit() {
    for regularization in [
        Regularization::Physics {
            lambda: Lambda::Fixed(1e-3),
        },
        Regularization::Orthogonal { beta: 1.0 },
    ] {
        let model = trained_with(Kind::Pgnn2, Activation::Tanh, regularization);
        let FeedforwardModel::Pgnn2(learned) = &model else {
            panic!("a PGNN-II model")
        };
        assert!(
            learned.training.regularization.is_some(),
            "{regularization:?}: recorded"
        );
        assert!(model.to_json().contains(regularization.name()));
        assert_runs_bit_for_bit(model);
    }
}

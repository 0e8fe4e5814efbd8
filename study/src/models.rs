//! The models of the study and their names: `none`, `mass`, `friction`, `ideal`, and
//! `<kind>-n<neurons>-<activation>` for the twelve network configurations.

use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_training::certify::CERTIFY_MAX_LIPSCHITZ;
use pgnn_training::regularization::{DEFAULT_BETA, Lambda, Regularization};

/// A model of the study with its name.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedModel {
    /// `none`, `mass`, ..., `pgnn2-n4-tanh`.
    pub name: String,
    /// The model file's content.
    pub model: FeedforwardModel,
}

/// How a configuration is trained: the paper's trainlm on the MSE, or one of the same
/// group's later methods (Bolderman et al. 2022, Kon et al. 2022), PGNN-II only.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// The paper's: trainlm on the MSE.
    #[default]
    Plain,
    /// Regularized PGNN (Bolderman et al. 2022): physics weights towards the least-squares
    /// ones, lambda by the L-curve; names `pgnn2r-...`.
    Regularized,
    /// Orthogonal-projection PGNN (Kon et al. 2022): the network's output in the span of
    /// the physics regressor penalized; names `pgnn2o-...`.
    Orthogonal,
    /// The paper's training with the stability certificate imposed (after Bolderman et al. 2023, `pgnn train
    /// --certify`): after every step the weights are projected onto a Lipschitz bound in
    /// u(t-1) of at most 0.99; names `pgnn1c-...`, `pgnn2c-...`.
    Certified,
    /// Trained off the training motion (docs/extrapolation.md): on the envelope
    /// identification, with physics compliance on the envelope's grid, selected by
    /// closed-loop tracking over the envelope's motions; names `pgnn1x-...`, `pgnn2x-...`.
    Extrapolation,
}

impl Method {
    /// The training's regularization: none; the physics regularization with lambda at the
    /// L-curve's corner; the orthogonal projection with the default beta.
    pub fn regularization(self) -> Regularization {
        match self {
            Method::Plain | Method::Certified | Method::Extrapolation => Regularization::None,
            Method::Regularized => Regularization::Physics {
                lambda: Lambda::Auto,
            },
            Method::Orthogonal => Regularization::Orthogonal { beta: DEFAULT_BETA },
        }
    }

    /// The suffix of the kind in a configuration's name.
    pub fn suffix(self) -> &'static str {
        match self {
            Method::Plain => "",
            Method::Regularized => "r",
            Method::Orthogonal => "o",
            Method::Certified => "c",
            Method::Extrapolation => "x",
        }
    }

    /// The bound the training imposes on the Lipschitz constant in u(t-1), if any.
    pub fn certify(self) -> Option<f64> {
        (self == Method::Certified).then_some(CERTIFY_MAX_LIPSCHITZ)
    }
}

/// One network configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NetworkConfig {
    /// Kind.
    pub kind: Kind,
    /// Hidden neurons.
    pub hidden: usize,
    /// Activation.
    pub activation: Activation,
    /// Training method.
    pub method: Method,
}

impl NetworkConfig {
    /// `pgnn2-n2-tanh`, `pgnn2r-n2-tanh` etc.
    pub fn name(&self) -> String {
        format!(
            "{}{}-n{}-{}",
            self.kind.name(),
            self.method.suffix(),
            self.hidden,
            self.activation.name()
        )
    }
}

/// Every `method` for every one of `kinds` (in that order), each for n = 2, 4 and ReLU,
/// tanh: the study's grids.
fn grid(methods: &[Method], kinds: &[Kind]) -> Vec<NetworkConfig> {
    let mut v = Vec::new();
    for &method in methods {
        for &kind in kinds {
            for hidden in [2, 4] {
                for activation in [Activation::Relu, Activation::Tanh] {
                    v.push(NetworkConfig {
                        kind,
                        hidden,
                        activation,
                        method,
                    });
                }
            }
        }
    }
    v
}

/// The paper's twelve: NNARX, PGNN-I, PGNN-II for n = 2, 4 and ReLU, tanh.
pub fn paper_configs() -> Vec<NetworkConfig> {
    grid(&[Method::Plain], &Kind::ALL)
}

/// The extended study's further eight: regularized and orthogonal-projection
/// PGNN-II for n = 2, 4 and ReLU, tanh.
pub fn extended_configs() -> Vec<NetworkConfig> {
    grid(&[Method::Regularized, Method::Orthogonal], &[Kind::Pgnn2])
}

/// The certified study's further eight (`--certify`): PGNN-I and PGNN-II trained with
/// the stability certificate imposed, for n = 2, 4 and ReLU, tanh.
pub fn certified_configs() -> Vec<NetworkConfig> {
    grid(&[Method::Certified], &[Kind::Pgnn1, Kind::Pgnn2])
}

/// The extrapolation study's further eight (`--extrapolation`): PGNN-I and PGNN-II trained
/// for the motions off the training motion, for n = 2, 4 and ReLU, tanh.
pub fn extrapolation_configs() -> Vec<NetworkConfig> {
    grid(&[Method::Extrapolation], &[Kind::Pgnn1, Kind::Pgnn2])
}

/// The baselines fitted on the envelope identification, after [`BASELINES`] when the
/// study has x rows.
pub const BASELINES_X: [&str; 2] = ["mass-x", "friction-x"];

/// The baselines, in table order.
pub const BASELINES: [&str; 4] = ["none", "mass", "friction", "ideal"];

/// Every model name of the study in table order: the baselines, then `configs`.
pub fn table_order(configs: &[NetworkConfig]) -> Vec<String> {
    let x = configs.iter().any(|c| c.method == Method::Extrapolation);
    BASELINES
        .iter()
        .chain(BASELINES_X.iter().filter(|_| x))
        .map(|s| s.to_string())
        .chain(configs.iter().map(NetworkConfig::name))
        .collect()
}

/// Display name of a model for tables.
pub fn label(name: &str) -> String {
    match name {
        "none" => "no feedforward".into(),
        "mass" => "mass-acceleration".into(),
        "friction" => "friction compensator".into(),
        "ideal" => "ideal (true friction, beyond the paper)".into(),
        "mass-x" => "mass-acceleration (envelope data)".into(),
        "friction-x" => "friction compensator (envelope data)".into(),
        other => {
            let mut parts = other.split('-');
            let kind = match parts.next() {
                Some("nnarx") => "NNARX",
                Some("pgnn1") => "PGNN-I",
                Some("pgnn2") => "PGNN-II",
                Some("pgnn2r") => "regularized PGNN-II",
                Some("pgnn2o") => "orthogonal PGNN-II",
                Some("pgnn1c") => "certified PGNN-I",
                Some("pgnn2c") => "certified PGNN-II",
                Some("pgnn1x") => "envelope PGNN-I",
                Some("pgnn2x") => "envelope PGNN-II",
                _ => return other.into(),
            };
            let rest: Vec<&str> = parts.collect();
            format!("{kind} {}", rest.join(" "))
        }
    }
}

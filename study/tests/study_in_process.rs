//! A whole study run in process on a small configuration: what it writes, what it
//! reports, and that its baselines are the ones identified elsewhere from the same data.

use std::sync::Mutex;

use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::evaluation::tracking_mae;
use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::trajectory::Preset;
use pgnn_study::models::{Method, NetworkConfig, paper_configs};
use pgnn_study::{Progress, Simulation, Stage, StudyConfig, run};

/// Records every progress call as text.
#[derive(Default)]
struct Recorder(Mutex<Vec<String>>);

impl Progress for Recorder {
    fn start(&self, stage: Stage<'_>, total: u64) {
        self.0
            .lock()
            .unwrap()
            .push(format!("start {stage:?} {total}"));
    }
    fn advance(&self, stage: Stage<'_>) {
        self.0.lock().unwrap().push(format!("advance {stage:?}"));
    }
    fn finish(&self, stage: Stage<'_>) {
        self.0.lock().unwrap().push(format!("finish {stage:?}"));
    }
}

#[test]
fn the_papers_settings_are_the_defaults() {
    let c = StudyConfig::paper(
        "out".as_ref(),
        Simulation::InProcess(PlantParams::default()),
    );
    assert_eq!(c.experiment, ExperimentConfig::paper(0));
    assert_eq!((c.restarts, c.train_seed, c.quick), (50, 1, false));
    assert_eq!(c.configs, paper_configs());
    assert_eq!(c.configs.len(), 12);
    assert_eq!(c.ideal, Some(PlantParams::default()));
    match Simulation::clm_fmus("target/fmu".as_ref()) {
        Simulation::CoSimulation {
            plant, controller, ..
        } => {
            assert!(plant.ends_with("target/fmu/ClmPlant.fmu"));
            assert!(controller.ends_with("target/fmu/PgnnController.fmu"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn one_configuration_in_process_writes_everything_and_reports_progress() {
    let dir = tempfile::tempdir().unwrap();
    let config = StudyConfig {
        configs: vec![NetworkConfig {
            kind: Kind::Pgnn2,
            hidden: 2,
            activation: Activation::Tanh,
            method: Method::Plain,
        }],
        restarts: 1,
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    };
    let progress = Recorder::default();
    let outcome = run(&config, &progress).unwrap();

    let names = ["none", "mass", "friction", "ideal", "pgnn2-n2-tanh"];
    assert_eq!(outcome.order, names);
    assert_eq!(
        outcome.results.mae_um.keys().collect::<Vec<_>>(),
        ["friction", "ideal", "mass", "none", "pgnn2-n2-tanh"]
    );
    assert!(!outcome.results.mse_n2.contains_key("ideal"));
    // The identified baselines are the controller FMU's default ones (same seed, same
    // data), and their tracking is that of the in-process evaluation.
    let defaults = pgnn_models::default_baselines();
    let friction = defaults
        .iter()
        .find(|m| m.kind() == pgnn_models::FeedforwardKind::Friction)
        .unwrap();
    let written = std::fs::read_to_string(dir.path().join("models/friction.json")).unwrap();
    assert_eq!(written.trim_end(), friction.to_json().trim_end());
    let FeedforwardModel::Friction(f) = friction else {
        unreachable!()
    };
    for preset in Preset::ALL {
        let mae = tracking_mae(&PlantParams::default(), *f, preset, TS).unwrap() * 1e6;
        assert_eq!(
            outcome.results.mae_um["friction"].get(preset.name()),
            mae,
            "{preset:?}"
        );
    }
    // The paper's claims need all three kinds; with one configuration there are none.
    assert!(outcome.claims.is_empty());
    assert_eq!(outcome.training.len(), 1);
    assert_eq!(outcome.training[0].restarts, 1);
    let parts: Vec<&str> = outcome.timings.iter().map(|(p, _)| p.as_str()).collect();
    assert_eq!(
        parts,
        [
            "identification experiment",
            "training and closed-loop selection (1 configurations)",
            "evaluation (closed-loop runs)",
            "figures",
            "total"
        ]
    );

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["mae_um"]["friction"]["fast"].as_f64(),
        Some(outcome.results.mae_um["friction"].fast)
    );
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains("- Identification: 4 nominal back-and-forth cycles, feedback only, 80 N dither held 0.01 s, seed 0."),
        "{report}"
    );
    assert!(report.contains("| pgnn2-n2-tanh | 1 |"), "{report}");
    // The timings name the machine and the kernels' instruction set they were taken on.
    let isa = pgnn_training::isa::current().name();
    assert!(
        report.contains(&format!(
            "threads of {}, {isa} (J'J tile",
            pgnn_training::isa::cpu()
        )),
        "{report}"
    );
    let data = pgnn_plant_loop::io_csv::read(&dir.path().join("identification.csv")).unwrap();
    assert_eq!(
        data.u.len() as u64,
        ExperimentConfig::paper(0).samples().unwrap()
    );
    for name in names {
        assert!(
            dir.path().join(format!("models/{name}.json")).exists(),
            "{name}"
        );
    }
    assert!(!dir.path().join("fmus").exists(), "in process: no FMUs");

    let events = progress.0.into_inner().unwrap();
    let expected_start = [
        "start Training 1",
        "start Configuration(\"pgnn2-n2-tanh\") 1",
        "advance Configuration(\"pgnn2-n2-tanh\")",
        "finish Configuration(\"pgnn2-n2-tanh\")",
        "advance Training",
        "finish Training",
        "start Evaluation 15",
    ];
    assert_eq!(&events[..7], expected_start);
    assert_eq!(events[7..22], ["advance Evaluation"; 15]);
    assert_eq!(events[22..], ["finish Evaluation"]);
}

#[test]
fn closed_loop_selection_keeps_the_restart_that_tracks_best_on_the_identification_reference() {
    let dir = tempfile::tempdir().unwrap();
    let config = StudyConfig {
        configs: vec![NetworkConfig {
            kind: Kind::Pgnn1,
            hidden: 2,
            activation: Activation::Tanh,
            method: Method::Plain,
        }],
        restarts: 4,
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    };
    let outcome = run(&config, &pgnn_study::Silent).unwrap();
    let r = &outcome.results;
    let sel = &r.selection["pgnn1-n2-tanh"];
    let cl = sel.by_closed_loop.expect("a candidate passes the guard");
    // The selection's run is the tables' nominal run, bit for bit.
    assert_eq!(
        cl.nominal_selection_mae_um,
        Some(r.mae_um["pgnn1-n2-tanh"].nominal)
    );
    assert_eq!(cl.mae_um, r.mae_um["pgnn1-n2-tanh"]);
    // The validation rule's choice is one of the candidates the closed-loop rule ranked,
    // so it cannot track the identification reference better.
    let v = sel.by_validation;
    assert!(v.mae_um.nominal >= cl.mae_um.nominal, "{v:?} {cl:?}");
    assert_eq!(v.nominal_selection_mae_um, Some(v.mae_um.nominal));
    // The model file is the closed-loop choice's restart.
    let file = std::fs::read_to_string(dir.path().join("models/pgnn1-n2-tanh.json")).unwrap();
    assert!(
        file.contains(&format!("\"restart\": {}", cl.restart)),
        "{file}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("results.json")).unwrap())
            .unwrap();
    assert_eq!(
        json["selection"]["pgnn1-n2-tanh"]["rule"].as_str(),
        Some("closed_loop")
    );
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(report.contains("## Selection rules"), "{report}");
    assert!(report.contains("closed-loop MAE (in force)"), "{report}");
}

#[test]
fn seeds_repeat_the_study_per_pair_and_the_first_pair_is_the_single_study() {
    use pgnn_study::seeds::{SeedPair, run_seeds};
    let dir = tempfile::tempdir().unwrap();
    let config = StudyConfig {
        configs: vec![NetworkConfig {
            kind: Kind::Pgnn2,
            hidden: 2,
            activation: Activation::Relu,
            method: Method::Plain,
        }],
        restarts: 1,
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    };
    let pairs = SeedPair::sequence(
        SeedPair {
            identification: 0,
            training: 1,
        },
        2,
    );
    let (summary, outcomes) = run_seeds(&config, &pairs, &pgnn_study::Silent).unwrap();
    assert_eq!(outcomes.len(), 2);
    // Another dither seed is another identification experiment: other baselines.
    assert_ne!(
        outcomes[0].results.mse_n2["friction"],
        outcomes[1].results.mse_n2["friction"]
    );
    let single = StudyConfig {
        out: dir.path().join("single"),
        ..config.clone()
    };
    let alone = run(&single, &pgnn_study::Silent).unwrap();
    assert_eq!(alone.results, outcomes[0].results);
    for folder in ["seeds-0-1", "seeds-1-2"] {
        assert!(
            dir.path().join(folder).join("results.json").exists(),
            "{folder}"
        );
    }
    let md = std::fs::read_to_string(dir.path().join("seeds.md")).unwrap();
    assert!(
        md.contains("2 pairs of (identification dither seed, training seed): (0, 1), (1, 2)."),
        "{md}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("seeds.json")).unwrap())
            .unwrap();
    let spread = &json["mae_um"]["friction"]["nominal"];
    let values = [
        outcomes[0].results.mae_um["friction"].nominal,
        outcomes[1].results.mae_um["friction"].nominal,
    ];
    assert_eq!(spread["min"].as_f64(), Some(values[0].min(values[1])));
    assert_eq!(spread["max"].as_f64(), Some(values[0].max(values[1])));
    // One configuration: no claims to count.
    assert!(summary.claims.is_empty());
}

#[test]
fn certified_configurations_train_with_the_certificate_imposed_beside_the_plain_one() {
    let dir = tempfile::tempdir().unwrap();
    let base = StudyConfig {
        configs: vec![NetworkConfig {
            kind: Kind::Pgnn2,
            hidden: 2,
            activation: Activation::Tanh,
            method: Method::Plain,
        }],
        restarts: 2,
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    };
    let config = base.clone().certified();
    let names: Vec<String> = config.configs.iter().map(NetworkConfig::name).collect();
    assert_eq!(names[0], "pgnn2-n2-tanh");
    assert_eq!(
        names[1..],
        [
            "pgnn1c-n2-relu",
            "pgnn1c-n2-tanh",
            "pgnn1c-n4-relu",
            "pgnn1c-n4-tanh",
            "pgnn2c-n2-relu",
            "pgnn2c-n2-tanh",
            "pgnn2c-n4-relu",
            "pgnn2c-n4-tanh"
        ]
    );
    assert_eq!(
        config.clone().certified(),
        config,
        "adding them twice adds nothing"
    );
    let config = StudyConfig {
        configs: vec![
            base.configs[0],
            NetworkConfig {
                method: Method::Certified,
                ..base.configs[0]
            },
        ],
        ..base
    };
    let outcome = run(&config, &pgnn_study::Silent).unwrap();
    let certified = FeedforwardModel::read(&dir.path().join("models/pgnn2c-n2-tanh.json")).unwrap();
    let c = certified.certificate();
    assert!(c.certified && c.lipschitz_u_prev <= 0.99 + 1e-12, "{c:?}");
    // Both were trained from the same initial weights; the projection changed the result.
    let plain = FeedforwardModel::read(&dir.path().join("models/pgnn2-n2-tanh.json")).unwrap();
    assert_ne!(plain, certified);
    let r = &outcome.results;
    assert!(r.mae_um["pgnn2c-n2-tanh"].nominal < r.mae_um["friction"].nominal);
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains(&format!(
            "| certified PGNN-II n2 tanh | {:.4} | yes |",
            c.lipschitz_u_prev
        )),
        "{report}"
    );
}

#[test]
fn x_rows_are_identified_over_the_envelope_and_trained_with_its_compliance() {
    use pgnn_study::extrapolation::Extrapolation;
    let dir = tempfile::tempdir().unwrap();
    let pgnn2 = NetworkConfig {
        kind: Kind::Pgnn2,
        hidden: 2,
        activation: Activation::Relu,
        method: Method::Plain,
    };
    let x = Extrapolation {
        levels: 2,
        rounds: 1,
        gamma: pgnn_study::extrapolation::Gamma::Fixed(0.1),
        ..Extrapolation::paper()
    };
    let config = StudyConfig {
        configs: vec![pgnn2],
        restarts: 1,
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    }
    .with_extrapolation(x);
    assert_eq!(config.configs.len(), 9);
    // One network of each kind the claims read, to keep the test short.
    let of = |kind: Kind, method: Method| NetworkConfig {
        kind,
        method,
        ..pgnn2
    };
    let config = StudyConfig {
        configs: vec![
            of(Kind::Nnarx, Method::Plain),
            pgnn2,
            of(Kind::Pgnn1, Method::Extrapolation),
            of(Kind::Pgnn2, Method::Extrapolation),
        ],
        ..config
    };
    let outcome = run(&config, &pgnn_study::Silent).unwrap();
    assert_eq!(
        outcome.order,
        [
            "none",
            "mass",
            "friction",
            "ideal",
            "mass-x",
            "friction-x",
            "nnarx-n2-relu",
            "pgnn2-n2-relu",
            "pgnn1x-n2-relu",
            "pgnn2x-n2-relu"
        ]
    );
    // The envelope data: one round of its two motions, written beside the paper's.
    let expected = x.experiment(&config.experiment);
    let data =
        pgnn_physics::identification::run_experiment(&PlantParams::default(), &expected).unwrap();
    let written = pgnn_plant_loop::io_csv::read(&dir.path().join("identification-x.csv")).unwrap();
    assert_eq!(written.u, data.u);
    // Its baselines are fitted on it, not on the paper's data.
    let split = pgnn_physics::identification::Split::paper(data.usable());
    let friction_x = pgnn_physics::identification::fit_friction(&data, split.train.clone());
    let file = FeedforwardModel::read(&dir.path().join("models/friction-x.json")).unwrap();
    assert_eq!(file, FeedforwardModel::Friction(friction_x));
    // The x model records its compliance and was trained on the envelope data.
    let m = FeedforwardModel::read(&dir.path().join("models/pgnn2x-n2-relu.json")).unwrap();
    let FeedforwardModel::Pgnn2(learned) = m else {
        panic!("a PGNN-II")
    };
    let c = learned.training.compliance.expect("recorded");
    assert_eq!((c.gamma_envelope, c.envelope_velocity), (0.1, 0.25));
    assert_eq!(
        learned.training.data_hash,
        pgnn_training::train::data_hash(&data)
    );
    // Its claims are read beside the paper's, and the report shows them.
    assert_eq!(outcome.claims_extrapolation.len(), 4);
    let report = std::fs::read_to_string(dir.path().join("report.md")).unwrap();
    assert!(
        report.contains("### Off the training motion: the x rows"),
        "{report}"
    );
    assert!(
        report.contains("1 rounds of the envelope motions (0.25 m/s 20 m/s^2; 0.125 m/s 10 m/s^2)")
    );
    let r = &outcome.results;
    assert!(r.mae_um["pgnn2x-n2-relu"].fast.is_finite());
    // The figure of the three references at the scale of the claims' models.
    if outcome.warnings.is_empty() {
        assert!(
            outcome
                .figures
                .iter()
                .any(|(f, _)| f == "tracking_errors.png"),
            "{:?}",
            outcome.figures
        );
        assert!(dir.path().join("tracking_errors.png").exists());
    }
    assert_eq!(
        r.mse_n2["friction-x"],
        data.mse(&friction_x, split.test.clone())
    );
}

#[test]
fn the_closed_loop_gamma_rule_keeps_the_value_whose_selected_restart_scores_best() {
    use pgnn_study::extrapolation::{Extrapolation, GAMMAS, Gamma};
    let dir = tempfile::tempdir().unwrap();
    let x = Extrapolation {
        levels: 2,
        rounds: 1,
        gamma: Gamma::ClosedLoop,
        ..Extrapolation::paper()
    };
    let pgnn2x = NetworkConfig {
        kind: Kind::Pgnn2,
        hidden: 2,
        activation: Activation::Tanh,
        method: Method::Extrapolation,
    };
    let config = StudyConfig {
        configs: vec![pgnn2x],
        restarts: 2,
        extrapolation: Some(x),
        ..StudyConfig::paper(dir.path(), Simulation::InProcess(PlantParams::default()))
    };
    let outcome = run(&config, &pgnn_study::Silent).unwrap();
    let choice = &outcome.results.gamma["pgnn2x-n2-tanh"];
    assert_eq!(choice.gammas, GAMMAS);
    // A gamma none of whose restarts passed the guard has no score and cannot be chosen.
    let best = choice
        .scores_um
        .iter()
        .flatten()
        .copied()
        .fold(f64::INFINITY, f64::min);
    assert!(best.is_finite(), "{choice:?}");
    let k = choice
        .scores_um
        .iter()
        .position(|&s| s == Some(best))
        .unwrap();
    assert_eq!(choice.chosen, GAMMAS[k], "{choice:?}");
    // The model in the tables is the chosen gamma's, and its file says so.
    let sel = &outcome.results.selection["pgnn2x-n2-tanh"];
    assert_eq!(
        sel.by_closed_loop.unwrap().nominal_selection_mae_um,
        Some(best)
    );
    let m = FeedforwardModel::read(&dir.path().join("models/pgnn2x-n2-tanh.json")).unwrap();
    let FeedforwardModel::Pgnn2(learned) = m else {
        panic!("a PGNN-II")
    };
    assert_eq!(
        learned.training.compliance.unwrap().gamma_envelope,
        choice.chosen
    );
    let json = std::fs::read_to_string(dir.path().join("results.json")).unwrap();
    assert!(json.contains("\"gamma\""), "{json}");
}

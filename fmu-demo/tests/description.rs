//! The generated modelDescription of FirstOrder is valid, round-trips, and its GUID is the
//! hash of the rest.

use fmu_demo::FirstOrder;
use model_description::{Causality, ModelDescription};

#[test]
fn generated_description_validates() {
    let md = fmu_export::model_description::<FirstOrder>();
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn generated_description_round_trips() {
    let xml = fmu_export::model_description_xml::<FirstOrder>();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    let parsed = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(parsed, fmu_export::model_description::<FirstOrder>());
    assert_eq!(parsed.to_xml().unwrap(), xml);
}

#[test]
fn generated_description_has_the_table_contents() {
    let md = fmu_export::model_description::<FirstOrder>();
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "FirstOrder");
    assert!(
        cs.can_get_and_set_fmu_state
            && cs.can_serialize_fmu_state
            && cs.can_handle_variable_communication_step_size
    );
    assert!(!cs.provides_directional_derivative && !cs.can_interpolate_inputs);
    let names: Vec<&str> = md.variables().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, ["k", "T", "x0", "u", "x", "resourcesDir", "b"]);
    assert_eq!(md.variable("u").unwrap().causality, Causality::Input);
    assert_eq!(md.model_structure.outputs.indices(), vec![5]);
    assert_eq!(
        md.model_structure.outputs.unknowns[0].dependencies,
        Some(vec![])
    );
    assert_eq!(md.model_structure.initial_unknowns.indices(), vec![5]);
    let cats: Vec<&str> = md
        .log_categories
        .categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    assert!(
        cats.contains(&"logEvents") && cats.contains(&"logStatusError") && cats.contains(&"logAll")
    );
    assert_eq!(
        md.unit_definitions
            .get("s")
            .unwrap()
            .base_unit
            .as_ref()
            .unwrap()
            .s,
        Some(1)
    );
}

#[test]
fn guid_is_deterministic_and_uuid_shaped() {
    let md = fmu_export::model_description::<FirstOrder>();
    assert_eq!(md.guid, fmu_export::guid::<FirstOrder>());
    assert_eq!(
        fmu_export::guid::<FirstOrder>(),
        fmu_export::guid::<FirstOrder>()
    );
    let g = md.guid.trim_start_matches('{').trim_end_matches('}');
    let groups: Vec<usize> = g.split('-').map(str::len).collect();
    assert_eq!(groups, [8, 4, 4, 4, 12]);
    assert!(g.chars().all(|c| c == '-' || c.is_ascii_hexdigit()));
}

/// `generationDateAndTime` is the sources' date (`SOURCE_DATE_EPOCH`, else the last
/// commit's), converted here by `date`, not the build's clock.
#[test]
fn generation_date_is_the_sources_date_and_outside_the_guid() {
    let run = |cmd: &str, args: &[&str]| -> Option<String> {
        let out = std::process::Command::new(cmd).args(args).output().ok()?;
        out.status
            .success()
            .then(|| String::from_utf8_lossy(&out.stdout).trim().to_owned())
    };
    let epoch = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .or_else(|| run("git", &["log", "-1", "--format=%ct"]));
    let md = fmu_export::model_description::<FirstOrder>();
    assert_eq!(
        md.generation_date_and_time.as_deref(),
        Some(fmu_export::GENERATION_DATE)
    );
    match epoch {
        Some(epoch) => {
            let expected = run(
                "date",
                &["-u", "-d", &format!("@{epoch}"), "+%Y-%m-%dT%H:%M:%SZ"],
            )
            .expect("GNU date");
            assert_eq!(fmu_export::GENERATION_DATE, expected);
        }
        None => assert_eq!(fmu_export::GENERATION_DATE, "2021-01-01T00:00:00Z"),
    }
    assert_eq!(md.guid, fmu_export::guid::<FirstOrder>());
}

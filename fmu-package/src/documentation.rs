//! The documentation page an FMU ships (`documentation/index.html`), generated from its
//! model description so it always lists the variables the FMU has.

use model_description::{ModelDescription, VariableType};

/// A short HTML page: the model's name and description, `note` (one paragraph, e.g. how
/// to step the FMU), and a table of the variables with causality, type (an Enumeration
/// with its items), unit, start value and description.
pub fn documentation(md: &ModelDescription, note: &str) -> String {
    let mut rows = String::new();
    for v in &md.model_variables.variables {
        let (ty, unit, start) = match &v.kind {
            VariableType::Real(r) => (
                "Real".to_owned(),
                r.unit.clone().unwrap_or_default(),
                r.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::Integer(i) => (
                "Integer".to_owned(),
                String::new(),
                i.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::Boolean(b) => (
                "Boolean".to_owned(),
                String::new(),
                b.start.map(|s| s.to_string()).unwrap_or_default(),
            ),
            VariableType::String(s) => (
                "String".to_owned(),
                String::new(),
                s.start.clone().unwrap_or_default(),
            ),
            VariableType::Enumeration(e) => {
                let items = md
                    .type_definitions
                    .get(&e.declared_type)
                    .and_then(|t| t.enumeration.as_ref())
                    .map(|t| t.items.as_slice())
                    .unwrap_or_default();
                let name_of = |value: i32| items.iter().find(|i| i.value == value);
                let listed: Vec<String> = items
                    .iter()
                    .map(|i| format!("{} = {}", i.value, i.name))
                    .collect();
                let start = e.start.map(|s| match name_of(s) {
                    Some(i) => format!("{} ({s})", i.name),
                    None => s.to_string(),
                });
                (
                    format!("Enumeration {} ({})", e.declared_type, listed.join(", ")),
                    String::new(),
                    start.unwrap_or_default(),
                )
            }
        };
        rows += &format!(
            "<tr><td>{}</td><td>{:?}</td><td>{}</td><td>{unit}</td><td>{}</td><td>{}</td></tr>\n",
            html(&v.name),
            v.causality,
            html(&ty),
            html(&start),
            html(v.description.as_deref().unwrap_or(""))
        );
    }
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{name}</title></head><body>\n<h1>{name}</h1>\n<p>{desc}</p>\n\
         <p>{note}</p>\n\
         <table border=\"1\"><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n{rows}</table>\n</body></html>\n",
        name = html(&md.model_name),
        desc = html(md.description.as_deref().unwrap_or("")),
        note = html(note),
    )
}

/// Escapes text for HTML element content.
fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

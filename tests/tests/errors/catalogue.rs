//! The catalogue of bad inputs in `tests/bad_inputs/`: every scenario file there is refused,
//! none panics, and each message — which names the file, line, column and field — is kept as a
//! snapshot (`tests/tests/snapshots/bad_inputs__*.snap`), so a change of wording is a
//! reviewed change.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use mopl_scenarios::{Registry, load_str};

/// Where the catalogue lies, relative to this package (the directory tests run in), so that
/// messages naming its files are the same on every machine.
const CATALOGUE: &str = "bad_inputs";

/// What loading and building one file gave.
enum Outcome {
    Refused(String),
    Accepted,
    Panicked,
}

fn run(text: &str, origin: &str, registry: &Registry) -> Outcome {
    let r = catch_unwind(AssertUnwindSafe(|| {
        load_str(text, origin, Some(Path::new(CATALOGUE)))
            .and_then(|s| s.build(registry))
            .map(|_| ())
    }));
    match r {
        Ok(Err(e)) => Outcome::Refused(e.to_string()),
        Ok(Ok(())) => Outcome::Accepted,
        Err(_) => Outcome::Panicked,
    }
}

/// `origin:LINE:COLUMN: PATH: …` with numbers from 1 and a non-empty field path.
fn names_file_line_column_and_field(message: &str, origin: &str) -> bool {
    let Some(rest) = message.strip_prefix(&format!("{origin}:")) else {
        return false;
    };
    let mut parts = rest.splitn(4, ':');
    let number = |p: Option<&str>| {
        p.and_then(|s| s.parse::<usize>().ok())
            .is_some_and(|n| n >= 1)
    };
    number(parts.next())
        && number(parts.next())
        && parts
            .next()
            .is_some_and(|path| !path.trim().is_empty() && path.starts_with(' '))
        && parts.next().is_some_and(|what| !what.trim().is_empty())
}

#[test]
fn every_bad_input_is_refused_with_its_message_and_none_panics() {
    let mut files: Vec<_> = std::fs::read_dir(CATALOGUE)
        .expect("the catalogue directory")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 40, "only {} cases", files.len());
    let registry = Registry::with_defaults();
    let mut problems = Vec::new();
    let mut messages = Vec::new();
    for path in &files {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let origin = format!("{CATALOGUE}/{stem}.ron");
        let text = std::fs::read_to_string(path).unwrap();
        match run(&text, &origin, &registry) {
            Outcome::Panicked => problems.push(format!("{origin}: panicked")),
            Outcome::Accepted => problems.push(format!("{origin}: accepted, expected an error")),
            Outcome::Refused(m) if !names_file_line_column_and_field(&m, &origin) => problems.push(
                format!("{origin}: the message names no file:line:column: field: {m}"),
            ),
            Outcome::Refused(m) => messages.push((stem, m)),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    insta::with_settings!({
        snapshot_path => "../snapshots",
        prepend_module_to_snapshot => false,
        omit_expression => true,
    }, {
        for (stem, message) in messages {
            insta::assert_snapshot!(format!("bad_inputs__{stem}"), message);
        }
    });
}

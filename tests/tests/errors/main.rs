//! Every error message a user can get from a scenario, in one place: each names the file,
//! line, column and spec path of the mistake and says what was expected. `file`: the
//! scenario's own fields and syntax; `plugins`: inside the plugins' entries and parameters;
//! `catalogue`: every file of `tests/bad_inputs/`, refused without a panic, its message kept
//! as a snapshot.

mod catalogue;
mod file;
mod plugins;

use mopl_scenarios::{Registry, ScenarioError, bundled, load_str};

/// The error of loading and building `text` as `t.ron`.
fn error(text: &str) -> ScenarioError {
    match load_str(text, "t.ron", None).and_then(|s| s.build(&Registry::with_defaults())) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

fn message(e: &ScenarioError) -> String {
    e.to_string()
}

/// (line, column) of byte `off` of `text`, counted independently of the library: lines from
/// newlines, columns in characters, both from 1.
fn line_col_at(text: &str, off: usize) -> (usize, usize) {
    let before = &text[..off];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().unwrap().chars().count() + 1;
    (line, col)
}

/// `t.ron:LINE:COL` of the `n`-th (0-based) occurrence of `needle` in `text`.
fn pos_nth(text: &str, needle: &str, n: usize) -> String {
    let off = text
        .match_indices(needle)
        .nth(n)
        .unwrap_or_else(|| panic!("`{needle}` not in text"))
        .0;
    let (l, c) = line_col_at(text, off);
    format!("t.ron:{l}:{c}")
}

/// `t.ron:LINE:COL` of the first `needle`.
fn pos(text: &str, needle: &str) -> String {
    pos_nth(text, needle, 0)
}

/// (line, column) of the first `inner` inside the first `context`; `context` disambiguates
/// needles that also occur earlier in the file.
fn line_col(text: &str, context: &str, inner: &str) -> (usize, usize) {
    let at = text
        .find(context)
        .unwrap_or_else(|| panic!("`{context}` not in the text"));
    let within = context
        .find(inner)
        .unwrap_or_else(|| panic!("`{inner}` not in `{context}`"));
    line_col_at(text, at + within)
}

/// `t.ron:LINE:COL` of the first `inner` inside the first `context`.
fn pos_in(text: &str, context: &str, inner: &str) -> String {
    let (l, c) = line_col(text, context, inner);
    format!("t.ron:{l}:{c}")
}

/// The four-object bundled scenario with the `n`-th occurrence of `from` replaced by `to`.
fn edited_nth(from: &str, to: &str, n: usize) -> String {
    let base = bundled::get("mobile_blocked").unwrap();
    let (off, _) = base
        .match_indices(from)
        .nth(n)
        .unwrap_or_else(|| panic!("`{from}` not in the scenario"));
    format!("{}{}{}", &base[..off], to, &base[off + from.len()..])
}

/// The four-object bundled scenario with the first `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    edited_nth(from, to, 0)
}

fn assert_starts(e: &ScenarioError, prefix: &str) {
    let m = e.to_string();
    assert!(
        m.starts_with(prefix),
        "message:\n  {m}\nexpected to start with:\n  {prefix}"
    );
}

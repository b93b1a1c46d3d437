//! Property tests that mutate the shipped TOML files one key at a time: a hostile
//! value (NaN, ±inf, ±1e300, 1e-300, 0, 2^63−1, −1, a string, a list, a table, a bool), a deleted
//! key or an unknown key. Property: reading never panics and returns either a configuration or an
//! error whose key path exists in the input or in the schema of the original file.
//! 600 cases per file (≈ 1 s in release).

use pcspark_core::Error;
use pcspark_core::dynamics::Config;
use pcspark_core::grid::{EXAMPLE_TOML, GridConfig};
use proptest::prelude::*;
use std::collections::BTreeSet;
use toml::{Table, Value};

const DYNAMICS: [&str; 6] = [
    include_str!("../../../python/pcspark/data/en50318_2002.toml"),
    include_str!("../../../python/pcspark/data/en50318_2018.toml"),
    include_str!("../../../python/pcspark/data/beijing_shanghai_350.toml"),
    // Lines: sections and an overlap, a defect, kilometres with a travelling window.
    include_str!("../../../python/pcspark/data/line_overlap.toml"),
    include_str!("../../../python/pcspark/data/line_missing_dropper.toml"),
    include_str!("../../../python/pcspark/data/line_5km.toml"),
];

/// Optional keys the schema has but the shipped files leave out (`None` is not serialised).
const OPTIONAL: [&str; 7] = [
    "simulation.start_m",
    "simulation.end_m",
    "irregularity.wavelength_m",
    "catenary.spans",
    "catenary.span_length_m",
    "catenary.span",
    "catenary.support",
];

/// The shipped catenaries and the 2018 one written span by span (`[[catenary.span]]` with
/// their own droppers and pre-sag, `[[catenary.support]]` with heights, staggers and
/// encumbrances), so that the span and support tables are mutated too.
fn dynamics_files() -> Vec<String> {
    let mut files: Vec<String> = DYNAMICS.iter().map(|s| s.to_string()).collect();
    let mut table: Table = DYNAMICS[1].parse().expect("shipped file parses");
    let cat = table["catenary"].as_table_mut().expect("a table");
    let spans = cat
        .remove("spans")
        .and_then(|v| v.as_integer())
        .expect("spans");
    let length = cat.remove("span_length_m").expect("span_length_m");
    let span: Table = toml::toml! { dropper_positions_m = [5.0, 27.5, 50.0] presag_m = 0.03 };
    let support: Table = toml::toml! { height_m = 0.1 stagger_m = -0.2 encumbrance_m = 1.3 };
    let mut spans_out = Vec::new();
    for s in 0..spans {
        let mut t = if s % 3 == 1 {
            span.clone()
        } else {
            Table::new()
        };
        t.insert("length_m".into(), length.clone());
        spans_out.push(Value::Table(t));
    }
    cat.insert("span".into(), Value::Array(spans_out));
    let supports = (0..=spans).map(|s| {
        Value::Table(if s % 4 == 2 {
            support.clone()
        } else {
            Table::new()
        })
    });
    cat.insert("support".into(), Value::Array(supports.collect()));
    files.push(toml::to_string(&table).expect("serialises"));
    files
}

fn paths(prefix: &str, table: &Table, out: &mut BTreeSet<String>) {
    for (k, v) in table {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        out.insert(path.clone());
        match v {
            Value::Table(t) => paths(&path, t, out),
            Value::Array(a) => {
                for item in a {
                    if let Value::Table(t) = item {
                        paths(&path, t, out);
                    }
                }
            }
            _ => {}
        }
    }
}

fn prefixed(key: &str, inner: Vec<Vec<String>>) -> Vec<Vec<String>> {
    inner
        .into_iter()
        .map(|mut p| {
            p.insert(0, key.to_string());
            p
        })
        .collect()
}

/// Every leaf key, tables of an array of tables included (their index as a path segment).
fn leaf_paths(table: &Table) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (k, v) in table {
        match v {
            Value::Table(t) => out.extend(prefixed(k, leaf_paths(t))),
            Value::Array(a) if a.iter().any(Value::is_table) => {
                out.push(vec![k.clone()]);
                for (i, item) in a.iter().enumerate() {
                    if let Value::Table(t) = item {
                        out.extend(prefixed(k, prefixed(&i.to_string(), leaf_paths(t))));
                    }
                }
            }
            _ => out.push(vec![k.clone()]),
        }
    }
    out
}

#[derive(Clone, Debug)]
enum Mutation {
    Replace(Value),
    Delete,
    Unknown,
}

fn hostile_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            1e-300,
            0.0,
            -1.0,
            5e-324,
        ])
        .prop_map(Value::Float),
        prop::sample::select(vec![0i64, -1, i64::MAX, i64::MIN, 1 << 40]).prop_map(Value::Integer),
        Just(Value::String("abc".into())),
        Just(Value::String(String::new())),
        Just(Value::Boolean(true)),
        Just(Value::Array(vec![])),
        Just(Value::Array(vec![
            Value::Float(1.0),
            Value::String("a".into())
        ])),
        Just(Value::Table(Table::new())),
        any::<f64>().prop_map(Value::Float),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => hostile_value().prop_map(Mutation::Replace),
        2 => Just(Mutation::Delete),
        1 => Just(Mutation::Unknown),
    ]
}

fn mutate(table: &mut Table, path: &[String], m: &Mutation) {
    let (last, parents) = path.split_last().expect("non-empty path");
    let t: &mut Table = match parents.split_first() {
        None => table,
        Some((first, rest)) => {
            let mut v = table.get_mut(first).expect("a key");
            for p in rest {
                v = match v {
                    Value::Array(a) => &mut a[p.parse::<usize>().expect("an index")],
                    other => other.get_mut(p.as_str()).expect("a key"),
                };
            }
            v.as_table_mut().expect("a table")
        }
    };
    match m {
        Mutation::Replace(v) => {
            t.insert(last.clone(), v.clone());
        }
        Mutation::Delete => {
            t.remove(last);
        }
        Mutation::Unknown => {
            t.insert(format!("{last}_typo"), Value::Float(1.0));
        }
    }
}

/// The key an error names, without element indices and explanations.
fn error_key(e: &Error) -> Option<String> {
    let raw = match e {
        Error::Config { path, .. } => path.clone(),
        Error::OutOfRange { parameter, .. } | Error::NonFinite { parameter, .. } => {
            parameter.clone()
        }
        Error::LengthMismatch { first, .. } => first.clone(),
        _ => return None,
    };
    let key = raw.split_whitespace().next().unwrap_or("").to_string();
    let mut plain = String::new();
    let mut depth = 0;
    for c in key.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => plain.push(c),
            _ => {}
        }
    }
    Some(plain)
}

/// `defaults_filled`: the original re-serialised with every default, so that a default the
/// mutation made invalid (`simulation.filter_hz` after `dt_s`) counts as a key of the schema.
fn check_one<T>(
    original: &str,
    defaults_filled: &str,
    read: impl Fn(&str) -> Result<T, Error>,
    path: &[String],
    m: &Mutation,
) -> Result<(), TestCaseError> {
    let mut table: Table = original.parse().expect("shipped file parses");
    let mut known = BTreeSet::new();
    paths("", &defaults_filled.parse().expect("parses"), &mut known);
    paths("", &table, &mut known);
    mutate(&mut table, path, m);
    paths("", &table, &mut known);
    known.extend(OPTIONAL.iter().map(|s| s.to_string()));
    let text = toml::to_string(&table).expect("serialises");
    if let Err(e) = read(&text) {
        let key = error_key(&e);
        prop_assert!(
            key.as_ref().is_some_and(|k| known.contains(k)),
            "mutation {m:?} of {path:?}: error names {key:?}, not a key of the input: {e}"
        );
    }
    Ok(())
}

fn dynamics_case() -> impl Strategy<Value = (usize, Vec<String>, Mutation)> {
    (0..dynamics_files().len()).prop_flat_map(|i| {
        let table: Table = dynamics_files()[i].parse().expect("shipped file parses");
        (
            Just(i),
            prop::sample::select(leaf_paths(&table)),
            mutation(),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 600, ..ProptestConfig::default() })]

    #[test]
    fn mutated_catenary_files_fail_with_an_existing_key((i, path, m) in dynamics_case()) {
        let file = &dynamics_files()[i];
        let full = Config::from_toml(file).and_then(|c| c.to_toml()).expect("valid");
        check_one(file, &full, Config::from_toml, &path, &m)?;
    }

    #[test]
    fn mutated_grid_files_fail_with_an_existing_key(
        path in prop::sample::select(leaf_paths(&EXAMPLE_TOML.parse::<Table>().expect("parses"))),
        m in mutation(),
    ) {
        let full = toml::to_string(&GridConfig::from_toml(EXAMPLE_TOML).expect("valid")).expect("serialises");
        check_one(EXAMPLE_TOML, &full, GridConfig::from_toml, &path, &m)?;
    }
}

/// The key paths of a wrong type, a missing key, an unknown key, a wrong array element and an
/// empty file.
#[test]
fn errors_name_the_offending_key_path() {
    let text = DYNAMICS[1];
    let key_of = |t: &str| match Config::from_toml(t) {
        Err(Error::Config { path, .. }) => path,
        other => panic!("expected a config error, got {other:?}"),
    };
    assert_eq!(
        key_of(&text.replace("stagger_m = 0.2", "stagger_m = \"abc\"")),
        "catenary.stagger_m"
    );
    assert_eq!(
        key_of(&text.replace("static_uplift_n = 70.0", "")),
        "pantograph.static_uplift_n"
    );
    assert_eq!(
        key_of(&text.replacen("mass_kg = 0.0", "mass_kg = 0.0\nbogus = 1", 1)),
        "catenary.steady_arm.bogus"
    );
    assert_eq!(
        key_of(&text.replace("[4.5, 10.25", "[4.5, \"x\", 10.25")),
        "catenary.droppers.positions_m[1]"
    );
    assert_eq!(key_of("# only a comment\n"), "catenary");
}

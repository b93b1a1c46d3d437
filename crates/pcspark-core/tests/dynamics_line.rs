//! Checks of spans and supports of their own (`[[catenary.span]]`, `[[catenary.support]]`):
//! equal spans written out one by one give today's model bit for bit, a line of unequal spans
//! with its own heights is shape-found to its design, a cut-out of spans keeps the absolute
//! positions, a line kilometres from the origin is the line at the origin, and bad tables name
//! their key paths.

use pcspark_core::Error;
use pcspark_core::dynamics::catenary::Catenary;
use pcspark_core::dynamics::config::{SpanConfig, SupportPointConfig};
use pcspark_core::dynamics::{Config, Model, Run};

fn data(name: &str) -> String {
    let path = format!(
        "{}/../../python/pcspark/data/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("shipped example")
}

/// The 2018 reference catenary shortened to 6 spans, window on span 2.
fn short_2018() -> Config {
    let mut c = Config::from_toml(&data("en50318_2018")).expect("valid example");
    c.catenary.spans = Some(6);
    c.simulation.evaluation_first_span = 2;
    c.simulation.evaluation_spans = 1;
    c
}

fn span(length_m: f64) -> SpanConfig {
    SpanConfig {
        length_m,
        dropper_positions_m: None,
        presag_m: None,
    }
}

/// `c` with its equal spans written out as `[[catenary.span]]` tables.
fn spans_written_out(c: &Config) -> Config {
    let mut out = c.clone();
    let l = c.catenary.span_length_m.expect("equal spans");
    out.catenary.span = vec![span(l); c.catenary.spans.expect("equal spans")];
    out.catenary.spans = None;
    out.catenary.span_length_m = None;
    out
}

fn build(c: &Config) -> Catenary {
    c.validate().expect("valid line");
    Catenary::build(&c.catenary, c.simulation.element_length_m).expect("builds")
}

#[test]
fn equal_spans_written_out_give_the_same_run_bit_for_bit() {
    let c = short_2018();
    let d = spans_written_out(&c);
    assert_ne!(c, d);
    let v = 300.0 / 3.6;
    let (ma, mb) = (Model::new(&c, v).unwrap(), Model::new(&d, v).unwrap());
    assert_eq!(ma.catenary, mb.catenary);
    let (a, b) = (
        Run::new(&ma).unwrap().finish().unwrap(),
        Run::new(&mb).unwrap().finish().unwrap(),
    );
    assert!(a.contact_force_n[0].iter().any(|&f| f > 0.0));
    assert_eq!(a, b);
}

/// The same catenary 20 km along the track, in 3-D: the static Newton iteration converges (its
/// tolerance, 10⁻⁴ N, is absolute, and the elements' chords are taken relative to the nodes,
/// not as differences of positions 20 km from the origin) and the run is the run at the origin:
/// the same number of steps and contact forces equal to within 10⁻⁶ N (rounding of the node
/// coordinates alone).
#[test]
fn a_line_kilometres_along_runs_as_at_the_origin() {
    let mut c = short_2018();
    c.simulation.vertical_plane = false;
    let mut far = c.clone();
    far.catenary.start_m = 20_000.0;
    let v = 300.0 / 3.6;
    let (near, far) = (Model::new(&c, v).unwrap(), Model::new(&far, v).unwrap());
    assert!(
        far.catenary.shape_residual_n < 1e-2,
        "{}",
        far.catenary.shape_residual_n
    );
    let a = Run::new(&near).unwrap().finish().unwrap();
    let b = Run::new(&far).unwrap().finish().unwrap();
    assert_eq!(a.time_s.len(), b.time_s.len());
    let worst = a.contact_force_n[0]
        .iter()
        .zip(&b.contact_force_n[0])
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "contact forces differ by {worst} N");
    assert!(a.contact_force_n[0].iter().any(|&f| f > 100.0));
}

/// A line of unequal spans, per-span droppers and pre-sag, and support heights and staggers.
fn uneven_line() -> Config {
    let mut c = short_2018();
    c.catenary.spans = None;
    c.catenary.span_length_m = None;
    c.catenary.span = vec![
        span(55.0),
        span(50.0),
        span(60.0),
        span(45.0),
        span(55.0),
        span(55.0),
    ];
    c.catenary.span[1].dropper_positions_m = Some(vec![4.0, 15.0, 25.0, 35.0, 46.0]);
    c.catenary.span[3].dropper_positions_m = Some(vec![4.5, 12.0, 19.5, 27.0, 34.5, 41.0]);
    c.catenary.span[2].presag_m = Some(0.03);
    c.catenary.support = (0..7)
        .map(|s| SupportPointConfig {
            height_m: Some([0.0, 0.0, 0.1, 0.25, 0.3, 0.3, 0.3][s]),
            stagger_m: Some(if s % 2 == 0 { 0.3 } else { -0.2 }),
            encumbrance_m: (s == 3).then_some(1.4),
        })
        .collect();
    c.simulation.element_length_m = 0.5;
    c
}

#[test]
fn an_uneven_line_is_shape_found_to_its_design() {
    let c = uneven_line();
    let g = c.catenary.geometry();
    assert_eq!(g.supports[3].x_m, 165.0);
    assert_eq!(g.span_length_m(3), 45.0);
    let cat = build(&c);
    let s = &cat.structure;
    let z = |n: usize| s.coords[n][2];
    let node_at = |x: f64| {
        *cat.contact_wires[0]
            .iter()
            .find(|&&n| (s.coords[n][0] - x).abs() < 1e-9)
            .expect("key points are nodes")
    };
    for sup in &g.supports {
        let n = node_at(sup.x_m);
        assert!(
            (z(n) - sup.height_m).abs() < 1e-12,
            "support at {}",
            sup.x_m
        );
        assert!((s.coords[n][1] - sup.stagger_m).abs() < 1e-12);
        let m = cat.messenger_wires[0][cat.contact_wires[0].iter().position(|&k| k == n).unwrap()];
        assert!((z(m) - sup.height_m - sup.encumbrance_m).abs() < 1e-12);
    }
    for (k, d) in cat.droppers.iter().enumerate() {
        let span = d.span;
        let p = d.x_m - g.supports[span].x_m;
        let design = g.dropper_height_m(span, p);
        assert!((z(node_at(d.x_m)) - design).abs() < 1e-12, "dropper {k}");
    }
    // Spans 1 and 3 have their own 5 and 6 droppers, the others the 9 of the 2018 data.
    assert_eq!(cat.droppers.iter().filter(|d| d.span == 1).count(), 5);
    assert_eq!(cat.droppers.len(), 4 * 9 + 5 + 6);
    // Midway between span 2's first and last dropper: the support heights' straight line
    // minus its own 30 mm pre-sag.
    let mid = g.dropper_height_m(2, 27.5);
    assert!((mid - (0.1 + 0.15 * 27.5 / 60.0 - 0.03)).abs() < 1e-12);
}

#[test]
fn a_cut_out_keeps_positions_heights_and_droppers() {
    let c = uneven_line();
    let g = c.catenary.geometry();
    let cut = c.catenary.restricted(1, 5).unwrap();
    let h = cut.geometry();
    assert_eq!(h.span_count(), 4);
    assert_eq!(h.supports[..], g.supports[1..=5]);
    assert_eq!(h.spans[..], g.spans[1..5]);
    // Equal spans stay equal spans, the stagger keeps its sign.
    let e = short_2018().catenary;
    let f = e.restricted(1, 4).unwrap();
    assert_eq!(f.spans, Some(3));
    assert_eq!(f.geometry().supports[..], e.geometry().supports[1..=4]);
    assert!(matches!(e.restricted(2, 4), Err(Error::Config { .. })));
}

fn error_path(c: &Config) -> String {
    match c.validate() {
        Err(Error::Config { path, .. }) => path,
        Err(Error::OutOfRange { parameter, .. }) => parameter,
        other => panic!("expected an error, got {other:?}"),
    }
}

#[test]
fn bad_span_and_support_tables_name_their_key_paths() {
    let mut c = uneven_line();
    c.catenary.span[4].length_m = 0.5;
    assert_eq!(error_path(&c), "catenary.span[4].length_m");
    let mut c = uneven_line();
    c.catenary.span[1].dropper_positions_m = Some(vec![4.0, 3.0]);
    assert_eq!(error_path(&c), "catenary.span[1].dropper_positions_m[1]");
    let mut c = uneven_line();
    c.catenary.span[3].dropper_positions_m = Some(vec![4.0, 46.0]);
    assert_eq!(error_path(&c), "catenary.span[3].dropper_positions_m[1]");
    let mut c = uneven_line();
    c.catenary.span[3].dropper_positions_m = None;
    assert_eq!(error_path(&c), "catenary.droppers.positions_m[8]");
    let mut c = uneven_line();
    c.catenary.support.pop();
    assert_eq!(error_path(&c), "catenary.support");
    let mut c = uneven_line();
    c.catenary.support[2].height_m = Some(f64::NAN);
    assert_eq!(error_path(&c), "catenary.support[2].height_m");
    let mut c = uneven_line();
    c.catenary.spans = Some(6);
    assert_eq!(error_path(&c), "catenary.spans");
    let mut c = short_2018();
    c.catenary.span_length_m = None;
    assert_eq!(error_path(&c), "catenary.span_length_m");
}

/// A run that ends before the evaluation window begins (or starts after it ends) would have
/// EN 50318 statistics of no sample: it is refused by the key that leaves the window empty.
#[test]
fn a_run_that_never_reaches_the_evaluation_window_is_refused_by_name() {
    let text = include_str!("../../../python/pcspark/data/en50318_2018.toml");
    let with = |key: &str, value: f64| {
        let mut t: toml::Table = text.parse().expect("shipped file parses");
        let sim = t["simulation"].as_table_mut().expect("a table");
        sim.insert(key.into(), toml::Value::Float(value));
        Config::from_toml(&toml::to_string(&t).expect("writes"))
    };
    let (a, b) = Config::from_toml(text).expect("shipped").window_m();
    assert!(
        with("end_m", 0.5 * (a + b)).is_ok(),
        "a run ending inside the window"
    );
    let message = with("end_m", a - 10.0)
        .expect_err("ends before the window")
        .to_string();
    assert!(
        message.contains("simulation.end_m") && message.contains("without a sample"),
        "{message}"
    );
    let message = with("start_m", b + 10.0)
        .expect_err("starts after the window")
        .to_string();
    assert!(
        message.contains("simulation.start_m") && message.contains("without a sample"),
        "{message}"
    );
    assert!(
        with("end_m", a + 1.0).is_ok(),
        "a run into the window is accepted"
    );
}

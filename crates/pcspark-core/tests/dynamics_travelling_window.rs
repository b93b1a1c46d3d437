//! The travelling window (`[simulation.travelling_window]`): a line within one window is run
//! exactly as one model; on a long line the windows' joined records follow one model of the
//! whole line within the truncation's error, on the line's time grid, with every dropper once;
//! the windows run side by side give the same records for any number of threads.

use pcspark_core::dynamics::aero::{AeroLoad, FieldFrame};
use pcspark_core::dynamics::catenary::Catenary;
use pcspark_core::dynamics::en50318::Statistics;
use pcspark_core::dynamics::line_config::SupportPointConfig;
use pcspark_core::dynamics::travelling_window::TravellingWindowConfig;
use pcspark_core::dynamics::window_cuts::LineStatics;
use pcspark_core::dynamics::{Config, Model, Run, RunOutput, WindowedRun, en50318, statics};

fn data(name: &str) -> String {
    let path = format!(
        "{}/../../python/pcspark/data/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    std::fs::read_to_string(path).expect("shipped example")
}

/// The 2002 reference catenary, vertical plane, `spans` spans, evaluated over all but the first
/// two and the last two.
fn line_2002(spans: usize) -> Config {
    let mut c = Config::from_toml(&data("en50318_2002")).expect("valid example");
    c.catenary.spans = Some(spans);
    c.simulation.vertical_plane = true;
    c.simulation.evaluation_first_span = 2;
    c.simulation.evaluation_spans = spans - 4;
    c
}

fn window(spans: usize, run_in: usize, run_out: usize) -> Option<TravellingWindowConfig> {
    Some(TravellingWindowConfig {
        spans,
        run_in_spans: run_in,
        run_out_spans: run_out,
    })
}

#[test]
fn a_line_within_one_window_is_run_as_one_model() {
    let mut c = line_2002(10);
    let v = 300.0 / 3.6;
    let single = one_model(&c, v);
    c.simulation.travelling_window = window(20, 3, 3);
    let w = WindowedRun::new(&c, v).unwrap();
    assert_eq!(w.windows(), 1);
    let out = w.finish().unwrap();
    assert_eq!(out.output.time_s, single.time_s);
    assert_eq!(out.output.contact_force_n, single.contact_force_n);
    assert_eq!(out.output.head_displacement_m, single.head_displacement_m);
    assert_eq!(out.output.support_uplift_m, single.support_uplift_m);
    assert_eq!(
        out.output.dropper_force_range_n,
        single.dropper_force_range_n
    );
}

/// The run of `c` at `v` m/s as one model.
fn one_model(c: &Config, v: f64) -> RunOutput {
    Run::new(&Model::new(c, v).unwrap())
        .unwrap()
        .finish()
        .unwrap()
}

/// Relative difference of a windowed statistic from the whole line's.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The windowed statistics `s` follow the whole line's within the calm window test's
/// tolerances: F_m 0.1 %, σ 1 %, max and min 2 %.
fn assert_within_calm_tolerances(s: &Statistics, reference: &Statistics) {
    for (name, got, want, tolerance) in [
        ("F_m", s.mean_n, reference.mean_n, 1e-3),
        ("sigma", s.std_n, reference.std_n, 1e-2),
        ("max", s.max_n, reference.max_n, 2e-2),
        ("min", s.min_n, reference.min_n, 2e-2),
    ] {
        assert!(rel(got, want) < tolerance, "{name} {got} against {want}");
    }
}

/// The 2002 line of `spans` spans in 3-D in wind W3 (20 m/s, attack angle 60°), `extra` the
/// further keys of its `[wind]` table.
fn line_2002_in_w3(spans: usize, extra: &str) -> Config {
    let mut c = line_2002(spans);
    c.simulation.vertical_plane = false;
    let text = format!(
        "{}\n[wind]\nspeed_m_s = 20.0\nattack_angle_deg = 60.0\n{extra}\n",
        data("en50318_2002")
    );
    c.wind = Config::from_toml(&text).expect("valid wind").wind;
    c
}

/// The truncation's error with the default window (8 spans recorded, 6 of run-in, 3 of
/// run-out) on a 30-span line at 300 km/h: the statistics of the whole evaluation window within
/// 0.1 % (F_m), 1 % (σ) and 2 % (max, min) of one model of the whole line. Measured: F_m
/// +0.004 %, σ +0.32 %, max and min equal; the largest difference at one step is 43 N, at the
/// windows' first recorded spans (the catenary there misses the waves the pantograph sent ahead
/// before the window's run-in).
#[test]
fn travelling_window_follows_the_whole_line() {
    let mut c = line_2002(30);
    let v = 300.0 / 3.6;
    let whole = one_model(&c, v);
    let reference = en50318::statistics_of(&c, &whole, 0);
    c.simulation.travelling_window = Some(TravellingWindowConfig::default());
    let run = WindowedRun::new(&c, v).unwrap();
    assert_eq!(run.windows(), 4);
    let out = run.finish().unwrap();
    let o = &out.output;
    assert_eq!(o.time_s.len(), whole.time_s.len());
    let dt = c.simulation.dt_s;
    assert!(
        o.time_s
            .iter()
            .zip(&whole.time_s)
            .all(|(a, b)| (a - b).abs() < 1e-6 * dt)
    );
    assert!(
        o.position_m[0]
            .iter()
            .zip(&whole.position_m[0])
            .all(|(a, b)| (a - b).abs() < 1e-6)
    );
    let s = en50318::statistics_of(&c, o, 0);
    // A sample at an end of the evaluation window may fall either side (positions agree to 1e-6 m).
    assert!(
        s.samples.abs_diff(reference.samples) <= 1,
        "{} against {} samples",
        s.samples,
        reference.samples
    );
    assert_within_calm_tolerances(&s, &reference);
    // Every dropper once, with a force range of the window that recorded its span.
    let x: Vec<f64> = out.droppers.iter().map(|d| d.x_m).collect();
    assert_eq!(x.len(), whole.dropper_force_range_n.len());
    assert!(x.windows(2).all(|p| p[0] < p[1]));
    assert!(o.dropper_force_range_n.iter().all(|r| r[0] <= r[1]));
}

/// A line whose contact wire climbs 0.3 m over six spans (a gradient of 1/1200) and stays
/// there: the windows after the climb start with the wire, and the pantograph's head, 0.3 m
/// higher than the line's start, but the train's roof is where it was, so each window's
/// pantograph keeps the roof height of the line's start and the mean force follows one model's
/// within the calm tolerance (with each window's chain at rest at its own start, k_static ·
/// 0.3 m ≈ 15 N too high after the climb: F_m 111.5 N against 107.6 N, +3.6 %).
#[test]
fn windows_after_a_change_of_wire_height_keep_the_roof_height() {
    let mut c = line_2002(30);
    c.catenary.support = (0..=30)
        .map(|s: usize| SupportPointConfig {
            height_m: Some(0.05 * s.saturating_sub(8).min(6) as f64),
            ..Default::default()
        })
        .collect();
    let v = 300.0 / 3.6;
    let whole = one_model(&c, v);
    let reference = en50318::statistics_of(&c, &whole, 0);
    c.simulation.travelling_window = Some(TravellingWindowConfig::default());
    let out = WindowedRun::new(&c, v).unwrap().finish().unwrap().output;
    let s = en50318::statistics_of(&c, &out, 0);
    assert!(
        rel(s.mean_n, reference.mean_n) < 1e-3,
        "F_m {} against {}",
        s.mean_n,
        reference.mean_n
    );
}

/// In wind W3 (20 m/s, attack angle 60°) on the 30-span line in 3-D, windows of 8 recorded
/// spans with 6 of run-in and 6 of run-out: one turbulent field for the whole line, every
/// window sampling its own stretch and time of it, its cut ends held where the line's
/// mean-wind statics put them. The windowed run is on the one model's time grid, its F_m and σ
/// follow the one model's within the calm test's tolerances (0.1 %, 1 %; measured +0.01 %,
/// −0.26 %), and the wind raises σ over calm air by more than 20 % in both. The extremes need
/// longer windows (measured here: max −4.9 %, min +5.1 %; the next test).
#[test]
fn in_wind_the_windows_follow_the_mean_and_sigma_and_raise_sigma() {
    let mut c = line_2002_in_w3(30, "seed = 1");
    let mut calm = c.clone();
    calm.wind = None;
    let v = 300.0 / 3.6;
    let whole = one_model(&c, v);
    let calm_whole = one_model(&calm, v);
    for o in [&mut c, &mut calm] {
        o.simulation.travelling_window = window(8, 6, 6);
    }
    let windowed = WindowedRun::new(&c, v).unwrap().finish().unwrap().output;
    let calm_windowed = WindowedRun::new(&calm, v).unwrap().finish().unwrap().output;
    assert_eq!(windowed.time_s.len(), whole.time_s.len());
    let (one, win) = (
        en50318::statistics_of(&c, &whole, 0),
        en50318::statistics_of(&c, &windowed, 0),
    );
    assert!(
        rel(win.mean_n, one.mean_n) < 1e-3,
        "F_m {} against {}",
        win.mean_n,
        one.mean_n
    );
    assert!(
        rel(win.std_n, one.std_n) < 1e-2,
        "sigma {} against {}",
        win.std_n,
        one.std_n
    );
    let sigma = |c: &Config, o: &RunOutput| en50318::statistics_of(c, o, 0).std_n;
    let (one_calm, win_calm) = (sigma(&calm, &calm_whole), sigma(&calm, &calm_windowed));
    assert!(
        one.std_n > 1.2 * one_calm,
        "one model: {} against calm {one_calm}",
        one.std_n
    );
    assert!(
        win.std_n > 1.2 * win_calm,
        "windowed: {} against calm {win_calm}",
        win.std_n
    );
}

/// In wind W3 on a 50-span line in 3-D, windows of 8 recorded spans with 12 of run-in and 12
/// of run-out, their cut ends held where the line's mean-wind statics put them: five windows
/// whose F_m, σ, max and min follow one model of the line within the calm test's tolerances
/// (measured: F_m −0.01 %, σ +0.30 %, max −0.14 %, min +0.91 %).
#[test]
fn in_wind_long_windows_follow_the_whole_line_within_the_calm_tolerances() {
    let mut c = line_2002_in_w3(50, "seed = 1");
    let v = 300.0 / 3.6;
    let whole = one_model(&c, v);
    let reference = en50318::statistics_of(&c, &whole, 0);
    c.simulation.travelling_window = window(8, 12, 12);
    let run = WindowedRun::new(&c, v).unwrap();
    assert_eq!(run.windows(), 5);
    let s = en50318::statistics_of(&c, &run.finish().unwrap().output, 0);
    assert_within_calm_tolerances(&s, &reference);
}

/// In steady W3 the wires of a 30-span line slide along the track and the droppers carry
/// tension from the messenger to the contact wire, the more the longer the section; a window
/// (spans 8..20) cut as a section of its own lifts its contact wire differently, and with its
/// cut ends held where the line's mean-wind solution puts them it lifts as the line does: the
/// contact wire's static height at the window's supports, two spans and more from its cuts,
/// within 0.05 mm of the line's (measured 0.005 mm; without the hold 2.2 mm off).
#[test]
fn in_steady_wind_a_window_with_held_cut_ends_lifts_as_the_line() {
    let c = line_2002_in_w3(30, "turbulence = \"none\"");
    let v = 300.0 / 3.6;
    let frame = FieldFrame::of_line(&c, v);
    let h = c.simulation.element_length_m;
    let lift_at_supports = |cat: &Catenary| -> Vec<(f64, f64)> {
        let s = &cat.structure;
        let wind = c.wind.as_ref().unwrap();
        let load = AeroLoad::for_catenary(cat, wind, &frame, 1.0)
            .unwrap()
            .unwrap()
            .mean_load_n(s.dofs());
        let u = statics::solve(s, &load, 1e-4).unwrap();
        cat.supports
            .iter()
            .map(|p| (p.x_m, u[s.dof(p.node, 2)]))
            .collect()
    };
    let whole = lift_at_supports(&Catenary::build_line(&c.sections(), h).unwrap());
    let window = c.restricted(8, 20).unwrap();
    let build = || Catenary::build_line(&window.sections(), h).unwrap();
    let mut held = build();
    LineStatics::solve(&c, v)
        .unwrap()
        .expect("wind in 3-D")
        .hold_cut_ends(&mut held, &[0]);
    let largest_difference_m = |w: &[(f64, f64)]| {
        w.iter()
            .filter(|(x, _)| (10.0 * 60.0..=18.0 * 60.0).contains(x))
            .map(|(x, z)| {
                let (_, z_line) = whole.iter().find(|(y, _)| (y - x).abs() < 1e-6).unwrap();
                (z - z_line).abs()
            })
            .fold(0.0, f64::max)
    };
    let (free, kept) = (
        largest_difference_m(&lift_at_supports(&build())),
        largest_difference_m(&lift_at_supports(&held)),
    );
    assert!(
        free > 1e-3,
        "a cut window lifts as the line without the hold: {free} m"
    );
    assert!(kept < 5e-5, "held cut ends: {kept} m from the line's lift");
}

/// The windows are independent models run side by side on the rayon pool and joined in order:
/// the records, droppers and summary are the same bits on 1, 2 and 3 threads.
#[test]
fn windows_give_the_same_records_on_any_number_of_threads() {
    let mut c = line_2002(30);
    c.simulation.travelling_window = Some(TravellingWindowConfig::default());
    let v = 300.0 / 3.6;
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| WindowedRun::new(&c, v).unwrap().finish().unwrap())
    };
    let one = on(1);
    assert_eq!(one.windows, 4);
    assert!(one.output.contact_force_n[0].iter().any(|&f| f > 100.0));
    for threads in [2, 3] {
        assert!(on(threads) == one, "{threads} threads differ from one");
    }
}

#[test]
fn bad_windows_name_their_keys() {
    let mut c = line_2002(10);
    c.simulation.travelling_window = window(0, 3, 3);
    let e = WindowedRun::new(&c, 80.0).unwrap_err().to_string();
    assert!(e.contains("simulation.travelling_window.spans"), "{e}");
    c.simulation.travelling_window = window(8, 3, 0);
    let e = Config::from_toml(&c.to_toml().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("simulation.travelling_window.run_out_spans"),
        "{e}"
    );
}

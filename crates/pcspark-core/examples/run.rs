//! `cargo run --release --example run -- CONFIG.toml SPEED_KMH`: one run, statistics printed.
#![allow(clippy::print_stdout)]
use pcspark_core::dynamics::{Config, Model, Run, en50318};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let cfg = Config::from_toml(&std::fs::read_to_string(&args[1])?)?;
    let v: f64 = args[2].parse::<f64>()? / 3.6;
    let t0 = std::time::Instant::now();
    let model = Model::new(&cfg, v)?;
    println!(
        "built in {:.2} s, dofs {}, free {}, shape residual {:.3e} N",
        t0.elapsed().as_secs_f64(),
        model.dofs(),
        model.free_dofs(),
        model.catenary.shape_residual_n
    );
    for d in model.catenary.droppers.iter().filter(|d| d.span == 9) {
        println!(
            "dropper x {:.2} length {:.4} force {:.2}",
            d.x_m, d.length_m, d.force_n
        );
    }
    let t1 = std::time::Instant::now();
    let out = Run::new(&model)?.finish()?;
    let wall = t1.elapsed().as_secs_f64();
    let sim = model.duration_s();
    let its: u32 = out.iterations.iter().sum();
    println!(
        "simulated {:.2} s in {:.2} s wall ({:.2} sim-s/wall-s), {} steps, {:.2} it/step",
        sim,
        wall,
        sim / wall,
        out.time_s.len(),
        its as f64 / out.time_s.len() as f64
    );
    println!(
        "converged (fallback) steps: {}, steps with iterated bars: {}",
        out.converged_steps, out.iterated_bar_steps
    );
    for p in 0..model.pantographs.len() {
        println!("{:?}", en50318::statistics(&model, &out, p));
    }
    Ok(())
}

//! Solver benchmark (`cargo bench -p lrb-solver --bench building`): wall time of one
//! full record on the 3-D sample building, the cost per bearing state determination
//! inside it, and how both grow with the number of bearings and storeys. Prints
//! markdown tables (docs/performance.md §4).
//!
//! Scaling models: the sample's 30 m x 30 m plan and 900 mm bearings on an n x n grid;
//! the weight is 3756 kN per bearing (~6 MPa), 20 % in the slab and the rest spread over
//! the storeys, whose uniform stiffness gives a fixed-base period of 0.1 s per storey.

use std::path::Path;

use lrb_solver::{
    GroundMotion, Model, ModelSpec, Results, RunOptions, SolverChoice, ground_motion, run,
};

fn examples() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples")
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn run_once(model: &mut Model, motions: &[GroundMotion], solver: SolverChoice) -> Results {
    run(
        model,
        motions,
        &RunOptions {
            solver: Some(solver),
            ..Default::default()
        },
        &mut |_, _| {},
    )
    .expect("benchmark run")
}

fn scaling_model(grid: usize, storeys: usize) -> Model {
    let n_b = grid * grid;
    let w_total = 3756.25 * n_b as f64;
    let slab = 0.2 * w_total;
    let floor = 0.8 * w_total / storeys as f64;
    let m = floor / ground_motion::G_MM_S2;
    let t1 = 0.1 * storeys as f64;
    let w1 = 2.0 * std::f64::consts::PI / t1;
    let s = (std::f64::consts::PI / (4.0 * storeys as f64 + 2.0)).sin();
    let k = m * (w1 / (2.0 * s)).powi(2);
    let xs: Vec<String> = (0..grid)
        .map(|i| format!("{:.1}", -15000.0 + 30000.0 * i as f64 / (grid - 1) as f64))
        .collect();
    let mut text = format!(
        "dimension = 3\nplan = [30000.0, 30000.0]\n[base]\nweight = {slab}\n\
         [[bearings]]\nparams = \"full-scale-lrb.toml\"\nx = [{0}]\ny = [{0}]\n",
        xs.join(", ")
    );
    for _ in 0..storeys {
        text.push_str(&format!(
            "[[storeys]]\nweight = {floor}\nheight = 3500.0\nstiffness = [{k}, {k}]\n"
        ));
    }
    Model::build(&ModelSpec::from_toml_str(&text).unwrap(), &examples()).unwrap()
}

fn main() {
    // `cargo bench` passes `--bench`; anything else (e.g. `cargo test --benches`) runs a
    // smoke version.
    let quick = !std::env::args().any(|a| a == "--bench");
    let repeats = if quick { 1 } else { 3 };
    let records = ["FF01", "FF07"];
    println!("## One full record on the sample building (docs/examples/building-3d.toml)\n");
    println!(
        "| record | steps | Newton iterations / step | max r_k+1/r_k^2 | wall per record (s) | state determinations | us per state determination | share in state determination | linear solves (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for rec in records {
        let motions = ground_motion::load(rec, None).unwrap();
        let motions: Vec<GroundMotion> = if quick {
            motions
                .into_iter()
                .map(|mut m| {
                    m.accel.truncate(200);
                    m
                })
                .collect()
        } else {
            motions
        };
        let mut model = Model::from_file(&examples().join("building-3d.toml")).unwrap();
        let mut walls = Vec::new();
        let mut per = Vec::new();
        let mut last = None;
        for _ in 0..repeats {
            let r = run_once(&mut model, &motions, SolverChoice::Dense);
            walls.push(r.timing.wall);
            per.push(r.timing.state_determination_time / r.timing.state_determinations as f64);
            last = Some(r);
        }
        let r = last.unwrap();
        let c = r.convergence();
        let wall = median(walls);
        println!(
            "| {} x 1.0 ({:.1} s) | {} | {:.2} (max {}) | {:.2e} | {:.3} | {} | {:.2} | {:.0} % | {:.3} |",
            r.records.join(" + "),
            r.time.last().unwrap(),
            c.steps,
            c.mean_iterations,
            c.max_iterations,
            c.max_ratio.map_or(0.0, |m| m.0),
            wall,
            r.timing.state_determinations,
            1e6 * median(per),
            100.0 * r.timing.state_determination_time / r.timing.wall,
            r.timing.linear_solve_time
        );
    }
    println!("\n## Scaling: bearings x storeys (3-D, FF07 both components, full record)\n");
    println!(
        "| bearings | storeys | DOFs | steps | iterations / step | wall dense (s) | wall sparse (s) | us per state determination | share in state determination | linear solves dense / sparse (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let motions = ground_motion::load("FF07", None).unwrap();
    let motions: Vec<GroundMotion> = if quick {
        motions
            .into_iter()
            .map(|mut m| {
                m.accel.truncate(100);
                m
            })
            .collect()
    } else {
        motions
    };
    for grid in [2, 4, 8] {
        for storeys in [1, 5, 20] {
            let mut model = scaling_model(grid, storeys);
            let d = run_once(&mut model, &motions, SolverChoice::Dense);
            let s = run_once(&mut model, &motions, SolverChoice::Sparse);
            let c = d.convergence();
            println!(
                "| {} | {storeys} | {} | {} | {:.2} | {:.3} | {:.3} | {:.2} | {:.0} % | {:.3} / {:.3} |",
                grid * grid,
                d.ndof(),
                c.steps,
                c.mean_iterations,
                d.timing.wall,
                s.timing.wall,
                1e6 * d.timing.state_determination_time / d.timing.state_determinations as f64,
                100.0 * d.timing.state_determination_time / d.timing.wall,
                d.timing.linear_solve_time,
                s.timing.linear_solve_time
            );
        }
    }
}

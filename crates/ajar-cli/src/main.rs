//! `ajar`: the command line of the ajar system. Each subcommand runs one stage on saved inputs and
//! writes what it found; `ajar --help` lists them.
//!
//! One module per subcommand: its clap `Args` and a `run` that turns them into library calls and
//! the text printed. Subcommands share only `common`; what they compute lives in the libraries.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod bench;
mod common;
mod dataset;
mod demo;
mod detect_eval;
mod eval;
mod joint_states;
mod model;
mod perceive;
mod plan;
mod robot;
mod run;
mod scene;
mod sim_driver;
mod train;

#[derive(Parser)]
#[command(
    name = "ajar",
    version,
    about = "Open cabinets and drawers with a Hello Robot Stretch RE2"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Inspect the robot model: joints and limits, forward kinematics, URDF export.
    Robot(robot::RobotArgs),
    /// Open a cabinet in the simulator and write a report (report.html, episode.json, images).
    Demo(demo::DemoArgs),
    /// The study: run a suite of episodes in the simulator under one condition; write
    /// summary.json, episodes.jsonl, report.html and each episode's frames.
    #[command(args_conflicts_with_subcommands = true)]
    Eval(eval::EvalArgs),
    /// Detector training data: render simulated views as a COCO dataset, import labelled
    /// photographs from a COCO export, or check a dataset.
    #[command(args_conflicts_with_subcommands = true)]
    Dataset(dataset::DatasetArgs),
    /// Simulated scenes: render a generated room, or show a saved or imported one.
    Scene(scene::SceneArgs),
    /// Plan the opening of an articulation: navigation target and whole-body trajectory.
    Plan(plan::PlanArgs),
    /// Lift 2-D detections to articulations with the aligned depth image.
    Perceive(perceive::PerceiveArgs),
    /// Train the detector on a dataset (`ajar dataset`); checkpoints go to --out as it runs.
    Train(train::TrainArgs),
    /// Change a trained model's post-processing.
    Model(model::ModelArgs),
    /// Evaluate the detector on an annotated dataset (simulated or imported): mask/box AP50,
    /// type, keypoint and orientation figures per class and class-agnostic; recall, precision,
    /// false detections per negative image and the skill's target at the accepted score, and
    /// the accept score these images suggest; overlays of the worst images.
    DetectEval(detect_eval::DetectEvalArgs),
    /// Run the demo's pipeline on a robot: over ROS 2, a Stretch behind stretch_driver (or
    /// `ajar sim-driver`); report.html, attempt.json and frames go to --out. Exits 0 when every
    /// stage ran through the pull, 3 when a stage failed, 4 on a robot or driver fault, 130
    /// after Ctrl-C, 2 when it could not run.
    Run(run::RunArgs),
    /// Serve the simulated Stretch (the demo's episode of --seed) as stretch_driver on ROS 2:
    /// joint states, odometry, camera, FollowJointTrajectory, the mode/stop/home/stow services.
    SimDriver(sim_driver::SimDriverArgs),
    /// Print joint states heard on ROS 2 (checked as `ajar run` checks them), as JSON lines.
    JointStates(joint_states::JointStatesArgs),
    /// Measure speed.
    Bench(bench::BenchArgs),
}

fn main() -> ExitCode {
    let result = match Cli::parse().command {
        Command::Robot(args) => robot::run(args),
        Command::Demo(args) => demo::run(args),
        Command::Eval(args) => eval::run(args),
        Command::Dataset(args) => dataset::run(args),
        Command::Scene(args) => scene::run(args),
        Command::Plan(args) => plan::run(args),
        Command::Perceive(args) => perceive::run(args),
        Command::Train(args) => train::run(args),
        Command::Model(args) => model::run(args),
        Command::DetectEval(args) => detect_eval::run(args),
        Command::Run(args) => run::run(args),
        Command::SimDriver(args) => sim_driver::run(args),
        Command::JointStates(args) => joint_states::run(args),
        Command::Bench(args) => bench::run(args),
    };
    match result.and_then(|text| common::write_stdout(&text)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => match error.downcast_ref::<run::RunFailure>() {
            // `ajar run`: the attempt ran and failed; its line goes where success's would.
            Some(failure) => {
                let _ = common::write_stdout(&failure.line);
                ExitCode::from(failure.code)
            }
            None => {
                eprintln!("error: {error:#}");
                ExitCode::from(2)
            }
        },
    }
}

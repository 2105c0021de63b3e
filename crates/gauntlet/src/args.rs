//! The command line: every command, option and its help.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Teleoperate robot arms from data gloves and wrist trackers — filtered, mapped, fuzzy- or
/// piecewise-controlled or servoed through IK, supervised for safety, recorded; in simulation.
#[derive(Parser)]
#[command(
    name = "gauntlet",
    version,
    about,
    long_about = None,
    after_help = "Exit status (every command): 0 done, 1 failed (task, replay, soak), 2 bad command line, \
                  3 partial (a damaged recording), 4 bad input, 5 internal or output error, \
                  130 stopped by Ctrl-C."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The hand's actions, as `gauntlet hand` names them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum HandActionArg {
    /// Go to a preshape (SpaceMouse button 2).
    Preshape,
    /// Execute the autonomous grasp from the preshape (button 3).
    Grasp,
}

#[derive(Subcommand)]
pub enum Command {
    /// Run a scenario (default: the embedded `glove-fuzzy-ur3e`, seed 000's grasp experiment
    /// in simulation), record it, and print a summary.
    Run {
        // The help names every registered scenario.
        #[arg(default_value = gauntlet_scenarios::default_scenario().name, help = scenario_help())]
        scenario: String,
        /// List the scenarios, one line each, and exit.
        #[arg(long)]
        list: bool,
        /// Run a scenario from this TOML file instead of the embedded one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Print the embedded scenario file and exit.
        #[arg(long)]
        show_default_config: bool,
        /// Joint-velocity controller: Table 2 (fuzzy) or Eq. (4) (piecewise); `glove-fuzzy-ur3e`
        /// only.
        #[arg(long, value_enum)]
        controller: Option<ControllerArg>,
        /// Simulation seed (same seed, same run).
        #[arg(long, value_name = "N")]
        seed: Option<u64>,
        /// Pace simulated time to the wall clock (default: as fast as the machine allows).
        #[arg(long)]
        realtime: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
        /// Record every stream to this MCAP file (default: `runs/<scenario>-<UTC time>.mcap`).
        #[arg(long, value_name = "FILE.mcap", conflicts_with = "no_record")]
        record: Option<PathBuf>,
        /// Do not record.
        #[arg(long)]
        no_record: bool,
        /// Serve a live 3-D view for the Foxglove app on ws://127.0.0.1:PORT while the run goes
        /// on (implies --realtime).
        #[arg(long, value_name = "PORT", num_args = 0..=1, default_missing_value = "8765")]
        live: Option<u16>,
        // The help names every registered scenario's devices.
        #[arg(long, value_name = "SPEC", help = fault_help())]
        fault: Vec<String>,
        /// Drive a robot instead of the simulated arm: `ur://HOST[:RTDE_PORT]` (a UR controller
        /// or `gauntlet fake-ur`) or `zenoh://HOST:PORT` (`gauntlet robot` on another machine,
        /// with --credentials). It must stand at the task's home pose. Implies --realtime;
        /// `glove-fuzzy-ur3e` only.
        #[arg(long, value_name = "URL")]
        robot: Option<String>,
        /// The operator's identity for a `zenoh://` robot: a `user:password` file from
        /// `gauntlet keys`.
        #[arg(long, value_name = "FILE")]
        credentials: Option<PathBuf>,
    },
    /// Make credentials for the operator ↔ robot link: random passwords for `operator` (who
    /// may command) and `viewer` (who may only watch), a users file for `gauntlet robot` and
    /// one credentials file each (mode 0600).
    Keys {
        /// Directory to write users.txt, operator.cred and viewer.cred into.
        #[arg(long, value_name = "DIR", default_value = "keys")]
        dir: PathBuf,
    },
    /// The robot's half of seed 000's scenario as its own process: the arm (simulated, or a UR
    /// with --robot) behind the guard and the supervisor, commanded over Zenoh by an operator
    /// running `gauntlet run --robot zenoh://THIS_HOST:PORT --credentials operator.cred`.
    Robot {
        /// Zenoh endpoint to listen on.
        #[arg(long, value_name = "ENDPOINT", default_value = "tcp/127.0.0.1:7447")]
        listen: String,
        /// The users file from `gauntlet keys`.
        #[arg(long, value_name = "FILE", default_value = "keys/users.txt")]
        users: PathBuf,
        /// Drive this UR (`ur://HOST[:PORT]`) instead of the simulated arm.
        #[arg(long, value_name = "ur://HOST")]
        robot: Option<String>,
        /// Stop after this many seconds (default: until Ctrl-C).
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
        /// Print the joints every this many seconds (0: never).
        #[arg(long, value_name = "S", default_value_t = 1.0)]
        status_every: f64,
        /// Also simulate this hand (`hit-dlr`: seed 001's, open around a bottle at its
        /// workstation) and serve its actions — go to a preshape, execute the autonomous grasp
        /// — to `gauntlet hand`.
        #[arg(long, value_name = "HAND")]
        hand: Option<String>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Send the hand of a `gauntlet robot --hand …` a goal — seed 001's buttons: (2) go to a
    /// preshape, (3) execute the autonomous grasp — and print its feedback and its result.
    Hand {
        /// `preshape` (with the preshape's name) or `grasp`.
        #[arg(value_enum)]
        action: HandActionArg,
        /// The preshape's name (for `preshape`), e.g. `cylinder-power`.
        name: Option<String>,
        /// Contact torque the grasp holds per joint, N·m (default: the robot's configured τ_d).
        #[arg(long, value_name = "N·m")]
        torque: Option<f64>,
        /// The robot's Zenoh endpoint.
        #[arg(long, value_name = "ENDPOINT", default_value = "tcp/127.0.0.1:7447")]
        connect: String,
        /// The operator's identity (a `user:password` file from `gauntlet keys`).
        #[arg(long, value_name = "FILE", default_value = "keys/operator.cred")]
        credentials: PathBuf,
        /// Give up waiting for the result after this many seconds.
        #[arg(long, value_name = "S", default_value_t = 30.0)]
        timeout: f64,
        /// Print the outcome as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Calibrate an operator's gloves: hold three poses (flat, fist, spread) per glove; writes
    /// the calibration file the scenarios read (`[files] calibration`).
    Calibrate {
        /// A glove to calibrate (once per hand): cyberglove:PORT[:left|right] or
        /// udp-glove:ADDR[:left|right].
        #[arg(long, value_name = "KIND:WHERE", required = true)]
        glove: Vec<String>,
        /// Who is being calibrated (stored in the file).
        #[arg(long, value_name = "NAME")]
        operator: String,
        /// Where to write the calibration.
        #[arg(long, value_name = "FILE.toml")]
        out: PathBuf,
        /// Seconds to hold each pose.
        #[arg(long, value_name = "S", default_value_t = 3.0)]
        hold: f64,
        /// Ranges for a hand not calibrated now (default: the embedded simulated operator's).
        #[arg(long, value_name = "FILE.toml")]
        base: Option<PathBuf>,
        /// Overwrite FILE if it exists.
        #[arg(long)]
        force: bool,
    },
    /// List the devices this machine has (serial ports, spacenavd, hidraw), or stream one
    /// device's readings live to check it before a run.
    Devices {
        /// Stream this device: cyberglove:PORT[:left|right], udp-glove:ADDR[:left|right],
        /// udp-tracker:ADDR, spacenav[:SOCKET], hidraw:PATH[:six-axis].
        #[arg(long, value_name = "KIND:WHERE")]
        stream: Option<String>,
        /// Stop after this many readings.
        #[arg(long, value_name = "N")]
        count: Option<u64>,
        /// Stop after this many seconds.
        #[arg(long, value_name = "S", default_value_t = 3600.0)]
        seconds: f64,
    },
    /// A fake UR controller for tests and demos: dashboard (29999), script (30002) and RTDE
    /// (30004) served by the simulated UR3e at the default scenario's home pose. Runs Gauntlet's
    /// speedj script natively; RTDE clients such as ur_rtde's RTDEReceiveInterface can connect.
    FakeUr {
        /// Address to listen on.
        #[arg(long, default_value = "127.0.0.1")]
        host: std::net::IpAddr,
        /// Dashboard server port.
        #[arg(long, default_value_t = 29_999)]
        dashboard_port: u16,
        /// Script (secondary interface) port.
        #[arg(long, default_value_t = 30_002)]
        script_port: u16,
        /// RTDE port.
        #[arg(long, default_value_t = 30_004)]
        rtde_port: u16,
        /// Stop after this many seconds (default: until Ctrl-C).
        #[arg(long, value_name = "S")]
        duration: Option<f64>,
        /// Print the joints every this many seconds (0: never).
        #[arg(long, value_name = "S", default_value_t = 1.0)]
        status_every: f64,
    },
    /// Run one scenario over many seeds, in parallel, as users will: the success rate with its
    /// 95 % interval, the failures grouped by cause (with their seeds), and a row per seed
    /// (`--csv`). A seed's row depends on the seed alone. Exit status 1 if the rate is below
    /// `--min-rate`.
    Sweep {
        /// The scenario (`gauntlet run --list` names them).
        scenario: String,
        /// Seeds: a range `FIRST..LAST` (inclusive) or a list `A,B,C`.
        #[arg(long, value_name = "SEEDS", default_value = "1..100")]
        seeds: String,
        /// Run the scenario from this TOML file instead of the embedded one.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
        /// Runs at once (default: one per core).
        #[arg(long, value_name = "N")]
        jobs: Option<usize>,
        /// Write a row per seed to this CSV file.
        #[arg(long, value_name = "FILE.csv")]
        csv: Option<PathBuf>,
        /// Print the result as JSON (rows included).
        #[arg(long)]
        json: bool,
        /// Fail (exit status 1) below this success rate, 0 to 1.
        #[arg(long, value_name = "RATE", default_value_t = 0.0)]
        min_rate: f64,
    },
    /// Soak test: the busiest scenario (`dual-arm`) in real time at 1 kHz with recording and the
    /// live view on, run after run for a bounded time. Prints deadline misses, control-step
    /// percentiles to p99.99, memory (RSS) at the start, a quarter of the way through, its peak
    /// and at the end, and recording drops; exit status 1 if a record was dropped, memory grew
    /// past the bound after the first quarter, or an invalid configuration was sent.
    Soak {
        /// How long, minutes.
        #[arg(long, default_value_t = 10.0, conflicts_with = "seconds")]
        minutes: f64,
        /// How long, seconds (instead of --minutes).
        #[arg(long)]
        seconds: Option<f64>,
        /// Control rate, Hz.
        #[arg(long, default_value_t = 1000.0)]
        rate: f64,
        /// Do not serve the live view.
        #[arg(long)]
        no_live: bool,
        /// Where the recordings go (each is read back whole, then removed unless --keep).
        #[arg(long, value_name = "DIR", default_value = "runs/soak")]
        dir: PathBuf,
        /// Keep every run's recording.
        #[arg(long)]
        keep: bool,
        /// Largest memory growth from a quarter of the way through to the end that passes, MB.
        #[arg(long, default_value_t = 32.0)]
        max_growth_mb: f64,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Re-drive the recorded scenario from its recorded operator inputs (gloves, trackers, the
    /// SpaceMouse) and check that every command reproduces bit for bit (exit status 0 if so, 1
    /// if not, 3 if the file is damaged and what came before reproduces).
    Replay {
        /// The recording.
        file: PathBuf,
        /// Print the report as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Summarise a recording: metadata, channels, rates, gaps, damage and the run's figures.
    Inspect {
        /// The recording.
        file: PathBuf,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write an HTML report of a recording (inline SVG, no network): the seed's figures of
    /// that run, drawn by its scenario's kind.
    Report {
        /// The recording.
        file: PathBuf,
        /// Where to write the page (default: the recording's name with `.html`).
        #[arg(long, short, value_name = "FILE.html")]
        out: Option<PathBuf>,
    },
    /// Experiments from the seeds, run in simulation: `tracking` is seed 003's PID-vs-fuzzy
    /// comparison, `autograsp` seed 001's autonomous grasps in contact physics.
    Experiment {
        #[command(subcommand)]
        command: ExperimentCommand,
    },
    /// Seed 003's data mining: grasp types in glove postures, association rules, rule-base
    /// tuning.
    Mine {
        #[command(subcommand)]
        command: MineCommand,
    },
    /// Fuzzy-logic tools.
    Fuzzy {
        #[command(subcommand)]
        command: FuzzyCommand,
    },
    /// Kinematics tools: forward and inverse kinematics of a URDF chain, CSV in and out; the
    /// hands as URDF.
    Kin {
        #[command(subcommand)]
        command: KinCommand,
    },
    /// Signal tools.
    Signal {
        #[command(subcommand)]
        command: SignalCommand,
    },
}

#[derive(Subcommand)]
pub enum ExperimentCommand {
    /// Seed 003's tracking experiment: every joint of a 12-joint hand follows an open → closed
    /// grasp at 1 kHz under a PID and under the fuzzy (e, Δe) controller (both tuned alike on
    /// the nominal plant), over randomised trials (friction ±30 %, glove and voltage noise),
    /// nominal and with +50 g at the fingertips. Prints the seed's table (SSE, overshoot,
    /// rise, settling, IAE, SSE change with the load) beside the seed's own numbers, and
    /// writes tracking.csv, tracking.json and tracking.html.
    Tracking {
        /// Randomised trials.
        #[arg(long, default_value_t = 20)]
        trials: usize,
        /// Seed of the randomisation (same seed, same table).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Drive parameters (default: the embedded assets/hands/finger_drive.toml).
        #[arg(long, value_name = "FILE.toml")]
        drive: Option<PathBuf>,
        /// An (e, de) → du rule base instead of seed 003's (e.g. from `gauntlet mine tune`).
        #[arg(long, value_name = "FILE.fll")]
        rules: Option<PathBuf>,
        /// Rounds of the coordinate search that tunes both controllers.
        #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(0..=12))]
        tuning_rounds: u32,
        /// Where the CSV, JSON and HTML go.
        #[arg(long, value_name = "DIR", default_value = "runs/experiment-tracking")]
        out: PathBuf,
        /// Print the summary as JSON instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// Seed 001's three autonomous grasps (Fig. 10: a small bar by the fingertips, a bottle by
    /// a cylindrical power grasp, a ball by the fingertips) with the HIT/DLR hand in contact
    /// physics at 1 kHz: preshape, approach, close, lift 0.1 m, hold — each under seed 001's
    /// parallel torque/position autograsp and under full teleoperation with hand tremor. Prints
    /// held or not, rise, drops, slips, joint switches and the holding torque's mean and
    /// standard deviation; writes Fig. 11's joint angles and torques as autograsp.csv.
    Autograsp {
        /// The operator's tremor under teleoperation (standard deviation, rad).
        #[arg(long, default_value_t = 0.02)]
        tremor: f64,
        /// Seed of the tremor.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Where autograsp.csv goes.
        #[arg(long, value_name = "DIR", default_value = "runs/experiment-autograsp")]
        out: PathBuf,
        /// Also run every trial with the palm misplaced by −MM, 0 and +MM along the table's x
        /// and y (nine placements) and report how many held (0: not run; 9× the trials).
        #[arg(long, value_name = "MM", default_value_t = 0.0)]
        placement_error: f64,
        /// Print the table as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Subcommand)]
pub enum MineCommand {
    /// Find grasp types in glove postures: PCA, then k-means in PCA space. Reads recordings
    /// (every glove JointState topic ending in --topic-suffix) or CSV files of postures.
    Grasps {
        /// Recordings (.mcap) or CSV files (a header, numeric columns).
        #[arg(required = true, value_name = "FILE")]
        files: Vec<PathBuf>,
        /// Which glove topics of a recording: /glove/<hand>/<this> (the calibrated postures by
        /// default, comparable across operators; `/raw` for the sensor readings).
        #[arg(long, default_value = "/normalised")]
        topic_suffix: String,
        /// Principal components kept.
        #[arg(long, default_value_t = 3)]
        components: usize,
        /// Grasp types (clusters).
        #[arg(long, short, default_value_t = 3)]
        k: usize,
        /// Seed of k-means++.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Write every posture's grasp type and coordinates here.
        #[arg(long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
    },
    /// Association rules (apriori) from a CSV of categorical columns, e.g. object features,
    /// grasp type and grip-force set-point per trial; sorted by lift.
    Rules {
        /// The table.
        #[arg(value_name = "FILE.csv")]
        file: PathBuf,
        /// Least support of an itemset.
        #[arg(long, default_value_t = 0.1)]
        min_support: f64,
        /// Least confidence of a rule.
        #[arg(long, default_value_t = 0.7)]
        min_confidence: f64,
        /// Rules printed.
        #[arg(long, default_value_t = 20)]
        top: usize,
    },
    /// Tune the (e, de) rule base from a tracking experiment's scans (the cells where tracking
    /// was poor get adjusted consequents), write it, and print the tracking table with the
    /// original and the tuned rules.
    Tune {
        /// The scans: `fuzzy_scans.csv` of `gauntlet experiment tracking`.
        #[arg(long, value_name = "FILE.csv")]
        scans: PathBuf,
        /// The rule base to tune (default: seed 003's).
        #[arg(long, value_name = "FILE.fll")]
        rules: Option<PathBuf>,
        /// How many of the worst cells to adjust.
        #[arg(long, default_value_t = 3)]
        cells: usize,
        /// Trials of each tracking run.
        #[arg(long, default_value_t = 10)]
        trials: usize,
        /// Seed of the tracking runs.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Where the tuned rule base goes.
        #[arg(long, value_name = "FILE.fll", default_value = "runs/tuned_e_de.fll")]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
pub enum FuzzyCommand {
    /// Evaluate an FLL (or `.fis`) engine on CSV from stdin (header = input names); write inputs and
    /// outputs as CSV to stdout, like fuzzylite's batch mode.
    Eval {
        /// The FLL file.
        file: PathBuf,
        /// Samples of the integral defuzzifiers (default: the file's, else fuzzylite's 1000).
        #[arg(long, value_name = "N")]
        resolution: Option<usize>,
        /// Compute the centroid analytically (piecewise-linear terms only).
        #[arg(long, conflicts_with = "resolution")]
        exact: bool,
    },
    /// Sample an engine's control surface over two inputs (the others held fixed): CSV, and
    /// an SVG of the membership functions and the surface (seed 000 Figs. 8–10).
    Surface {
        /// The FLL file.
        file: PathBuf,
        /// Input along x (default: the first).
        #[arg(long)]
        x: Option<String>,
        /// Input along y (default: the second).
        #[arg(long)]
        y: Option<String>,
        /// Output to plot (default: the first).
        #[arg(long)]
        output: Option<String>,
        /// Grid points per axis.
        #[arg(long, default_value_t = 41)]
        points: usize,
        /// Hold another input at a value: `--at name=value` (default: its range's middle).
        #[arg(long, value_name = "NAME=VALUE")]
        at: Vec<String>,
        /// Write the CSV here (default: stdout).
        #[arg(long, value_name = "FILE")]
        csv: Option<PathBuf>,
        /// Write the SVG here.
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
    },
    /// Convert between FLL and MATLAB FIS (by the files' extensions).
    Convert {
        /// Engine to read (`.fll` or `.fis`).
        from: PathBuf,
        /// Engine to write (`.fll` or `.fis`).
        to: PathBuf,
    },
    /// Compile an engine to a lookup table (multilinear interpolation), write it as CSV and
    /// print its measured worst-case error.
    Compile {
        /// The FLL file.
        file: PathBuf,
        /// Grid points per input: one number for all, or one per input (`33,17`).
        #[arg(long, default_value = "65")]
        points: String,
        /// Write the table here (default: stdout).
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
}

#[derive(clap::Args)]
pub struct ChainArgs {
    /// The robot description.
    #[arg(long, value_name = "FILE")]
    pub urdf: PathBuf,
    /// First link of the chain.
    #[arg(long, default_value = "base_link")]
    pub base: String,
    /// Last link of the chain.
    #[arg(long, default_value = "tcp")]
    pub tip: String,
}

#[derive(Subcommand)]
pub enum KinCommand {
    /// Joint values on stdin (CSV, one column per joint: named by the joints' names, or in
    /// chain order), tip poses `x,y,z,qx,qy,qz,qw` on stdout (m, unit quaternion).
    Fk {
        #[command(flatten)]
        chain: ChainArgs,
    },
    /// Tip poses on stdin (CSV `x,y,z,qx,qy,qz,qw`), joint values, `converged` (1/0),
    /// `residual_m` and `residual_rad` on stdout. Damped least squares with adaptive damping.
    ///
    /// A row may give its own start in `start_<joint>` columns, one for every joint (e.g. the
    /// robot's current configuration, as a teleoperation loop would); without them each row
    /// starts from the previous row's solution (the first from the joints' mid-range). If that
    /// start does not converge, five fallback shapes (mid-range, elbow up and down, shoulder
    /// left and right) and then up to `--restarts` random configurations are tried; the first
    /// that converges is returned, else the closest. Any other column is an error.
    Ik {
        #[command(flatten)]
        chain: ChainArgs,
        /// Iterations per start.
        #[arg(long, default_value_t = 100)]
        iterations: usize,
        /// Position tolerance, m.
        #[arg(long, default_value_t = 1e-5)]
        tolerance_m: f64,
        /// Orientation tolerance, rad.
        #[arg(long, default_value_t = 1e-4)]
        tolerance_rad: f64,
        /// Random restarts after the given and fallback starts (deterministic: the same input
        /// gives the same output).
        #[arg(long, default_value_t = 32)]
        restarts: usize,
        /// Add a `solve_us` column: each row's solve time, µs.
        #[arg(long)]
        time: bool,
    },
    /// Print one of the shipped hands (`hit-dlr`, `sah`, `sdh`) as URDF: a link per joint,
    /// coupled joints as `<mimic>`, a `<finger>_tip` link per fingertip — for Pinocchio, RViz,
    /// Foxglove or a retargeting library.
    HandUrdf {
        /// The hand.
        hand: String,
    },
    /// Seed 001's Cartesian fingertip mapping, offline: a human hand's degrees of freedom on
    /// stdin (CSV, rad; a column per degree of freedom, named as the human model names them or
    /// unnamed in its order), the robot hand's on stdout, then each paired fingertip's target
    /// `<finger>_x,_y,_z` (palm frame, m) and the distance left to it `<finger>_error_m`. Rows
    /// are consecutive steps (each warm-starts from the last). Fingers pair by name; a robot
    /// finger without a human namesake holds. tools/retarget_vs_dex.py feeds the same targets
    /// to dex-retargeting.
    Retarget {
        /// The robot hand (`hit-dlr`, `sah`, `sdh`).
        robot: String,
        /// The human hand's kinematics: one of the shipped hands, scaled by --human-scale
        /// (`human`: the SAH's kinematics at human size with human finger ranges).
        #[arg(long, default_value = "human")]
        human: String,
        /// Scale of the human model.
        #[arg(long, default_value_t = 1.0)]
        human_scale: f64,
        /// Low-pass corner on the robot's degrees of freedom, Hz (`inf`: none).
        #[arg(long, default_value_t = f64::INFINITY)]
        cutoff_hz: f64,
        /// The rows' period (the filter's step), s.
        #[arg(long, default_value_t = 1e-3)]
        dt_s: f64,
        /// Add a `step_us` column: each row's step time, µs.
        #[arg(long)]
        time: bool,
    },
}

#[derive(Subcommand)]
pub enum SignalCommand {
    /// Butterworth low-pass every column of CSV from stdin (with a header) to stdout.
    Lowpass {
        /// Filter order.
        #[arg(long, default_value_t = 2)]
        order: usize,
        /// Cut-off frequency, Hz.
        #[arg(long, default_value_t = 5.0)]
        cutoff: f64,
        /// Sample rate, Hz.
        #[arg(long, default_value_t = 90.0)]
        rate: f64,
        /// Start from steady state at the first row instead of from zero (scipy's sosfilt
        /// starts from zero).
        #[arg(long)]
        prime: bool,
    },
}

/// `gauntlet run`'s scenario argument, naming every registered scenario.
fn scenario_help() -> String {
    let names: Vec<String> = gauntlet_scenarios::all()
        .map(|(_, n)| format!("`{}`", n.name))
        .collect();
    format!(
        "Scenario: {} (`--list` says what each is)",
        names.join(", ")
    )
}

/// `--fault`'s help, with each registered scenario's devices.
pub(crate) fn fault_help() -> String {
    format!(
        "Inject a fault, to see what the arms and the recording do (repeatable): \
         `DEVICE:KIND[=VALUE]@FROM[-UNTIL]`, times in s. Devices: {}. Kinds: vanish, silence \
         (lose-lock), stutter=N, flood=N, nan, jump=S, drop=N, delay=S, duplicate, reorder; \
         disconnect, protective-stop (arms); disk-full=BYTES (recording). E.g. \
         `--fault right-glove:nan@10-10.5`.",
        gauntlet_scenarios::fault_devices_help()
    )
}

/// `--controller`: seed 000's joint-velocity controllers (the scenario's `ControllerKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ControllerArg {
    /// Seed 000 Table 2, Mamdani, centroid (Eq. 3).
    Fuzzy,
    /// Seed 000 Eq. (4).
    Piecewise,
}

impl From<ControllerArg> for gauntlet_scenarios::config::ControllerKind {
    fn from(c: ControllerArg) -> Self {
        match c {
            ControllerArg::Fuzzy => Self::Fuzzy,
            ControllerArg::Piecewise => Self::Piecewise,
        }
    }
}

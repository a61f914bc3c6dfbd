//! `mace vop solve INSTANCE.json`: reads a budgeted vehicle-orienteering instance (the
//! problem a MACE robot solves at a communication window), solves it with the heuristic the
//! simulation uses (with the slack fallback when the file gives `slack`), and prints the
//! route, prize, length, budget, kind and solve time, as text or with `--json`. It only
//! reads the file and formats; the solving lives in `mace_core::orienteering`.
//!
//! The instance format is documented in `mace_core::orienteering::instance`; a ready
//! example is `docs/examples/vop_example.json`:
//!
//! ```text
//! mace vop solve docs/examples/vop_example.json
//! mace vop solve docs/examples/vop_example.json --json --exact
//! ```

use anyhow::{Context, Result, bail};
use clap::{Args, Subcommand};
use mace_core::orienteering::{
    InstanceFile, RouteKind, Solution, SolveOptions, VopWorkspace, parse_instance, solve_exact,
};
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// `mace vop`: the orienteering solver on its own, for checking and tuning detour plans.
#[derive(Debug, Args)]
pub struct VopArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: VopCommand,
}

/// Subcommands of `mace vop`.
#[derive(Debug, Subcommand)]
pub enum VopCommand {
    /// Solve one instance file and print the route.
    Solve(SolveArgs),
}

/// Arguments of `mace vop solve`.
#[derive(Debug, Args)]
pub struct SolveArgs {
    /// The instance, as JSON (see docs/examples/vop_example.json).
    pub instance: PathBuf,
    /// Print one machine-readable JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Slack for the fallback (same unit as the distances) [default: the file's `slack`, or
    /// no fallback].
    #[arg(long, value_name = "LENGTH")]
    pub slack: Option<f64>,
    /// How many of the nearest sinks to try [default: the file's `max_sinks`, or 3].
    #[arg(long, value_name = "N")]
    pub max_sinks: Option<usize>,
    /// Also run the exact solver (at most 16 prize nodes) and report the heuristic's share
    /// of the optimal prize.
    #[arg(long)]
    pub exact: bool,
}

/// Runs `mace vop …`, printing to `out`.
///
/// # Errors
/// An unreadable file, an invalid instance or bad option values (all bad input), each as
/// one message naming the file; a failed write to `out`.
pub fn run_to(args: &VopArgs, out: &mut dyn Write) -> Result<()> {
    match &args.command {
        VopCommand::Solve(solve) => solve_command(solve, out),
    }
}

/// What one solve produced, ready to print.
struct Report<'a> {
    path: &'a Path,
    file: InstanceFile,
    solution: Option<Solution>,
    elapsed: Duration,
    /// `Some(optimum)` when `--exact` was given (`Some(None)`: no feasible route).
    exact: Option<Option<Solution>>,
}

fn solve_command(args: &SolveArgs, out: &mut dyn Write) -> Result<()> {
    let path = args.instance.as_path();
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read instance {}", path.display()))?;
    let mut file = parse_instance(&text).with_context(|| format!("{}", path.display()))?;
    if let Some(slack) = args.slack {
        if !(slack.is_finite() && slack >= 0.0) {
            bail!("--slack {slack}: must be a finite number ≥ 0");
        }
        file.slack = Some(slack);
    }
    if let Some(max_sinks) = args.max_sinks {
        if max_sinks == 0 {
            bail!("--max-sinks 0: at least one sink must be tried");
        }
        file.options = SolveOptions { max_sinks };
    }

    let mut workspace = VopWorkspace::new();
    let start = Instant::now();
    let solution = match file.slack {
        Some(slack) => workspace.plan_detour(&file.instance, &file.options, slack),
        None => workspace.solve(&file.instance, &file.options),
    };
    let elapsed = start.elapsed();
    let exact = if args.exact {
        let optimum =
            solve_exact(&file.instance).with_context(|| format!("{}: --exact", path.display()))?;
        Some(optimum)
    } else {
        None
    };
    let report = Report { path, file, solution, elapsed, exact };
    if args.json { print_json(&report, out) } else { print_text(&report, out) }
}

/// A prize, length or budget for the text report: at most two decimals, trailing zeros
/// dropped (`154.57`, `15`, `0.5`). `--json` keeps every digit.
fn num(v: f64) -> String {
    let text = format!("{v:.2}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" { "0".to_string() } else { text.to_string() }
}

fn print_text(r: &Report<'_>, out: &mut dyn Write) -> Result<()> {
    let inst = &r.file.instance;
    writeln!(
        out,
        "instance    {}: {} nodes, {} prize nodes, {} sinks",
        r.path.display(),
        inst.len(),
        inst.prize_nodes().len(),
        inst.sinks().len()
    )?;
    let slack = r.file.slack.map_or(String::new(), |s| format!(" (slack {})", num(s)));
    writeln!(out, "budget      {}{slack}", num(inst.budget()))?;
    match &r.solution {
        Some(s) => {
            let kind = match s.kind {
                RouteKind::Budgeted => "budgeted (within the budget)",
                RouteKind::Slack => "slack (no route fits the budget; nearest sink alone)",
            };
            let route: Vec<String> = s.route.iter().map(usize::to_string).collect();
            writeln!(out, "kind        {kind}")?;
            writeln!(out, "route       {}", route.join(" -> "))?;
            writeln!(out, "prize       {}", num(s.prize))?;
            writeln!(out, "length      {}", num(s.length))?;
        }
        None => {
            let why = if r.file.slack.is_some() {
                "no route: no sink reachable within budget + slack"
            } else {
                "no route: no sink reachable within the budget"
            };
            writeln!(out, "kind        none ({why})")?;
        }
    }
    writeln!(out, "solve time  {:.1} µs", r.elapsed.as_secs_f64() * 1e6)?;
    if let Some(optimum) = &r.exact {
        match optimum {
            Some(e) => {
                let share = r.solution.as_ref().map_or(0.0, |s| share(s, e));
                writeln!(
                    out,
                    "exact       prize {} length {} (heuristic {:.1} % of optimal)",
                    num(e.prize),
                    num(e.length),
                    100.0 * share
                )?;
            }
            None => writeln!(out, "exact       no route within the budget")?,
        }
    }
    Ok(())
}

fn print_json(r: &Report<'_>, out: &mut dyn Write) -> Result<()> {
    let inst = &r.file.instance;
    let mut value = json!({
        "instance": r.path.display().to_string(),
        "feasible": r.solution.is_some(),
        "kind": r.solution.as_ref().map(|s| s.kind),
        "route": r.solution.as_ref().map(|s| &s.route),
        "prize": r.solution.as_ref().map(|s| s.prize),
        "length": r.solution.as_ref().map(|s| s.length),
        "budget": inst.budget(),
        "slack": r.file.slack,
        "max_sinks": r.file.options.max_sinks,
        "solve_time_us": r.elapsed.as_secs_f64() * 1e6,
    });
    if let Some(optimum) = &r.exact {
        value["exact"] = json!({
            "feasible": optimum.is_some(),
            "route": optimum.as_ref().map(|e| &e.route),
            "prize": optimum.as_ref().map(|e| e.prize),
            "length": optimum.as_ref().map(|e| e.length),
        });
    }
    writeln!(out, "{value}")?;
    Ok(())
}

/// The heuristic's prize as a fraction of the optimum's (1 when both are 0).
fn share(heuristic: &Solution, optimum: &Solution) -> f64 {
    if optimum.prize > 0.0 { heuristic.prize / optimum.prize } else { 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples/vop_example.json")
    }

    fn solve_args(instance: PathBuf) -> SolveArgs {
        SolveArgs { instance, json: false, slack: None, max_sinks: None, exact: false }
    }

    fn run_solve(args: SolveArgs) -> Result<String> {
        let mut out = Vec::new();
        run_to(&VopArgs { command: VopCommand::Solve(args) }, &mut out)?;
        Ok(String::from_utf8(out).expect("output is UTF-8"))
    }

    #[test]
    fn solves_the_shipped_example_as_text() {
        let text = run_solve(solve_args(example())).unwrap();
        assert!(text.contains("14 nodes, 10 prize nodes, 3 sinks"), "{text}");
        assert!(text.contains("kind        budgeted"), "{text}");
        assert!(text.contains("route       0 -> "), "{text}");
        assert!(text.contains("solve time"), "{text}");
    }

    #[test]
    fn json_output_is_one_parseable_object_with_the_exact_comparison() {
        let mut args = solve_args(example());
        args.json = true;
        args.exact = true;
        let text = run_solve(args).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["feasible"], true);
        assert_eq!(v["kind"], "budgeted");
        assert_eq!(v["budget"], 160.0);
        let route = v["route"].as_array().unwrap();
        assert_eq!(route[0], 0);
        assert!(v["length"].as_f64().unwrap() <= 160.0);
        assert!(v["prize"].as_f64().unwrap() <= v["exact"]["prize"].as_f64().unwrap() + 1e-9);
    }

    #[test]
    fn numbers_round_to_two_decimals() {
        assert_eq!(num(154.5739363706902), "154.57");
        assert_eq!(num(15.0), "15");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(-0.001), "0");
    }

    #[test]
    fn slack_override_turns_an_infeasible_budget_into_a_slack_route() {
        // The nearest sink of the example is ~110 away; --max-sinks and --slack apply.
        let dir = std::env::temp_dir().join(format!("mace-vop-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tight.json");
        let text = std::fs::read_to_string(example()).unwrap();
        std::fs::write(&path, text.replace("\"budget\": 160.0", "\"budget\": 100.0")).unwrap();
        let mut args = solve_args(path.clone());
        args.json = true;
        args.slack = Some(20.0);
        args.max_sinks = Some(1);
        let v: serde_json::Value = serde_json::from_str(&run_solve(args).unwrap()).unwrap();
        assert_eq!(v["kind"], "slack");
        assert_eq!(v["route"], json!([0, 11]));
        assert_eq!(v["max_sinks"], 1);
        let mut args = solve_args(path.clone());
        args.slack = Some(1.0);
        let text = run_solve(args).unwrap();
        assert!(text.contains("kind        none (no route"), "{text}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_input_errors_name_the_file_on_one_line() {
        let missing = PathBuf::from("/nonexistent/vop.json");
        let e = run_solve(solve_args(missing)).unwrap_err();
        let msg = format!("{e:#}");
        assert!(msg.starts_with("cannot read instance /nonexistent/vop.json: "), "{msg}");
        assert!(!msg.contains('\n'), "{msg}");

        let dir = std::env::temp_dir().join(format!("mace-vop-bad-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bad.json");
        std::fs::write(
            &path,
            r#"{"source": 0, "sinks": [9], "budget": 1, "prizes": [0, 0],
            "coordinates": [[0, 0], [1, 1]]}"#,
        )
        .unwrap();
        let msg = format!("{:#}", run_solve(solve_args(path.clone())).unwrap_err());
        assert_eq!(msg, format!("{}: sink 9 out of range (2 nodes)", path.display()));
        std::fs::write(&path, "{ not json").unwrap();
        let msg = format!("{:#}", run_solve(solve_args(path.clone())).unwrap_err());
        assert!(msg.starts_with(&format!("{}: bad JSON: ", path.display())), "{msg}");
        assert!(!msg.contains('\n'), "{msg}");
        let mut args = solve_args(example());
        args.slack = Some(-1.0);
        assert!(run_solve(args).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! `heli`: the command-line tool of HeliElastic. This file dispatches to the commands, one module
//! each (a new command is a new module and one row of [`COMMANDS`]), and answers `heli --help`,
//! `heli help COMMAND` and `heli --version`; `heli COMMAND --help` is the command's own.

mod linearize;
mod model_description;
mod options;
mod simulate;
mod trim;

use std::process::ExitCode;

/// A command: its name, its arguments as the usage shows them, one line on what it does, its
/// help and its entry point.
struct Command {
    name: &'static str,
    args: &'static str,
    summary: &'static str,
    help: fn() -> String,
    run: fn(&[String]) -> Result<(), String>,
}

const COMMANDS: &[Command] = &[
    Command { name: "trim", args: "[OPTIONS]", summary: trim::SUMMARY, help: trim::help, run: trim::run },
    Command {
        name: "simulate",
        args: "SCENARIO [OPTIONS]",
        summary: simulate::SUMMARY,
        help: simulate::help,
        run: simulate::run,
    },
    Command {
        name: "linearize",
        args: "--speed A[:B[:STEP]] --out DIR [OPTIONS]",
        summary: linearize::SUMMARY,
        help: linearize::help,
        run: linearize::run,
    },
    Command {
        name: "model-description",
        args: "",
        summary: model_description::SUMMARY,
        help: model_description::help,
        run: model_description::run,
    },
];

fn version() -> String {
    format!("heli {}", env!("CARGO_PKG_VERSION"))
}

fn help() -> String {
    let usage = |c: &Command| format!("heli {} {}", c.name, c.args).trim_end().to_string();
    let width = COMMANDS.iter().map(|c| usage(c).len()).max().unwrap_or(0);
    let mut s = format!(
        "{}: HeliElastic, helicopter flight dynamics (UH-60A) with elastic main-rotor blades\n\nCOMMANDS:\n",
        version()
    );
    for c in COMMANDS {
        s += &format!("  {:width$}  {}\n", usage(c), c.summary);
    }
    s += &format!(
        "\n  {:width$}  the options of a command, each with its unit (also heli COMMAND --help)\n  \
         {:width$}  the version\n  {:width$}  this text\n\n\
         Units are SI (m, s, kg, rad, N) unless an option names another one.\n",
        "heli help COMMAND", "heli --version", "heli --help"
    );
    s
}

fn command(name: &str) -> Result<&'static Command, String> {
    COMMANDS.iter().find(|c| c.name == name).ok_or_else(|| format!("unknown command `{name}`; see heli --help"))
}

fn run(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        None | Some("--help") | Some("-h") => print!("{}", help()),
        Some("help") => match args.get(1) {
            None => print!("{}", help()),
            Some(name) => print!("{}", (command(name)?.help)()),
        },
        Some("--version") | Some("-V") => println!("{}", version()),
        Some(name) => return (command(name)?.run)(&args[1..]),
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("heli: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_command_is_listed_and_has_its_own_help() {
        let top = help();
        for c in COMMANDS {
            assert!(top.contains(c.summary), "{} missing from heli --help", c.name);
            let h = (c.help)();
            assert!(h.starts_with(&format!("heli {}: ", c.name)), "{}", h);
            assert!(h.contains("-h, --help"));
        }
        assert!(command("simulate --help").is_err());
        assert_eq!(command("linearise").err().unwrap(), "unknown command `linearise`; see heli --help");
    }

    #[test]
    fn help_is_not_an_argument() {
        // `heli simulate --help` once read `--help` as the scenario's name
        let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        for c in ["trim", "simulate", "linearize", "model-description"] {
            assert_eq!(run(&args(&[c, "--help"])), Ok(()));
            assert_eq!(run(&args(&["help", c])), Ok(()));
        }
        assert!(run(&args(&["simulate", "--rigid", "collective-step"])).is_err());
        assert!(run(&args(&["simulate", "wind-shear", "--blade-frequency", "60"])).is_err());
    }
}

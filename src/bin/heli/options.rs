//! The command line of one command: its options as a table (flag, value, meaning with unit, what
//! it sets), parsed and rendered as help from that one table, and the model options that several
//! commands share.

use helielastic::physics::aircraft::Aircraft;
use helielastic::vocabulary::{IntegratorKind, Parameters};
use std::path::Path;

/// One option of a command.
pub struct Opt<S> {
    /// `--name`.
    pub flag: &'static str,
    /// The placeholder of its value in the help (`None`: a switch without a value).
    pub value: Option<&'static str>,
    /// What it means, with its unit and default.
    pub help: String,
    /// Applies it to the command's settings (a switch receives "").
    pub apply: Box<Apply<S>>,
}

/// What an option does to the settings `S` of its command, given its value.
pub type Apply<S> = dyn Fn(&mut S, &str) -> Result<(), String>;

impl<S> Opt<S> {
    /// An option with a value.
    pub fn value(
        flag: &'static str,
        value: &'static str,
        help: impl Into<String>,
        apply: impl Fn(&mut S, &str) -> Result<(), String> + 'static,
    ) -> Opt<S> {
        Opt { flag, value: Some(value), help: help.into(), apply: Box::new(apply) }
    }

    /// A switch.
    pub fn switch(flag: &'static str, help: impl Into<String>, set: impl Fn(&mut S) + 'static) -> Opt<S> {
        Opt {
            flag,
            value: None,
            help: help.into(),
            apply: Box::new(move |s, _| {
                set(s);
                Ok(())
            }),
        }
    }
}

/// What a command line asks for.
pub enum Parsed {
    /// Run the command with these positional arguments (the options are applied).
    Run(Vec<String>),
    /// `--help` or `-h` was given: the caller prints its help.
    Help,
}

/// Applies the options of `args` to `settings` in the order given (a repeated option: the last
/// one wins) and collects the positional arguments. `--flag VALUE` and `--flag=VALUE` are both
/// accepted; an unknown option or a missing value is refused, naming it.
pub fn parse<S>(command: &str, args: &[String], opts: &[Opt<S>], settings: &mut S) -> Result<Parsed, String> {
    let mut positional = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg == "--help" || arg == "-h" {
            return Ok(Parsed::Help);
        }
        if !arg.starts_with('-') || arg.len() == 1 {
            positional.push(arg.clone());
            continue;
        }
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) => (f, Some(v)),
            None => (arg.as_str(), None),
        };
        let opt = opts
            .iter()
            .find(|o| o.flag == flag)
            .ok_or_else(|| format!("{command}: unknown option `{flag}`; see heli help {command}"))?;
        let value = match (opt.value, inline) {
            (None, None) => "",
            (None, Some(_)) => return Err(format!("{command}: {flag} takes no value")),
            (Some(_), Some(v)) => v,
            (Some(name), None) => {
                it.next().ok_or_else(|| format!("{command}: {flag} needs a value ({flag} {name})"))?.as_str()
            }
        };
        (opt.apply)(settings, value).map_err(|e| format!("{command}: {flag}: {e}"))?;
    }
    Ok(Parsed::Run(positional))
}

/// The help of a command: what it does, its usage, every option with its value and unit, then
/// `more` (what it writes).
pub fn help<S>(about: &str, usage: &str, opts: &[Opt<S>], more: &str) -> String {
    let width = opts.iter().map(|o| label(o).chars().count()).max().unwrap_or(0).max("-h, --help".len());
    let mut s = format!("{about}\n\nUSAGE:\n  {usage}\n\nOPTIONS:\n");
    for o in opts {
        for (i, l) in o.help.lines().flat_map(|l| wrap(l, LINE.saturating_sub(4 + width).max(30))).enumerate() {
            let first = if i == 0 { label(o) } else { String::new() };
            s += &format!("  {first:width$}  {l}\n");
        }
    }
    s += &format!("  {:width$}  this text\n", "-h, --help");
    if !more.is_empty() {
        s += &format!("\n{more}");
    }
    s
}

/// The width of the help's lines.
const LINE: usize = 100;

/// `text` in lines of at most `width` characters, broken at spaces (a longer word stays whole).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let last = lines.last_mut().expect("one line at least");
        if last.is_empty() {
            last.push_str(word);
        } else if last.chars().count() + 1 + word.chars().count() <= width {
            last.push(' ');
            last.push_str(word);
        } else {
            lines.push(word.to_string());
        }
    }
    lines
}

fn label<S>(o: &Opt<S>) -> String {
    match o.value {
        Some(v) => format!("{} {v}", o.flag),
        None => o.flag.to_string(),
    }
}

/// A real number.
pub fn number(value: &str) -> Result<f64, String> {
    value.parse::<f64>().map_err(|_| format!("`{value}` is not a number"))
}

/// A whole number.
pub fn whole(value: &str) -> Result<i32, String> {
    value.parse::<i32>().map_err(|_| format!("`{value}` is not a whole number"))
}

/// The model a command runs: the parameters (validated after parsing) and the aircraft.
pub struct Model {
    pub params: Parameters,
    pub aircraft: Aircraft,
}

impl Default for Model {
    fn default() -> Model {
        Model { params: Parameters::default(), aircraft: Aircraft::uh60a() }
    }
}

/// The settings of a command that runs the model.
pub trait HasModel {
    fn model(&mut self) -> &mut Model;
}

/// The defaults of the model's parameters (the FMU's start values), as the help quotes them.
fn defaults() -> Parameters {
    Parameters::default()
}

/// A real-valued parameter of the model.
fn real<S: HasModel>(flag: &'static str, value: &'static str, help: String, set: fn(&mut Parameters, f64)) -> Opt<S> {
    Opt::value(flag, value, help, move |s: &mut S, v| {
        set(&mut s.model().params, number(v)?);
        Ok(())
    })
}

/// An integer parameter of the model.
fn integer<S: HasModel>(
    flag: &'static str,
    value: &'static str,
    help: String,
    set: fn(&mut Parameters, i32),
) -> Opt<S> {
    Opt::value(flag, value, help, move |s: &mut S, v| {
        set(&mut s.model().params, whole(v)?);
        Ok(())
    })
}

/// `--blade-frequency W`, described by `help`.
pub fn blade_frequency<S: HasModel>(help: String) -> Opt<S> {
    real("--blade-frequency", "W", help, |p, x| p.blade_frequency = x)
}

/// The blade frequency as most commands describe it.
pub fn blade_frequency_help() -> String {
    format!(
        "rotating frequency of the elastic blade's tuned flap mode (the clamped blade's first, the hinged blade's \
         first elastic one), rad/s; 0 = the blade's own stiffness (default {})",
        defaults().blade_frequency
    )
}

/// `--rigid`.
pub fn rigid<S: HasModel>() -> Opt<S> {
    Opt::switch("--rigid", "the articulated rigid blade (1.035/rev) instead of the elastic blade", |s: &mut S| {
        s.model().params.elastic_blade = false
    })
}

/// `--root clamped|hinged` (the FMU's `blade_root`).
pub fn root<S: HasModel>() -> Opt<S> {
    let help = "root of the elastic blade (docs/model.md §3): clamped (the paper's cantilever, default) or hinged \
                (at the aircraft file's flap hinge, with its hinge spring; blade_frequency then sets mode 2, \
                the first elastic mode: give --blade-frequency 0 for the blade's own stiffness)";
    Opt::value("--root", "clamped|hinged", help, |s: &mut S, v| {
        s.model().params.blade_root = match v {
            "clamped" | "0" => 0,
            "hinged" | "1" => 1,
            o => return Err(format!("`{o}`: use clamped or hinged")),
        };
        Ok(())
    })
}

/// `--modes N` (the FMU's `blade_modes`).
pub fn modes<S: HasModel>() -> Opt<S> {
    let help = format!(
        "flap modes of the elastic main-rotor blade, 1 to 4, each in multi-blade coordinates (default {})",
        defaults().blade_modes
    );
    integer("--modes", "N", help, |p, n| p.blade_modes = n)
}

/// `--nr N`.
pub fn nr<S: HasModel>() -> Opt<S> {
    let help = format!("main-rotor span segments of the blade-element summation (default {})", defaults().nr);
    integer("--nr", "N", help, |p, n| p.nr = n)
}

/// `--nw N`.
pub fn nw<S: HasModel>() -> Opt<S> {
    let help = format!("main-rotor azimuth stations of the blade-element summation (default {})", defaults().nw);
    integer("--nw", "N", help, |p, n| p.nw = n)
}

/// `--mass KG`.
pub fn mass<S: HasModel>() -> Opt<S> {
    real("--mass", "KG", format!("gross mass, kg (default {})", defaults().mass), |p, x| p.mass = x)
}

/// `--altitude M`.
pub fn altitude<S: HasModel>() -> Opt<S> {
    let help = format!("altitude (ISA), m (default {})", defaults().initial_altitude);
    real("--altitude", "M", help, |p, x| p.initial_altitude = x)
}

/// `--rotor-speed W`.
pub fn rotor_speed<S: HasModel>() -> Opt<S> {
    let help = format!("main-rotor speed, rad/s (default {})", defaults().rotor_speed);
    real("--rotor-speed", "W", help, |p, x| p.rotor_speed = x)
}

/// `--aircraft FILE`.
pub fn aircraft<S: HasModel>() -> Opt<S> {
    let help = "aircraft data file, JSON in the form of resources/uh60a.json (default: the bundled UH-60A)";
    Opt::value("--aircraft", "FILE", help, |s: &mut S, v| {
        s.model().aircraft = Aircraft::from_file(Path::new(v))?;
        Ok(())
    })
}

/// `--integrator I`.
pub fn integrator<S: HasModel>() -> Opt<S> {
    let help = "time integration scheme (docs/model.md §11):\n\
                0 or newmark: Newmark + Dormand-Prince 5(4), iterated staggered (default)\n\
                1 or dopri: one Dormand-Prince 5(4) over all states (the reference)\n\
                2 or newmark-bs: linearised Newmark + Bogacki-Shampine 3(2), the real-time scheme";
    Opt::value("--integrator", "I", help, |s: &mut S, v| {
        s.model().params.integrator = match v {
            "0" | "newmark" => IntegratorKind::NewmarkDormandPrince,
            "1" | "dopri" => IntegratorKind::DormandPrince,
            "2" | "newmark-bs" => IntegratorKind::NewmarkBogackiShampine,
            o => return Err(format!("`{o}`: use 0 (newmark), 1 (dopri) or 2 (newmark-bs)")),
        };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct S {
        model: Model,
        x: f64,
    }
    impl HasModel for S {
        fn model(&mut self) -> &mut Model {
            &mut self.model
        }
    }
    fn opts() -> Vec<Opt<S>> {
        vec![
            Opt::value("--x", "X", "x, m", |s: &mut S, v| {
                s.x = number(v)?;
                Ok(())
            }),
            rigid(),
            nr(),
        ]
    }
    fn args(a: &[&str]) -> Vec<String> {
        a.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn options_apply_in_order_and_positionals_are_kept() {
        let mut s = S::default();
        let Parsed::Run(pos) =
            parse("t", &args(&["a", "--x", "1.5", "--rigid", "b", "--x=2", "--nr", "12"]), &opts(), &mut s).unwrap()
        else {
            panic!("no help asked")
        };
        assert_eq!(pos, ["a", "b"]);
        assert_eq!(s.x, 2.0);
        assert!(!s.model.params.elastic_blade);
        assert_eq!(s.model.params.nr, 12);
    }

    #[test]
    fn help_wins_and_bad_options_are_refused_naming_them() {
        let mut s = S::default();
        assert!(matches!(parse("t", &args(&["--x", "1", "--help"]), &opts(), &mut s), Ok(Parsed::Help)));
        assert!(matches!(parse("t", &args(&["-h"]), &opts(), &mut s), Ok(Parsed::Help)));
        let err = |a: &[&str]| match parse("t", &args(a), &opts(), &mut S::default()) {
            Err(e) => e,
            Ok(_) => panic!("{a:?} accepted"),
        };
        assert_eq!(err(&["--y"]), "t: unknown option `--y`; see heli help t");
        assert_eq!(err(&["--x"]), "t: --x needs a value (--x X)");
        assert_eq!(err(&["--x", "fast"]), "t: --x: `fast` is not a number");
        assert_eq!(err(&["--nr", "10.5"]), "t: --nr: `10.5` is not a whole number");
        assert_eq!(err(&["--rigid=yes"]), "t: --rigid takes no value");
    }

    fn words(s: &str) -> String {
        s.split_whitespace().collect::<Vec<_>>().join(" ")
    }

    #[test]
    fn help_wraps_at_word_boundaries() {
        assert_eq!(wrap("aa bb cc dddddd e", 5), ["aa bb", "cc", "dddddd", "e"]);
        assert_eq!(wrap("", 5), [""]);
    }

    #[test]
    fn help_lists_every_option_with_its_value() {
        let h = help("about", "t [OPTIONS]", &opts(), "");
        for o in opts() {
            assert!(h.contains(&label(&o)), "{} missing in\n{h}", o.flag);
            assert!(words(&h).contains(&words(&o.help)), "{}'s help missing in\n{h}", o.flag);
        }
        assert!(h.contains("-h, --help"));
    }
}

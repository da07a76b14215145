//! `heli model-description`: the FMU's modelDescription.xml (what `scripts/build-fmu` packs).

use crate::options::{self, Opt, Parsed};

pub const SUMMARY: &str = "print the FMU's modelDescription.xml (FMI 2.0 Co-Simulation) to stdout";

fn opts() -> Vec<Opt<()>> {
    Vec::new()
}

pub fn help() -> String {
    options::help(
        &format!("heli model-description: {SUMMARY}"),
        "heli model-description",
        &opts(),
        "The XML is generated from the variable table src/vocabulary/variables.rs, the one the FMU\n\
         implements; scripts/build-fmu packs it into dist/HeliElastic.fmu.\n",
    )
}

/// `heli model-description`.
pub fn run(args: &[String]) -> Result<(), String> {
    match options::parse("model-description", args, &opts(), &mut ())? {
        Parsed::Help => print!("{}", help()),
        Parsed::Run(positional) => {
            if let Some(p) = positional.first() {
                return Err(format!("model-description: unexpected argument `{p}`"));
            }
            print!("{}", helielastic::fmu::model_description_xml());
        }
    }
    Ok(())
}

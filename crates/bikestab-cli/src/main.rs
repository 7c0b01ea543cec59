//! `bikestab`: a thin binary over `bikestab-model` and `bikestab-input`.

mod args;
mod commands;
mod display;
mod figures;
mod report;
mod subject;

use clap::Parser;
use std::io::Write;

fn run(cli: &args::Cli) -> anyhow::Result<String> {
    use args::Command::*;
    match &cli.command {
        Presets(a) => commands::presets(a),
        Show(a) => commands::show(a),
        Roots(a) => commands::roots(a),
        Sweep(a) => commands::sweep_cmd(a),
        Indices(a) => commands::indices(a),
        Gains(a) => commands::gains(a),
        Tf(a) => commands::tf(a),
        Compare(a) => commands::compare(a),
        Convert(a) => commands::convert(a),
        Plot(a) => commands::plot(a),
        Simulate(a) => commands::simulate(a),
        Report(a) => report::report(a),
    }
}

fn main() {
    let cli = args::Cli::parse();
    match run(&cli) {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            // A closed pipe (`bikestab sweep … | head`) is not an error.
            if let Err(e) = out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
                if e.kind() != std::io::ErrorKind::BrokenPipe {
                    eprintln!("error: cannot write output: {e}");
                    std::process::exit(1);
                }
            }
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::exit(1);
        }
    }
}

//! `bikestab`: a thin binary over `bikestab-analysis`: arguments → request → analysis →
//! exporter.

mod args;
mod commands;

use clap::Parser;
use std::io::Write;

fn main() {
    let cli = args::Cli::parse();
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::with_capacity(1 << 16, stdout.lock());
    let result = commands::run(&cli, &mut out).and_then(|code| {
        out.flush()
            .map_err(|e| anyhow::Error::new(bikestab_analysis::Error::Io(e)))?;
        Ok(code)
    });
    match result {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            // A closed pipe (`bikestab sweep … | head`) is not an error.
            if is_broken_pipe(&e) {
                std::process::exit(0);
            }
            drop(out);
            eprintln!("error: {e}");
            // 2 for an error (`check` uses 1 for a failed criterion).
            std::process::exit(2);
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || matches!(c.downcast_ref::<bikestab_analysis::Error>(), Some(bikestab_analysis::Error::Io(io)) if io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

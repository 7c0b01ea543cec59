//! `bikestab`: a thin binary over `bikestab-analysis`: arguments → request → analysis →
//! exporter.

mod args;
mod commands;

use clap::Parser;
use std::io::Write;

fn main() {
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // Help and version print as clap writes them; a usage error is shown with any
            // long value shortened (a 100 KB argument is not echoed whole).
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                e.exit();
            }
            let text = shorten_quoted(&e.render().to_string());
            let _ = write!(std::io::stderr(), "{text}");
            std::process::exit(2);
        }
    };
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
            // A closed standard error is not worth a panic: the exit status still says.
            let _ = writeln!(std::io::stderr(), "error: {e}");
            // 2 for an error (`check` uses 1 for a failed criterion).
            std::process::exit(2);
        }
    }
}

/// `'…'` and `"…"` segments longer than 80 characters cut to their first 60.
fn shorten_quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(4096));
    let mut rest = text;
    while let Some(i) = rest.find(['\'', '"']) {
        let q = rest.as_bytes()[i] as char;
        out.push_str(&rest[..=i]);
        rest = &rest[i + 1..];
        match rest.find(q) {
            Some(j) => {
                out.push_str(&bikestab_analysis::options::echo_len(&rest[..j], 80, 60));
                out.push(q);
                rest = &rest[j + 1..];
            }
            None => break,
        }
    }
    out.push_str(&bikestab_analysis::options::echo_len(rest, 400, 300));
    out
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || matches!(c.downcast_ref::<bikestab_analysis::Error>(), Some(bikestab_analysis::Error::Io(io)) if io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

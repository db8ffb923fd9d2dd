//! The `terrell` binary: parse the command line, call the library, report errors in one line.

mod cli;
mod cmd;
#[cfg(feature = "view")]
mod window;

use clap::Parser;
use cli::{Cli, Command, RenderArgs};
use cmd::SIGNAL;
use std::process::ExitCode;
use std::sync::atomic::Ordering;
use terrell::Error;

fn main() -> ExitCode {
    let cli = Cli::parse();
    // No subcommand: render the built-in default scene (`cargo run --release`).
    let command = cli.command.unwrap_or_else(|| {
        Command::Render(Box::new(RenderArgs {
            scene: "default".into(),
            ..RenderArgs::default()
        }))
    });
    if let Err(message) = terrell::memory::check_budget_variable() {
        eprintln!("error: {message}");
        return ExitCode::FAILURE;
    }
    let result = match command {
        Command::Render(args) => cmd::render::render(&args),
        Command::Assemble(args) => cmd::assemble::assemble(&args),
        Command::Gallery(args) => cmd::gallery::gallery(&args),
        Command::View(args) => cmd::view::view(&args),
        Command::Compare(args) => cmd::compare::compare(&args),
        Command::Study(args) => cmd::study::study(&args),
        Command::Animate(args) => cmd::animate::animate(&args),
        Command::Scenes => {
            // Name, then what it shows: the name alone is the first word of each line.
            use terrell::loader::builtin::SCENES;
            let width = SCENES.iter().map(|s| s.name.len()).max().unwrap_or(0);
            for s in SCENES {
                println!("{:<width$}  {}", s.name, s.about);
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ Error::Stopped(_)) => {
            eprintln!("{e}");
            // What a shell reports for a process a signal ended: 128 + the signal.
            ExitCode::from(128 + SIGNAL.load(Ordering::Relaxed).min(127) as u8)
        }
        Err(e) => {
            // One line whatever a file put into the message.
            eprintln!("error: {}", terrell::error::printable(&e.to_string()));
            ExitCode::FAILURE
        }
    }
}

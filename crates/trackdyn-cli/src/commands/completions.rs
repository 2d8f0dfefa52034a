//! `trackdyn completions`: shell completion scripts.

use std::process::ExitCode;

/// Print the completion script of trackdyn for SHELL on stdout.
///
/// Install it where the shell looks, e.g.
/// `trackdyn completions bash > ~/.local/share/bash-completion/completions/trackdyn`,
/// `trackdyn completions zsh > ~/.zfunc/_trackdyn` (with `fpath+=~/.zfunc` before `compinit`),
/// `trackdyn completions fish > ~/.config/fish/completions/trackdyn.fish`.
#[derive(clap::Args)]
pub struct Args {
    /// The shell.
    #[arg(value_enum)]
    shell: clap_complete::Shell,
}

/// Run the command on the whole command-line definition `cli`.
pub fn run(a: Args, cli: &mut clap::Command) -> anyhow::Result<ExitCode> {
    let name = cli.get_name().to_string();
    let mut script = Vec::new();
    clap_complete::generate(a.shell, cli, name, &mut script);
    // Through print!, so that a closed pipe ends quietly like the other commands.
    print!("{}", String::from_utf8_lossy(&script));
    Ok(ExitCode::SUCCESS)
}

//! `cargo xtask man [DIR]`: the man pages `ratmotion.1` and one per command
//! (`ratmotion-fit.1`, …) and the shell completions for bash, zsh, fish, PowerShell and elvish, rendered
//! from the CLI's own definition (`rational_motion_cli::command`), so they cannot drift
//! from `--help`. Default DIR: `target/assets`.

use clap_complete::Shell;
use std::path::PathBuf;

pub(crate) fn run(args: &[String]) -> Result<(), String> {
    let dir = match args {
        [] => crate::workspace_root().join("target/assets"),
        [dir] if !dir.starts_with('-') => PathBuf::from(dir),
        _ => {
            return Err(format!(
                "`cargo xtask man` takes one directory at most, got {args:?}"
            ));
        }
    };
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut command = rational_motion_cli::command();
    // builds the definition as parsing does, which copies the global flags (-q/--quiet)
    // into every command, so that each command's page lists them as its --help does
    command.build();
    // ratmotion.1, and a page per command as git has them (ratmotion-fit.1, …), each from
    // the same definition as its --help
    let mut pages = vec![("ratmotion".to_string(), command.clone())];
    for sub in command.get_subcommands() {
        let name = format!("ratmotion-{}", sub.get_name());
        // clap takes a &'static name without its `string` feature (which would change the
        // CLI's own build): this short-lived task leaks the few bytes
        let leaked: &'static str = Box::leak(name.clone().into_boxed_str());
        pages.push((name, sub.clone().name(leaked)));
    }
    let mut written = Vec::new();
    for (name, page) in pages {
        let mut text = Vec::new();
        clap_mangen::Man::new(page)
            .render(&mut text)
            .map_err(|e| format!("rendering {name}.1: {e}"))?;
        let path = dir.join(format!("{name}.1"));
        std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
        written.push(path.display().to_string());
    }
    for shell in [
        Shell::Bash,
        Shell::Zsh,
        Shell::Fish,
        Shell::PowerShell,
        Shell::Elvish,
    ] {
        let path = clap_complete::generate_to(shell, &mut command.clone(), "ratmotion", &dir)
            .map_err(|e| format!("writing the {shell} completions: {e}"))?;
        written.push(path.display().to_string());
    }
    println!("wrote {}", written.join(", "));
    Ok(())
}

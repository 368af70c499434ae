//! `ratmotion`: exact rational rigid-body motions through given positions, from the
//! command line. Run `ratmotion --help` for the commands.

fn main() -> std::process::ExitCode {
    rational_motion_cli::main()
}

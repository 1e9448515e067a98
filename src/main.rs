//! The `vdyn` command: parse arguments, run, map errors to exit codes
//! (0 success, 2 bad input or usage, 1 internal failure).

fn main() {
    std::process::exit(vdyn::cli::main());
}

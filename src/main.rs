//! The `vesselsim` command line (see `vesselsim --help`).

fn main() {
    std::process::exit(vesselsim::cli::main_with_args(std::env::args().collect()));
}

//! The `frostrock` binary: parse arguments, dispatch, map errors to exit
//! codes (0 ok, 2 bad input, 1 a failure while computing).

use clap::Parser;

/// Large buffers on huge pages (see `frostrock::huge_pages`).
#[global_allocator]
static ALLOC: frostrock::huge_pages::HugePageAlloc = frostrock::huge_pages::HugePageAlloc;

fn main() {
    let cli = frostrock::cli::Cli::parse();
    if let Err(e) = frostrock::cli::dispatch(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}

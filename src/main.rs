fn main() {
    std::process::exit(shgen::cli::main());
}

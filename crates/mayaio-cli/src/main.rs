fn main() {
    std::process::exit(mayaio_cli::run(std::env::args_os()));
}

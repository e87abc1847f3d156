fn main() {
    println!("csh-dem {}", env!("CARGO_PKG_VERSION"));
}

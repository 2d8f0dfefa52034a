//! Nothing to build: this script exists for its build-dependency on syn with the `full`
//! feature (Cargo.toml says why).

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
}

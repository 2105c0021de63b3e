//! Compile the C++ shim against fuzzylite (pkg-config finds its flags).

fn main() {
    println!("cargo:rerun-if-changed=src/shim.cpp");
    let pkg = std::process::Command::new("pkg-config")
        .args(["--cflags", "--libs", "fuzzylite"])
        .output();
    let flags = match pkg {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).into_owned(),
        _ => {
            println!("cargo:warning=pkg-config does not know fuzzylite: apt-get install libfuzzylite-dev");
            "-lfuzzylite".to_owned()
        }
    };
    let mut build = cc::Build::new();
    build.cpp(true).file("src/shim.cpp").flag("-std=c++11").opt_level(2);
    for f in flags.split_whitespace() {
        if let Some(dir) = f.strip_prefix("-I") {
            build.include(dir);
        } else if let Some(dir) = f.strip_prefix("-L") {
            println!("cargo:rustc-link-search=native={dir}");
        } else if let Some(lib) = f.strip_prefix("-l") {
            println!("cargo:rustc-link-lib=dylib={lib}");
        }
    }
    build.compile("flshim");
    println!("cargo:rustc-link-lib=dylib=stdc++");
}

//! Links the BLAS/LAPACK that clarabel's semidefinite cones call (its
//! `blas-src`/`lapack-src` features carry no library of their own): Debian's
//! prebuilt reference (Netlib) BLAS and LAPACK, `liblapack-dev` and
//! `libblas-dev`, found through their `lapack-netlib.pc` and `blas-netlib.pc`.
//! Deterministic from any number of threads; docs/lmi.md, "Build
//! requirements", says why not OpenBLAS.

fn main() {
    for lib in ["lapack-netlib", "blas-netlib"] {
        if let Err(e) = pkg_config::Config::new().probe(lib) {
            panic!(
                "{lib} not found ({e}); install Debian's reference BLAS/LAPACK: \
                 apt-get install liblapack-dev libblas-dev pkg-config"
            );
        }
    }
}

//! terrell's integration tests, one binary (one link on 2 cores instead of nineteen).

mod cli;
mod common;
mod compare;
mod determinism;
mod drivers;
mod expansion;
mod extremes;
mod families;
mod fuzz;
mod gltf;
mod hostile;
mod journey;
mod moving;
mod path;
mod progressive;
mod properties;
mod relativity;
mod render;
mod shared_assets;
mod sizes;
mod spectra;
mod spectral;
mod stars;
mod techniques;
mod traversal;
mod view;

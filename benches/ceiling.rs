//! The machine's own ceiling for thread scaling: a compute-bound kernel that touches no
//! memory and shares nothing (a few independent chains of integer hashing and floating-point
//! multiply-adds per thread), run on 1, 2, 4, … threads at once. Its speed-up from one thread
//! to T is what the processor gives any program that does not wait on memory or on other
//! threads: clock boost for one busy core, shared execution units, a host's other guests. A
//! renderer's speed-up is read against it (docs/benchmarks-log.md, "On the lent 16-core machine").
//!
//! `cargo bench --bench ceiling [-- THREADS...]` (default: powers of two up to the CPU count,
//! and the count itself). Each count runs three times; the best of three is reported.

use std::hint::black_box;
use std::time::Instant;

/// Work per thread: iterations of the kernel's loop (about 1 s of one core).
const ITERATIONS: u64 = 100_000_000;

/// Four independent chains, so that the core's pipelines are busy as in real code.
fn kernel(seed: u64, iterations: u64) -> f64 {
    let mut h = [seed, seed ^ 1, seed ^ 2, seed ^ 3];
    let mut x = [1.0f64, 1.5, 2.0, 2.5];
    for _ in 0..iterations {
        for k in 0..4 {
            h[k] ^= h[k] << 13;
            h[k] ^= h[k] >> 7;
            h[k] ^= h[k] << 17;
            let u = (h[k] >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
            x[k] = x[k].mul_add(0.999_999, u);
        }
    }
    x.iter().sum()
}

/// Seconds for `threads` threads to run the kernel once each, all at once.
fn run(threads: usize) -> f64 {
    let start = Instant::now();
    std::thread::scope(|s| {
        for t in 0..threads {
            s.spawn(move || black_box(kernel(black_box(t as u64 + 7), ITERATIONS)));
        }
    });
    start.elapsed().as_secs_f64()
}

fn main() {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut counts: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .filter(|&t| t > 0)
        .collect();
    if counts.is_empty() {
        counts = (0..).map(|k| 1 << k).take_while(|&t| t < cpus).collect();
        counts.push(cpus);
    }
    println!("compute-bound kernel, {ITERATIONS} iterations per thread, best of three");
    let mut one = None;
    for t in counts {
        let best = (0..3).map(|_| run(t)).fold(f64::INFINITY, f64::min);
        // Work done per second relative to one thread's: the speed-up a perfectly parallel
        // program could have.
        let base = *one.get_or_insert(best);
        let speedup = t as f64 * base / best;
        println!("threads {t:>3}: {best:.3} s, speed-up {speedup:.2}× (of {t})");
    }
}

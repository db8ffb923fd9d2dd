//! How much memory a render may take: inputs are refused up front, with a clear message,
//! rather than letting an allocation fail (which aborts) or the machine swap.

/// Bytes the machine can still give (`MemAvailable` in /proc/meminfo), or a conservative
/// 8 GiB where that cannot be read.
pub fn available() -> u64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<u64>().ok())
        })
        .map_or(8 << 30, |kb| kb * 1024)
}

/// The share of [`available`] memory one scene's geometry, or one film, may use.
pub fn budget() -> u64 {
    available() / 2
}

//! How much memory a render may take: inputs are refused up front, with a clear message,
//! rather than letting an allocation fail (which aborts) or the machine swap.
//!
//! One budget, kept here, for everything a file can make terrell allocate — films, geometry,
//! sky maps, glTF accessors, checkpoints: half of what the process can actually get (the
//! machine's available memory, or the address-space limit `ulimit -v` sets, whichever is
//! smaller). `TERRELL_MEMORY_BUDGET` (bytes, or with a K/M/G/T suffix) replaces it, for big
//! machines and big stills.

/// The variable that sets the budget.
pub const BUDGET_VARIABLE: &str = "TERRELL_MEMORY_BUDGET";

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

/// The process's address-space limit (`ulimit -v`), if it has one.
pub fn address_space_limit() -> Option<u64> {
    let limits = std::fs::read_to_string("/proc/self/limits").ok()?;
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    // "Max address space   <soft>   <hard>   bytes"
    line.split_whitespace().nth(3)?.parse().ok()
}

/// `TERRELL_MEMORY_BUDGET` as bytes: a number with an optional K, M, G or T suffix (powers of
/// 1024). `None` when unset; an unreadable value is reported by [`check_budget_variable`].
fn budget_from_environment() -> Option<u64> {
    parse_bytes(&std::env::var(BUDGET_VARIABLE).ok()?)
}

/// `8G`, `512M`, `1048576` as bytes.
pub fn parse_bytes(text: &str) -> Option<u64> {
    let t = text.trim();
    let (number, shift) = match t.chars().last()?.to_ascii_uppercase() {
        'K' => (&t[..t.len() - 1], 10),
        'M' => (&t[..t.len() - 1], 20),
        'G' => (&t[..t.len() - 1], 30),
        'T' => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let n: u64 = number.trim().parse().ok()?;
    n.checked_mul(1 << shift).filter(|&b| b > 0)
}

/// Refuses a `TERRELL_MEMORY_BUDGET` that is not a size, so that a typo is not silently
/// replaced by the default.
pub fn check_budget_variable() -> Result<(), String> {
    match std::env::var(BUDGET_VARIABLE) {
        Ok(v) if parse_bytes(&v).is_none() => Err(format!(
            "{BUDGET_VARIABLE} must be a positive number of bytes, optionally with K, M, G or T \
             (e.g. 16G), found {v:?}"
        )),
        _ => Ok(()),
    }
}

/// The bytes one film, one scene's geometry, or one decoded input may use.
pub fn budget() -> u64 {
    budget_from_environment().unwrap_or_else(|| {
        let usable = address_space_limit().map_or(available(), |l| l.min(available()));
        usable / 2
    })
}

/// Bytes as GiB with one decimal, for messages.
pub fn gib(bytes: u64) -> String {
    format!("{:.1} GiB", bytes as f64 / (1u64 << 30) as f64)
}

/// Refuses `what`, which would need `bytes`, when they exceed the budget; `what` names it
/// (`"the sky map sky.exr (60000 × 30000)"`).
pub fn check(what: &str, bytes: u64) -> Result<(), String> {
    let budget = budget();
    if bytes > budget {
        return Err(format!(
            "{what} needs {}, more than terrell's memory budget of {} (half the memory this \
             process can use; set {BUDGET_VARIABLE}, e.g. 64G, to allow more)",
            gib(bytes),
            gib(budget)
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_suffixes() {
        assert_eq!(parse_bytes("1048576"), Some(1 << 20));
        assert_eq!(parse_bytes("512M"), Some(512 << 20));
        assert_eq!(parse_bytes("16g"), Some(16 << 30));
        assert_eq!(parse_bytes("2T"), Some(2 << 40));
        for bad in ["", "G", "-1G", "1.5G", "0", "20000000T", "lots"] {
            assert_eq!(parse_bytes(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn the_address_space_limit_is_read_when_set() {
        // This process may or may not have a limit; the reader must agree with the file.
        let text = std::fs::read_to_string("/proc/self/limits").unwrap_or_default();
        let unlimited = text
            .lines()
            .any(|l| l.starts_with("Max address space") && l.contains("unlimited"));
        assert_eq!(
            address_space_limit().is_none(),
            unlimited || text.is_empty()
        );
    }
}

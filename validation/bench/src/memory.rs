//! Peak resident set size of this process (Linux `/proc/self/status`, `VmHWM`).

/// Peak resident set size, bytes, or `None` where `/proc` is not available.
pub fn peak_rss() -> Option<u64> {
    status_field("VmHWM:")
}

/// Current resident set size, bytes.
pub fn current_rss() -> Option<u64> {
    status_field("VmRSS:")
}

/// Resets the peak to the current resident set size (`echo 5 > /proc/self/clear_refs`, Linux
/// 4.0+), so the next [`peak_rss`] measures what follows. Returns whether it worked.
pub fn reset_peak() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

fn status_field(name: &str) -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with(name))?;
    let kb: u64 = line[name.len()..]
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    Some(kb * 1024)
}

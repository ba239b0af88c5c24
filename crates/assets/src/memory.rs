//! The memory limit a scene is held to by default: half of what this
//! machine, or the control group the process runs in, can give it — the
//! rest is left to the system, the process's own transient buffers (a
//! loader's text, thread stacks) and whatever else runs beside it.
//!
//! Read from Linux's `/proc/meminfo` (`MemTotal`), the control group's
//! limit (cgroup v2 `memory.max`, v1 `memory.limit_in_bytes`) and the
//! process's address-space limit (`ulimit -v`, in `/proc/self/limits`),
//! the smallest of them; where none can be read (another system), 4 GiB.
//! Total memory rather than what is free now, so that the same scene on
//! the same machine is refused or not whatever else is running.

/// The default limit where the machine's memory cannot be read.
pub const FALLBACK_MEMORY_LIMIT: u64 = 4 << 30;

/// The memory a scene may use unless the user says otherwise (see the
/// module's documentation).
pub fn default_memory_limit() -> u64 {
    let read = |path: &str| std::fs::read_to_string(path).ok();
    let limits = [
        read("/proc/meminfo").as_deref().and_then(mem_total),
        read("/sys/fs/cgroup/memory.max")
            .as_deref()
            .and_then(cgroup_limit),
        read("/sys/fs/cgroup/memory/memory.limit_in_bytes")
            .as_deref()
            .and_then(cgroup_limit),
        read("/proc/self/limits")
            .as_deref()
            .and_then(address_space_limit),
    ];
    limits
        .into_iter()
        .flatten()
        .min()
        .map_or(FALLBACK_MEMORY_LIMIT, |bytes| bytes / 2)
}

/// `MemTotal` of `/proc/meminfo`, in bytes.
fn mem_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let mut words = line.split_whitespace().skip(1);
    let value: u64 = words.next()?.parse().ok()?;
    match words.next() {
        Some("kB") => value.checked_mul(1024),
        None => Some(value),
        Some(_) => None,
    }
}

/// A control group's memory limit in bytes; `None` for "max" or for the
/// huge number cgroup v1 writes when there is no limit.
fn cgroup_limit(text: &str) -> Option<u64> {
    let value: u64 = text.trim().parse().ok()?;
    (value < 1 << 60).then_some(value)
}

/// "Max address space" of `/proc/self/limits` (its soft limit), in bytes;
/// `None` when unlimited.
fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    let soft = line
        .trim_start_matches("Max address space")
        .split_whitespace()
        .next()?;
    soft.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_machine_files_are_read_as_linux_writes_them() {
        let meminfo = "MemTotal:       24683724 kB\nMemFree:         1000 kB\n";
        assert_eq!(mem_total(meminfo), Some(24683724 * 1024));
        assert_eq!(mem_total("MemFree: 3 kB\n"), None);
        assert_eq!(cgroup_limit("max\n"), None);
        assert_eq!(cgroup_limit("9223372036854771712\n"), None);
        assert_eq!(cgroup_limit("2147483648\n"), Some(2 << 30));
        let limits = "Limit                     Soft Limit           Hard Limit           Units     \n\
                      Max address space         unlimited            unlimited            bytes     \n";
        assert_eq!(address_space_limit(limits), None);
        let limited = limits.replace(
            "unlimited            unlimited",
            "8589934592           unlimited",
        );
        assert_eq!(address_space_limit(&limited), Some(8 << 30));
    }

    #[test]
    fn the_default_is_half_of_what_can_be_read() {
        let limit = default_memory_limit();
        assert!(limit > 0);
        if let Some(total) = std::fs::read_to_string("/proc/meminfo")
            .ok()
            .as_deref()
            .and_then(mem_total)
        {
            assert!(limit <= total / 2, "{limit} vs {total}");
        }
    }
}

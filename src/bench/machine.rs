//! The machine a run was made on: CPU model, flags, clock and cores from /proc/cpuinfo,
//! the Mesa version from dpkg's status file (no subprocess), and the lane-operation rate
//! `cores × SIMD lanes × clock` that bounds what the CPU can do per second.

use serde::Serialize;

/// What /proc/cpuinfo, dpkg and the device name say about the machine.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Machine {
    /// `model name` of the first processor (what `lscpu` calls "Model name").
    pub cpu_model: String,
    /// The first processor's vendor, family, model and stepping (`lscpu`'s "Vendor ID", "CPU
    /// family", "Model", "Stepping"), e.g. `AuthenticAMD family 23 model 49 stepping 0`: the
    /// model name of a virtual machine's CPU often names no generation.
    pub cpu_id: Option<String>,
    /// `flags` of the first processor, space-separated.
    pub cpu_flags: String,
    /// `cpu MHz` of the first processor.
    pub cpu_mhz: Option<f64>,
    /// CPUs this process may run on (`nproc`).
    pub cores: usize,
    /// 32-bit lanes of llvmpipe's vectors: the "N bits" of the device name / 32.
    pub simd_lanes: Option<u32>,
    /// `cores × simd_lanes × cpu_mhz × 10⁶`: 32-bit lane operations per second if every
    /// core retired one full-width vector operation per cycle.
    pub lane_ops_per_second: Option<f64>,
    /// Version of Debian's `mesa-vulkan-drivers` package (lavapipe), when installed by dpkg.
    pub mesa_version: Option<String>,
}

/// The value after `key` and a colon on the first line of /proc/cpuinfo starting with it.
pub fn cpuinfo_field<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines()
        .find(|l| {
            l.strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with(':'))
        })
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim())
}

/// 32-bit lanes of a llvmpipe/lavapipe device name: `llvmpipe (LLVM 15.0.6, 256 bits)` → 8.
pub fn simd_lanes_of_device(name: &str) -> Option<u32> {
    let before = name
        .split(" bits")
        .next()
        .filter(|_| name.contains(" bits"))?;
    let digits: String = before
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_digit())
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let bits: u32 = digits.parse().ok()?;
    (bits >= 32).then_some(bits / 32)
}

/// `VENDOR family F model M stepping S` of the first processor, when /proc/cpuinfo names
/// its family and model (x86; other architectures leave it out).
fn cpu_id(cpuinfo: &str) -> Option<String> {
    let family = cpuinfo_field(cpuinfo, "cpu family")?;
    let model = cpuinfo_field(cpuinfo, "model")?;
    let vendor = cpuinfo_field(cpuinfo, "vendor_id").unwrap_or("unknown vendor");
    let stepping = cpuinfo_field(cpuinfo, "stepping").unwrap_or("unknown");
    Some(format!(
        "{vendor} family {family} model {model} stepping {stepping}"
    ))
}

/// The `Version:` of package `package` in a dpkg status file.
pub fn dpkg_version(status: &str, package: &str) -> Option<String> {
    let wanted = format!("Package: {package}");
    status
        .split("\n\n")
        .find(|para| para.lines().next().map(str::trim) == Some(wanted.as_str()))
        .and_then(|para| para.lines().find_map(|l| l.strip_prefix("Version:")))
        .map(|v| v.trim().to_string())
}

impl Machine {
    /// From the texts of /proc/cpuinfo and dpkg's status, the core count and the device name.
    pub fn from_parts(cpuinfo: &str, dpkg_status: &str, cores: usize, device: &str) -> Machine {
        let cpu_mhz = cpuinfo_field(cpuinfo, "cpu MHz").and_then(|v| v.parse::<f64>().ok());
        let simd_lanes = simd_lanes_of_device(device);
        let lane_ops_per_second = match (cpu_mhz, simd_lanes) {
            (Some(mhz), Some(lanes)) => Some(cores as f64 * f64::from(lanes) * mhz * 1e6),
            _ => None,
        };
        Machine {
            cpu_model: cpuinfo_field(cpuinfo, "model name")
                .unwrap_or("unknown")
                .to_string(),
            cpu_id: cpu_id(cpuinfo),
            cpu_flags: cpuinfo_field(cpuinfo, "flags").unwrap_or("").to_string(),
            cpu_mhz,
            cores,
            simd_lanes,
            lane_ops_per_second,
            mesa_version: dpkg_version(dpkg_status, "mesa-vulkan-drivers"),
        }
    }

    /// This machine, for the compute device named `device`.
    pub fn detect(device: &str) -> Machine {
        let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
        let status = std::fs::read_to_string("/var/lib/dpkg/status").unwrap_or_default();
        let cores = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1);
        Machine::from_parts(&cpuinfo, &status, cores, device)
    }

    /// `2 cores × 8 lanes × 2600 MHz = 41.6 G lane-ops/s`, or what is missing.
    pub fn lane_ops_summary(&self) -> String {
        match (self.simd_lanes, self.cpu_mhz, self.lane_ops_per_second) {
            (Some(lanes), Some(mhz), Some(rate)) => format!(
                "{} cores × {lanes} lanes × {mhz:.0} MHz = {:.1} G lane-ops/s",
                self.cores,
                rate / 1e9
            ),
            _ => String::from("lane-ops/s unknown (no 'N bits' in the device name or no cpu MHz)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CPUINFO: &str = "processor\t: 0\nvendor_id\t: GenuineIntel\ncpu family\t: 6\nmodel\t\t: 85\n\
model name\t: Intel(R) Xeon(R) Processor\nstepping\t: 7\n\
cpu MHz\t\t: 2600.000\nflags\t\t: fpu vme sse2 avx2\n\nprocessor\t: 1\nmodel name\t: Other\ncpu MHz\t\t: 1200.000\n";
    const STATUS: &str = "Package: mesa-vulkan-drivers-dev\nVersion: 1.0\n\n\
Package: mesa-vulkan-drivers\nStatus: install ok installed\nVersion: 22.3.6-1+deb12u2\n\n";

    #[test]
    fn machine_from_cpuinfo_dpkg_and_device() {
        let m = Machine::from_parts(CPUINFO, STATUS, 2, "llvmpipe (LLVM 15.0.6, 256 bits)");
        assert_eq!(m.cpu_model, "Intel(R) Xeon(R) Processor");
        // "model" is not "model name": the field name is matched whole.
        assert_eq!(
            m.cpu_id.as_deref(),
            Some("GenuineIntel family 6 model 85 stepping 7")
        );
        assert_eq!(m.cpu_flags, "fpu vme sse2 avx2");
        assert_eq!(m.cpu_mhz, Some(2600.0));
        assert_eq!(m.simd_lanes, Some(8));
        assert_eq!(m.lane_ops_per_second, Some(2.0 * 8.0 * 2600e6));
        assert_eq!(m.mesa_version.as_deref(), Some("22.3.6-1+deb12u2"));
        assert_eq!(
            m.lane_ops_summary(),
            "2 cores × 8 lanes × 2600 MHz = 41.6 G lane-ops/s"
        );
    }

    #[test]
    fn unknown_parts_stay_unknown() {
        let m = Machine::from_parts("", "", 4, "NVIDIA H100");
        assert_eq!(m.cpu_model, "unknown");
        assert!(m.cpu_id.is_none());
        assert_eq!(
            (m.cpu_mhz, m.simd_lanes, m.lane_ops_per_second),
            (None, None, None)
        );
        assert!(m.mesa_version.is_none());
        assert_eq!(
            simd_lanes_of_device("llvmpipe (LLVM 12, 128 bits)"),
            Some(4)
        );
        assert_eq!(simd_lanes_of_device("x (16 bits)"), None);
    }
}

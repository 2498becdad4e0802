//! Which instruction set a batch runs on.

use std::fmt;

/// The instruction set a batch of evaluations runs on. Every level gives
/// the same bits (see the [module](super) docs): only the speed differs.
///
/// [`Simd::detected`] is the fastest the running CPU has, checked once at
/// run time, so that a build for cargo's default target (x86-64 with SSE2
/// only) still runs AVX-512 or AVX2 code where the CPU has it.
///
/// ```
/// use hpsoga::lanes::Simd;
///
/// let best = Simd::detected();
/// assert!(best.is_available());
/// assert!(Simd::Portable.is_available());
/// assert!(Simd::available().contains(&best));
/// assert_eq!("avx2".parse::<Simd>(), Ok(Simd::Avx2));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum Simd {
    /// What the build's target guarantees (SSE2 on x86-64), on any CPU.
    Portable,
    /// x86-64 with AVX2: four lanes to a register.
    Avx2,
    /// x86-64 with AVX-512 (F, VL and DQ): eight lanes to a register.
    Avx512,
}

impl Simd {
    /// The fastest level this CPU runs.
    pub fn detected() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            // Every feature the AVX-512 clone is compiled with, so that
            // calling it is sound on whatever CPU says yes.
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
                && std::arch::is_x86_feature_detected!("avx2")
            {
                return Simd::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Simd::Avx2;
            }
        }
        Simd::Portable
    }

    /// Whether this CPU runs this level.
    pub fn is_available(self) -> bool {
        match self {
            Simd::Portable => true,
            Simd::Avx2 => matches!(Simd::detected(), Simd::Avx2 | Simd::Avx512),
            Simd::Avx512 => Simd::detected() == Simd::Avx512,
        }
    }

    /// Every level this CPU runs, slowest first.
    pub fn available() -> Vec<Simd> {
        [Simd::Portable, Simd::Avx2, Simd::Avx512]
            .into_iter()
            .filter(|s| s.is_available())
            .collect()
    }

    /// The lowercase name (`portable`, `avx2`, `avx512`).
    pub fn name(self) -> &'static str {
        match self {
            Simd::Portable => "portable",
            Simd::Avx2 => "avx2",
            Simd::Avx512 => "avx512",
        }
    }
}

impl fmt::Display for Simd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Simd {
    type Err = crate::Error;

    /// Parses [`name`](Simd::name).
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// string otherwise.
    fn from_str(s: &str) -> crate::Result<Simd> {
        match s {
            "portable" => Ok(Simd::Portable),
            "avx2" => Ok(Simd::Avx2),
            "avx512" => Ok(Simd::Avx512),
            other => Err(crate::Error::setting(
                "simd",
                other,
                "one of portable, avx2, avx512",
            )),
        }
    }
}

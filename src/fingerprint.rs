//! What identifies a problem: named parts, each hashed, so that a run
//! resumed against another problem is refused naming the part that
//! differs.

/// A problem's identity, as named parts each reduced to a 64-bit hash:
/// what [`Problem::fingerprint`](crate::Problem::fingerprint) gives and a
/// [`Run`](crate::Run) keeps (in its checkpoint too), so that the same run
/// is never continued on another problem.
///
/// Give each part that changes what an evaluation returns (data, model
/// settings, the objective, tolerances) its own name: a mismatch names the
/// first part that differs. The hash is FNV-1a, which tells accidental
/// differences apart, not a deliberate forgery.
///
/// ```
/// use hpsoga::Fingerprint;
///
/// let a = Fingerprint::new("fitting")
///     .with_f64s("data", &[1.0, 2.0, 3.0])
///     .with_text("loss", "huber");
/// let b = Fingerprint::new("fitting")
///     .with_f64s("data", &[1.0, 2.0, 3.5])
///     .with_text("loss", "huber");
/// assert_eq!(a.first_difference(&a), None);
/// assert_eq!(a.first_difference(&b).as_deref(), Some("data"));
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Fingerprint {
    parts: Vec<(String, u64)>,
}

impl Fingerprint {
    /// A fingerprint whose first part is the problem's `kind`, a name for
    /// what sort of problem it is.
    pub fn new(kind: &str) -> Self {
        Fingerprint { parts: Vec::new() }.with_text("kind", kind)
    }

    /// Adds a part: `bytes` under `name`.
    pub fn with_bytes(mut self, name: impl Into<String>, bytes: &[u8]) -> Self {
        self.parts.push((name.into(), fnv1a(bytes)));
        self
    }

    /// Adds a part: a text.
    pub fn with_text(self, name: impl Into<String>, text: &str) -> Self {
        self.with_bytes(name, text.as_bytes())
    }

    /// Adds a part: numbers, by their bits (so `-0.0` is not `0.0`, and
    /// every NaN is the NaN it is).
    pub fn with_f64s(self, name: impl Into<String>, values: &[f64]) -> Self {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.with_bytes(name, &bytes)
    }

    /// Adds a part: whole numbers (counts, sizes, flags).
    pub fn with_u64s(self, name: impl Into<String>, values: &[u64]) -> Self {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.with_bytes(name, &bytes)
    }

    /// Adds the parts of `other`, each named `prefix` and its own name: a
    /// fingerprint of a problem made of parts that have their own.
    ///
    /// ```
    /// use hpsoga::Fingerprint;
    /// let wing = Fingerprint::new("wing").with_f64s("area", &[20.0]);
    /// let a = Fingerprint::new("fleet").with_parts_of("aircraft 1", &wing);
    /// assert_eq!(a.names().collect::<Vec<_>>(), ["kind", "aircraft 1 kind", "aircraft 1 area"]);
    /// ```
    pub fn with_parts_of(mut self, prefix: &str, other: &Fingerprint) -> Self {
        for (name, hash) in &other.parts {
            self.parts.push((format!("{prefix} {name}"), *hash));
        }
        self
    }

    /// The parts' names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.parts.iter().map(|(name, _)| name.as_str())
    }

    /// The name of the first part in which `self` and `other` differ (a
    /// part one has and the other has not counts), or `None` when they
    /// are the same.
    ///
    /// ```
    /// use hpsoga::Fingerprint;
    /// let short = Fingerprint::new("p").with_text("a", "1");
    /// let long = short.clone().with_text("b", "2");
    /// assert_eq!(short.first_difference(&long).as_deref(), Some("b"));
    /// let other = Fingerprint::new("q").with_text("a", "1");
    /// assert_eq!(short.first_difference(&other).as_deref(), Some("kind"));
    /// ```
    pub fn first_difference(&self, other: &Fingerprint) -> Option<String> {
        let n = self.parts.len().max(other.parts.len());
        (0..n).find_map(|i| match (self.parts.get(i), other.parts.get(i)) {
            (Some(a), Some(b)) if a == b => None,
            (Some((a, _)), Some((b, _))) if a != b => Some(format!("{a} (or {b})")),
            (Some((name, _)), _) | (_, Some((name, _))) => Some(name.clone()),
            (None, None) => None,
        })
    }
}

impl Fingerprint {
    /// The parts as bytes, for ranks to compare: per part, the name's
    /// length (u32 LE), the name, the hash (u64 LE).
    pub(crate) fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::new();
        for (name, hash) in &self.parts {
            out.extend_from_slice(&(name.len() as u32).to_le_bytes());
            out.extend_from_slice(name.as_bytes());
            out.extend_from_slice(&hash.to_le_bytes());
        }
        out
    }

    /// What [`to_bytes`](Self::to_bytes) wrote, or `None`.
    pub(crate) fn from_bytes(mut bytes: &[u8]) -> Option<Self> {
        let mut parts = Vec::new();
        while !bytes.is_empty() {
            let (len, rest) = bytes.split_first_chunk::<4>()?;
            let len = u32::from_le_bytes(*len) as usize;
            let name = std::str::from_utf8(rest.get(..len)?).ok()?;
            let (hash, rest) = rest[len..].split_first_chunk::<8>()?;
            parts.push((name.to_string(), u64::from_le_bytes(*hash)));
            bytes = rest;
        }
        Some(Fingerprint { parts })
    }
}

/// FNV-1a, 64 bits: a check against torn or edited files and accidental
/// differences, not a cryptographic hash.
pub(crate) fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// What differs between the fingerprint of a run's problem (`known`) and
/// that of the problem it is asked to go on with (`seen`), either possibly
/// absent; `None` when they agree.
pub(crate) fn difference(
    known: &Option<Fingerprint>,
    seen: &Option<Fingerprint>,
) -> Option<String> {
    match (known, seen) {
        (None, None) => None,
        (Some(a), Some(b)) => a.first_difference(b),
        (Some(_), None) => Some("fingerprint: none, the run's problem had one".into()),
        (None, Some(_)) => Some("fingerprint: one, the run's problem had none".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published FNV-1a 64 test vectors (Fowler, Noll, Vo).
    #[test]
    fn fnv1a_matches_the_published_vectors() {
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn bytes_round_trip_and_garbage_is_none() {
        let f = Fingerprint::new("p")
            .with_text("é", "1")
            .with_u64s("n", &[7]);
        assert_eq!(Fingerprint::from_bytes(&f.to_bytes()), Some(f.clone()));
        let bytes = f.to_bytes();
        for cut in 1..bytes.len() {
            let parsed = Fingerprint::from_bytes(&bytes[..cut]);
            assert!(parsed.is_none_or(|p| p != f), "cut at {cut}");
        }
    }

    #[test]
    fn negative_zero_is_another_part() {
        let a = Fingerprint::new("p").with_f64s("x", &[0.0]);
        let b = Fingerprint::new("p").with_f64s("x", &[-0.0]);
        assert_eq!(a.first_difference(&b).as_deref(), Some("x"));
    }
}

//! [`TypeName`]: the name of a link or joint type as an AIM stores it.

use std::borrow::Borrow;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

/// The name of a module type (a link type in the last column of an AIM, a joint
/// type in its last row, Def. 4.5), shared rather than owned: an AIM's rows and
/// columns mostly repeat a few names, and copying an AIM or building its canonical
/// form (which permutes them) then copies no strings. Reads as a `str` (it derefs
/// to one) and compares equal to `str`, `&str` and `String`.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TypeName(Arc<str>);

impl TypeName {
    /// The name as a string slice.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Deref for TypeName {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl AsRef<str> for TypeName {
    fn as_ref(&self) -> &str {
        &self.0
    }
}

impl Borrow<str> for TypeName {
    fn borrow(&self) -> &str {
        &self.0
    }
}

impl From<&str> for TypeName {
    fn from(s: &str) -> Self {
        TypeName(Arc::from(s))
    }
}

impl From<String> for TypeName {
    fn from(s: String) -> Self {
        TypeName(Arc::from(s))
    }
}

impl From<&String> for TypeName {
    fn from(s: &String) -> Self {
        TypeName(Arc::from(s.as_str()))
    }
}

impl From<TypeName> for String {
    fn from(n: TypeName) -> Self {
        n.0.to_string()
    }
}

impl fmt::Display for TypeName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.pad(&self.0)
    }
}

impl fmt::Debug for TypeName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&*self.0, f)
    }
}

impl PartialEq<str> for TypeName {
    fn eq(&self, other: &str) -> bool {
        &*self.0 == other
    }
}

impl PartialEq<&str> for TypeName {
    fn eq(&self, other: &&str) -> bool {
        &*self.0 == *other
    }
}

impl PartialEq<String> for TypeName {
    fn eq(&self, other: &String) -> bool {
        *self.0 == **other
    }
}

impl PartialEq<TypeName> for str {
    fn eq(&self, other: &TypeName) -> bool {
        self == &*other.0
    }
}

impl PartialEq<TypeName> for &str {
    fn eq(&self, other: &TypeName) -> bool {
        *self == &*other.0
    }
}

impl PartialEq<TypeName> for String {
    fn eq(&self, other: &TypeName) -> bool {
        **self == *other.0
    }
}

impl serde::Serialize for TypeName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.0)
    }
}

impl<'de> serde::Deserialize<'de> for TypeName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        String::deserialize(d).map(TypeName::from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_compares_as_a_string() {
        let n = TypeName::from("FB");
        assert_eq!(n, "FB");
        assert_eq!("FB", n);
        assert_eq!(n, String::from("FB"));
        assert_ne!(n, "L");
        assert_eq!(n.len(), 2);
        assert_eq!(format!("{n}|{n:>4}|{n:?}"), "FB|  FB|\"FB\"");
        assert_eq!(serde_json::to_string(&n).unwrap(), "\"FB\"");
        let back: TypeName = serde_json::from_str("\"FB\"").unwrap();
        assert_eq!(back, n);
        let (b, l) = (TypeName::from("B"), TypeName::from("L"));
        assert!(b < l && l > n);
    }
}

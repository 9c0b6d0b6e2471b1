//! Unit enums written as keywords in scenario and model files (`elbow = "positive"`).

/// Implement `Serialize` and `Deserialize` for a unit enum as its keyword, with errors that
/// list every keyword: serde's derive leaves the message to the format, and toml says only
/// "wanted string or table" for `elbow = 1.0`. Needs `serde` in the calling crate.
#[macro_export]
macro_rules! keyword_serde {
    ($ty:ident { $($variant:ident = $text:literal),+ $(,)? }) => {
        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(match self {
                    $($ty::$variant => $text,)+
                })
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                const NAMES: &[&str] = &[$($text),+];
                struct V;
                impl<'de> ::serde::de::Visitor<'de> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut ::std::fmt::Formatter) -> ::std::fmt::Result {
                        let names: Vec<String> =
                            NAMES.iter().map(|n| format!("\"{n}\"")).collect();
                        write!(f, "one of {}", names.join(", "))
                    }
                    fn visit_str<E: ::serde::de::Error>(self, v: &str) -> Result<$ty, E> {
                        match v {
                            $($text => Ok($ty::$variant),)+
                            _ => Err(E::unknown_variant(v, NAMES)),
                        }
                    }
                }
                d.deserialize_str(V)
            }
        }
    };
}

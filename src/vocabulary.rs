//! One table per enum of the command line's vocabulary: each variant with
//! its name, spelled once. [`vocabulary!`] derives from it `ALL`, `name`,
//! `Display`, `FromStr` (its error lists the names), serde's `Serialize`
//! (by name) and, with the `cli` feature, clap's `ValueEnum` (the variant's
//! doc comment is its help).

/// Defines an enum, after the kind of thing it names (`"language";`), from
/// `Variant = "name"` lines; each variant's doc
/// comment documents it and is its `--help` text. A default variant is
/// given by a hand `Default` impl: a variant takes doc comments only.
macro_rules! vocabulary {
    (
        $kind:literal;
        $(#[$meta:meta])*
        $vis:vis enum $enum:ident {
            $(
                $(#[doc = $doc:literal])*
                $variant:ident = $name:literal,
            )+
        }
    ) => {
        $(#[$meta])*
        $vis enum $enum {
            $(
                $(#[doc = $doc])*
                $variant,
            )+
        }

        impl $enum {
            /// Every variant, in the table's order.
            pub const ALL: [$enum; [$($name),+].len()] = [$($enum::$variant),+];

            /// The name the command line, scene files and reports use.
            pub fn name(self) -> &'static str {
                match self {
                    $($enum::$variant => $name,)+
                }
            }
        }

        impl std::fmt::Display for $enum {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $enum {
            type Err = String;

            fn from_str(name: &str) -> Result<Self, String> {
                $enum::ALL
                    .into_iter()
                    .find(|v| v.name() == name)
                    .ok_or_else(|| {
                        let names: Vec<&str> = $enum::ALL.iter().map(|v| v.name()).collect();
                        format!("unknown {} '{name}': expected {}", $kind, names.join(", "))
                    })
            }
        }

        impl serde::Serialize for $enum {
            fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }

        #[cfg(feature = "cli")]
        impl clap::ValueEnum for $enum {
            fn value_variants<'a>() -> &'a [Self] {
                &$enum::ALL
            }

            fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
                let help = match self {
                    $($enum::$variant => $crate::vocabulary::help(&[$($doc),*]),)+
                };
                Some(clap::builder::PossibleValue::new(self.name()).help(help))
            }
        }
    };
}

pub(crate) use vocabulary;

/// A variant's help: its doc comment's first paragraph on one line, as
/// clap's derive writes it.
#[cfg(feature = "cli")]
pub(crate) fn help(doc: &[&str]) -> String {
    let lines: Vec<&str> = doc
        .iter()
        .map(|line| line.trim())
        .take_while(|line| !line.is_empty())
        .collect();
    let text = lines.join(" ");
    text.strip_suffix('.').unwrap_or(&text).to_string()
}

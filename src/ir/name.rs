//! Which function a [`Function`](super::Function), a [`Native`](super::Native)
//! or a call means: an identity, not a string. Each function's text name is
//! written once, in its entry of the registry (`methods::registry`), which
//! makes [`Name`]; the emitter puts the prefix before it.

use std::fmt;

pub use crate::methods::registry::Name;

impl fmt::Display for Name {
    /// The name in shader code, before the prefix: the registry's.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Name::MulZonal(kernel) => write!(f, "mul_{}", kernel.function_suffix()),
            Name::MulZonalWorld(kernel) => write!(f, "mul_{}_world", kernel.function_suffix()),
            name => f.write_str(name.text()),
        }
    }
}

/// A function of a module: a generated function whole, its RGB form, or
/// one part of either cut by `passes::split`. Parts get no batch kernel of
/// their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FunctionId {
    pub name: Name,
    /// The RGB form: the function on one vec3 per SH coefficient.
    pub rgb: bool,
    /// The padded form (`<name>_padded`): the same function with its RGB SH
    /// inputs one vec4 per coefficient, `.xyz` used, as std140 and std430
    /// pad a vec3 array and as engines declare it.
    pub padded: bool,
    /// Which part, for the pieces of a split function.
    pub part: Option<u32>,
}

impl FunctionId {
    /// The RGB form of `self`.
    pub fn rgb(self) -> FunctionId {
        debug_assert!(
            !self.rgb && self.part.is_none(),
            "an RGB form of a whole function"
        );
        FunctionId { rgb: true, ..self }
    }

    /// The padded form of `self`.
    pub fn padded(self) -> FunctionId {
        debug_assert!(
            !self.padded && self.part.is_none(),
            "a padded form of a whole function"
        );
        FunctionId {
            padded: true,
            ..self
        }
    }

    /// The function `self` is the padded form of, or `self`.
    pub fn unpadded(self) -> FunctionId {
        FunctionId {
            padded: false,
            ..self
        }
    }

    /// Part `index` of `self`.
    pub fn part(self, index: u32) -> FunctionId {
        debug_assert!(self.part.is_none(), "parts are not split again");
        FunctionId {
            part: Some(index),
            ..self
        }
    }

    pub fn is_part(self) -> bool {
        self.part.is_some()
    }
}

impl From<Name> for FunctionId {
    fn from(name: Name) -> FunctionId {
        FunctionId {
            name,
            rgb: false,
            padded: false,
            part: None,
        }
    }
}

impl PartialEq<Name> for FunctionId {
    fn eq(&self, name: &Name) -> bool {
        !self.rgb && !self.padded && self.part.is_none() && self.name == *name
    }
}

impl fmt::Display for FunctionId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        if self.rgb {
            f.write_str("_rgb")?;
        }
        if self.padded {
            f.write_str("_padded")?;
        }
        match self.part {
            None => Ok(()),
            Some(index) => write!(f, "_part{index}"),
        }
    }
}

//! The one string table of the FMI 2.0 enumerations this layer uses: each enum's attribute value
//! as modelDescription.xml spells it (FMI 2.0 §2.2.7) and back. The XML writer writes these, the
//! export layer's messages quote them, and an importer or checker can parse with `from_name`.
//! (The log categories and fmi2Status keep their tables beside their types: `LogCategory::name`,
//! `fmi2Status::name`.)

use crate::variables::{Causality, Initial, VarType, Variability};

/// An enumeration with a fixed spelling for each value.
pub trait FmiName: Copy + Sized + 'static {
    /// Every value, in the order of the standard.
    const ALL: &'static [Self];
    /// The spelling in modelDescription.xml.
    fn name(self) -> &'static str;
    /// The value spelled `name`, if any.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|v| v.name() == name)
    }
}

macro_rules! fmi_names {
    ($ty:ty { $($variant:ident => $name:literal),* $(,)? }) => {
        impl $ty {
            /// The spelling in modelDescription.xml ([`FmiName::name`], callable without the
            /// trait in scope).
            pub fn name(self) -> &'static str {
                <Self as FmiName>::name(self)
            }
        }

        impl FmiName for $ty {
            const ALL: &'static [Self] = &[$(<$ty>::$variant),*];
            fn name(self) -> &'static str {
                match self {
                    $(<$ty>::$variant => $name),*
                }
            }
        }
    };
}

fmi_names!(Causality {
    Parameter => "parameter",
    CalculatedParameter => "calculatedParameter",
    Input => "input",
    Output => "output",
    Local => "local",
});

fmi_names!(Variability {
    Constant => "constant",
    Fixed => "fixed",
    Tunable => "tunable",
    Discrete => "discrete",
    Continuous => "continuous",
});

fmi_names!(Initial {
    Exact => "exact",
    Approx => "approx",
    Calculated => "calculated",
});

fmi_names!(VarType {
    Real => "Real",
    Integer => "Integer",
    Boolean => "Boolean",
    String => "String",
});

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip<T: FmiName + PartialEq + std::fmt::Debug>() {
        for v in T::ALL {
            assert_eq!(T::from_name(v.name()), Some(*v));
        }
        let mut names: Vec<_> = T::ALL.iter().map(|v| v.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), T::ALL.len(), "two values share a name");
        assert_eq!(T::from_name("no such value"), None);
    }

    #[test]
    fn every_name_reads_back_as_its_value() {
        round_trip::<Causality>();
        round_trip::<Variability>();
        round_trip::<Initial>();
        round_trip::<VarType>();
    }
}

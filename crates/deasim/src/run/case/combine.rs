//! Which model a case runs on, and which of its features combine: the one table
//! that validation ([`Case::validate`]), the dispatcher
//! ([`crate::run::dynamics::dispatch`]), the solver choice ([`Case::method`]) and the
//! lockstep lanes of a study read.
//!
//! The models: the elastic equi-biaxial film (2 states, the paper's Eq. 19), the same
//! with k Maxwell branches (k + 3 states), the two-degree-of-freedom film of unequal
//! pre-stretch (4 states) and the film charged through a source resistance (6
//! states). A case is biaxial when λ₀ᵧ ≠ λ₀ₓ, else a circuit when its source is not
//! ideal, else viscoelastic when its material has branches, else elastic; the
//! combinations no model covers are [`REFUSED`].

use super::Case;
use crate::base::error::{number, Error, Result};

/// A feature of a case that decides, or rules out, its model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Feature {
    /// Unequal pre-stretch, `prestretch_y` ≠ `prestretch`.
    Biaxial,
    /// A source resistance or leakage.
    Circuit,
    /// Maxwell branches of the material.
    Maxwell,
    /// A load on the film's edges.
    Load,
    /// A stretch-dependent permittivity.
    VariablePermittivity,
    /// Viscous damping (`damping_ratio` or `damping_coefficient`).
    Damping,
}

impl Feature {
    /// Whether `case` has this feature.
    pub fn of(self, case: &Case) -> bool {
        match self {
            Feature::Biaxial => case.biaxial_y().is_some(),
            Feature::Circuit => !case.circuit.is_ideal(),
            Feature::Maxwell => !case.material.maxwell().is_empty(),
            Feature::Load => !case.load.is_none(),
            Feature::VariablePermittivity => case.material.permittivity_exponent() != 0.0,
            Feature::Damping => case.damping_ratio != 0.0 || case.damping_coefficient != 0.0,
        }
    }
}

/// The model a case runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// The elastic equi-biaxial film.
    Elastic,
    /// The equi-biaxial film with Maxwell branches.
    Viscoelastic,
    /// The two-degree-of-freedom film of unequal pre-stretch.
    Biaxial,
    /// The film charged through a source resistance.
    Circuit,
}

/// A combination of two features that no model covers, and the key the refusal
/// names.
#[derive(Debug, Clone, Copy)]
pub struct Refusal {
    /// The feature whose model rules the other out.
    pub with: Feature,
    /// The feature ruled out.
    pub and: Feature,
    /// The case key the message names.
    pub key: &'static str,
    /// The value of that key, for the message.
    pub value: fn(&Case) -> f64,
    /// Why, in the message's words.
    pub why: &'static str,
}

/// The combinations no model covers, in the order they are checked (the first one
/// a case has is its error).
pub const REFUSED: [Refusal; 4] = [
    Refusal {
        with: Feature::Biaxial,
        and: Feature::Load,
        key: "prestretch_y",
        value: |c| c.prestretch_y.unwrap_or(c.prestretch),
        why: "a load acts alike on both in-plane directions (an equi-biaxial frame); the two-degree-of-freedom model's edges move differently, so loads are modelled for equi-biaxial pre-stretch only",
    },
    Refusal {
        with: Feature::Circuit,
        and: Feature::Biaxial,
        key: "source_resistance",
        value: |c| c.circuit.source_resistance,
        why: "the circuit is modelled for equi-biaxial pre-stretch only (not with prestretch_y)",
    },
    Refusal {
        with: Feature::Circuit,
        and: Feature::Maxwell,
        key: "source_resistance",
        value: |c| c.circuit.source_resistance,
        why: "the circuit is modelled for elastic materials only (not with Maxwell branches)",
    },
    Refusal {
        with: Feature::Biaxial,
        and: Feature::VariablePermittivity,
        key: "permittivity_exponent",
        value: |c| c.material.permittivity_exponent(),
        why: "a stretch-dependent permittivity is modelled on the equi-biaxial path only (not with prestretch_y)",
    },
];

/// What the DPRKN12 pairs need absent (their acceleration may not depend on the
/// velocity, and they integrate the elastic film in its constant-mass coordinate),
/// each with its name in the refusal.
pub const DPRKN12_OBSTACLES: [(Feature, &str); 4] = [
    (Feature::Damping, "damping"),
    (Feature::Maxwell, "Maxwell branches"),
    (Feature::Biaxial, "prestretch_y (the 2-DOF model)"),
    (
        Feature::Circuit,
        "a source resistance or leakage (the circuit)",
    ),
];

impl Case {
    /// The model this case runs on (see the module documentation).
    pub fn model_kind(&self) -> ModelKind {
        if Feature::Biaxial.of(self) {
            ModelKind::Biaxial
        } else if Feature::Circuit.of(self) {
            ModelKind::Circuit
        } else if Feature::Maxwell.of(self) {
            ModelKind::Viscoelastic
        } else {
            ModelKind::Elastic
        }
    }

    /// The first of [`REFUSED`] this case has, as its error.
    pub(super) fn check_combinations(&self) -> Result<()> {
        match REFUSED.iter().find(|r| r.with.of(self) && r.and.of(self)) {
            Some(r) => Err(Error::invalid(r.key, &number((r.value)(self)), r.why)),
            None => Ok(()),
        }
    }

    /// Why this case cannot run on DPRKN12 (the first of [`DPRKN12_OBSTACLES`] it
    /// has), or `None` when it can.
    pub fn nystrom_obstacle(&self) -> Option<&'static str> {
        DPRKN12_OBSTACLES
            .iter()
            .find(|(feature, _)| feature.of(self))
            .map(|(_, name)| *name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::material::{ConstitutiveLaw, InvariantModel, Material, MaxwellBranch};
    use crate::physics::model::Load;

    /// The baseline with `feature` switched on.
    fn with(mut c: Case, feature: Feature) -> Case {
        let nh = |mu| InvariantModel::NeoHookean { shear_modulus: mu };
        match feature {
            Feature::Biaxial => c.prestretch_y = Some(2.0),
            Feature::Circuit => c.circuit.source_resistance = 1e5,
            Feature::Maxwell => {
                c.material = Material::new(
                    "ve",
                    1000.0,
                    4.7,
                    8.85e-12,
                    ConstitutiveLaw::Invariant(nh(2e4)),
                )
                .unwrap()
                .with_maxwell(vec![MaxwellBranch::new(nh(1e4), 0.01).unwrap()])
                .unwrap()
            }
            Feature::Load => {
                c.load = Load {
                    mass: 0.005,
                    ..Load::default()
                }
            }
            Feature::VariablePermittivity => {
                c.material = c.material.clone().with_permittivity_exponent(0.5).unwrap()
            }
            Feature::Damping => c.damping_ratio = 0.05,
        }
        assert!(feature.of(&c), "{feature:?}");
        c
    }

    const ALL: [Feature; 6] = [
        Feature::Biaxial,
        Feature::Circuit,
        Feature::Maxwell,
        Feature::Load,
        Feature::VariablePermittivity,
        Feature::Damping,
    ];

    #[test]
    fn every_pair_of_features_is_refused_exactly_when_the_table_says() {
        for a in ALL {
            for b in ALL {
                let mut c = with(with(Case::paper_baseline(), a), b);
                c.duration = 0.05;
                let refused = REFUSED
                    .iter()
                    .find(|r| (r.with, r.and) == (a, b) || (r.with, r.and) == (b, a));
                match (refused, c.validate()) {
                    (Some(r), Err(e)) => {
                        let text = e.to_string();
                        assert!(
                            text.contains(r.key) && text.contains(r.why),
                            "{a:?}+{b:?}: {text}"
                        )
                    }
                    (Some(_), Ok(())) => panic!("{a:?}+{b:?} is in the table but runs"),
                    (None, Err(e)) => {
                        // A refusal of one model's own (the 2-DOF film's damping or
                        // branches), not of the table.
                        assert_eq!(c.model_kind(), ModelKind::Biaxial, "{a:?}+{b:?}: {e}");
                    }
                    (None, Ok(())) => {}
                }
            }
        }
    }

    #[test]
    fn the_model_follows_the_features() {
        let base = Case::paper_baseline();
        assert_eq!(base.model_kind(), ModelKind::Elastic);
        assert_eq!(
            with(base.clone(), Feature::Load).model_kind(),
            ModelKind::Elastic
        );
        assert_eq!(
            with(base.clone(), Feature::Maxwell).model_kind(),
            ModelKind::Viscoelastic
        );
        assert_eq!(
            with(base.clone(), Feature::Circuit).model_kind(),
            ModelKind::Circuit
        );
        assert_eq!(
            with(base.clone(), Feature::Biaxial).model_kind(),
            ModelKind::Biaxial
        );
        assert_eq!(base.nystrom_obstacle(), None);
        for (feature, name) in DPRKN12_OBSTACLES {
            assert_eq!(with(base.clone(), feature).nystrom_obstacle(), Some(name));
        }
    }
}

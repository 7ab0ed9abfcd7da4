//! The physics layer: the film, its materials, its drive and its equations of motion.
//!
//! Materials ([`material`]: Ogden and invariant laws, Maxwell branches, dielectric
//! laws, limits, presets, files), the equi-biaxial pre-stretch s(λₚ) ([`prestretch`]),
//! drives ([`drive`]), the static curve and pull-in ([`statics`]), the failure
//! envelope ([`envelope`]: dynamic pull-in by the energy method, breakdown, rupture,
//! loss of tension), and the dynamic models: the equi-biaxial one-degree-of-freedom
//! film of the paper's Eq. (19) ([`model`]), the same in a coordinate of constant
//! mass for the Runge–Kutta–Nyström pairs ([`constant_mass`]), Maxwell branches
//! ([`viscoelastic`]), unequal pre-stretch with two degrees of freedom
//! ([`biaxial`]) and the film charged through a source resistance ([`circuit`]).
//! Uses only [`crate::base`] and [`crate::numerics`].

pub mod biaxial;
pub mod circuit;
pub mod constant_mass;
pub mod drive;
pub mod envelope;
pub mod material;
pub mod model;
pub mod prestretch;
pub mod statics;
pub mod viscoelastic;

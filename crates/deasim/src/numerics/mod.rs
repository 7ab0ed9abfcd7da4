//! The numerics layer: generic methods that know nothing of actuators.
//!
//! The ODE solvers and their step control ([`solver`]: RK4, DOPRI5, DOP853, the
//! Runge–Kutta–Nyström pairs, turning points, dense output), piecewise Chebyshev
//! interpolants on a stretch's floating-point bits ([`interpolant`]), the largest
//! Lyapunov exponent by Benettin's method on the variational equations
//! ([`lyapunov`]: the tangent-linear machinery any model plugs into through
//! [`lyapunov::Linearised`]) and amplitude spectra ([`spectrum`]). Uses only
//! [`crate::base`].

pub mod interpolant;
pub mod lyapunov;
pub mod solver;
pub mod spectrum;

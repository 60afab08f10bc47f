//! Non-linear time-domain ship motions in heave, roll and pitch (NR 667 Sec 1 [3.1.1],
//! App 2 [3.2.3]): Froude-Krylov and hydrostatic forces from the instantaneous wetted hull,
//! radiation through memory functions (Cummins, state-space form), linear diffraction, and
//! linear + quadratic viscous roll damping (Sec 1 [3.2.5]).
//!
//! * [`restoring`]: Froude-Krylov + hydrostatic loads on the instantaneous wetted hull, by
//!   sections (Sec 1 [3.1.2]), validated against the panel integration of
//!   [`crate::hydrostatics`].

pub mod restoring;

//! Froude-Krylov + hydrostatic loads on the instantaneous wetted hull, by sections
//! (NR 667 Sec 1 [3.1.2]). Placeholder: implemented on the `fk` branch.

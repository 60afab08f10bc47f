//! Statistics of simulated responses (NR 667 Sec 1 [3.3.3], App 2 [3.4.2]). Placeholder:
//! implemented on the `stats` branch.

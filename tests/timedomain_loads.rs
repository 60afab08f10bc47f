//! The solver's load interface (`timedomain::loads`): a further load with its own degree of
//! freedom and mass plugs in without touching the step, and the layout it shifts (the
//! radiation and speed-term states move behind the new coordinate) gives the same motions.

use crate::barge;

use paroll::timedomain::input::WaveInput;
use paroll::timedomain::loads::{Load, Slot, Stage};
use paroll::timedomain::model::MotionModel;
use paroll::timedomain::restoring::SectionRestoring;
use paroll::timedomain::simulate::{SimulationOptions, Simulator};
use paroll::units::G;
use paroll::waves::{EncounterComponent, EncounterField};

/// A mass on a spring as an own degree of freedom, not coupled to the ship: a 4 × 4 mass
/// matrix, two more states in front of the radiation filters.
struct Oscillator {
    mass_kg: f64,
    stiffness_n_m: f64,
}

impl Load for Oscillator {
    fn n_dofs(&self) -> usize {
        1
    }
    fn add_mass(&self, slot: Slot, mass: &mut nalgebra::DMatrix<f64>) {
        mass[(slot.dof, slot.dof)] += self.mass_kg;
    }
    fn eval(&self, stage: &Stage<'_>, slot: Slot, _dy: &mut [f64], force: &mut [f64]) {
        force[slot.dof] -= self.stiffness_n_m * stage.q(slot.dof);
    }
}

/// Head waves at 4 m/s (radiation memory, speed terms and diffraction all active): the ship's
/// heave, roll and pitch with the extra oscillator equal those without it within 10⁻¹² of
/// their range.
#[test]
fn an_own_degree_of_freedom_plugs_in_without_changing_the_ship() {
    let dir = tempfile::tempdir().unwrap();
    let (ship, cond) = barge::box_barge(dir.path(), 60.0, 12.0, 6.0, 3.0, 1.0, 4.8);
    let model = MotionModel::build(&ship, &cond, 4.0, &barge::options(0.0)).unwrap();
    assert!(model.k33().is_some(), "the speed terms need K33");
    let rest = SectionRestoring::new(&ship.hull, 20, ship.rho()).unwrap();
    let plain = Simulator::new(&model, &rest, &ship.hull, &cond.pose).unwrap();
    let n_plain = plain.n_states();
    let with = Simulator::new(&model, &rest, &ship.hull, &cond.pose)
        .unwrap()
        .with_load(Oscillator {
            mass_kg: 1e4,
            stiffness_n_m: 1e4,
        })
        .unwrap();
    assert_eq!((plain.n_dofs(), with.n_dofs()), (3, 4));
    assert_eq!(with.n_states(), n_plain + 2);
    let omega: f64 = 0.9;
    let k = omega * omega / G;
    let field = EncounterField {
        components: vec![EncounterComponent {
            amplitude_m: 1.0,
            omega,
            omega_e: omega + k * 4.0,
            k,
            kx: -k,
            ky: 0.0,
            phase_rad: 0.0,
        }],
        beta_rad: std::f64::consts::PI,
        speed_ms: 4.0,
    };
    let opts = SimulationOptions {
        duration_s: 120.0,
        ramp_s: 20.0,
        initial_heel_rad: 2f64.to_radians(),
        ..SimulationOptions::default()
    };
    let mut input = WaveInput::new(&field, &model, &rest, &cond.pose, opts.dt_s).unwrap();
    let a = plain.run(&mut input, 0.5, &opts).unwrap();
    let b = with.run(&mut input, 0.5, &opts).unwrap();
    for (x, y, name) in [
        (&a.heave_m, &b.heave_m, "heave"),
        (&a.roll_rad, &b.roll_rad, "roll"),
        (&a.pitch_rad, &b.pitch_rad, "pitch"),
    ] {
        let range = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let diff = x
            .iter()
            .zip(y)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
        assert!(
            range > 0.0 && diff <= 1e-12 * range,
            "{name}: {diff:e} of {range:e}"
        );
    }
}

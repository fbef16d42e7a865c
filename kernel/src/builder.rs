//! Composing a [`Simulation`]: its setup, then each part of the composition by name, any part
//! left out being the inactive one ([`NoPairs`], [`Frictionless`], [`NoExternal`],
//! [`NoLedger`]), so a composition says only what it uses:
//!
//! ```
//! use dem_kernel::{AllPairs, Coulomb, Material, Particles, SchemeOptions, Setup, Simulation, Vec2};
//!
//! let material = Material::table_4_1();
//! let mut particles = Particles::default();
//! for x in [0.0, 0.0199] {
//!     particles.push(Vec2::new(x, 0.0), Vec2::zeros(), 0.0, 0.01, material.density, material.mass_model);
//! }
//! let setup = Setup {
//!     particles,
//!     walls: Vec::new(),
//!     material,
//!     gravity: Vec2::zeros(),
//!     dt: 1e-5,
//!     options: SchemeOptions::default(),
//! };
//! let mut sim = Simulation::builder(setup).detector(AllPairs).law(Coulomb).build();
//! sim.step().expect("a stable step");
//! assert!(sim.particles().vel[0].x < 0.0, "the overlapping disks push apart");
//! ```

use std::marker::PhantomData;

use crate::contact::tangential::{Frictionless, TangentialLaw};
use crate::cycle::pairs::PoolError;
use crate::detect::{NoPairs, PairDetector};
use crate::external::{ExternalForces, NoExternal};
use crate::ledger::{EnergyLedger, NoLedger};
use crate::saved::SavedContacts;
use crate::simulation::{Setup, Simulation};

/// A [`Simulation`] being composed ([`Simulation::builder`]); [`Builder::build`] makes it.
#[must_use = "a builder does nothing until `build`"]
pub struct Builder<D = NoPairs, T = Frictionless, E = NoExternal, L = NoLedger> {
    setup: Setup,
    detector: D,
    law: PhantomData<T>,
    external: E,
    ledger: L,
    threads: usize,
    history: Option<SavedContacts>,
}

impl Simulation<NoPairs, Frictionless, NoExternal, NoLedger> {
    /// Starts composing a simulation of `setup`: no pair detection, no friction, no external
    /// forces, no energy ledger and one thread until told otherwise.
    pub fn builder(setup: Setup) -> Builder {
        Builder {
            setup,
            detector: NoPairs,
            law: PhantomData,
            external: NoExternal,
            ledger: NoLedger,
            threads: 1,
            history: None,
        }
    }
}

impl<D: PairDetector, T: TangentialLaw, E: ExternalForces, L: EnergyLedger> Builder<D, T, E, L> {
    /// The pair detector (e.g. [`crate::AllPairs`], [`crate::Nbs`], a [`crate::Skin`] over
    /// either). Any detector that returns every overlapping pair gives the same results.
    pub fn detector<D2: PairDetector>(self, detector: D2) -> Builder<D2, T, E, L> {
        Builder {
            setup: self.setup,
            detector,
            law: self.law,
            external: self.external,
            ledger: self.ledger,
            threads: self.threads,
            history: self.history,
        }
    }

    /// The tangential law ([`crate::Coulomb`], [`crate::DissipativeCoulomb`]; a zero-sized
    /// marker, whose type is all the simulation keeps).
    pub fn law<T2: TangentialLaw>(self, _law: T2) -> Builder<D, T2, E, L> {
        Builder {
            setup: self.setup,
            detector: self.detector,
            law: PhantomData,
            external: self.external,
            ledger: self.ledger,
            threads: self.threads,
            history: self.history,
        }
    }

    /// Forces the scene adds each step (drag, springs, ...).
    pub fn external<E2: ExternalForces>(self, external: E2) -> Builder<D, T, E2, L> {
        Builder {
            setup: self.setup,
            detector: self.detector,
            law: self.law,
            external,
            ledger: self.ledger,
            threads: self.threads,
            history: self.history,
        }
    }

    /// The energy ledger ([`crate::Ledger`] books the work of every force).
    pub fn ledger<L2: EnergyLedger>(self, ledger: L2) -> Builder<D, T, E, L2> {
        Builder {
            setup: self.setup,
            detector: self.detector,
            law: self.law,
            external: self.external,
            ledger,
            threads: self.threads,
            history: self.history,
        }
    }

    /// Threads of the contact pass (1, the default, runs everything on the calling thread).
    /// Results are bitwise the same for any count: the pair contacts are resolved in parallel
    /// over fixed chunks of the sorted candidate list and applied on the calling thread in
    /// candidate order, so every force is summed in the same order. At most one thread per
    /// disk is started.
    pub fn threads(self, threads: usize) -> Self {
        Builder { threads, ..self }
    }

    /// Resumes from `saved` at step 0, a packing file's contact history
    /// ([`Simulation::load_history`]), instead of starting the contacts present at t = 0 from
    /// their overlaps: the same simulation as building and then loading it, without a store of
    /// start contacts beside the saved history (most of the peak memory of building from a
    /// large packing file), whose memory is given back as it is loaded.
    /// [`Simulation::initial_contacts`] still counts the contacts present at t = 0.
    pub fn history(self, saved: SavedContacts) -> Self {
        Builder {
            history: Some(saved),
            ..self
        }
    }

    /// The simulation at t = 0. Contacts that exist then start with `F_n = -K_n overlap`
    /// (compression) and `F_t = 0` (docs/files.md, Scene files), unless it resumes from a saved
    /// history ([`Self::history`]).
    ///
    /// # Panics
    /// When the workers of [`Self::threads`] cannot be started; [`Self::try_build`] returns
    /// that as an error. One thread, the default, never fails.
    pub fn build(self) -> Simulation<D, T, E, L> {
        self.try_build()
            .unwrap_or_else(|e| panic!("{e} (Builder::try_build returns this as an error)"))
    }

    /// [`Self::build`], with the workers of [`Self::threads`] that cannot be started an error
    /// instead of a panic (never a quiet fall back to one thread).
    pub fn try_build(self) -> Result<Simulation<D, T, E, L>, PoolError> {
        let sim = Simulation::compose(
            self.setup,
            (self.detector, self.external, self.ledger),
            self.history,
        );
        if self.threads > 1 {
            sim.with_threads(self.threads)
        } else {
            Ok(sim)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::testing::on_floor;
    use crate::{AllPairs, Simulation, Vec2};

    /// The thread count a simulation reports is the pool it runs on: 1 without one, and no
    /// more workers than disks.
    #[test]
    fn threads_reports_the_pool() {
        let disk = |x| (Vec2::new(x, 0.01), Vec2::zeros(), 0.0);
        let one_disk = Simulation::builder(on_floor(&[disk(0.0)]))
            .detector(AllPairs)
            .threads(5000)
            .build();
        assert_eq!(one_disk.threads(), 1);
        let setup = on_floor(&[disk(0.0), disk(0.1), disk(0.2), disk(0.3)]);
        let serial = Simulation::builder(setup.clone())
            .detector(AllPairs)
            .build();
        assert_eq!(serial.threads(), 1);
        let one = Simulation::builder(setup.clone()).threads(1).build();
        assert_eq!(one.threads(), 1);
        let three = Simulation::builder(setup)
            .detector(AllPairs)
            .threads(3)
            .build();
        assert_eq!(three.threads(), 3);
    }
}

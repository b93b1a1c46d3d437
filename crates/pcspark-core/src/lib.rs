//! # pcspark-core
//!
//! Pure-Rust core of pcspark, the simulator of electric sparking between pantograph and catenary
//! (PC). It knows nothing of Python. Equation numbers in the doc comments refer to the seed paper,
//! "Study on electric spark discharge between pantograph and catenary in electrified railway".
//!
//! Modules, one per physical concept:
//! - [`arc`]: arcs as events (ignition, burning, AC current zeros, quenching), arc voltage and
//!   energy, NQ;
//! - [`spark`]: a-spot contact resistance, spot temperature, supply-voltage criterion, a-spot count
//!   and the spark-rate kernel (paper sections 2 and 4, eq. 1–10, 15–16, Figure 13);
//! - [`grid`]: the vehicle–grid model (AT network, CRH380BL-type EMU, T1–T10 run; section 3.2);
//! - [`wear`]: the energies that wear wire and strip (friction, Joule heat in the contact);
//! - [`materials`]: contact-wire alloys and pantograph strips with their sources;
//! - [`stats`], [`random`], [`check`], [`limits`]: shared numerical helpers and size limits;
//! - [`ordered`]: independent jobs on the rayon pool, their results in order;
//! - [`toml_file`]: configuration files with the key path in every error.
//!
//! SI units everywhere; every public function validates its input and returns [`Error`] rather
//! than panicking.
#![warn(missing_docs)]

pub mod arc;
pub mod check;
pub mod dynamics;
pub mod error;
pub mod grid;
pub mod limits;
pub mod materials;
pub mod ordered;
pub mod random;
pub mod spark;
pub mod stats;
pub mod toml_file;
pub mod wear;
pub mod wind;

pub use error::{Error, Result};

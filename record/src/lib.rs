//! Ground-motion records for srths, shared by the master (`srths run`, campaigns) and the
//! ground-motion FMU (`srths_ground_motion.fmu`), so that both play the same samples bit for bit:
//! one reader ([`record`]: two-column text and PEER NGA `.AT2`, accelerations converted to
//! m/s^2) and one interpolation ([`excitation`]: intensity, zero tail, cut, linear interpolation
//! at any time).

pub mod excitation;
pub mod record;

pub use excitation::{Excitation, ExcitationSettings, GroundMotion};
pub use record::{AccelUnit, Record, RecordFormat};

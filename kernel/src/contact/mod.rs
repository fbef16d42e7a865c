//! Contacts, split as in YADE: geometry (overlap, normal, tangent), the relative velocity at
//! the contact point, the force law (forces from geometry, physics and history), the history
//! store, and the application of a contact's force and torque to its particles ([`apply`]).

pub mod apply;
pub mod geometry;
pub mod law;
pub mod relative;
pub mod store;
pub mod tangential;

pub use geometry::ContactGeometry;
pub use law::{resolve, ContactForces, Resolved};
pub use relative::{Motion, RelativeVelocity};
pub use store::{ContactStore, SpringHistory};

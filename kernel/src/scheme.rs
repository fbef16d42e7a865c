//! Readings of the thesis's scheme where section 3.7 is silent (see DESIGN.md, Conventions).

/// How the first half-step velocity is obtained from the scene's `v(0)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum StartVelocity {
    /// The thesis reading: `v(0)` is taken as `V^{-dT/2}` and the first update is a full step,
    /// `V^{dT/2} = V^{-dT/2} + a(0) dT`. First-order error in the velocity.
    #[default]
    Thesis,
    /// `V^{dT/2} = v(0) + a(0) dT/2`: the first update is a half step (same damping closed form
    /// with dT/2), which keeps the leapfrog second order.
    HalfStep,
}

/// How the stored spring force of a contact follows the contact when its normal turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HistoryUpdate {
    /// Thesis section 3.5 as written: `F_n = F^T . n_new + dF_n`, `F_t = F^T . t_new + dF_t`,
    /// i.e. the previous spring force vector is projected onto the new normal and tangent.
    #[default]
    Project,
    /// The previous normal and tangential magnitudes are kept and re-attached to the new
    /// normal and tangent (a rotation of the stored force vector with the contact).
    Rotate,
}

/// Options of the central-difference scheme.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SchemeOptions {
    /// First half-step velocity.
    pub start: StartVelocity,
    /// Spring history update when the normal turns.
    pub history: HistoryUpdate,
}

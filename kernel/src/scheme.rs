//! Readings of the thesis's scheme where section 3.7 is silent, each a named option (the
//! `[time]` keys of docs/files.md), with the thesis's reading as the default.

/// The revision of the kernel's arithmetic under the implicit dashpots, or any scheme whose
/// arithmetic is not [`EXPLICIT_NUMERICS`]: changed by every commit that means to change
/// results (a scheme's method, a law's formula), so that stored results keyed on it (the slope
/// study's finished runs and checkpoints, [`SchemeOptions::numerics`]) are not taken for the
/// new kernel's. A scheme's name alone did not do: `second_order` kept its name when its
/// dashpots became L-stable.
pub const NUMERICS: &str = "2026-12-24b: l_stable steps as impulse balances at the solved \
     velocity; direct solves below 8 disks, else the explicit midpoint rule where the damping is \
     resolved and conjugate gradients to a share of the step's error estimate; a new contact's \
     tangential spring from the estimated moment of touch; solves stopped also at 3 % of the last step's velocity change";

/// The revision of the thesis's explicit arithmetic (lagged dashpots, increment onset): the
/// text the kernel's one revision had when that arithmetic last changed, kept byte for byte
/// when [`NUMERICS`] moved on without touching it, so that the thesis-scheme runs stored
/// under it (hours of dt = 1e-6 s) stay valid; a stored run recomputed at HEAD is compared
/// with its stored result to the last bit (tests/pages_match_head.rs).
pub const EXPLICIT_NUMERICS: &str =
    "2026-12-17b: l_stable dashpots; sliding forces corrected once at the solved velocity";

/// A scheme option whose values have names: the spelling of scene files, `summary.json` and
/// the pages (`time.start = "half_step"`), owned here so that every reader and writer uses
/// the same.
pub trait Named: Copy + PartialEq + 'static {
    /// Every value's name, in the order of [`Named::VALUES`].
    const NAMES: &'static [&'static str];
    /// Every value.
    const VALUES: &'static [Self];
    /// Earlier names still read, with the value each now means.
    const FORMER: &'static [(&'static str, Self)] = &[];

    /// The value's name.
    fn name(self) -> &'static str {
        let k = Self::VALUES.iter().position(|v| *v == self);
        Self::NAMES[k.expect("every value is listed")]
    }

    /// The value of a name or a former name; `None` for any other text.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|k| Self::VALUES[k])
            .or_else(|| Self::FORMER.iter().find(|f| f.0 == name).map(|f| f.1))
    }
}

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

/// How a contact that starts during a step gets its first spring force.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Onset {
    /// Thesis 3.5 as written: the spring starts at zero and its first increment `K dV dT`
    /// includes the gap closed during the step before contact (a first-order error).
    #[default]
    Increment,
    /// The normal spring starts at `-K_n overlap`, the force the overlap implies.
    Overlap,
}

/// How the contact dashpots (and the global damping) act over a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Damping {
    /// Thesis reading: the dashpots use the latest half-step velocity `V^{T - dT/2}`, lagged by
    /// half a step; the global damping acts at the mean of the two half-step velocities.
    /// Explicit; first order; the dashpot bounds the stable step.
    #[default]
    Lagged,
    /// The dashpots and the global damping act at the mean `(V^{T-dT/2} + V^{T+dT/2})/2`,
    /// solved implicitly over the contact graph each step
    /// (`(M (1 + alpha dT/2) + dT/2 C) V+ = ...`). Second order and A-stable but not L-stable:
    /// where the dashpot is not resolved (`c dT / m >> 1`) the relative velocity flips sign
    /// every step instead of dying out ([`crate::implicit`]).
    Trapezoidal,
    /// The three-stage L-stable SDIRK method over the contact graph ([`crate::implicit`]):
    /// second order where the damping is resolved, and a strongly damped relative velocity
    /// dies out within the step where it is not. Three solves of the same system per step.
    LStable,
}

impl Damping {
    /// Whether the dashpots are solved over the contact graph (every reading but the lagged).
    pub fn is_implicit(self) -> bool {
        self != Damping::Lagged
    }
}

impl Named for StartVelocity {
    const NAMES: &'static [&'static str] = &["thesis", "half_step"];
    const VALUES: &'static [Self] = &[StartVelocity::Thesis, StartVelocity::HalfStep];
}

impl Named for HistoryUpdate {
    const NAMES: &'static [&'static str] = &["project", "rotate"];
    const VALUES: &'static [Self] = &[HistoryUpdate::Project, HistoryUpdate::Rotate];
}

impl Named for Onset {
    const NAMES: &'static [&'static str] = &["increment", "overlap"];
    const VALUES: &'static [Self] = &[Onset::Increment, Onset::Overlap];
}

impl Named for Damping {
    const NAMES: &'static [&'static str] = &["lagged", "trapezoidal", "l_stable"];
    const VALUES: &'static [Self] = &[Damping::Lagged, Damping::Trapezoidal, Damping::LStable];
    /// `implicit`: the trapezoidal rule's name before the L-stable method existed.
    const FORMER: &'static [(&'static str, Self)] = &[("implicit", Damping::Trapezoidal)];
}

/// Options of the central-difference scheme.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SchemeOptions {
    /// First half-step velocity.
    pub start: StartVelocity,
    /// Spring history update when the normal turns.
    pub history: HistoryUpdate,
    /// First spring force of a new contact.
    pub onset: Onset,
    /// Where the dashpots read the velocity.
    pub damping: Damping,
}

impl SchemeOptions {
    /// The thesis reading (all defaults).
    pub fn thesis() -> Self {
        Self::default()
    }

    /// Every first-order ingredient removed: half-step start, onset at the overlap force,
    /// L-stable implicit damping.
    pub fn second_order() -> Self {
        SchemeOptions {
            start: StartVelocity::HalfStep,
            history: HistoryUpdate::Project,
            onset: Onset::Overlap,
            damping: Damping::LStable,
        }
    }

    /// The revision of these options' arithmetic: [`EXPLICIT_NUMERICS`] for lagged dashpots
    /// with the increment onset (the only options that neither the implicit solve nor the
    /// overlap onset reaches), else [`NUMERICS`].
    pub fn numerics(&self) -> &'static str {
        if self.damping == Damping::Lagged && self.onset == Onset::Increment {
            EXPLICIT_NUMERICS
        } else {
            NUMERICS
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip<T: Named + std::fmt::Debug>() {
        assert_eq!(T::NAMES.len(), T::VALUES.len());
        for &v in T::VALUES {
            assert_eq!(T::from_name(v.name()), Some(v), "{v:?}");
        }
        assert_eq!(T::from_name("no such name"), None);
    }

    /// Every value has one name that reads back as itself; a former name still reads.
    #[test]
    fn names_read_back() {
        round_trip::<StartVelocity>();
        round_trip::<HistoryUpdate>();
        round_trip::<Onset>();
        round_trip::<Damping>();
        assert_eq!(Damping::from_name("implicit"), Some(Damping::Trapezoidal));
        assert_eq!(Damping::LStable.name(), "l_stable");
    }
}

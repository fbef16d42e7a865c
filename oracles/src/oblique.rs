//! A disk's impact on a rigid wall with the linear no-tension normal contact and the
//! Coulomb-capped tangential spring-dashpot: the 2D linear-spring form of the particle-impact
//! tests of Chung & Ooi (Granular Matter 13:643-656, 2011; tests 2-4 and 6).
//!
//! Derived here. The wall is the plane `y = 0`, the disk (mass `m`, radius `r`, moment of
//! inertia `I` about its centre) above it, approaching at the normal speed `v_n > 0` with the
//! centre's tangential velocity `v_t` and the spin `omega` (counter-clockwise). The disk's
//! contact point, at `-r y` from the centre, moves along the wall with the slip
//!
//! `u = v_t + omega r` (the point velocity `V + omega k x (-r y)`).
//!
//! A tangential force `F` (along `x`, on the disk) acts at that point, so `m dv_t/dt = F` and,
//! with the torque `(-r y) x (F x) = r F k`, `I domega/dt = r F`; hence
//!
//! `du/dt = kappa F / m`, `kappa = 1 + m r^2 / I`
//!
//! (`kappa = 7/2` for the sphere mass `I = 2/5 m r^2`, `3` for the disk mass `I = 1/2 m r^2`).
//! The normal part is the overlap `delta` of the no-tension collision
//! ([`crate::collision::no_tension`]): `m delta'' = -N`, `N = K_n delta + c_n delta'`,
//! `c_n = beta K_n`, from `delta(0) = 0`, `delta'(0) = v_n` until `N` returns to zero at
//! `t_f = 2 A(zeta) / omega_n` with `delta'(t_f) = -e v_n`.
//!
//! The tangential element is a spring `S` (`dS/dt = K_t u`) in parallel with a dashpot
//! `c_t u`, `c_t = beta K_t`, pushing back on the slip, `F = -(S + c_t u)`, while the total
//! stays under the Coulomb limit, `|S + c_t u| <= mu N` (sticking). Beyond it the total is the
//! limit, `F = -mu N sgn(S + c_t u)` (sliding), the spring gives up load to stay within
//! `|S| <= mu N` and the dashpot carries the rest (the energy-consistent split of a sliding
//! contact: the spring only loses load). The contact slides again from sticking when
//! `|S + c_t u|` exceeds `mu N`, and sticks again from sliding when it falls below it.
//!
//! Closed forms:
//!
//! * Onset. At `t = 0+`, `N = c_n v_n` and the total is `c_t u_0`, so the contact starts
//!   sliding iff `beta K_t |u_0| > mu beta K_n v_n`; without damping both start at zero and
//!   grow at `K_t u_0` and `K_n v_n`, the same test: it slides at onset iff
//!   `K_t |u_0| > mu K_n v_n` ([`WallImpact::slides_at_onset`]).
//! * Gross sliding. A contact that slides throughout takes the tangential impulse
//!   `-mu sgn(u_0) int N dt = -mu sgn(u_0) m (1 + e) v_n` (the normal impulse), so
//!   `v_t' = v_t - mu (1 + e) v_n sgn(u_0)`, `omega' = omega - mu (1 + e) v_n m r sgn(u_0) / I`
//!   and `u' = u_0 - kappa mu (1 + e) v_n sgn(u_0)`: the rigid-body sliding impact
//!   ([`WallImpact::gross_sliding`]). It needs the slip to keep its sign,
//!   `|u_0| >= kappa mu (1 + e) v_n`, and the total to stay over the limit throughout; once
//!   the spring sits on the limit, the total `mu N + c_t |u|` does while `u` keeps its sign.
//! * Sticking without damping (`beta = 0`): the slip is a harmonic oscillator,
//!   `m u'' / kappa = -K_t u`, so `u = u_0 cos(omega_t t)`, `S = K_t u_0 sin(omega_t t) /
//!   omega_t`, `omega_t = sqrt(kappa K_t / m)`, while `N = K_n v_n sin(omega_n t) / omega_n`;
//!   the first slip is the first root of `mu N = K_t |u_0| sin(omega_t t) / omega_t`
//!   ([`WallImpact::first_slip_undamped`]), which lies before `pi / omega_n` when
//!   `omega_t < omega_n`.
//!
//! Between these (a contact that sticks and slides in turn, with damping) no closed form is
//! known to us for the linear law, and [`WallImpact::reference`] integrates the continuous
//! model above: classical RK4 at a tiny step, each switch between sticking and sliding and the
//! contact's end located within its step by bisection; sliding, the spring is projected onto
//! the limit after each step. It is a numerical reference, not a closed form; its unit tests
//! hold it to the closed forms where they apply, and to itself at half the step (to 3e-7 m/s:
//! where the slip reverses, the modes switch at the step's scale).

use crate::collision::no_tension::no_tension_restitution;

/// The impact of a disk on a wall (module doc), SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallImpact {
    /// Mass `m`, kg.
    pub mass: f64,
    /// Radius `r`, m (the lever arm of the tangential force).
    pub radius: f64,
    /// Moment of inertia `I` about the centre, kg m^2.
    pub inertia: f64,
    /// Normal spring stiffness `K_n`, N/m.
    pub kn: f64,
    /// Tangential spring stiffness `K_t`, N/m.
    pub kt: f64,
    /// Contact damping constant `beta`, s: `c_n = beta K_n`, `c_t = beta K_t`.
    pub beta: f64,
    /// Friction coefficient `mu`.
    pub mu: f64,
    /// Normal approach speed `v_n > 0`, m/s.
    pub v_n: f64,
    /// Tangential velocity of the centre before the impact, m/s.
    pub v_t: f64,
    /// Spin before the impact, rad/s, counter-clockwise.
    pub omega: f64,
}

/// The steps per normal contact at which [`WallImpact::reference`] agrees with itself at
/// twice the steps to 3e-7 m/s for a 0.1 m/s impact (its unit test).
pub const STEPS: usize = 20_000;

/// The state after the impact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rebound {
    /// Normal rebound speed (away from the wall), m/s.
    pub v_n: f64,
    /// Tangential velocity of the centre, m/s.
    pub v_t: f64,
    /// Spin, rad/s.
    pub omega: f64,
    /// Whether the contact slid from its start to its end.
    pub slid_throughout: bool,
    /// When the contact first went from sticking to sliding, s (`None`: it never did).
    pub first_slip: Option<f64>,
}

impl Rebound {
    /// The slip of the contact point after the impact, `v_t + omega r`.
    pub fn slip(&self, radius: f64) -> f64 {
        self.v_t + self.omega * radius
    }

    /// The rebound angle of the contact point from the normal, `atan(u' / v_n')`, degrees (the
    /// tests of Chung & Ooi).
    pub fn rebound_angle_deg(&self, radius: f64) -> f64 {
        (self.slip(radius) / self.v_n).atan().to_degrees()
    }
}

/// The contact damping `beta` whose no-tension restitution is `e` (0 < e <= 1) for the
/// effective mass `m_eff` and stiffness `kn`: `zeta` from `e = exp(-2 zeta A(zeta))` by
/// bisection (`e` falls strictly with `zeta`), then `beta = 2 zeta sqrt(m_eff / kn)`
/// (`zeta = beta K_n / (2 sqrt(K_n m_eff))`).
pub fn beta_for_restitution(e: f64, kn: f64, m_eff: f64) -> f64 {
    assert!(e > 0.0 && e <= 1.0, "restitution {e} outside (0, 1]");
    if e == 1.0 {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while no_tension_restitution(hi) > e {
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if no_tension_restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * 0.5 * (lo + hi) * (m_eff / kn).sqrt()
}

/// The continuous state of the reference integration: overlap, its rate, slip, tangential
/// spring and the tangential impulse `int F dt`.
#[derive(Clone, Copy, Debug)]
struct State {
    delta: f64,
    rate: f64,
    slip: f64,
    spring: f64,
    impulse: f64,
}

/// Sticking, or sliding with the sign of the total tangential force `S + c_t u`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Mode {
    Stick,
    Slide(f64),
}

impl WallImpact {
    /// `kappa = 1 + m r^2 / I` (module doc).
    pub fn kappa(&self) -> f64 {
        1.0 + self.mass * self.radius * self.radius / self.inertia
    }

    /// Normal damping ratio `zeta = beta K_n / (2 sqrt(K_n m))`.
    pub fn zeta(&self) -> f64 {
        self.beta * self.kn / (2.0 * (self.kn * self.mass).sqrt())
    }

    /// Normal frequency `omega_n = sqrt(K_n / m)`.
    pub fn omega_n(&self) -> f64 {
        (self.kn / self.mass).sqrt()
    }

    /// The sticking contact's tangential frequency `omega_t = sqrt(kappa K_t / m)` (module doc).
    pub fn omega_t(&self) -> f64 {
        (self.kappa() * self.kt / self.mass).sqrt()
    }

    /// Normal restitution `e = exp(-2 zeta A(zeta))` ([`crate::collision::no_tension`]).
    pub fn restitution(&self) -> f64 {
        no_tension_restitution(self.zeta())
    }

    /// The slip before the impact, `u_0 = v_t + omega r`.
    pub fn slip(&self) -> f64 {
        self.v_t + self.omega * self.radius
    }

    /// Whether the contact slides at its onset, `K_t |u_0| > mu K_n v_n` (module doc).
    pub fn slides_at_onset(&self) -> bool {
        self.kt * self.slip().abs() > self.mu * self.kn * self.v_n
    }

    /// The rigid-body sliding impact, `v_t' = v_t - mu (1 + e) v_n sgn(u_0)` and
    /// `omega' = omega - mu (1 + e) v_n m r sgn(u_0) / I` (module doc): the answer where the
    /// contact slides throughout ([`Rebound::slid_throughout`] of [`Self::reference`]).
    pub fn gross_sliding(&self) -> Rebound {
        let e = self.restitution();
        let impulse = -self.mu * (1.0 + e) * self.v_n * self.mass * self.slip().signum();
        Rebound {
            v_n: e * self.v_n,
            v_t: self.v_t + impulse / self.mass,
            omega: self.omega + impulse * self.radius / self.inertia,
            slid_throughout: true,
            first_slip: None,
        }
    }

    /// Without damping and sticking at onset: the first root of
    /// `mu K_n v_n sin(omega_n t) / omega_n = K_t |u_0| sin(omega_t t) / omega_t` (module doc),
    /// by a scan at `1/1000` of the normal contact and bisection; `None` with damping, sliding
    /// at onset or no slip.
    pub fn first_slip_undamped(&self) -> Option<f64> {
        if self.beta != 0.0 || self.slides_at_onset() || self.slip() == 0.0 {
            return None;
        }
        let (wn, wt) = (self.omega_n(), self.omega_t());
        let margin = |t: f64| {
            self.mu * self.kn * self.v_n * (wn * t).sin() / wn
                - self.kt * self.slip().abs() * (wt * t).sin() / wt
        };
        let end = std::f64::consts::PI / wn;
        let step = end / 1000.0;
        let mut lo = step;
        while margin(lo + step) > 0.0 {
            lo += step;
            if lo > end {
                return None;
            }
        }
        let mut hi = lo + step;
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid == lo || mid == hi {
                break;
            }
            if margin(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The normal force `N = K_n delta + c_n delta'`.
    fn normal(&self, s: &State) -> f64 {
        self.kn * (s.delta + self.beta * s.rate)
    }

    /// The total tangential force of the element, `S + c_t u` (pushing back on the slip).
    fn total(&self, s: &State) -> f64 {
        s.spring + self.beta * self.kt * s.slip
    }

    /// Time derivative of the state in `mode` (module doc).
    fn derivative(&self, s: &State, mode: Mode) -> State {
        let n = self.normal(s);
        let force = match mode {
            Mode::Stick => -self.total(s),
            Mode::Slide(sign) => -self.mu * n * sign,
        };
        State {
            delta: s.rate,
            rate: -n / self.mass,
            slip: self.kappa() * force / self.mass,
            spring: self.kt * s.slip,
            impulse: force,
        }
    }

    /// One RK4 step of length `h` in `mode`; sliding, the spring is then held within the
    /// limit (a projection: its error is first order in `h`, where the spring meets or leaves
    /// the limit).
    fn rk4(&self, s: &State, mode: Mode, h: f64) -> State {
        let at = |base: &State, k: &State, f: f64| State {
            delta: base.delta + f * k.delta,
            rate: base.rate + f * k.rate,
            slip: base.slip + f * k.slip,
            spring: base.spring + f * k.spring,
            impulse: base.impulse + f * k.impulse,
        };
        let k1 = self.derivative(s, mode);
        let k2 = self.derivative(&at(s, &k1, h / 2.0), mode);
        let k3 = self.derivative(&at(s, &k2, h / 2.0), mode);
        let k4 = self.derivative(&at(s, &k3, h), mode);
        let comb = |a: f64, b: f64, c: f64, d: f64| (a + 2.0 * b + 2.0 * c + d) * h / 6.0;
        let mut next = State {
            delta: s.delta + comb(k1.delta, k2.delta, k3.delta, k4.delta),
            rate: s.rate + comb(k1.rate, k2.rate, k3.rate, k4.rate),
            slip: s.slip + comb(k1.slip, k2.slip, k3.slip, k4.slip),
            spring: s.spring + comb(k1.spring, k2.spring, k3.spring, k4.spring),
            impulse: s.impulse + comb(k1.impulse, k2.impulse, k3.impulse, k4.impulse),
        };
        if let Mode::Slide(_) = mode {
            let cap = self.mu * self.normal(&next).max(0.0);
            next.spring = next.spring.clamp(-cap, cap);
        }
        next
    }

    /// What ends the current mode at state `s`: the contact's end (`N < 0`) or the switch
    /// between sticking and sliding; `None` while neither.
    fn event(&self, s: &State, mode: Mode) -> Option<Mode> {
        let limit = self.mu * self.normal(s);
        let total = self.total(s);
        if self.normal(s) < 0.0 {
            return Some(mode);
        }
        match mode {
            Mode::Stick if total.abs() > limit => Some(Mode::Slide(total.signum())),
            Mode::Slide(sign) if sign * total < limit => Some(Mode::Stick),
            _ => None,
        }
    }

    /// The reference solution of the continuous model (module doc): RK4 at the step
    /// `t_f / steps` (`t_f` the normal contact's duration), each mode switch and the end
    /// located within its step by bisection on the step's length.
    pub fn reference(&self, steps: usize) -> Rebound {
        let duration =
            crate::collision::no_tension::no_tension_duration(self.omega_n(), self.zeta());
        let h = duration / steps as f64;
        let mut s = State {
            delta: 0.0,
            rate: self.v_n,
            slip: self.slip(),
            spring: 0.0,
            impulse: 0.0,
        };
        let mut mode = if self.slides_at_onset() {
            Mode::Slide(self.slip().signum())
        } else {
            Mode::Stick
        };
        let (mut t, mut slid_throughout, mut first_slip) = (0.0, mode != Mode::Stick, None);
        // A contact switches a few times; a count beyond this would be a chattering loop.
        for _ in 0..steps * 100 {
            let next = self.rk4(&s, mode, h);
            if self.event(&next, mode).is_none() {
                s = next;
                t += h;
                continue;
            }
            // Bisect on the sub-step: `lo` has no event, `hi` has one.
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if mid == lo || mid == hi {
                    break;
                }
                if self.event(&self.rk4(&s, mode, mid), mode).is_some() {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            s = self.rk4(&s, mode, hi);
            t += hi;
            if self.normal(&s) < 0.0 {
                return Rebound {
                    v_n: -s.rate,
                    v_t: self.v_t + s.impulse / self.mass,
                    omega: self.omega + s.impulse * self.radius / self.inertia,
                    slid_throughout,
                    first_slip,
                };
            }
            let new = self
                .event(&s, mode)
                .expect("the bisection ends on the event's side");
            if mode == Mode::Stick && first_slip.is_none() {
                first_slip = Some(t);
            }
            slid_throughout &= new != Mode::Stick;
            mode = new;
        }
        panic!("no end of the contact within {steps} steps: {self:?}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 7.5 mm disk with sphere mass (2560 kg/m^3), Table 4-1's springs and friction
    /// (K_n = 200 N/m, K_t = 20 N/m, mu = tan 35 deg), at 0.1 m/s and incidence `deg`.
    fn impact(e: f64, deg: f64, omega: f64) -> WallImpact {
        let r = 0.0075;
        let mass = 4.0 / 3.0 * std::f64::consts::PI * r * r * r * 2560.0;
        let th = deg.to_radians();
        WallImpact {
            mass,
            radius: r,
            inertia: 0.4 * mass * r * r,
            kn: 200.0,
            kt: 20.0,
            beta: beta_for_restitution(e, 200.0, mass),
            mu: 35f64.to_radians().tan(),
            v_n: 0.1 * th.cos(),
            v_t: 0.1 * th.sin(),
            omega,
        }
    }

    /// The inversion reproduces the target restitution; e = 1 needs no damping.
    #[test]
    fn beta_for_restitution_inverts_the_no_tension_restitution() {
        for e in [0.05, 0.3, 0.7, 0.95, 0.999] {
            let p = impact(e, 0.0, 0.0);
            assert!(
                (p.restitution() - e).abs() < 1e-14,
                "{e}: {}",
                p.restitution()
            );
        }
        assert_eq!(beta_for_restitution(1.0, 200.0, 1.0), 0.0);
    }

    /// Head-on, the reference integration's rebound is the no-tension closed form
    /// `e v_n`, with no tangential impulse.
    #[test]
    fn reference_rebound_is_the_no_tension_restitution() {
        for e in [0.2, 0.6, 1.0] {
            let p = impact(e, 0.0, 0.0);
            let r = p.reference(STEPS);
            assert!((r.v_n - e * p.v_n).abs() < 1e-12, "{e}: {r:?}");
            assert_eq!((r.v_t, r.omega), (0.0, 0.0));
        }
    }

    /// Where the contact slides at onset with a slip well above `kappa mu (1 + e) v_n`, the
    /// reference slides throughout and equals the rigid-body sliding closed form, with and
    /// without spin.
    #[test]
    fn reference_equals_gross_sliding_where_it_slides_throughout() {
        for (e, deg, omega) in [(0.9, 85.0, 0.0), (0.5, 88.0, 0.0), (0.9, 0.0, -120.0)] {
            let p = impact(e, deg, omega);
            assert!(p.slides_at_onset());
            let (r, g) = (p.reference(STEPS), p.gross_sliding());
            assert!(r.slid_throughout, "{r:?}");
            for (a, b) in [
                (r.v_n, g.v_n),
                (r.v_t, g.v_t),
                (r.omega * p.radius, g.omega * p.radius),
            ] {
                assert!((a - b).abs() < 1e-12, "{p:?}: {r:?} vs {g:?}");
            }
        }
    }

    /// Sliding at onset is `K_t |u_0| > mu K_n v_n`: just below the threshold the contact
    /// sticks at onset, just above it slides.
    #[test]
    fn onset_threshold() {
        let p = impact(0.9, 0.0, 0.0);
        let ratio = p.mu * p.kn / p.kt;
        let at = |x: f64| WallImpact {
            v_t: x * ratio * p.v_n,
            ..p
        };
        assert!(!at(0.999).slides_at_onset() && at(1.001).slides_at_onset());
        assert!(at(1.001).reference(STEPS).first_slip.is_none());
        assert!(at(0.999).reference(STEPS).first_slip.is_some());
    }

    /// Without damping, a contact that sticks at onset oscillates harmonically at omega_t and
    /// first slips where `mu N` meets `K_t |u_0| sin(omega_t t) / omega_t`: the reference's
    /// first slip is at the closed form's root.
    #[test]
    fn undamped_stick_slips_at_the_harmonic_root() {
        for deg in [10.0, 45.0, 80.0] {
            let p = impact(1.0, deg, 0.0);
            let root = p.first_slip_undamped().expect("sticks, then slips");
            let got = p.reference(STEPS).first_slip.expect("slips");
            assert!((got - root).abs() < 1e-9 * root, "{deg}: {got} vs {root}");
        }
    }

    /// Mixed stick-slip with damping: at [`STEPS`], halving the step changes the reference
    /// by less than 3e-7 m/s in `v_t` and `omega r` (measured: 1.2e-7 m/s at 60 deg, as at
    /// 10x the steps: where the slip reverses the modes switch at the step's scale, and
    /// that part does not converge with the step), a decade or more below the kernel's errors
    /// at dt = 1e-5 s (1e-6 to 4e-5 m/s, `tests/chung_ooi.rs`).
    #[test]
    fn reference_converges_in_its_step() {
        for deg in [5.0, 30.0, 60.0, 80.0] {
            let p = impact(0.7, deg, 0.0);
            let (a, b) = (p.reference(STEPS), p.reference(2 * STEPS));
            assert!((a.v_t - b.v_t).abs() < 3e-7, "{deg}: {a:?} {b:?}");
            assert!(
                (a.omega - b.omega).abs() * p.radius < 3e-7,
                "{deg}: {a:?} {b:?}"
            );
            assert!((a.v_n - b.v_n).abs() < 1e-12, "{deg}: {a:?} {b:?}");
        }
    }
}

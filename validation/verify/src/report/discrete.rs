//! Section: the kernel computes the scheme it claims (kernel vs the exact discrete solution).

use crate::cases::{collision, wall, CaseOptions};
use crate::compare::discrete::{
    collision_agreement, roundoff_bounds, wall_agreement, DiscreteAgreement,
};
use dem_pages::markdown::{sig, Table};
use dem_pages::page::Section;

fn row(t: &mut Table, case: String, a: &DiscreteAgreement, position: f64) {
    let (bx, bu) = roundoff_bounds(a.steps, position, a.max_overlap);
    let end = if a.drift_from as usize > a.steps {
        "holds".to_string()
    } else {
        format!("step {}", a.drift_from)
    };
    t.row(vec![
        case,
        a.steps.to_string(),
        end,
        sig(a.overlap, 2),
        sig(bx, 2),
        sig(a.rate, 2),
        sig(bu, 2),
    ]);
}

/// Builds the section.
pub fn section() -> Section {
    let mut s = Section::new("The kernel computes the scheme it claims");
    s.push(
        "While the contact holds and pushes, the thesis cycle (section 3.7) applied to the wall \
         and to the head-on collision is an affine recurrence on the overlap, solved exactly by \
         the oracle (matrix power by repeated squaring, cross-checked with its eigen form). After \
         the contact phase (no overlap, or a total normal force that would pull, where the \
         kernel's no-tension clamp acts) no force acts and the state drifts. Columns: relative \
         max differences `max|kernel - exact| / max|exact|` of the overlap and of the half-step \
         overlap rate, beside the round-off bounds derived in `compare::discrete::roundoff_bounds` \
         (`4 N eps`, times `1 + position/overlap` for the overlap, which the kernel forms from \
         disk positions). dt = 1e-6 s, thesis start.",
    );
    let mut t = Table::new(&[
        "case",
        "steps",
        "contact phase",
        "overlap diff",
        "bound",
        "rate diff",
        "bound",
    ]);
    for beta in [0.0, 0.01, 0.1] {
        for alpha in [0.0, 3.0] {
            let a = wall_agreement(&CaseOptions::thesis(1e-6, beta, alpha), 25_000);
            row(
                &mut t,
                format!("wall, beta = {beta} s, alpha = {alpha} 1/s"),
                &a,
                wall::RADIUS,
            );
        }
    }
    for beta in [0.0, 0.001, 0.01, 0.1] {
        let a = collision_agreement(&CaseOptions::thesis(1e-6, beta, 0.0), 20_000);
        row(
            &mut t,
            format!("collision, beta = {beta} s"),
            &a,
            2.0 * collision::RADIUS,
        );
    }
    s.push(&t.render());
    s.push(
        "The undamped wall case stops at 25 000 steps: under the thesis start the discrete motion \
         overshoots (`y_n = y_0 cos(theta (n + 1/2)) / cos(theta/2)`) and the disk leaves the wall \
         at its first top, near step 30 000, where the recurrence no longer applies.",
    );
    s
}

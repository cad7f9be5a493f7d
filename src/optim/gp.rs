//! Geometric programs (GPs) in log space, solved as exponential-cone programs with clarabel
//! (through the row builder of [`super::qp`]).
//!
//! *Problem.* Variables x ∈ ℝⁿ, x > 0. Minimise a posynomial f₀(x) subject to posynomial
//! constraints fᵢ(x) ≤ 1 and monomial equalities gⱼ(x) = 1. A monomial is c·Π xⱼ^aⱼ with
//! c > 0 and real aⱼ; a posynomial is a sum of monomials.
//!
//! *Convex form.* With y = log x a monomial becomes exp(a·y + log c), so
//! - a monomial constraint c·Π xⱼ^aⱼ ≤ 1 is the linear row a·y ≤ −log c, and an equality
//!   the linear row a·y = −log c;
//! - a posynomial constraint Σₖ exp(aₖ·y + bₖ) ≤ 1 (bₖ = log cₖ, two or more terms) is, with
//!   one auxiliary uₖ per term, uₖ ≥ exp(aₖ·y + bₖ) for every k and Σₖ uₖ ≤ 1;
//! - the objective is minimised through its epigraph t ≥ log f₀(x): with one term, the linear
//!   objective a·y (+ b) directly; with several, minimise t subject to
//!   uₖ ≥ exp(aₖ·y + bₖ − t) and Σₖ uₖ ≤ 1.
//!
//! *Rows and sign conventions* (clarabel reads every row as s = b − A·v in its cone; the column
//! vector is v = (y₀ … yₙ₋₁, t, u₀, u₁, …), t present only for a multi-term objective):
//! - linear "≤" row for a·y ≤ β: A-row = a, b = β, s = β − a·y ≥ 0 (`NonnegativeConeT`);
//! - linear "=" row for a·y = β: A-row = a, b = β, s = 0 (`ZeroConeT`);
//! - exponential cone for u ≥ exp(a·y + β − t): three rows
//!   1. s₁ = a·y + β − t: A-row = (−a on y, +1 on t), b = β;
//!   2. s₂ = 1: A-row = 0, b = 1;
//!   3. s₃ = u: A-row = −1 on u, b = 0;
//!
//!   and clarabel's cone s₂·exp(s₁/s₂) ≤ s₃ then reads exp(a·y + β − t) ≤ u (for a constraint
//!   posynomial there is no t entry);
//! - the sum row Σ uₖ ≤ 1: A-row = +1 on each uₖ, b = 1.
//!
//! Nothing outside `optim/` names a clarabel type.

use super::OptimError;
use super::qp::{Qp, QpSettings, QpStatus, RowKind};

/// A monomial `c·Π x[j]^a_j` (c > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Monomial {
    /// Coefficient c > 0.
    pub coeff: f64,
    /// Exponents (variable index, a_j); an index may appear once.
    pub exponents: Vec<(usize, f64)>,
}

impl Monomial {
    /// `c·Π x[j]^a_j`.
    pub fn new(coeff: f64, exponents: &[(usize, f64)]) -> Monomial {
        Monomial {
            coeff,
            exponents: exponents.to_vec(),
        }
    }

    /// Value at `x` (natural, not log, variables). Indices out of range count as x = 1.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.exponents.iter().fold(self.coeff, |acc, &(j, a)| {
            acc * x.get(j).map_or(1.0, |v| v.powf(a))
        })
    }
}

/// A posynomial: a sum of monomials.
#[derive(Debug, Clone, PartialEq)]
pub struct Posynomial {
    /// The terms (at least one).
    pub terms: Vec<Monomial>,
}

impl Posynomial {
    /// Σ of `terms`.
    pub fn new(terms: Vec<Monomial>) -> Posynomial {
        Posynomial { terms }
    }

    /// Value at `x` (natural variables).
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|m| m.eval(x)).sum()
    }
}

impl From<Monomial> for Posynomial {
    fn from(m: Monomial) -> Posynomial {
        Posynomial { terms: vec![m] }
    }
}

/// How a GP solve ended (verdict as data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GpStatus {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to clarabel's reduced tolerances only.
    AlmostSolved,
    /// The constraints cannot all hold.
    Infeasible,
    /// The objective is unbounded below (tends to 0 in natural variables).
    Unbounded,
    /// Iteration or time limit reached.
    LimitReached,
    /// Numerical trouble or lack of progress.
    NumericalFailure,
}

impl GpStatus {
    /// Whether the point is an optimum (`Solved` or `AlmostSolved`).
    pub fn is_optimal(self) -> bool {
        matches!(self, GpStatus::Solved | GpStatus::AlmostSolved)
    }
}

impl From<QpStatus> for GpStatus {
    fn from(s: QpStatus) -> GpStatus {
        // Exhaustive: QpStatus is itself an exhaustive map of clarabel's SolverStatus.
        match s {
            QpStatus::Solved => GpStatus::Solved,
            QpStatus::AlmostSolved => GpStatus::AlmostSolved,
            QpStatus::Infeasible => GpStatus::Infeasible,
            QpStatus::Unbounded => GpStatus::Unbounded,
            QpStatus::LimitReached => GpStatus::LimitReached,
            QpStatus::NumericalFailure => GpStatus::NumericalFailure,
        }
    }
}

/// Tolerances of [`Gp::solve`]. Exponential cones do not reach the 1e-12 of the QP defaults;
/// 1e-10 still gives the optimum to far better than the 1e-4 the tests ask.
#[derive(Debug, Clone, Copy)]
pub struct GpSettings {
    /// Absolute and relative duality-gap tolerance (in log space).
    pub tol_gap: f64,
    /// Primal/dual feasibility tolerance (in log space).
    pub tol_feas: f64,
    /// Iteration cap.
    pub max_iter: u32,
}

impl Default for GpSettings {
    fn default() -> Self {
        GpSettings {
            tol_gap: 1e-10,
            tol_feas: 1e-10,
            max_iter: 200,
        }
    }
}

/// Result of [`Gp::solve`].
#[derive(Debug, Clone)]
pub struct GpSolution {
    /// How the solve ended.
    pub status: GpStatus,
    /// The point in natural variables, x = exp(y) (meaningful when optimal).
    pub x: Vec<f64>,
    /// f₀(x), evaluated at `x`.
    pub objective: f64,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// A geometric program under construction (see the module doc).
#[derive(Debug, Clone)]
pub struct Gp {
    n: usize,
    objective: Posynomial,
    le_one: Vec<Posynomial>,
    eq_one: Vec<Monomial>,
}

impl Gp {
    /// A GP in `n` variables minimising `objective`, with no constraints yet.
    pub fn new(n: usize, objective: Posynomial) -> Result<Gp, OptimError> {
        check_posynomial(n, &objective)?;
        Ok(Gp {
            n,
            objective,
            le_one: Vec::new(),
            eq_one: Vec::new(),
        })
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Adds the constraint p(x) ≤ 1.
    pub fn add_le_one(&mut self, p: Posynomial) -> Result<(), OptimError> {
        check_posynomial(self.n, &p)?;
        self.le_one.push(p);
        Ok(())
    }

    /// Adds the constraint m(x) = 1.
    pub fn add_eq_one(&mut self, m: Monomial) -> Result<(), OptimError> {
        check_monomial(self.n, &m)?;
        self.eq_one.push(m);
        Ok(())
    }

    /// The conic program in v = (y, t, u…) (see the module doc for the row layout).
    fn conic(&self) -> Result<Qp, OptimError> {
        let n = self.n;
        let obj_terms = self.objective.terms.len();
        let epigraph = obj_terms > 1;
        let n_t = usize::from(epigraph);
        let n_u = if epigraph { obj_terms } else { 0 }
            + self
                .le_one
                .iter()
                .filter(|p| p.terms.len() > 1)
                .map(|p| p.terms.len())
                .sum::<usize>();
        let t_col = n;
        let mut next_u = n + n_t;
        let mut qp = Qp::new(n + n_t + n_u);

        let row = |m: &Monomial| -> Vec<(usize, f64)> { m.exponents.clone() };
        // Posynomial Σ exp(aₖ·y + bₖ − t·[with_t]) ≤ 1 through exp cones and one sum row.
        let mut posy_rows = |qp: &mut Qp, p: &Posynomial, with_t: bool| -> Result<(), OptimError> {
            let mut sum = Vec::with_capacity(p.terms.len());
            for m in &p.terms {
                let u = next_u;
                next_u += 1;
                let mut first: Vec<(usize, f64)> =
                    m.exponents.iter().map(|&(j, a)| (j, -a)).collect();
                if with_t {
                    first.push((t_col, 1.0));
                }
                qp.add_exp_cone([(&first, m.coeff.ln()), (&[], 1.0), (&[(u, -1.0)], 0.0)])?;
                sum.push((u, 1.0));
            }
            qp.add_row(&sum, RowKind::Nonnegative, 1.0)
        };

        if epigraph {
            qp.add_q(t_col, 1.0)?;
            posy_rows(&mut qp, &self.objective, true)?;
        } else {
            // Minimise a·y; the constant log c does not move the optimum.
            for &(j, a) in &self.objective.terms[0].exponents {
                qp.add_q(j, a)?;
            }
        }
        for p in &self.le_one {
            if p.terms.len() == 1 {
                let m = &p.terms[0];
                qp.add_row(&row(m), RowKind::Nonnegative, -m.coeff.ln())?;
            } else {
                posy_rows(&mut qp, p, false)?;
            }
        }
        for m in &self.eq_one {
            qp.add_row(&row(m), RowKind::Zero, -m.coeff.ln())?;
        }
        Ok(qp)
    }

    /// Solves the GP. `Err` only for bad input; every way the solver can end is a
    /// [`GpStatus`].
    pub fn solve(&self, settings: &GpSettings) -> Result<GpSolution, OptimError> {
        let qp = self.conic()?;
        let sol = qp.solve(&QpSettings {
            tol_gap: settings.tol_gap,
            tol_feas: settings.tol_feas,
            max_iter: settings.max_iter,
        })?;
        let status = GpStatus::from(sol.status);
        let x: Vec<f64> = sol.x.iter().take(self.n).map(|y| y.exp()).collect();
        let objective = self.objective.eval(&x);
        Ok(GpSolution {
            status,
            x,
            objective,
            iterations: sol.iterations,
        })
    }
}

fn check_monomial(n: usize, m: &Monomial) -> Result<(), OptimError> {
    if !(m.coeff.is_finite() && m.coeff > 0.0) {
        return Err(OptimError::Solver(format!(
            "GP monomial coefficient {} is not a finite number > 0",
            m.coeff
        )));
    }
    for (k, &(j, a)) in m.exponents.iter().enumerate() {
        if j >= n {
            return Err(OptimError::Solver(format!(
                "GP variable index {j} out of range (n = {n})"
            )));
        }
        if !a.is_finite() {
            return Err(OptimError::Solver(format!("GP exponent {a} not finite")));
        }
        if m.exponents[..k].iter().any(|&(i, _)| i == j) {
            return Err(OptimError::Solver(format!(
                "GP monomial names variable {j} twice"
            )));
        }
    }
    Ok(())
}

fn check_posynomial(n: usize, p: &Posynomial) -> Result<(), OptimError> {
    if p.terms.is_empty() {
        return Err(OptimError::Solver("GP posynomial has no terms".into()));
    }
    p.terms.iter().try_for_each(|m| check_monomial(n, m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clarabel::solver::SupportedConeT;

    #[test]
    fn builds_the_documented_rows() {
        // min 2·x0 + 3·x0^-1·x1  s.t. 0.5·x1^-1 ≤ 1 (linear), x0·x1 + x1 ≤ 1 (exp), x0 = 4 (zero).
        let obj = Posynomial::new(vec![
            Monomial::new(2.0, &[(0, 1.0)]),
            Monomial::new(3.0, &[(0, -1.0), (1, 1.0)]),
        ]);
        let mut gp = Gp::new(2, obj).unwrap();
        gp.add_le_one(Monomial::new(0.5, &[(1, -1.0)]).into())
            .unwrap();
        gp.add_le_one(Posynomial::new(vec![
            Monomial::new(1.0, &[(0, 1.0), (1, 1.0)]),
            Monomial::new(1.0, &[(1, 1.0)]),
        ]))
        .unwrap();
        gp.add_eq_one(Monomial::new(0.25, &[(0, 1.0)])).unwrap();
        let qp = gp.conic().unwrap();
        // v = (y0, y1, t, u0, u1, u2, u3): 2 + 1 + 4 columns.
        assert_eq!(qp.n(), 7);
        let cones = qp.cones();
        let kinds: Vec<&str> = cones
            .iter()
            .map(|c| match c {
                SupportedConeT::ExponentialConeT() => "exp",
                SupportedConeT::NonnegativeConeT(_) => "nonneg",
                SupportedConeT::ZeroConeT(_) => "zero",
                _ => "other",
            })
            .collect();
        // objective: exp, exp, Σu ≤ 1 and the linear row merge into one nonneg cone of 2;
        // the posynomial: exp, exp, Σu ≤ 1; then the equality.
        assert_eq!(
            kinds,
            vec!["exp", "exp", "nonneg", "exp", "exp", "nonneg", "zero"]
        );
        assert!(matches!(cones[2], SupportedConeT::NonnegativeConeT(2)));
        let (_, a) = qp.matrices();
        assert_eq!(a.m, 3 + 3 + 1 + 1 + 3 + 3 + 1 + 1);
        let dense = |r: usize| -> Vec<f64> {
            (0..a.n)
                .map(|c| {
                    (a.colptr[c]..a.colptr[c + 1])
                        .find(|&k| a.rowval[k] == r)
                        .map_or(0.0, |k| a.nzval[k])
                })
                .collect()
        };
        let rows: Vec<Vec<f64>> = (0..a.m).map(dense).collect();
        let z = [0.0; 7];
        let e = |k: usize, v: f64| -> Vec<f64> {
            let mut r = z.to_vec();
            r[k] = v;
            r
        };
        let expected: Vec<Vec<f64>> = vec![
            // objective term 2·x0: s1 = a·y + log 2 − t, s2 = 1, s3 = u0
            vec![-1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            z.to_vec(),
            e(3, -1.0),
            // objective term 3·x1/x0
            vec![1.0, -1.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            z.to_vec(),
            e(4, -1.0),
            // u0 + u1 ≤ 1
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0],
            // 0.5/x1 ≤ 1 as −y1 ≤ −log 0.5
            e(1, -1.0),
            // constraint term x0·x1 (no t entry)
            vec![-1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            z.to_vec(),
            e(5, -1.0),
            // constraint term x1
            e(1, -1.0),
            z.to_vec(),
            e(6, -1.0),
            // u2 + u3 ≤ 1
            vec![0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0],
            // 0.25·x0 = 1 as y0 = −log 0.25
            e(0, 1.0),
        ];
        assert_eq!(rows, expected);
        let (l2, l3, l05, l025) = (2f64.ln(), 3f64.ln(), -(0.5f64.ln()), -(0.25f64.ln()));
        let b = vec![
            l2, 1.0, 0.0, l3, 1.0, 0.0, 1.0, l05, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, l025,
        ];
        assert_eq!(qp.rhs(), &b[..]);
    }

    #[test]
    fn one_variable_closed_form() {
        // min x^1.5 s.t. 3/x ≤ 1: x = 3, f = 3^1.5.
        let mut gp = Gp::new(1, Monomial::new(1.0, &[(0, 1.5)]).into()).unwrap();
        gp.add_le_one(Monomial::new(3.0, &[(0, -1.0)]).into())
            .unwrap();
        let s = gp.solve(&GpSettings::default()).unwrap();
        assert_eq!(s.status, GpStatus::Solved);
        assert!((s.x[0] - 3.0).abs() < 1e-7, "{:?}", s.x);
        assert!((s.objective - 3f64.powf(1.5)).abs() < 1e-6);
    }

    #[test]
    fn two_term_objective_matches_calculus() {
        // min x + 1/x: x = 1, f = 2 (exp-cone path, no constraints).
        let obj = Posynomial::new(vec![
            Monomial::new(1.0, &[(0, 1.0)]),
            Monomial::new(1.0, &[(0, -1.0)]),
        ]);
        let s = Gp::new(1, obj)
            .unwrap()
            .solve(&GpSettings::default())
            .unwrap();
        assert!(s.status.is_optimal(), "{:?}", s.status);
        assert!((s.x[0] - 1.0).abs() < 1e-4 && (s.objective - 2.0).abs() < 1e-8);
    }

    #[test]
    fn infeasible_is_a_status() {
        // x ≤ 1 and x ≥ 2; and x + x ≤ 1 with x ≥ 1 through the exp-cone path.
        let mut gp = Gp::new(1, Monomial::new(1.0, &[(0, 1.0)]).into()).unwrap();
        gp.add_le_one(Monomial::new(1.0, &[(0, 1.0)]).into())
            .unwrap();
        gp.add_le_one(Monomial::new(2.0, &[(0, -1.0)]).into())
            .unwrap();
        let s = gp.solve(&GpSettings::default()).unwrap();
        assert_eq!(s.status, GpStatus::Infeasible);
        let mut gp = Gp::new(1, Monomial::new(1.0, &[(0, 1.0)]).into()).unwrap();
        gp.add_le_one(Posynomial::new(vec![
            Monomial::new(1.0, &[(0, 1.0)]),
            Monomial::new(1.0, &[(0, 1.0)]),
        ]))
        .unwrap();
        gp.add_le_one(Monomial::new(1.0, &[(0, -1.0)]).into())
            .unwrap();
        let s = gp.solve(&GpSettings::default()).unwrap();
        assert_eq!(s.status, GpStatus::Infeasible);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(Gp::new(1, Posynomial::new(vec![])).is_err());
        assert!(Gp::new(1, Monomial::new(0.0, &[(0, 1.0)]).into()).is_err());
        assert!(Gp::new(1, Monomial::new(1.0, &[(1, 1.0)]).into()).is_err());
        assert!(Gp::new(1, Monomial::new(1.0, &[(0, f64::NAN)]).into()).is_err());
        assert!(Gp::new(1, Monomial::new(1.0, &[(0, 1.0), (0, 2.0)]).into()).is_err());
    }
}

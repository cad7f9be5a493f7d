//! Convex quadratic (and exponential-cone) programs, as a thin adapter over clarabel, and a
//! non-negative least-squares solver built on it.
//!
//! *Problem form* (clarabel's): minimise ½·xᵀPx + qᵀx subject to A·x + s = b, s ∈ K.
//! Every constraint row is read as **s = b − a·x must lie in its cone**: a
//! [`RowKind::Zero`] row means a·x = b, a [`RowKind::Nonnegative`] row means a·x ≤ b.
//! To state x ≥ 0 write the row −x ≤ 0, i.e. coefficient −1 and right-hand side 0.
//! Three rows added together by [`Qp::add_exp_cone`] form one exponential cone: with
//! sᵣ = bᵣ − aᵣ·x for r = 1, 2, 3, the triple (s₁, s₂, s₃) must satisfy s₂·exp(s₁/s₂) ≤ s₃,
//! s₂ > 0 (clarabel's `ExponentialConeT`, rows in that order). [`super::gp`] builds its
//! geometric programs on this.
//!
//! The builder is row-wise with triplets (the pattern of good_lp's clarabel adapter): entries are
//! collected as (row, column, value) and turned into CSC by clarabel's `new_from_triplets`, so no
//! hand-written column pointers. Consecutive rows of the same kind are merged into one cone, so
//! cones are listed in row order. P is stored as its **upper triangle** (clarabel drops anything
//! below the diagonal). Nothing outside `optim/` names a clarabel type.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};

use super::OptimError;

/// Kind of a constraint row: which cone s = b − a·x must lie in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    /// s = 0: the equality a·x = b.
    Zero,
    /// s ≥ 0: the inequality a·x ≤ b.
    Nonnegative,
}

/// A convex QP under construction (see the module doc for the sign convention).
#[derive(Debug, Clone)]
pub struct Qp {
    n: usize,
    /// Upper-triangle entries of P: (row ≤ col, value); duplicates add up.
    p: Vec<(usize, usize, f64)>,
    q: Vec<f64>,
    /// Constraint entries (row, col, value); duplicates add up.
    a: Vec<(usize, usize, f64)>,
    b: Vec<f64>,
    /// One tag per row, in row order.
    rows: Vec<RowTag>,
}

/// What cone a row belongs to. `Exp` rows always come in consecutive triples.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RowTag {
    Linear(RowKind),
    Exp,
}

/// How the solve ended: our own copy of clarabel's status (verdict as data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Solved to the requested tolerances.
    Solved,
    /// Solved to the reduced tolerances only.
    AlmostSolved,
    /// The constraints cannot all hold (possibly only to reduced accuracy).
    Infeasible,
    /// The objective is unbounded below (possibly only to reduced accuracy).
    Unbounded,
    /// The iteration or time limit was reached.
    LimitReached,
    /// Numerical trouble or lack of progress.
    NumericalFailure,
}

/// Result of [`Qp::solve`].
#[derive(Debug, Clone)]
pub struct QpSolution {
    /// How the solve ended.
    pub status: QpStatus,
    /// The primal point (meaningful for `Solved`/`AlmostSolved`).
    pub x: Vec<f64>,
    /// ½xᵀPx + qᵀx at `x`.
    pub objective: f64,
    /// Interior-point iterations used.
    pub iterations: u32,
}

/// Tolerances for [`Qp::solve`]; tighter than clarabel's defaults because our problems are tiny
/// and our tests compare against closed forms.
#[derive(Debug, Clone, Copy)]
pub struct QpSettings {
    /// Absolute and relative duality-gap tolerance.
    pub tol_gap: f64,
    /// Primal/dual feasibility tolerance.
    pub tol_feas: f64,
    /// Iteration cap.
    pub max_iter: u32,
}

impl Default for QpSettings {
    fn default() -> Self {
        QpSettings {
            tol_gap: 1e-12,
            tol_feas: 1e-12,
            max_iter: 200,
        }
    }
}

impl Qp {
    /// An empty QP in `n` variables: P = 0, q = 0, no constraints.
    pub fn new(n: usize) -> Qp {
        Qp {
            n,
            p: Vec::new(),
            q: vec![0.0; n],
            a: Vec::new(),
            b: Vec::new(),
            rows: Vec::new(),
        }
    }

    /// Number of variables.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Adds `value` to the symmetric entries P(i, j) = P(j, i) (only the upper triangle is kept).
    pub fn add_p(&mut self, i: usize, j: usize, value: f64) -> Result<(), OptimError> {
        self.check_col(i)?;
        self.check_col(j)?;
        self.p.push((i.min(j), i.max(j), value));
        Ok(())
    }

    /// Adds `value` to q(i).
    pub fn add_q(&mut self, i: usize, value: f64) -> Result<(), OptimError> {
        self.check_col(i)?;
        self.q[i] += value;
        Ok(())
    }

    /// Appends the row `Σ coef·x[col]` (kind) `rhs`; see [`RowKind`] for the direction.
    pub fn add_row(
        &mut self,
        coeffs: &[(usize, f64)],
        kind: RowKind,
        rhs: f64,
    ) -> Result<(), OptimError> {
        self.push_row(coeffs, RowTag::Linear(kind), rhs)
    }

    /// Appends three rows forming one exponential cone: with `sᵣ = rhsᵣ − Σ coef·x[col]`, the
    /// triple (s₁, s₂, s₃) must satisfy s₂·exp(s₁/s₂) ≤ s₃ with s₂ > 0 (see the module doc).
    pub fn add_exp_cone(&mut self, rows: [(&[(usize, f64)], f64); 3]) -> Result<(), OptimError> {
        for (coeffs, _) in rows {
            for &(col, _) in coeffs {
                self.check_col(col)?;
            }
        }
        for (coeffs, rhs) in rows {
            self.push_row(coeffs, RowTag::Exp, rhs)?;
        }
        Ok(())
    }

    /// The right-hand sides b, one per row.
    #[cfg(test)]
    pub(super) fn rhs(&self) -> &[f64] {
        &self.b
    }

    /// Number of constraint rows so far.
    pub fn rows(&self) -> usize {
        self.b.len()
    }

    fn push_row(
        &mut self,
        coeffs: &[(usize, f64)],
        tag: RowTag,
        rhs: f64,
    ) -> Result<(), OptimError> {
        for &(col, _) in coeffs {
            self.check_col(col)?;
        }
        let row = self.b.len();
        for &(col, v) in coeffs {
            self.a.push((row, col, v));
        }
        self.b.push(rhs);
        self.rows.push(tag);
        Ok(())
    }

    fn check_col(&self, i: usize) -> Result<(), OptimError> {
        if i < self.n {
            Ok(())
        } else {
            Err(OptimError::Solver(format!(
                "QP variable index {i} out of range (n = {})",
                self.n
            )))
        }
    }

    /// The cones in row order: one per run of consecutive linear rows of the same kind, one
    /// `ExponentialConeT` per triple of exponential-cone rows.
    pub(super) fn cones(&self) -> Vec<SupportedConeT<f64>> {
        let mut cones = Vec::new();
        let mut i = 0;
        while i < self.rows.len() {
            match self.rows[i] {
                RowTag::Exp => {
                    cones.push(SupportedConeT::ExponentialConeT());
                    i += 3;
                }
                RowTag::Linear(kind) => {
                    let mut len = 0;
                    while i + len < self.rows.len() && self.rows[i + len] == RowTag::Linear(kind) {
                        len += 1;
                    }
                    cones.push(match kind {
                        RowKind::Zero => SupportedConeT::ZeroConeT(len),
                        RowKind::Nonnegative => SupportedConeT::NonnegativeConeT(len),
                    });
                    i += len;
                }
            }
        }
        cones
    }

    /// P (upper triangle) and A as CSC matrices.
    pub(super) fn matrices(&self) -> (CscMatrix<f64>, CscMatrix<f64>) {
        let (pi, pj, pv) = unzip3(&self.p);
        let p = CscMatrix::new_from_triplets(self.n, self.n, pi, pj, pv);
        let (ai, aj, av) = unzip3(&self.a);
        let a = CscMatrix::new_from_triplets(self.b.len(), self.n, ai, aj, av);
        (p, a)
    }

    /// Solves the QP. `Err` only for bad input (dimensions, non-finite data); every way the
    /// solver can end is a [`QpStatus`].
    pub fn solve(&self, settings: &QpSettings) -> Result<QpSolution, OptimError> {
        let finite = self.p.iter().all(|t| t.2.is_finite())
            && self.a.iter().all(|t| t.2.is_finite())
            && self.q.iter().all(|v| v.is_finite())
            && self.b.iter().all(|v| v.is_finite());
        if !finite {
            return Err(OptimError::Solver("QP data not finite".into()));
        }
        let (p, a) = self.matrices();
        let cones = self.cones();
        let s = DefaultSettingsBuilder::<f64>::default()
            .verbose(false)
            .max_iter(settings.max_iter)
            .tol_gap_abs(settings.tol_gap)
            .tol_gap_rel(settings.tol_gap)
            .tol_feas(settings.tol_feas)
            .build()
            .map_err(|e| OptimError::Solver(format!("clarabel settings: {e}")))?;
        let mut solver = DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, s)
            .map_err(|e| OptimError::Solver(format!("clarabel: {e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        let status = match sol.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                QpStatus::Unbounded
            }
            SolverStatus::MaxIterations | SolverStatus::MaxTime => QpStatus::LimitReached,
            SolverStatus::NumericalError
            | SolverStatus::InsufficientProgress
            | SolverStatus::Unsolved
            | SolverStatus::CallbackTerminated => QpStatus::NumericalFailure,
        };
        Ok(QpSolution {
            status,
            x: sol.x.clone(),
            objective: sol.obj_val,
            iterations: sol.iterations,
        })
    }
}

fn unzip3(t: &[(usize, usize, f64)]) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
    let mut i = Vec::with_capacity(t.len());
    let mut j = Vec::with_capacity(t.len());
    let mut v = Vec::with_capacity(t.len());
    for &(r, c, x) in t {
        i.push(r);
        j.push(c);
        v.push(x);
    }
    (i, j, v)
}

/// Result of [`nnls`].
#[derive(Debug, Clone)]
pub struct NnlsSolution {
    /// The minimiser x ≥ 0.
    pub x: Vec<f64>,
    /// ‖A·x − b‖₂ at `x`.
    pub residual_norm: f64,
    /// Indices with x = 0 (the active bounds), after polishing.
    pub active: Vec<usize>,
}

/// Non-negative least squares: minimise ½‖A·x − b‖² subject to x ≥ 0.
///
/// *Model.* Solved as the QP P = DAᵀAD (upper triangle), q = −DAᵀb, rows −y ≤ 0
/// (NonnegativeConeT with A_con = −I, b_con = 0), where D = diag(1/‖aⱼ‖) scales the columns to
/// unit norm (a positive scaling keeps the cone; x = D·y). The interior-point answer is then
/// *polished*: bounds with y ≤ 1e-9·max y are taken as active, the unconstrained least-squares
/// problem on the free columns is solved by SVD, and the polished point is kept only if it
/// satisfies the KKT conditions (free x > 0, gradient Aᵀ(Ax − b) ≥ 0 on the active set, within
/// tolerance); otherwise the clarabel point (clamped at 0) is returned.
///
/// *Errors.* Dimension mismatch, non-finite data, a zero column, or a solver status other than
/// `Solved`/`AlmostSolved`.
pub fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<NnlsSolution, OptimError> {
    let (m, n) = a.shape();
    if b.len() != m || m == 0 || n == 0 {
        return Err(OptimError::Solver(format!(
            "NNLS dimensions: A is {m}×{n}, b has {} entries",
            b.len()
        )));
    }
    if !(a.iter().all(|v| v.is_finite()) && b.iter().all(|v| v.is_finite())) {
        return Err(OptimError::Solver("NNLS data not finite".into()));
    }
    let norms: Vec<f64> = (0..n).map(|j| a.column(j).norm()).collect();
    if let Some(j) = norms.iter().position(|&c| c <= 0.0) {
        return Err(OptimError::Solver(format!("NNLS column {j} is zero")));
    }
    let scale = DMatrix::from_diagonal(&DVector::from_iterator(n, norms.iter().map(|c| 1.0 / c)));
    let a_s = a * &scale;
    let ata = a_s.transpose() * &a_s;
    let atb = a_s.transpose() * b;

    let mut qp = Qp::new(n);
    for j in 0..n {
        for i in 0..=j {
            qp.add_p(i, j, ata[(i, j)])?;
        }
        qp.add_q(j, -atb[j])?;
    }
    for j in 0..n {
        // s = 0 − (−y_j) = y_j ≥ 0.
        qp.add_row(&[(j, -1.0)], RowKind::Nonnegative, 0.0)?;
    }
    let sol = qp.solve(&QpSettings::default())?;
    match sol.status {
        QpStatus::Solved | QpStatus::AlmostSolved => {}
        other => {
            return Err(OptimError::Solver(format!(
                "NNLS QP ended with {other:?} after {} iterations",
                sol.iterations
            )));
        }
    }
    let y: Vec<f64> = sol.x.iter().map(|v| v.max(0.0)).collect();
    let y_max = y.iter().cloned().fold(0.0, f64::max);
    let active: Vec<usize> = (0..n)
        .filter(|&j| y[j] <= 1e-9 * y_max.max(1e-300))
        .collect();
    let polished = polish(&a_s, b, &active);
    let y_final = match polished {
        Some(p) => p,
        None => y,
    };
    let x: Vec<f64> = (0..n).map(|j| y_final[j] / norms[j]).collect();
    let xv = DVector::from_column_slice(&x);
    let residual_norm = (a * &xv - b).norm();
    let active = (0..n).filter(|&j| x[j] <= 0.0).collect();
    Ok(NnlsSolution {
        x,
        residual_norm,
        active,
    })
}

/// Least squares on the free columns with the `active` ones at zero; `Some` if KKT holds.
fn polish(a: &DMatrix<f64>, b: &DVector<f64>, active: &[usize]) -> Option<Vec<f64>> {
    let n = a.ncols();
    let free: Vec<usize> = (0..n).filter(|j| !active.contains(j)).collect();
    let mut y = vec![0.0; n];
    if !free.is_empty() {
        let af = a.select_columns(free.iter());
        let svd = af.svd(true, true);
        let yf = svd.solve(b, 1e-14).ok()?;
        for (k, &j) in free.iter().enumerate() {
            if yf[k] <= 0.0 {
                return None;
            }
            y[j] = yf[k];
        }
    }
    let r = a * DVector::from_column_slice(&y) - b;
    let grad = a.transpose() * r;
    let tol = 1e-9 * b.norm().max(1e-300);
    if active.iter().all(|&j| grad[j] >= -tol) {
        Some(y)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_upper_triangular_p_and_row_ordered_cones() {
        let mut qp = Qp::new(2);
        qp.add_p(0, 0, 2.0).unwrap();
        qp.add_p(1, 0, 0.5).unwrap(); // lower entry goes to the upper triangle
        qp.add_p(1, 1, 1.0).unwrap();
        qp.add_row(&[(0, 1.0), (1, 1.0)], RowKind::Zero, 1.0)
            .unwrap();
        qp.add_row(&[(0, -1.0)], RowKind::Nonnegative, 0.0).unwrap();
        qp.add_row(&[(1, -1.0)], RowKind::Nonnegative, 0.0).unwrap();
        let (p, a) = qp.matrices();
        assert_eq!(p.colptr, vec![0, 1, 3]);
        assert_eq!(p.rowval, vec![0, 0, 1]);
        assert_eq!(p.nzval, vec![2.0, 0.5, 1.0]);
        assert_eq!(a.m, 3);
        assert_eq!(a.colptr, vec![0, 2, 4]);
        assert_eq!(a.rowval, vec![0, 1, 0, 2]);
        assert_eq!(a.nzval, vec![1.0, -1.0, 1.0, -1.0]);
        let cones = qp.cones();
        assert_eq!(cones.len(), 2);
        assert!(matches!(cones[0], SupportedConeT::ZeroConeT(1)));
        assert!(matches!(cones[1], SupportedConeT::NonnegativeConeT(2)));
    }

    #[test]
    fn small_qp_matches_closed_form() {
        // min ½(2x² + y²) with x + y = 1, x, y ≥ 0: optimum x = 1/3, y = 2/3.
        let mut qp = Qp::new(2);
        qp.add_p(0, 0, 2.0).unwrap();
        qp.add_p(1, 1, 1.0).unwrap();
        qp.add_row(&[(0, 1.0), (1, 1.0)], RowKind::Zero, 1.0)
            .unwrap();
        qp.add_row(&[(0, -1.0)], RowKind::Nonnegative, 0.0).unwrap();
        qp.add_row(&[(1, -1.0)], RowKind::Nonnegative, 0.0).unwrap();
        let s = qp.solve(&QpSettings::default()).unwrap();
        assert_eq!(s.status, QpStatus::Solved);
        assert!((s.x[0] - 1.0 / 3.0).abs() < 1e-8, "{:?}", s.x);
        assert!((s.x[1] - 2.0 / 3.0).abs() < 1e-8, "{:?}", s.x);
    }

    #[test]
    fn infeasible_qp_is_a_status_not_an_error() {
        // x ≤ −1 and x ≥ 0.
        let mut qp = Qp::new(1);
        qp.add_p(0, 0, 1.0).unwrap();
        qp.add_row(&[(0, 1.0)], RowKind::Nonnegative, -1.0).unwrap();
        qp.add_row(&[(0, -1.0)], RowKind::Nonnegative, 0.0).unwrap();
        let s = qp.solve(&QpSettings::default()).unwrap();
        assert_eq!(s.status, QpStatus::Infeasible);
    }

    #[test]
    fn nnls_clips_a_negative_coefficient() {
        // Columns (1,0,0),(0,1,0); b = (1, −1, 0): unconstrained x = (1, −1), NNLS x = (1, 0).
        let a = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let b = DVector::from_column_slice(&[1.0, -1.0, 0.0]);
        let s = nnls(&a, &b).unwrap();
        assert!(
            (s.x[0] - 1.0).abs() < 1e-12 && s.x[1].abs() < 1e-15,
            "{:?}",
            s.x
        );
        assert_eq!(s.active, vec![1]);
        assert!((s.residual_norm - 1.0).abs() < 1e-12);
    }

    #[test]
    fn exp_cone_rows_are_grouped_in_row_order() {
        // Rows: x0 ≤ 1 (linear), then the cone (x0, 1, e⁵), then x0 ≥ −9 (linear).
        let mut qp = Qp::new(1);
        qp.add_row(&[(0, 1.0)], RowKind::Nonnegative, 10.0).unwrap();
        qp.add_exp_cone([(&[(0, -1.0)], 0.0), (&[], 1.0), (&[], 5f64.exp())])
            .unwrap();
        qp.add_row(&[(0, -1.0)], RowKind::Nonnegative, 9.0).unwrap();
        let cones = qp.cones();
        assert_eq!(cones.len(), 3);
        assert!(matches!(cones[0], SupportedConeT::NonnegativeConeT(1)));
        assert!(matches!(cones[1], SupportedConeT::ExponentialConeT()));
        assert!(matches!(cones[2], SupportedConeT::NonnegativeConeT(1)));
        let (_, a) = qp.matrices();
        assert_eq!(a.m, 5);
        assert_eq!(a.rowval, vec![0, 1, 4]);
        assert_eq!(a.nzval, vec![1.0, -1.0, -1.0]);
        // max x0 s.t. 1·exp(x0/1) ≤ e⁵: x0 = 5. (The 1e-12 QP defaults are tighter than an
        // exponential cone reaches: clarabel then says AlmostSolved.)
        qp.add_q(0, -1.0).unwrap();
        let settings = QpSettings {
            tol_gap: 1e-9,
            tol_feas: 1e-9,
            ..QpSettings::default()
        };
        let s = qp.solve(&settings).unwrap();
        assert_eq!(s.status, QpStatus::Solved);
        assert!((s.x[0] - 5.0).abs() < 1e-7, "{:?}", s.x);
    }

    #[test]
    fn bad_exp_cone_index_adds_no_rows() {
        let mut qp = Qp::new(1);
        assert!(
            qp.add_exp_cone([(&[(0, 1.0)], 0.0), (&[], 1.0), (&[(2, 1.0)], 0.0)])
                .is_err()
        );
        assert_eq!(qp.rows(), 0);
    }

    #[test]
    fn bad_index_is_an_error() {
        let mut qp = Qp::new(1);
        assert!(qp.add_p(0, 1, 1.0).is_err());
        assert!(qp.add_row(&[(3, 1.0)], RowKind::Zero, 0.0).is_err());
    }
}

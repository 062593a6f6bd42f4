//! Single-input single-output linear time-invariant systems in state-space form: realization of
//! a rational transfer function, series and feedback connection, frequency response, poles, DC
//! gain and an exact (zero-order-hold, matrix-exponential) step response.

use nalgebra::{Complex, DMatrix, DVector};

/// A complex number (frequency responses, poles).
pub type C64 = Complex<f64>;

/// ẋ = A·x + B·u, y = C·x + D·u (one input, one output).
#[derive(Debug, Clone, PartialEq)]
pub struct Ss {
    pub a: DMatrix<f64>,
    pub b: DVector<f64>,
    /// The output row, stored as a column vector.
    pub c: DVector<f64>,
    pub d: f64,
}

impl Ss {
    /// A static gain: no states, y = d·u.
    pub fn gain(d: f64) -> Ss {
        Ss { a: DMatrix::zeros(0, 0), b: DVector::zeros(0), c: DVector::zeros(0), d }
    }

    /// Number of states.
    pub fn order(&self) -> usize {
        self.a.nrows()
    }

    /// The controllable canonical realization of num(s)/den(s) (coefficients highest power
    /// first, as [`actccs_model::controller::transfer_function`] gives them). Proper only.
    pub fn from_tf(num: &[f64], den: &[f64]) -> Result<Ss, String> {
        let first = den.iter().position(|&a| a != 0.0).ok_or("zero denominator")?;
        let den = &den[first..];
        let num_first = num.iter().position(|&a| a != 0.0).unwrap_or(num.len());
        let num = &num[num_first..];
        let n = den.len() - 1;
        if num.len() > den.len() {
            return Err(format!(
                "improper transfer function: numerator degree {} > denominator degree {n}",
                num.len() - 1
            ));
        }
        if num.iter().chain(den).any(|v| !v.is_finite()) {
            return Err("transfer function coefficients must be finite".into());
        }
        let lead = den[0];
        let q: Vec<f64> = den.iter().map(|v| v / lead).collect();
        let mut p = vec![0.0; n + 1 - num.len()];
        p.extend(num.iter().map(|v| v / lead));
        let d = p[0];
        // b_i, the coefficient of s^(n−i) of the strictly proper remainder, i = 1..n.
        let rem: Vec<f64> = (0..=n).map(|i| p[i] - d * q[i]).collect();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n.saturating_sub(1) {
            a[(i, i + 1)] = 1.0;
        }
        for j in 0..n {
            a[(n - 1, j)] = -q[n - j];
        }
        let mut b = DVector::zeros(n);
        if n > 0 {
            b[n - 1] = 1.0;
        }
        let c = DVector::from_iterator(n, (0..n).map(|j| rem[n - j]));
        Ok(Ss { a, b, c, d })
    }

    /// G(jω) = C·(jωI − A)⁻¹·B + D.
    pub fn freq(&self, w: f64) -> C64 {
        self.eval(C64::new(0.0, w))
    }

    /// G(s) = C·(sI − A)⁻¹·B + D at any complex s.
    pub fn eval(&self, s: C64) -> C64 {
        let n = self.order();
        if n == 0 {
            return C64::new(self.d, 0.0);
        }
        let m = DMatrix::from_fn(n, n, |i, j| {
            let diag = if i == j { s } else { C64::new(0.0, 0.0) };
            diag - C64::new(self.a[(i, j)], 0.0)
        });
        let rhs = DVector::from_iterator(n, self.b.iter().map(|&v| C64::new(v, 0.0)));
        match m.lu().solve(&rhs) {
            Some(x) => x.iter().zip(self.c.iter()).map(|(xi, &ci)| xi * ci).sum::<C64>() + self.d,
            None => C64::new(f64::INFINITY, 0.0),
        }
    }

    /// The eigenvalues of A, sorted by real part (slowest last), then imaginary part.
    pub fn poles(&self) -> Vec<C64> {
        if self.order() == 0 {
            return Vec::new();
        }
        let mut p: Vec<C64> = self.a.complex_eigenvalues().iter().copied().collect();
        p.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        p
    }

    /// All poles strictly in the left half-plane.
    pub fn is_stable(&self) -> bool {
        self.poles().iter().all(|p| p.re < 0.0)
    }

    /// y/u at s = 0 (None if A is singular).
    pub fn dc_gain(&self) -> Option<f64> {
        if self.order() == 0 {
            return Some(self.d);
        }
        let x = self.a.clone().lu().solve(&self.b)?;
        Some(self.d - self.c.dot(&x))
    }

    /// `first` then `second`: u → first → second → y.
    pub fn series(first: &Ss, second: &Ss) -> Ss {
        let (n1, n2) = (first.order(), second.order());
        let mut a = DMatrix::zeros(n1 + n2, n1 + n2);
        a.view_mut((0, 0), (n1, n1)).copy_from(&first.a);
        a.view_mut((n1, n1), (n2, n2)).copy_from(&second.a);
        a.view_mut((n1, 0), (n2, n1)).copy_from(&(&second.b * first.c.transpose()));
        let mut b = DVector::zeros(n1 + n2);
        b.rows_mut(0, n1).copy_from(&first.b);
        b.rows_mut(n1, n2).copy_from(&(&second.b * first.d));
        let mut c = DVector::zeros(n1 + n2);
        c.rows_mut(0, n1).copy_from(&(&first.c * second.d));
        c.rows_mut(n1, n2).copy_from(&second.c);
        Ss { a, b, c, d: second.d * first.d }
    }

    /// The closed loop r → y of `forward` (e → y) with `back` (y → m) in the feedback path,
    /// e = r − m (negative feedback). Errors if 1 + D_forward·D_back = 0 (algebraic loop).
    pub fn feedback(forward: &Ss, back: &Ss) -> Result<Ss, String> {
        let (np, nh) = (forward.order(), back.order());
        let den = 1.0 + back.d * forward.d;
        if den.abs() < 1e-12 {
            return Err("ill-posed feedback: 1 + D·D_h = 0".into());
        }
        let k = 1.0 / den;
        let n = np + nh;
        // e = Ex·x + Er·r, x = [xp; xh]
        let mut ex = DVector::zeros(n);
        ex.rows_mut(0, np).copy_from(&(&forward.c * (-back.d * k)));
        ex.rows_mut(np, nh).copy_from(&(&back.c * (-k)));
        let er = k;
        // y = Yx·x + Yr·r
        let mut yx = DVector::zeros(n);
        yx.rows_mut(0, np).copy_from(&forward.c);
        yx += &ex * forward.d;
        let yr = forward.d * er;
        let mut bp = DVector::zeros(n);
        bp.rows_mut(0, np).copy_from(&forward.b);
        let mut bh = DVector::zeros(n);
        bh.rows_mut(np, nh).copy_from(&back.b);
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (np, np)).copy_from(&forward.a);
        a.view_mut((np, np), (nh, nh)).copy_from(&back.a);
        a += &bp * ex.transpose() + &bh * yx.transpose();
        let b = &bp * er + &bh * yr;
        Ok(Ss { a, b, c: yx, d: yr })
    }

    /// The response to a unit step in u from x = 0 over [0, t_end] at `n` equal intervals, exact
    /// for the piecewise-constant input (x_{k+1} = Φ·x_k + Γ, [Φ Γ] from exp([[A, B], [0, 0]]·h)).
    /// Returns (t, y), n + 1 samples each.
    pub fn step(&self, t_end: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
        let h = t_end / n as f64;
        let m = self.order();
        let mut aug = DMatrix::zeros(m + 1, m + 1);
        aug.view_mut((0, 0), (m, m)).copy_from(&(&self.a * h));
        aug.view_mut((0, m), (m, 1)).copy_from(&(&self.b * h));
        let e = aug.exp();
        let phi = e.view((0, 0), (m, m)).into_owned();
        let gamma = e.view((0, m), (m, 1)).column(0).into_owned();
        let mut x = DVector::zeros(m);
        let mut t = Vec::with_capacity(n + 1);
        let mut y = Vec::with_capacity(n + 1);
        for k in 0..=n {
            t.push(k as f64 * h);
            // The step is applied at t = 0+: y(0) = C·0 + D·1.
            y.push(self.c.dot(&x) + self.d);
            x = &phi * &x + &gamma;
        }
        (t, y)
    }
}

/// num(s)/den(s) at a complex s (coefficients highest power first).
pub fn tf_eval(num: &[f64], den: &[f64], s: C64) -> C64 {
    let horner = |c: &[f64]| c.iter().fold(C64::new(0.0, 0.0), |acc, &v| acc * s + v);
    horner(num) / horner(den)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realization_matches_the_transfer_function() {
        let num = [2.0, 3.0, 1.0];
        let den = [0.5, 4.0, 0.0];
        let ss = Ss::from_tf(&num, &den).unwrap();
        for w in [0.1, 1.0, 7.0, 100.0] {
            let s = C64::new(0.0, w);
            assert!(
                (ss.freq(w) - tf_eval(&num, &den, s)).norm() < 1e-9 * tf_eval(&num, &den, s).norm()
            );
        }
        let g = Ss::from_tf(&[3.0], &[1.0]).unwrap();
        assert_eq!((g.order(), g.d), (0, 3.0));
    }

    #[test]
    fn feedback_of_an_integrator() {
        // 1/s with unity feedback: 1/(s + 1), step → 1 − e^−t.
        let p = Ss::from_tf(&[1.0], &[1.0, 0.0]).unwrap();
        let cl = Ss::feedback(&p, &Ss::gain(1.0)).unwrap();
        assert!((cl.poles()[0].re + 1.0).abs() < 1e-12);
        let (t, y) = cl.step(5.0, 500);
        for (t, y) in t.iter().zip(&y) {
            assert!((y - (1.0 - (-t).exp())).abs() < 1e-12);
        }
        assert!((cl.dc_gain().unwrap() - 1.0).abs() < 1e-12);
        let s = Ss::series(&p, &Ss::from_tf(&[2.0], &[1.0, 3.0]).unwrap());
        let w = 2.0;
        let expect = tf_eval(&[2.0], &[1.0, 3.0, 0.0], C64::new(0.0, w));
        assert!((s.freq(w) - expect).norm() < 1e-12);
    }
}

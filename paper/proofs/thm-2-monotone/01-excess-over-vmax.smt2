; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-excess-over-vmax.smt2
; proof: thm-2-monotone (claims: thm-2-monotone, sec-4.2-remark)
; step 01-excess-over-vmax: Eq. 4.13 - V_MAX = (eps_R - (1-gamma) V_MAX) / (1 - gamma (1 - eps_T/2))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const V_MAX Real) ; bound on every value of M and M_hat
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const eps_T Real) ; L1 transition error (Eq. 4.2)
(declare-const gamma Real) ; discount
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(assert (> V_MAX 0.0)) ; [domain] V_MAX > 0
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
(let ((a!2 (/ (+ eps_R (* gamma (/ eps_T 2.0) V_MAX)) a!1))
      (a!3 (/ (- eps_R (* (- 1.0 gamma) V_MAX)) a!1)))
  (= (- a!2 V_MAX) a!3))))
(assert (not goal))
(check-sat)

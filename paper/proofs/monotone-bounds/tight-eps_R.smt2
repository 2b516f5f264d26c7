; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 tight-eps_R.smt2
; proof: monotone-bounds (claims: monotone-bounds)
; step tight-eps_R: tight is non-decreasing in eps_R
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const eps_R Real) ; reward error
(declare-const eps_R_2 Real) ; a second eps_R
(declare-const eps_T Real) ; transition error (L1; per entry for the options bounds)
(declare-const gamma Real) ; discount
(declare-const r_max Real) ; rewards lie in [0, r_max]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= the reward range
(assert (and (>= eps_R_2 0.0) (<= eps_R_2 r_max) (> r_max 0.0))) ; [domain] 0 <= eps_R <= the reward range (for eps_R_2)
(assert (<= eps_R eps_R_2)) ; [domain] eps_R <= eps_R_2
(define-fun goal () Bool (let ((a!1 (- 1.0 (* gamma (- 1.0 (/ eps_T 2.0))))))
  (<= (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R) a!1))
      (- (/ r_max (- 1.0 gamma)) (/ (- r_max eps_R_2) a!1)))))
(assert (not goal))
(check-sat)
